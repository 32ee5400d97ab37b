// JSON text in and out for the schedule and settings files, through nlohmann/json (private:
// no public header names it, so a C++ tool linking the library never sees it). nlohmann
// gives the values; this layer adds what the files promise (spec §5, §6): errors that name
// the file and the line, a key given twice rejected rather than silently dropped, and a
// written layout that reads like the spec's example and is byte-identical run to run.
#pragma once

#include <nlohmann/json.hpp>

#include <string>

namespace monaca::detail {

/// Objects keep their key order, so what was read is written back in the same order.
using Json = nlohmann::ordered_json;

/// Parses a whole JSON document. Throws ParseError naming `source_name`, the line and the
/// column for malformed text, a key that appears twice in one object, nesting deeper than
/// 256 levels or a number outside the range of a double.
Json parse_json(const std::string& text, const std::string& source_name);

/// The line (1-based) on which the value at `field` starts in `text`: `field` is a path as
/// the readers' messages name it ("intervals[1].koma", "source.fps"). For a field that is
/// not in the text, the line of the deepest value on its path that is (for a missing member,
/// the object that lacks it). Only called on the way to an error, so it parses again rather
/// than keep a line for every value of every document.
int json_line(const std::string& text, const std::string& field);

/// The text: two-space indentation; an array of numbers, strings or booleans on one line (a
/// frame list reads like the spec's example); integral numbers below 1e15 without a
/// fraction, any other double in its shortest form that reads back to the same bits
/// (std::to_chars); NaN and infinities, which JSON lacks, as null. Ends with a newline.
std::string dump_json(const Json& json);

}  // namespace monaca::detail
