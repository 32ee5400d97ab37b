#include "monaca/pipeline.hpp"

#include "monaca/conversion.hpp"

namespace monaca {

// The stages themselves live in conversion.cpp (issue 19: the pipeline as stage jobs over one
// typed context); convert() is their list run once, so a host that runs them one by one
// gets the same bits.
ConversionResult convert(const Motion& input, const Settings& settings, const std::string& source_path, int threads) {
    Conversion conversion(input, settings, source_path, threads);
    conversion.run();
    return conversion.take_result();
}

}  // namespace monaca
