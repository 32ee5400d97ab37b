#include "monaca/settings.hpp"

#include "monaca/error.hpp"

#include <cmath>
#include <functional>
#include <sstream>

namespace monaca {

const char* to_string(Method method) {
    switch (method) {
        case Method::Monaca: return "monaca";
        case Method::Ds: return "ds";
        case Method::Morishima: return "morishima";
        case Method::Roberts: return "roberts";
    }
    return "?";
}

Method method_from_string(const std::string& name, const char* parameter) {
    for (Method m : {Method::Monaca, Method::Ds, Method::Morishima, Method::Roberts})
        if (name == to_string(m)) return m;
    throw SettingsError(parameter, "unknown method '" + name + "'; expected monaca, ds, morishima or roberts");
}

namespace {

struct Field {
    SettingInfo info;
    std::function<Json(const Settings&)> get;
    std::function<void(Settings&, const Json&)> set;
};

std::string range_text(double lo, double hi) {
    std::ostringstream os;
    os << "[" << lo << ", " << hi << "]";
    return os.str();
}

template <class Acc>
Field number(const char* name, Acc acc, double lo, double hi, const char* help) {
    Settings d;
    Field f;
    f.info = {name, "float", Json(acc(d)), lo, hi, {}, help};
    f.get = [acc](const Settings& s) { return Json(acc(const_cast<Settings&>(s))); };
    f.set = [acc, name, lo, hi](Settings& s, const Json& v) {
        if (!v.is_number()) throw SettingsError(name, "expected a number in " + range_text(lo, hi));
        require_range(name, v.as_number(), lo, hi);
        acc(s) = v.as_number();
    };
    return f;
}

template <class Acc>
Field integer(const char* name, Acc acc, int lo, int hi, const char* help) {
    Settings d;
    Field f;
    f.info = {name, "int", Json(acc(d)), static_cast<double>(lo), static_cast<double>(hi), {}, help};
    f.get = [acc](const Settings& s) { return Json(acc(const_cast<Settings&>(s))); };
    f.set = [acc, name, lo, hi](Settings& s, const Json& v) {
        if (!v.is_number() || v.as_number() != std::floor(v.as_number()))
            throw SettingsError(name, "expected a whole number in " + range_text(lo, hi));
        require_range(name, v.as_number(), static_cast<double>(lo), static_cast<double>(hi));
        acc(s) = static_cast<int>(v.as_number());
    };
    return f;
}

template <class Acc>
Field boolean(const char* name, Acc acc, const char* help) {
    Settings d;
    Field f;
    f.info = {name, "bool", Json(static_cast<bool>(acc(d))), 0, 1, {}, help};
    f.get = [acc](const Settings& s) { return Json(static_cast<bool>(acc(const_cast<Settings&>(s)))); };
    f.set = [acc, name](Settings& s, const Json& v) {
        if (!v.is_bool()) throw SettingsError(name, "expected true or false");
        acc(s) = v.as_bool();
    };
    return f;
}

template <class Acc, class ToS, class FromS>
Field choice(const char* name, Acc acc, ToS to_s, FromS from_s, std::vector<std::string> choices, const char* help) {
    Settings d;
    Field f;
    f.info = {name, "choice", Json(std::string(to_s(acc(d)))), 0, 0, choices, help};
    f.get = [acc, to_s](const Settings& s) { return Json(std::string(to_s(acc(const_cast<Settings&>(s))))); };
    f.set = [acc, from_s, name](Settings& s, const Json& v) {
        if (!v.is_string()) throw SettingsError(name, "expected a name");
        acc(s) = from_s(v.as_string(), name);
    };
    return f;
}

#define ACC(expr) [](Settings& s) -> auto& { return s.expr; }

const std::vector<Field>& fields() {
    static const std::vector<Field> table = {
        number("analysis.fps", ACC(working_fps), 10, 1000,
               "working frame rate of the analysis; clips are resampled to it (the paper: 120)"),
        choice("method", ACC(method), [](Method m) { return to_string(m); },
               [](const std::string& n, const char* p) { return method_from_string(n, p); },
               {"monaca", "ds", "morishima", "roberts"}, "in-between method: MoNACA or a baseline of the paper's §7"),
        integer("keyposes.count", ACC(keyposes.count), -1, 100000,
                "automatic key poses besides the first and last frame; -1 = from the valley depths"),
        number("keyposes.filter_sigma", ACC(keyposes.filter_sigma), 0, 2,
               "filter strength: sigma of the zero-phase Gaussian low-pass of the speed, seconds"),
        number("keyposes.window", ACC(keyposes.window), 0.01, 10, "valley-depth window +-W, seconds"),
        number("keyposes.min_separation", ACC(keyposes.min_separation), 0, 10,
               "minimum time between two key poses, seconds"),
        number("keyposes.depth_threshold", ACC(keyposes.depth_threshold), 0, 1,
               "default count: candidates at least this deep, relative to the filtered speed's robust range"),
        boolean("keyposes.tpose_guard", ACC(keyposes.tpose.enabled),
                "detect and exclude a synthetic T-pose first frame"),
        number("keyposes.tpose_ratio", ACC(keyposes.tpose.ratio), 2, 1e6,
               "T-pose guard: frame-1 speed spike relative to the clip's 95th percentile"),
        boolean("keyposes.extremes", ACC(extremes.enabled),
                "limb extremes (hand or foot farthest from the hips) and jump apexes join the key poses"),
        number("keyposes.extreme_prominence", ACC(extremes.prominence), 0.01, 10,
               "limb extreme: prominence of the hand's or foot's distance from the hips, character heights"),
        number("keyposes.extreme_separation", ACC(extremes.separation), 0, 10,
               "limb extremes of one limb at least this far apart, seconds"),
        number("keyposes.apex_prominence", ACC(extremes.apex_prominence), 0.001, 10,
               "jump apex: prominence of the hips' height with both feet off the ground, character heights"),
        boolean("keyposes.contact_keys", ACC(extremes.contact_keys), "foot landings (contact starts) join the key poses"),
        boolean("defects.spikes", ACC(defects.spikes), "detect glitch frames and repair them by interpolation"),
        boolean("defects.seams", ACC(defects.seams),
                "detect seams of spliced takes (a jump, a synthetic T-pose) and convert each take on its own"),
        boolean("defects.frozen", ACC(defects.frozen), "detect frozen spans (a repeated pose) and hold one drawing over each"),
        number("defects.jump_mads", ACC(defects.jump_mads), 1, 1e6,
               "a jump: a joint's displacement this many robust deviations (1.4826 MAD) above its median"),
        number("defects.jump_speed", ACC(defects.jump_speed), 0.1, 1e6,
               "a jump: and faster than this, character heights per second"),
        number("defects.spike_max_duration", ACC(defects.spike_max_duration), 0.005, 2,
               "longest spike (a jump out and back), seconds"),
        number("defects.frozen_min_duration", ACC(defects.frozen_min_duration), 0.01, 60, "shortest frozen span, seconds"),
        number("defects.frozen_tolerance", ACC(defects.frozen_tolerance), 0, 0.01,
               "frozen: no joint moves more than this per working frame, character heights"),
        number("contacts.speed_threshold", ACC(contacts.speed_threshold), 0, 10,
               "foot contact below this speed, character heights per second"),
        number("contacts.height_tolerance", ACC(contacts.height_tolerance), 0, 1,
               "foot contact within this height above the foot's low level, character heights"),
        number("contacts.min_duration", ACC(contacts.min_duration), 0, 10, "shortest contact span kept, seconds"),
        number("view.fov_deg", ACC(view.fov_deg), 1, 170, "camera angle of view across the shorter side, degrees"),
        boolean("view.orthographic", ACC(view.orthographic), "orthographic instead of perspective projection"),
        number("view.margin", ACC(view.margin), 0, 10, "framing margin around the character, character heights"),
        boolean("cuts.enabled", ACC(cuts.enabled), "plan cuts across viewpoints (Algorithm 3); off = one camera"),
        number("cuts.min_angle_deg", ACC(cuts.min_angle_deg), 0, 180, "adjacent cuts differ by at least this, degrees"),
        number("cuts.min_duration", ACC(cuts.min_duration), 0, 3600, "shortest cut tau, seconds"),
        choice("inbetweens.curve", ACC(inbetweens.curve), [](CurveType c) { return to_string(c); },
               [](const std::string& n, const char* p) { return curve_type_from_string(n, p); },
               {"natural_cubic", "catmull_rom", "linear"}, "trajectory curve through the chosen frames (paper §5.1)"),
        choice("inbetweens.spacing", ACC(inbetweens.spacing), [](Spacing c) { return to_string(c); },
               [](const std::string& n, const char* p) { return spacing_from_string(n, p); },
               {"tsume", "even"}, "tsume-wari (tight near the keys) or kin-tou-wari (even)"),
        integer("inbetweens.count", ACC(inbetweens.count), -1, 100000,
                "in-betweens per key interval; -1 = automatic by the DTW threshold"),
        number("inbetweens.dtw_threshold", ACC(inbetweens.dtw_threshold), 1e-6, 1,
               "automatic count: add in-betweens until the DTW error is below this, character heights"),
        number("inbetweens.max_adjacent_ratio", ACC(inbetweens.max_adjacent_ratio), 1, 1000,
               "Eq. (2) 'not extreme': largest ratio of adjacent segment distances"),
        boolean("fast.enabled", ACC(fast.enabled), "fast-motion techniques: omission, obake, tame/tsume (§5.3)"),
        number("fast.threshold", ACC(fast.threshold), 0, 1,
               "fast interval: peak speed at least this share of the clip's 99th-percentile speed"),
        number("fast.min_speed", ACC(fast.min_speed), 0, 1000, "fast interval: peak speed at least this, heights per second"),
        number("fast.omission", ACC(fast.omission), 0, 0.999, "Eq. (3): the omitted segment's share of the distance exceeds this"),
        integer("fast.obake", ACC(fast.obake), 0, 4, "obake (ghost) drawings per omitted span"),
        number("timing.fps_out", ACC(timing.fps_out), 1, 240, "output frame rate"),
        integer("timing.koma", ACC(timing.koma), 1, 4, "frames per drawing (koma-uchi); 3 as in the paper"),
        choice("timing.hold", ACC(timing.hold), [](HoldPlacement h) { return to_string(h); },
               [](const std::string& n, const char* p) { return hold_placement_from_string(n, p); },
               {"start", "end", "split", "source_time"}, "where spare slots of an interval go"),
        integer("timing.obake_hold", ACC(timing.obake_hold), 0, 4, "frames an obake is shown; 0 = one koma"),
        integer("timing.extreme_hold", ACC(timing.extreme_hold), 1, 8, "koma slots an extreme key is held at least"),
        boolean("pose_edit.twist_omission", ACC(pose_edit.twist_omission), "remove minute torso twists (§5.4)"),
        number("pose_edit.twist_threshold_deg", ACC(pose_edit.twist_threshold_deg), 0, 180,
               "phi: twist changes below this are minute, degrees"),
        number("pose_edit.max_deviation_deg", ACC(pose_edit.max_deviation_deg), 0, 180,
               "largest twist change of an in-between from its own, degrees; 0 = phi, 180 = no bound"),
        boolean("pose_edit.hand_pinning", ACC(pose_edit.hand_pinning), "IK: wrists back to their original positions"),
        boolean("pose_edit.foot_pinning", ACC(pose_edit.foot_pinning), "IK: ankles back, feet in contact pinned"),
    };
    return table;
}

#undef ACC

const Field& field(const std::string& name) {
    for (const Field& f : fields())
        if (f.info.name == name) return f;
    std::string names;
    for (const Field& f : fields()) names += (names.empty() ? "" : ", ") + f.info.name;
    throw SettingsError(name, "unknown setting; known settings: " + names);
}

Json camera_to_json(const Camera& c) {
    Json j = Json::object();
    auto v = [](const Vec3& x) { return Json(Json::Array{Json(x.x), Json(x.y), Json(x.z)}); };
    j.set("position", v(c.position));
    j.set("target", v(c.target));
    j.set("up", v(c.up));
    j.set("fov_deg", c.fov_deg);
    j.set("orthographic", c.orthographic);
    j.set("ortho_scale", c.ortho_scale);
    return j;
}

Vec3 vec_from(const Json& j, const std::string& name) {
    if (!j.is_array() || j.as_array().size() != 3) throw SettingsError(name, "expected 3 numbers");
    Vec3 v;
    for (int i = 0; i < 3; ++i) {
        if (!j.as_array()[static_cast<std::size_t>(i)].is_number()) throw SettingsError(name, "expected 3 numbers");
        v[i] = j.as_array()[static_cast<std::size_t>(i)].as_number();
    }
    return v;
}

std::vector<int> ints_from(const Json& j, const std::string& name) {
    if (!j.is_array()) throw SettingsError(name, "expected a list of frame numbers");
    std::vector<int> out;
    for (const Json& v : j.as_array()) {
        if (!v.is_number() || v.as_number() != std::floor(v.as_number()) || v.as_number() < 0 || v.as_number() > 2e9)
            throw SettingsError(name, "expected whole, non-negative frame numbers");
        out.push_back(static_cast<int>(v.as_number()));
    }
    return out;
}

}  // namespace

const std::vector<SettingInfo>& setting_infos() {
    static const std::vector<SettingInfo> infos = [] {
        std::vector<SettingInfo> v;
        for (const Field& f : fields()) v.push_back(f.info);
        return v;
    }();
    return infos;
}

void set_setting(Settings& s, const std::string& name, const Json& value) { field(name).set(s, value); }
Json get_setting(const Settings& s, const std::string& name) { return field(name).get(s); }

void Settings::validate() const {
    // Scalars: the table's ranges (a value set directly in C++ is checked here too).
    for (const Field& f : fields()) {
        Settings copy = *this;
        f.set(copy, f.get(*this));
    }
    keyposes.validate();
    extremes.validate();
    defects.validate();
    contacts.validate();
    view.validate();
    cuts.validate();
    inbetweens.validate();
    fast.validate();
    pose_edit.validate();
    if (camera) camera->validate();
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        const IntervalOverride& o = intervals[i];
        const std::string p = "intervals[" + std::to_string(i) + "]";
        if (o.interval < 0) throw SettingsError(p + ".interval", "must name an interval (0 or more)");
        if (o.koma) require_range((p + ".koma").c_str(), *o.koma, 1, 4);
        if (o.count) require_range((p + ".count").c_str(), *o.count, -1, 100000);
        if (o.omission) require_range((p + ".omission").c_str(), *o.omission, 0.0, 0.999);
    }
}

Json settings_to_json(const Settings& s) {
    Json root = Json::object();
    for (const Field& f : fields()) {
        const std::string& n = f.info.name;
        const std::size_t dot = n.find('.');
        if (dot == std::string::npos) {
            root.set(n, f.get(s));
            continue;
        }
        const std::string group = n.substr(0, dot), key = n.substr(dot + 1);
        Json g = root.find(group) ? *root.find(group) : Json::object();
        g.set(key, f.get(s));
        root.set(group, g);
    }
    Json kp = *root.find("keyposes");
    kp.set("fixed", Json::array_of(s.fixed_keyposes));
    kp.set("frames", Json::array_of(s.keyposes_frames));
    root.set("keyposes", kp);
    root.set("camera", s.camera ? camera_to_json(*s.camera) : Json());
    Json face = Json::object();
    face.set("joint", s.face_joint);
    face.set("axis", Json(Json::Array{Json(s.face_axis.x), Json(s.face_axis.y), Json(s.face_axis.z)}));
    root.set("face", face);
    Json ct = *root.find("contacts");
    if (s.contact_spans) {
        Json feet = Json::array();
        for (const auto& foot : *s.contact_spans) {
            Json spans = Json::array();
            for (const FrameRange& r : foot) spans.push_back(Json(Json::Array{Json(r.first), Json(r.last)}));
            feet.push_back(spans);
        }
        ct.set("spans", feet);
    } else {
        ct.set("spans", Json());
    }
    root.set("contacts", ct);
    Json roles = Json::object();
    for (const auto& [k, v] : s.roles) roles.set(k, v);
    root.set("roles", roles);
    Json ivs = Json::array();
    for (const IntervalOverride& o : s.intervals) {
        Json j = Json::object();
        j.set("interval", o.interval);
        if (o.koma) j.set("koma", *o.koma);
        if (o.count) j.set("count", *o.count);
        if (o.hold) j.set("hold", to_string(*o.hold));
        if (o.curve) j.set("curve", to_string(*o.curve));
        if (o.spacing) j.set("spacing", to_string(*o.spacing));
        if (o.fast) j.set("fast", *o.fast);
        if (o.omission) j.set("omission", *o.omission);
        if (o.twist_omission) j.set("twist_omission", *o.twist_omission);
        if (o.hand_pinning) j.set("hand_pinning", *o.hand_pinning);
        if (o.foot_pinning) j.set("foot_pinning", *o.foot_pinning);
        ivs.push_back(j);
    }
    root.set("intervals", ivs);
    return root;
}

Settings settings_from_json(const Json& j) {
    Settings s;
    if (!j.is_object()) throw SettingsError("settings", "expected an object of setting groups");
    for (const auto& [group, value] : j.as_object()) {
        if (group == "camera") {
            if (value.is_null()) continue;
            Camera c;
            if (!value.is_object()) throw SettingsError("camera", "expected an object or null");
            for (const auto& [k, v] : value.as_object()) {
                if (k == "position") c.position = vec_from(v, "camera.position");
                else if (k == "target") c.target = vec_from(v, "camera.target");
                else if (k == "up") c.up = vec_from(v, "camera.up");
                else if (k == "fov_deg" && v.is_number()) c.fov_deg = v.as_number();
                else if (k == "orthographic" && v.is_bool()) c.orthographic = v.as_bool();
                else if (k == "ortho_scale" && v.is_number()) c.ortho_scale = v.as_number();
                else throw SettingsError("camera." + k, "unknown field or wrong type");
            }
            c.validate();
            s.camera = c;
        } else if (group == "face") {
            if (!value.is_object()) throw SettingsError("face", "expected {\"joint\": name, \"axis\": [x, y, z]}");
            for (const auto& [k, v] : value.as_object()) {
                if (k == "joint" && v.is_string()) s.face_joint = v.as_string();
                else if (k == "axis") s.face_axis = vec_from(v, "face.axis");
                else throw SettingsError("face." + k, "unknown field or wrong type");
            }
            if (!(glm::length(s.face_axis) > 0.0)) throw SettingsError("face.axis", "must not be zero");
        } else if (group == "roles") {
            if (!value.is_object()) throw SettingsError("roles", "expected an object of role: joint name");
            for (const auto& [k, v] : value.as_object()) {
                if (!v.is_string()) throw SettingsError("roles." + k, "expected a joint name");
                s.roles[k] = v.as_string();
            }
        } else if (group == "intervals") {
            if (!value.is_array()) throw SettingsError("intervals", "expected a list of per-interval overrides");
            for (std::size_t i = 0; i < value.as_array().size(); ++i) {
                const Json& o = value.as_array()[i];
                const std::string p = "intervals[" + std::to_string(i) + "]";
                if (!o.is_object()) throw SettingsError(p, "expected an object");
                IntervalOverride ov;
                for (const auto& kv : o.as_object()) {  // not a structured binding: lambdas below capture v
                    const std::string& k = kv.first;
                    const Json& v = kv.second;
                    const std::string n = p + "." + k;
                    auto num = [&] {
                        if (!v.is_number()) throw SettingsError(n, "expected a number");
                        return v.as_number();
                    };
                    auto whole = [&] {
                        const double x = num();
                        if (x != std::floor(x) || std::abs(x) > 1e9) throw SettingsError(n, "expected a whole number");
                        return static_cast<int>(x);
                    };
                    auto flag = [&] {
                        if (!v.is_bool()) throw SettingsError(n, "expected true or false");
                        return v.as_bool();
                    };
                    auto name = [&] {
                        if (!v.is_string()) throw SettingsError(n, "expected a name");
                        return v.as_string();
                    };
                    if (k == "interval") ov.interval = whole();
                    else if (k == "koma") ov.koma = whole();
                    else if (k == "count") ov.count = whole();
                    else if (k == "hold") ov.hold = hold_placement_from_string(name(), n.c_str());
                    else if (k == "curve") ov.curve = curve_type_from_string(name(), n.c_str());
                    else if (k == "spacing") ov.spacing = spacing_from_string(name(), n.c_str());
                    else if (k == "fast") ov.fast = flag();
                    else if (k == "omission") ov.omission = num();
                    else if (k == "twist_omission") ov.twist_omission = flag();
                    else if (k == "hand_pinning") ov.hand_pinning = flag();
                    else if (k == "foot_pinning") ov.foot_pinning = flag();
                    else throw SettingsError(n, "unknown per-interval setting");
                }
                s.intervals.push_back(ov);
            }
        } else if (value.is_object()) {
            for (const auto& [k, v] : value.as_object()) {
                if (group == "contacts" && k == "spans") {
                    if (v.is_null()) continue;
                    if (!v.is_array() || v.as_array().size() != 2)
                        throw SettingsError("contacts.spans", "expected null or two lists (left, right) of [first, last]");
                    std::array<std::vector<FrameRange>, 2> feet;
                    for (std::size_t side = 0; side < 2; ++side)
                        for (const Json& span : v.as_array()[side].is_array() ? v.as_array()[side].as_array() : Json::Array{Json()}) {
                            const std::vector<int> r = ints_from(span, "contacts.spans");
                            if (r.size() != 2 || r[1] < r[0])
                                throw SettingsError("contacts.spans", "each span is [first, last] with first <= last");
                            feet[side].push_back(FrameRange{r[0], r[1]});
                        }
                    s.contact_spans = feet;
                } else if (group == "keyposes" && k == "fixed") s.fixed_keyposes = ints_from(v, "keyposes.fixed");
                else if (group == "keyposes" && k == "frames") s.keyposes_frames = ints_from(v, "keyposes.frames");
                else set_setting(s, group + "." + k, v);
            }
        } else {
            set_setting(s, group, value);
        }
    }
    s.validate();
    return s;
}

}  // namespace monaca
