// Every setting of a conversion in one validated aggregate (spec §3, issue 10: "settings
// validation in one place"). Each scalar setting is declared once, as a row of
// cpp/src/settings.def (issue 19): a dotted name ("timing.koma"), the allowed range, a
// unit, a paper section and a one-line help; its default is the stage struct's initializer.
// The table of them (setting_infos) is what the command line, the Python Settings, the
// Blender add-on and the schedule file's "settings" are built from, so a name, its default
// and its range read the same everywhere.
#pragma once

#include "monaca/contacts.hpp"
#include "monaca/cuts.hpp"
#include "monaca/defects.hpp"
#include "monaca/extremes.hpp"
#include "monaca/fast_motion.hpp"
#include "monaca/keyposes.hpp"
#include "monaca/partition.hpp"
#include "monaca/pose_edit.hpp"
#include "monaca/timing.hpp"
#include "monaca/view.hpp"

#include <array>
#include <map>
#include <optional>
#include <string>
#include <variant>
#include <vector>

namespace monaca {

/// How in-betweens are chosen: MoNACA's Algorithm 2, or a baseline of the paper's §7.
enum class Method { Monaca, Ds, Morishima, Roberts };
const char* to_string(Method method);
Method method_from_string(const std::string& name, const char* parameter = "method");

/// Per-interval overrides (the paper's interface allows each interval its own choices, §6).
struct IntervalOverride {
    int interval = -1;                     ///< index of the key interval
    std::optional<int> koma;               ///< 1..4
    std::optional<int> count;              ///< in-betweens; −1 = automatic
    std::optional<HoldPlacement> hold;
    std::optional<CurveType> curve;
    std::optional<Spacing> spacing;
    std::optional<bool> fast;              ///< force the fast-motion techniques on or off
    std::optional<double> omission;        ///< Eq. (3) threshold for this interval
    std::optional<bool> twist_omission;
    std::optional<bool> hand_pinning;
    std::optional<bool> foot_pinning;
};

struct TimingSettings {
    double fps_out = 24.0;   ///< output frame rate, [1, 240]
    int koma = 3;            ///< frames per drawing, [1, 4]; 3 as in the paper's study (§7)
    HoldPlacement hold = HoldPlacement::Start;
    int obake_hold = 0;      ///< frames an obake is shown, [0, 4]; 0 = one koma
    /// Koma slots an extreme key is held at least, [1, 8] (issue 20: anime holds an impact
    /// frame). Default 2: twice the interval's koma, taken from the interval's spare slots
    /// first and from its in-betweens only when there are none.
    int extreme_hold = 2;

    /// Throws SettingsError naming the first field outside its range ("timing.koma").
    void validate() const;
};

struct Settings {
    double working_fps = 120.0;          ///< "analysis.fps": the paper analyses at 120 fps
    Method method = Method::Monaca;
    KeyposeSettings keyposes;
    /// Limb extremes, root apexes and contact keys ("keyposes.extremes", …; extremes.hpp).
    ExtremeSettings extremes;
    /// Capture defects ("defects.*"; defects.hpp).
    DefectSettings defects;
    std::vector<int> fixed_keyposes;     ///< user keys (working-rate frames), kept
    std::vector<int> keyposes_frames;    ///< a complete set of keys replacing the automatic one
    ContactSettings contacts;
    ViewSettings view;
    CutSettings cuts;
    std::optional<Camera> camera;        ///< a host camera, used as is (no automatic view)
    /// A host's own cuts ("cuts.plan", cuts.hpp HostCut): cameras used as is, each from the
    /// key pose nearest its frame, instead of the automatic views and cuts; empty = the
    /// automatic ones. Not with `camera` (one camera for every cut).
    std::vector<HostCut> cut_plan;
    /// A host face bone (paper §6 (D)): the face direction is this joint's world rotation
    /// applied to `face_axis` (in the joint's local frame, core axes) instead of the default
    /// shoulder-line normal. Empty = the default.
    std::string face_joint;
    Vec3 face_axis{0.0, 0.0, 1.0};
    /// Foot contact spans edited by the user (left, right; working-rate frames), replacing
    /// the detected ones (paper §6 (B)).
    std::optional<std::array<std::vector<FrameRange>, 2>> contact_spans;
    /// The conversion's curve defaults to centripetal Catmull-Rom (decision): the paper
    /// offers natural cubic ("highly exaggerating"), Catmull-Rom ("no cusps or
    /// self-intersections") and linear without naming a default, and a natural cubic with
    /// knots at frame numbers rings where the speed changes sharply, so its arc lengths
    /// measure the overshoot rather than the motion — on a constructed whip
    /// (tests/python/test_fast_motion.py) the whip's segment gets D = 0.18 of the interval
    /// under natural cubic against 0.41 under Catmull-Rom and linear, and the spacing
    /// conditions then follow the ringing. Natural cubic stays one setting away.
    InbetweenSettings inbetweens = [] {
        InbetweenSettings s;
        s.curve = CurveType::CatmullRom;
        return s;
    }();
    FastMotionSettings fast;
    TimingSettings timing;
    PoseEditSettings pose_edit;
    std::map<std::string, std::string> roles;  ///< role name -> joint name overrides
    std::vector<IntervalOverride> intervals;

    /// Throws SettingsError naming the first setting outside its range.
    void validate() const;
};

/// A scalar setting's value: a flag, a whole number, a number, or a choice's name. (Give a
/// name as std::string: a string literal would convert to bool.)
using SettingValue = std::variant<bool, int, double, std::string>;

/// What the table knows about one setting (one row of cpp/src/settings.def).
struct SettingInfo {
    std::string name;                  ///< "timing.koma"
    std::string type;                  ///< "float", "int", "bool", "choice"
    SettingValue default_value;        ///< the struct member's initializer
    double min = 0.0, max = 0.0;       ///< for float/int
    std::vector<std::string> choices;  ///< for choice
    std::string help;
    std::string unit;                  ///< "s", "H" (character heights), "deg", "fps"…; "" for none
    std::string section;               ///< where the paper or the spec describes it ("paper §5.3")
};

/// Every scalar setting of every stage (lists, maps and the camera are described in the
/// docs), in order: one row each of cpp/src/settings.def.
const std::vector<SettingInfo>& setting_infos();

/// Sets one scalar setting by name (a float setting takes an int too, an int setting a whole
/// double). Throws SettingsError naming it for an unknown name, a wrong type or a value out
/// of range.
void set_setting(Settings& settings, const std::string& name, const SettingValue& value);
/// The value of one scalar setting.
SettingValue get_setting(const Settings& settings, const std::string& name);

/// The JSON text of every setting ({"timing": {"koma": 3, …}, "roles": {…}, "intervals": […]}),
/// as the schedule file's "settings" holds it.
std::string format_settings(const Settings& settings);
/// The inverse, validated: unknown names are errors (a typo must not be ignored silently).
/// Throws ParseError naming `source_name` and the line for malformed JSON and SettingsError
/// naming the setting for a wrong type or a value out of range.
Settings parse_settings(const std::string& text, const std::string& source_name = "settings");

}  // namespace monaca
