// The settings table and the settings JSON (monaca/settings.hpp): every scalar setting
// round-trips through the text at a value other than its default, and bad input is an error
// naming the setting, its range, or the line of the text. The rows of cpp/src/settings.def
// are read here too, to hold each stage's own validate() to the row's range.
#include "monaca/error.hpp"
#include "monaca/settings.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <set>
#include <string>
#include <type_traits>
#include <utility>

using namespace monaca;

namespace {

// A value of `info` other than its default, inside its range.
SettingValue other_value(const SettingInfo& info) {
    if (info.type == "bool") return !std::get<bool>(info.default_value);
    if (info.type == "choice") {
        for (const std::string& c : info.choices)
            if (c != std::get<std::string>(info.default_value)) return c;
        FAIL("a choice with one choice: " << info.name);
        return info.default_value;
    }
    if (info.type == "int") {
        const int d = std::get<int>(info.default_value);
        return d < static_cast<int>(info.max) ? d + 1 : d - 1;
    }
    const double d = std::get<double>(info.default_value);
    // Not a round number, so that the text's shortest form is exercised.
    const double x = d + (info.max - d) / 3.0;
    return x != d ? x : d - (d - info.min) / 3.0;
}

}  // namespace

TEST_CASE("every setting: its default is in range, and JSON carries any other value exactly") {
    const Settings defaults;
    std::set<std::string> names;
    for (const SettingInfo& info : setting_infos()) {
        CAPTURE(info.name);
        CHECK(names.insert(info.name).second);  // one entry per name
        CHECK(get_setting(defaults, info.name) == info.default_value);
        if (info.type == "float" || info.type == "int") {
            const double d = info.type == "int" ? std::get<int>(info.default_value) : std::get<double>(info.default_value);
            CHECK(info.min <= d);
            CHECK(d <= info.max);
        }
        Settings s;
        const SettingValue v = other_value(info);
        set_setting(s, info.name, v);
        REQUIRE(get_setting(s, info.name) == v);
        const std::string text = format_settings(s);
        const Settings back = parse_settings(text, "s.json");
        CHECK(get_setting(back, info.name) == v);  // bit for bit: == on the double
        CHECK(format_settings(back) == text);
        for (const SettingInfo& other : setting_infos())
            if (other.name != info.name) CHECK(get_setting(back, other.name) == other.default_value);
    }
    CHECK(names.size() == setting_infos().size());
}

TEST_CASE("settings JSON: lists, maps, the camera and per-interval overrides round-trip") {
    Settings s;
    s.fixed_keyposes = {10, 200};
    s.roles = {{"head", "Head"}};
    Camera c;
    c.position = {0.1, 1.5, 4.0};
    s.camera = c;
    s.contact_spans = std::array<std::vector<FrameRange>, 2>{std::vector<FrameRange>{{0, 10}}, std::vector<FrameRange>{}};
    IntervalOverride o;
    o.interval = 2;
    o.koma = 2;
    o.omission = 0.3;
    s.intervals = {o};
    const std::string text = format_settings(s);
    const Settings back = parse_settings(text);
    CHECK(back.fixed_keyposes == s.fixed_keyposes);
    CHECK(back.roles == s.roles);
    REQUIRE(back.camera);
    CHECK(back.camera->position == c.position);
    REQUIRE(back.contact_spans);
    CHECK((*back.contact_spans)[0] == (*s.contact_spans)[0]);
    REQUIRE(back.intervals.size() == 1);
    CHECK(back.intervals[0].omission == 0.3);
    CHECK(format_settings(back) == text);
}

TEST_CASE("settings: a wrong name, type or value names the setting and its range; bad text its line") {
    Settings s;
    CHECK_THROWS_WITH_AS(set_setting(s, "timing.koma", 7), doctest::Contains("timing.koma: value 7 is outside the allowed range [1, 4]"),
                         SettingsError);
    CHECK_THROWS_WITH_AS(set_setting(s, "timing.koma", 2.5), doctest::Contains("expected a whole number in [1, 4]"), SettingsError);
    CHECK_THROWS_WITH_AS(set_setting(s, "timing.koma", std::string("3")), doctest::Contains("timing.koma"), SettingsError);
    CHECK_THROWS_WITH_AS(set_setting(s, "timing.komma", 3), doctest::Contains("unknown setting"), SettingsError);
    set_setting(s, "timing.fps_out", 30);  // a float setting takes a whole number
    CHECK(s.timing.fps_out == 30.0);
    set_setting(s, "timing.koma", 2.0);    // and an int setting a whole double
    CHECK(s.timing.koma == 2);
    CHECK_THROWS_WITH_AS(parse_settings("{\"timing\": {\"koma\": 9}}"), doctest::Contains("timing.koma"), SettingsError);
    CHECK_THROWS_WITH_AS(parse_settings("{\"timing\": {\"koma\": [3]}}"), doctest::Contains("timing.koma: expected a whole number in [1, 4]"),
                         SettingsError);
    CHECK_THROWS_WITH_AS(parse_settings("{\"timing\": {\"kome\": 3}}"), doctest::Contains("timing.kome"), SettingsError);
    try {
        parse_settings("{\n  \"timing\": {\n    \"koma\": 3,\n  }\n}", "mine.json");
        FAIL("expected ParseError");
    } catch (const ParseError& e) {
        CHECK(e.line() == 4);
        CHECK(std::string(e.what()).find("mine.json:4: column 3:") == 0);
    }
    CHECK_THROWS_WITH_AS(parse_settings("{\"method\": \"ds\", \"method\": \"roberts\"}", "twice.json"),
                         doctest::Contains("twice.json:1:"), ParseError);
    CHECK_THROWS_WITH_AS(parse_settings("", "empty.json"), doctest::Contains("empty"), ParseError);
    CHECK_THROWS_WITH_AS(parse_settings("{\"view\": {\"fov_deg\": 1e999}}", "big.json"), doctest::Contains("big.json:1: column 26: number overflow"), ParseError);
    CHECK_THROWS_WITH_AS(parse_settings(std::string(300, '[') + std::string(300, ']'), "deep.json"), doctest::Contains("256"), ParseError);
}

namespace {

// Struct has a validate() of its own (a stage's settings); the conversion-wide rows of
// Settings itself (analysis.fps, method) are checked by Settings::validate alone.
template <class T, class = void>
struct has_validate : std::false_type {};
template <class T>
struct has_validate<T, std::void_t<decltype(std::declval<const T&>().validate())>> : std::true_type {};

// The row's range is what the stage's own validate() accepts: its ends pass, the values just
// outside them fail naming the row (a stage called alone and convert() agree with --help).
template <class Struct, class V, class Set>
void check_stage_range(const char* name, V lo, V hi, Set set) {
    CAPTURE(name);
    if constexpr (has_validate<Struct>::value) {
        const auto probe = [&](V v) {
            Struct x{};
            set(x, v);
            x.validate();
        };
        CHECK_NOTHROW(probe(lo));
        CHECK_NOTHROW(probe(hi));
        V below = lo, above = hi;
        if constexpr (std::is_integral_v<V>) --below, ++above;
        else below = std::nextafter(lo, -1e300), above = std::nextafter(hi, 1e300);
        CHECK_THROWS_WITH_AS(probe(below), doctest::Contains(name), SettingsError);
        CHECK_THROWS_WITH_AS(probe(above), doctest::Contains(name), SettingsError);
    }
}

// A choice's member set to no value of its enum: the stage's own validate() names the row.
template <class Struct, class Set>
void check_stage_choice(const char* name, Set set) {
    CAPTURE(name);
    if constexpr (has_validate<Struct>::value) {
        Struct x{};
        CHECK_NOTHROW(x.validate());
        set(x);
        CHECK_THROWS_WITH_AS(x.validate(), doctest::Contains(name), SettingsError);
    }
}

}  // namespace

TEST_CASE("every row of the table: the stage's own validate() accepts exactly the row's range and choices") {
    int rows = 0;
#define MONACA_FLOAT(name, Struct, in_settings, in_struct, lo, hi, unit, section, help) \
    ++rows;                                                                              \
    check_stage_range<Struct, double>(name, lo, hi, [](Struct& x, double v) { x.in_struct = v; });
#define MONACA_INT(name, Struct, in_settings, in_struct, lo, hi, unit, section, help) \
    ++rows;                                                                            \
    check_stage_range<Struct, int>(name, lo, hi, [](Struct& x, int v) { x.in_struct = v; });
#define MONACA_BOOL(name, Struct, in_settings, in_struct, section, help) ++rows;
#define MONACA_CHOICE(name, Struct, in_settings, in_struct, values, section, help) \
    ++rows;                                                                          \
    check_stage_choice<Struct>(name, [](Struct& x) { x.in_struct = static_cast<decltype(x.in_struct)>(99); });
#include "../../cpp/src/settings.def"
#undef MONACA_FLOAT
#undef MONACA_INT
#undef MONACA_BOOL
#undef MONACA_CHOICE
    CHECK(rows == static_cast<int>(setting_infos().size()));
}

namespace {

// The number of members of an aggregate: the most initializers it accepts. `AnyMember`
// converts to any member type (a nested settings struct as a whole, not brace-elided).
struct AnyMember {
    template <class T>
    operator T() const;
};

template <class T, std::size_t... I>
constexpr auto accepts(std::index_sequence<I...>) -> decltype(T{(void(I), AnyMember{})...}, true) {
    return true;
}
template <class T, std::size_t... I>
constexpr bool accepts(...) {
    return false;
}

template <class T, std::size_t N = 0>
constexpr std::size_t member_count() {
    if constexpr (N > 64) {
        return 0;
    } else if constexpr (accepts<T>(std::make_index_sequence<N + 1>{})) {
        return member_count<T, N + 1>();
    } else {
        return N;
    }
}

template <class Struct>
int rows_of() {
    int n = 0;
#define MONACA_ROW(S) n += std::is_same_v<Struct, monaca::S> ? 1 : 0;
#define MONACA_FLOAT(name, S, in_settings, in_struct, lo, hi, unit, section, help) MONACA_ROW(S)
#define MONACA_INT MONACA_FLOAT
#define MONACA_BOOL(name, S, in_settings, in_struct, section, help) MONACA_ROW(S)
#define MONACA_CHOICE(name, S, in_settings, in_struct, values, section, help) MONACA_ROW(S)
#include "../../cpp/src/settings.def"
#undef MONACA_CHOICE
#undef MONACA_BOOL
#undef MONACA_INT
#undef MONACA_FLOAT
#undef MONACA_ROW
    return n;
}

}  // namespace

TEST_CASE("every member of a stage's settings struct has its row in settings.def (a setting is not forgotten)") {
    // A member without a row would be in no table, JSON, option, Python class or Blender
    // property; the struct's members and its rows are counted against each other.
    CHECK(member_count<KeyposeSettings>() == rows_of<KeyposeSettings>() + 1);  // + the T-pose guard's struct
    CHECK(member_count<TposeGuardSettings>() == rows_of<TposeGuardSettings>());
    CHECK(member_count<ExtremeSettings>() == rows_of<ExtremeSettings>());
    CHECK(member_count<DefectSettings>() == rows_of<DefectSettings>());
    CHECK(member_count<ContactSettings>() == rows_of<ContactSettings>());
    CHECK(member_count<ViewSettings>() == rows_of<ViewSettings>());
    CHECK(member_count<CutSettings>() == rows_of<CutSettings>());
    CHECK(member_count<InbetweenSettings>() == rows_of<InbetweenSettings>());
    CHECK(member_count<FastMotionSettings>() == rows_of<FastMotionSettings>());
    CHECK(member_count<TimingSettings>() == rows_of<TimingSettings>());
    CHECK(member_count<PoseEditSettings>() == rows_of<PoseEditSettings>());
}
