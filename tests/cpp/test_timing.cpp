#include "monaca/error.hpp"
#include "monaca/schedule.hpp"
#include "monaca/timing.hpp"

#include <doctest/doctest.h>

using namespace monaca;

namespace {
// Checks the spec §6 invariants directly (independently of Schedule::validate).
void check_tiling(const std::vector<Drawing>& d) {
    REQUIRE(!d.empty());
    CHECK(d.front().out_frame == 0);
    for (std::size_t i = 1; i < d.size(); ++i) CHECK(d[i].out_frame == d[i - 1].out_frame + d[i - 1].hold);
    for (const Drawing& x : d) CHECK(x.hold >= 1);
}

Schedule wrap(const std::vector<IntervalTiming>& ivs, const std::vector<Drawing>& d) {
    Schedule s;
    s.source.num_frames = ivs.back().end + 1;
    s.keyposes.push_back(ivs.front().start);
    for (const IntervalTiming& iv : ivs) {
        s.keyposes.push_back(iv.end);
        IntervalSchedule is;
        is.start = iv.start;
        is.end = iv.end;
        is.koma = iv.koma;
        is.inbetweens = iv.inbetweens;
        is.obake = iv.obake;
        if (!iv.obake.empty()) is.omitted = FrameRange{iv.obake.front(), iv.obake.back()};
        s.intervals.push_back(is);
    }
    s.drawings = d;
    return s;
}
}  // namespace

TEST_CASE("keys map to round(K * fps_out / fps_in) snapped to the koma grid") {
    // 120 -> 24 fps: factor 1/5. Keys 0, 57, 130, 212, 479 -> raw 0, 11.4, 26, 42.4, 95.8.
    const std::vector<int> out = key_out_frames({0, 57, 130, 212, 479}, {3, 3, 3, 3}, 120, 24);
    CHECK(out == std::vector<int>{0, 12, 27, 42, 96});
    for (std::size_t i = 1; i < out.size(); ++i) CHECK((out[i] - out[i - 1]) % 3 == 0);
    // A key interval shorter than a koma still gets one slot (keys strictly increasing).
    const std::vector<int> tight = key_out_frames({0, 2, 4}, {3, 3}, 120, 24);
    CHECK(tight == std::vector<int>{0, 3, 6});
    CHECK_THROWS_AS(key_out_frames({0, 10}, {5}, 120, 24), SettingsError);
}

TEST_CASE("hold placements spend the spare slots as the spec says") {
    // 60 source frames at 120 fps = 12 output frames = 4 slots of 3; 1 key + 2 in-betweens.
    IntervalTiming iv{0, 60, 3, HoldPlacement::Start, {20, 40}, {}, 0};
    {
        std::vector<Drawing> d = lay_out({iv}, 120, 24);
        check_tiling(d);
        REQUIRE(d.size() == 4);
        CHECK(d[0].hold == 6);  // the start key holds the spare slot
        CHECK(d[1].out_frame == 6);
        CHECK(d[2].out_frame == 9);
        CHECK(d[3].role == DrawingRole::Key);
        CHECK(d[3].out_frame == 12);
        CHECK(d[3].hold == 3);
        CHECK_NOTHROW(wrap({iv}, d).validate());
    }
    iv.hold = HoldPlacement::End;
    {
        std::vector<Drawing> d = lay_out({iv}, 120, 24);
        check_tiling(d);
        REQUIRE(d.size() == 5);
        CHECK(d[0].hold == 3);
        CHECK(d[3].source_frame == 60);  // end key drawn early and held
        CHECK(d[3].out_frame == 9);
        CHECK(d[4].out_frame == 12);
        CHECK_NOTHROW(wrap({iv}, d).validate());
    }
    iv.hold = HoldPlacement::SourceTime;
    iv.inbetweens = {50, 55};  // both late in the interval: slots 3 and (forced) ... clamp keeps order
    {
        std::vector<Drawing> d = lay_out({iv}, 120, 24);
        check_tiling(d);
        CHECK(d[1].out_frame == 6);   // slot 2 is the latest that leaves room for the next
        CHECK(d[2].out_frame == 9);
        CHECK_NOTHROW(wrap({iv}, d).validate());
    }
    iv.hold = HoldPlacement::Split;
    iv.inbetweens = {30};  // 2 spare slots: one on each key
    {
        std::vector<Drawing> d = lay_out({iv}, 120, 24);
        check_tiling(d);
        REQUIRE(d.size() == 4);
        CHECK(d[0].hold == 6);
        CHECK(d[1].hold == 3);
        CHECK(d[2].source_frame == 60);
        CHECK(d[2].hold == 3);
    }
}

TEST_CASE("obake shorter than a koma take their frames from the drawing before them") {
    IntervalTiming iv{0, 60, 3, HoldPlacement::Start, {20, 45}, {30}, 1};
    std::vector<Drawing> d = lay_out({iv}, 120, 24);
    check_tiling(d);
    // key(6) ib20(3 -> 2) obake30(1) ib45(3) key60
    REQUIRE(d.size() == 5);
    CHECK(d[1].source_frame == 20);
    CHECK(d[1].hold == 2);
    CHECK(d[2].role == DrawingRole::Obake);
    CHECK(d[2].hold == 1);
    CHECK(d[3].out_frame % 3 == 0);
    CHECK_NOTHROW(wrap({iv}, d).validate());
    // A full-koma obake takes a slot of its own.
    iv.obake_hold = 0;
    std::vector<Drawing> full = lay_out({iv}, 120, 24);
    check_tiling(full);
    CHECK(full[2].role == DrawingRole::Obake);
    CHECK(full[2].hold == 3);
}

TEST_CASE("too many drawings for the slots is a clear error naming the interval") {
    IntervalTiming iv{0, 30, 3, HoldPlacement::Start, {5, 10, 15, 20}, {}, 0};  // 6 out frames = 2 slots
    try {
        lay_out({iv}, 120, 24);
        FAIL("expected SettingsError");
    } catch (const SettingsError& e) {
        CHECK(std::string(e.what()).find("interval 0") != std::string::npos);
    }
}

TEST_CASE("schedule JSON round-trips and the reader names broken fields") {
    IntervalTiming a{0, 60, 3, HoldPlacement::Start, {20, 40}, {}, 0};
    IntervalTiming b{60, 100, 2, HoldPlacement::Start, {80}, {}, 0};
    Schedule s = wrap({a, b}, lay_out({a, b}, 120, 24));
    s.source.path = "clip \"x\".bvh";
    s.cuts.push_back({0, s.num_out_frames(), Camera{}});
    s.settings_json = "{\"koma\": 3}";
    s.validate();
    const std::string text = format_schedule(s);
    Schedule back = parse_schedule(text, "s.json");
    CHECK(back.drawings == s.drawings);
    CHECK(back.keyposes == s.keyposes);
    CHECK(back.source.path == s.source.path);
    CHECK(format_schedule(back) == text);  // byte-identical
    std::string broken = text;
    broken.replace(broken.find("\"koma\": 2"), 9, "\"koma\": \"2\"");
    try {
        parse_schedule(broken, "s.json");
        FAIL("expected ParseError");
    } catch (const ParseError& e) {
        CHECK(std::string(e.what()).find("intervals[1].koma") != std::string::npos);
        CHECK(e.line() > 1);
    }
    CHECK_THROWS_AS(parse_schedule("{\"format\": \"other\"}", "s.json"), ParseError);
    CHECK_THROWS_AS(parse_schedule("[1, 2", "s.json"), ParseError);
    CHECK_THROWS_AS(parse_schedule("", "s.json"), ParseError);
}

TEST_CASE("key_slots holds an extreme key longer, whatever the hold placement") {
    // 90 source frames = 18 output frames = 6 slots of 3; 1 key + 2 in-betweens: 3 spare.
    for (HoldPlacement h : {HoldPlacement::Start, HoldPlacement::End, HoldPlacement::Split, HoldPlacement::SourceTime}) {
        IntervalTiming iv{0, 90, 3, h, {10, 20}, {}, 0};
        iv.key_slots = 3;
        std::vector<Drawing> d = lay_out({iv}, 120, 24);
        check_tiling(d);
        CAPTURE(to_string(h));
        CHECK(d[0].role == DrawingRole::Key);
        CHECK(d[0].hold >= 9);
        CHECK_NOTHROW(wrap({iv}, d).validate());
        // More than the spare slots: the in-betweens keep theirs.
        iv.key_slots = 8;
        d = lay_out({iv}, 120, 24);
        CHECK(d[0].hold == 12);
        CHECK(d[1].role == DrawingRole::Inbetween);
        CHECK(d[2].role == DrawingRole::Inbetween);
    }
}

TEST_CASE("schedule: key kinds, takes and defects round-trip and are checked") {
    IntervalTiming a{0, 60, 3, HoldPlacement::Start, {20, 40}, {}, 0};
    IntervalTiming b{60, 62, 3, HoldPlacement::Start, {}, {}, 0};
    IntervalTiming c{62, 100, 3, HoldPlacement::Start, {80}, {}, 0};
    Schedule s = wrap({a, b, c}, lay_out({a, b, c}, 120, 24));
    s.keyposes_kind = {"fixed", "fixed", "fixed", "fixed"};
    s.takes = {{0, 60}, {62, 100}};
    s.defects = {{"seam", {60, 62}, "split"}, {"tpose", {61, 61}, "excluded"}};
    s.validate();
    const Schedule back = parse_schedule(format_schedule(s), "s.json");
    CHECK(back.keyposes_kind == s.keyposes_kind);
    CHECK(back.takes == s.takes);
    CHECK(back.defects == s.defects);
    Schedule bad = s;
    bad.keyposes_kind[1] = "apex";
    CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("keyposes_kind[1]"), InputError);
    bad = s;
    bad.keyposes_kind.pop_back();
    CHECK_THROWS_AS(bad.validate(), InputError);
    bad = s;
    bad.takes = {{0, 61}, {62, 100}};  // 61 is no key pose
    CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("takes[0]"), InputError);
    bad = s;
    bad.defects[0].action = "fixed";
    CHECK_THROWS_WITH_AS(bad.validate(), doctest::Contains("defects[0].action"), InputError);
    // A file without the additions (version 1 as first written) is still read.
    std::string text = format_schedule(s);
    for (const char* field : {"keyposes_kind", "takes", "defects"}) {
        const std::size_t at = text.find(std::string("\"") + field + "\"");
        REQUIRE(at != std::string::npos);
        const std::size_t open = text.find('[', at);
        int depth = 0;
        std::size_t end = open;
        for (; end < text.size(); ++end) {
            if (text[end] == '[') ++depth;
            if (text[end] == ']' && --depth == 0) break;
        }
        text.erase(at, end + 1 - at + 1);  // the field and its comma
    }
    const Schedule old = parse_schedule(text, "old.json");
    CHECK(old.keyposes_kind.empty());
    CHECK(old.takes.empty());
    CHECK(old.defects.empty());
}
