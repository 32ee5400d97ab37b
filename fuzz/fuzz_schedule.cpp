// libFuzzer target for the schedule file reader (the JSON layer, the field reader and the
// invariant check, issue 10). Any input must give a Schedule or a monaca::Error; anything
// else is a bug. An accepted schedule is written back and must read again to the same text,
// and its per-output-frame tables (what hosts key) must be computable.
#include "monaca/error.hpp"
#include "monaca/schedule.hpp"

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

[[noreturn]] void broken(const std::string& what) {
    std::fprintf(stderr, "fuzz_schedule: %s\n", what.c_str());
    std::abort();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
    using namespace monaca;
    const std::string text(reinterpret_cast<const char*>(data), size);

    Schedule s;
    try {
        s = parse_schedule(text, "fuzz.json");
    } catch (const Error&) {
        return 0;
    }
    const std::string written = format_schedule(s);
    try {
        const Schedule back = parse_schedule(written, "<format_schedule>");
        if (format_schedule(back) != written) broken("the schedule round trip is not stable");
    } catch (const Error& e) {
        broken(std::string("format_schedule wrote text that parse_schedule rejects: ") + e.what());
    }
    if (s.num_out_frames() < 1) broken("a validated schedule has no output frames");
    const std::vector<int> per_frame = s.source_frame_per_out_frame();
    for (int f : per_frame)
        if (f < 0) broken("a validated schedule leaves an output frame without a drawing");
    return 0;
}
