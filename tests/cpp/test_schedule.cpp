// The schedule file's text (monaca/schedule.hpp): doubles written in the shortest form that
// reads back to the same bits, the layout of spec §6, and errors that name the file, the
// line and the field.
#include "monaca/error.hpp"
#include "monaca/schedule.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cstring>
#include <string>

using namespace monaca;

namespace {

// One key interval 0..30 at koma 3 (2 in-betweens, a spare slot held on the key).
Schedule small_schedule() {
    Schedule s;
    s.source.path = "clip.bvh";
    s.source.num_frames = 31;
    s.keyposes = {0, 30};
    IntervalSchedule iv;
    iv.start = 0;
    iv.end = 30;
    iv.koma = 3;
    iv.inbetweens = {10, 20};
    s.intervals = {iv};
    s.drawings = {{0, 0, 3, DrawingRole::Key, 0, 0}, {10, 3, 3, DrawingRole::Inbetween, 0, 0},
                  {20, 6, 3, DrawingRole::Inbetween, 0, 0}, {30, 9, 3, DrawingRole::Key, 0, 0}};
    s.settings_json = "{\"timing\": {\"koma\": 3}, \"view\": {\"fov_deg\": 40.5}}";
    s.validate();
    return s;
}

}  // namespace

TEST_CASE("schedule text: doubles read back to the same bits; frame lists on one line") {
    Schedule s = small_schedule();
    s.source.height = 0.1 + 0.2;  // 0.30000000000000004: needs 17 digits
    s.source.fps = 119.88011988011988;
    s.source.file_fps = 1e-7;
    Cut c;
    c.out_end = s.num_out_frames();
    c.camera.position = {1.0 / 3.0, -2.5e-300, 12345678.901234567};
    s.cuts = {c};
    const std::string text = format_schedule(s);
    const Schedule back = parse_schedule(text, "s.json");
    CHECK(std::memcmp(&back.source.height, &s.source.height, sizeof(double)) == 0);
    CHECK(back.source.fps == s.source.fps);
    CHECK(back.source.file_fps == s.source.file_fps);
    CHECK(back.cuts[0].camera.position == c.camera.position);
    CHECK(format_schedule(back) == text);
    CHECK(text.find("\"keyposes\": [0, 30],") != std::string::npos);
    CHECK(text.find("\"inbetweens\": [10, 20],") != std::string::npos);
    CHECK(text.find("\"num_frames\": 31,") != std::string::npos);
    CHECK(text.find("\"height\": 0.30000000000000004,") != std::string::npos);
    CHECK(text.find("\"fov_deg\": 40.5") != std::string::npos);  // the settings, kept as written
    CHECK(text.rfind("{\n  \"format\": \"monaca.schedule\",\n  \"version\": 1,\n", 0) == 0);
}

TEST_CASE("schedule text: a broken field names the file, its line and the field; bad JSON the line and column") {
    const std::string text = format_schedule(small_schedule());
    auto line_of = [&](const std::string& needle) {
        const std::size_t at = text.find(needle);
        REQUIRE(at != std::string::npos);
        return 1 + static_cast<int>(std::count(text.begin(), text.begin() + static_cast<std::ptrdiff_t>(at), '\n'));
    };
    // The error parse_schedule raises on `bad` (a test failure if it raises none).
    auto error_of = [](const std::string& bad) {
        try {
            parse_schedule(bad, "bad.json");
        } catch (const ParseError& e) {
            return e;
        }
        FAIL("expected ParseError");
        return ParseError("", 0, "");
    };
    std::string bad = text;
    bad.replace(bad.find("\"source_frame\": 10"), 18, "\"source_frame\": 1.5");
    ParseError e = error_of(bad);
    CHECK(e.file() == "bad.json");
    CHECK(e.line() == line_of("\"source_frame\": 10"));
    CHECK(std::string(e.what()).find("drawings[1].source_frame") != std::string::npos);
    bad = text;
    const std::size_t at = bad.find("      \"hold\": 3,\n");
    bad.erase(at, std::strlen("      \"hold\": 3,\n"));  // drawing 0 loses its hold
    e = error_of(bad);
    // A missing member: the line of the object that lacks it.
    CHECK(e.line() == line_of("\"drawings\": [") + 1);
    CHECK(std::string(e.what()).find("drawings[0].hold': missing") != std::string::npos);
    bad = text;
    bad.replace(bad.find("\"end\": 30,"), 10, "\"end\": 30");  // a comma short
    e = error_of(bad);
    CHECK(e.line() == line_of("\"end\": 30") + 1);
    CHECK(std::string(e.what()).find("column ") != std::string::npos);
    CHECK_THROWS_WITH_AS(parse_schedule("{\"format\": \"monaca.schedule\", \"format\": \"x\"}", "dup.json"),
                         doctest::Contains("appears twice"), ParseError);
}
