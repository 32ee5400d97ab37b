#include "monaca/settings.hpp"

#include "monaca/error.hpp"
#include "json_text.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <sstream>
#include <type_traits>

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

using detail::Json;

struct Field {
    SettingInfo info;
    std::function<SettingValue(const Settings&)> get;
    std::function<void(Settings&, const SettingValue&)> set;
};

// A whole number or a double as a double (a float setting takes either).
const double* number_of(const SettingValue& v, double& out) {
    if (const int* i = std::get_if<int>(&v)) return &(out = *i);
    return std::get_if<double>(&v);
}

std::string range_text(double lo, double hi) {
    std::ostringstream os;
    os << "[" << lo << ", " << hi << "]";
    return os.str();
}

template <class Acc>
Field number(const char* name, Acc acc, double lo, double hi, const char* unit, const char* section, const char* help) {
    Settings d;
    Field f;
    f.info = {name, "float", SettingValue(acc(d)), lo, hi, {}, help, unit, section};
    f.get = [acc](const Settings& s) { return SettingValue(acc(const_cast<Settings&>(s))); };
    f.set = [acc, name, lo, hi](Settings& s, const SettingValue& v) {
        double buf = 0.0;
        const double* x = number_of(v, buf);
        if (!x) throw SettingsError(name, "expected a number in " + range_text(lo, hi));
        require_range(name, *x, lo, hi);
        acc(s) = *x;
    };
    return f;
}

template <class Acc>
Field integer(const char* name, Acc acc, int lo, int hi, const char* unit, const char* section, const char* help) {
    Settings d;
    Field f;
    f.info = {name, "int", SettingValue(acc(d)), static_cast<double>(lo), static_cast<double>(hi), {}, help, unit, section};
    f.get = [acc](const Settings& s) { return SettingValue(acc(const_cast<Settings&>(s))); };
    f.set = [acc, name, lo, hi](Settings& s, const SettingValue& v) {
        double buf = 0.0;
        const double* x = number_of(v, buf);
        if (!x || *x != std::floor(*x)) throw SettingsError(name, "expected a whole number in " + range_text(lo, hi));
        require_range(name, *x, static_cast<double>(lo), static_cast<double>(hi));
        acc(s) = static_cast<int>(*x);
    };
    return f;
}

template <class Acc>
Field boolean(const char* name, Acc acc, const char* section, const char* help) {
    Settings d;
    Field f;
    f.info = {name, "bool", SettingValue(static_cast<bool>(acc(d))), 0, 1, {}, help, "", section};
    f.get = [acc](const Settings& s) { return SettingValue(static_cast<bool>(acc(const_cast<Settings&>(s)))); };
    f.set = [acc, name](Settings& s, const SettingValue& v) {
        const bool* b = std::get_if<bool>(&v);
        if (!b) throw SettingsError(name, "expected true or false");
        acc(s) = *b;
    };
    return f;
}

std::string either(const std::vector<std::string>& names) {
    std::string out;
    for (std::size_t i = 0; i < names.size(); ++i)
        out += (i == 0 ? "" : i + 1 == names.size() ? " or " : ", ") + names[i];
    return out;
}

// A choice among an enum's values; its names are the values' to_string.
template <class Acc, class E>
Field choice(const char* name, Acc acc, std::vector<E> values, const char* section, const char* help) {
    Settings d;
    Field f;
    std::vector<std::string> names;
    for (E e : values) names.emplace_back(to_string(e));
    f.info = {name, "choice", SettingValue(std::string(to_string(acc(d)))), 0, 0, names, help, "", section};
    f.get = [acc](const Settings& s) { return SettingValue(std::string(to_string(acc(const_cast<Settings&>(s))))); };
    f.set = [acc, name, values, names](Settings& s, const SettingValue& v) {
        const std::string* n = std::get_if<std::string>(&v);
        if (!n) throw SettingsError(name, "expected a name: " + either(names));
        for (std::size_t i = 0; i < names.size(); ++i)
            if (names[i] == *n) {
                acc(s) = values[i];
                return;
            }
        throw SettingsError(name, "unknown value '" + *n + "'; expected " + either(names));
    };
    return f;
}

const std::vector<Field>& fields() {
#define ACC(expr) [](Settings& s) -> auto& { return s.expr; }
#define MONACA_UNPAREN(...) __VA_ARGS__
#define MONACA_FLOAT(name, Struct, in_settings, in_struct, lo, hi, unit, section, help) \
    number(name, ACC(in_settings), lo, hi, unit, section, help),
#define MONACA_INT(name, Struct, in_settings, in_struct, lo, hi, unit, section, help) \
    integer(name, ACC(in_settings), lo, hi, unit, section, help),
#define MONACA_BOOL(name, Struct, in_settings, in_struct, section, help) boolean(name, ACC(in_settings), section, help),
#define MONACA_CHOICE(name, Struct, in_settings, in_struct, values, section, help) \
    choice(name, ACC(in_settings), std::vector{MONACA_UNPAREN values}, section, help),
    static const std::vector<Field> table = {
#include "settings.def"
    };
#undef MONACA_CHOICE
#undef MONACA_BOOL
#undef MONACA_INT
#undef MONACA_FLOAT
#undef MONACA_UNPAREN
#undef ACC
    return table;
}

const Field& field(const std::string& name) {
    for (const Field& f : fields())
        if (f.info.name == name) return f;
    std::string names;
    for (const Field& f : fields()) names += (names.empty() ? "" : ", ") + f.info.name;
    throw SettingsError(name, "unknown setting; known settings: " + names);
}

Json vec3(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

Json camera_to_json(const Camera& c) {
    return Json{{"position", vec3(c.position)}, {"target", vec3(c.target)}, {"up", vec3(c.up)},
                {"fov_deg", c.fov_deg},        {"orthographic", c.orthographic}, {"ortho_scale", c.ortho_scale}};
}

Vec3 vec_from(const Json& j, const std::string& name) {
    if (!j.is_array() || j.size() != 3) throw SettingsError(name, "expected 3 numbers");
    Vec3 v;
    for (std::size_t i = 0; i < 3; ++i) {
        if (!j[i].is_number()) throw SettingsError(name, "expected 3 numbers");
        v[static_cast<int>(i)] = j[i].get<double>();
    }
    return v;
}

Camera camera_from(const Json& value, const std::string& name) {
    Camera c;
    if (!value.is_object()) throw SettingsError(name, "expected an object");
    for (const auto& kv : value.items()) {
        const std::string& k = kv.key();
        const Json& v = kv.value();
        if (k == "position") c.position = vec_from(v, name + ".position");
        else if (k == "target") c.target = vec_from(v, name + ".target");
        else if (k == "up") c.up = vec_from(v, name + ".up");
        else if (k == "fov_deg" && v.is_number()) c.fov_deg = v.get<double>();
        else if (k == "orthographic" && v.is_boolean()) c.orthographic = v.get<bool>();
        else if (k == "ortho_scale" && v.is_number()) c.ortho_scale = v.get<double>();
        else throw SettingsError(name + "." + k, "unknown field or wrong type");
    }
    return c;
}

std::vector<int> ints_from(const Json& j, const std::string& name) {
    if (!j.is_array()) throw SettingsError(name, "expected a list of frame numbers");
    std::vector<int> out;
    for (const Json& v : j) {
        const double x = v.is_number() ? v.get<double>() : -1.0;
        if (x != std::floor(x) || x < 0 || x > 2e9) throw SettingsError(name, "expected whole, non-negative frame numbers");
        out.push_back(static_cast<int>(x));
    }
    return out;
}

Json to_json(const SettingValue& v) {
    return std::visit([](const auto& x) { return Json(x); }, v);
}

// Sets a scalar from JSON; the setter names the setting and the type it expected.
void set_from_json(Settings& s, const std::string& name, const Json& v) {
    const Field& f = field(name);
    if (v.is_boolean()) return f.set(s, v.get<bool>());
    if (v.is_number_integer() && v.get<double>() >= -2147483648.0 && v.get<double>() <= 2147483647.0)
        return f.set(s, static_cast<int>(v.get<std::int64_t>()));
    if (v.is_number()) return f.set(s, v.get<double>());
    if (v.is_string()) return f.set(s, v.get<std::string>());
    // null, a list or an object: no setting takes one; a value of no type gives the message.
    const SettingInfo& i = f.info;
    if (i.type == "bool") throw SettingsError(name, "expected true or false");
    if (i.type == "choice") throw SettingsError(name, "expected a name");
    throw SettingsError(name, std::string(i.type == "int" ? "expected a whole number in " : "expected a number in ") +
                                  range_text(i.min, i.max));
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

void set_setting(Settings& s, const std::string& name, const SettingValue& value) { field(name).set(s, value); }
SettingValue get_setting(const Settings& s, const std::string& name) { return field(name).get(s); }

namespace detail {

template <class Struct>
void check_rows(const Struct& s) {
    // Each row names its struct; only the rows of Struct expand to a check here.
#define MONACA_UNPAREN(...) __VA_ARGS__
#define MONACA_RANGE(name, Row, in_struct, lo, hi)                                        \
    if constexpr (std::is_same_v<Struct, Row>) {                                         \
        using Value = std::decay_t<decltype(s.in_struct)>;                               \
        require_range(name, s.in_struct, static_cast<Value>(lo), static_cast<Value>(hi)); \
    }
#define MONACA_FLOAT(name, Row, in_settings, in_struct, lo, hi, unit, section, help) \
    MONACA_RANGE(name, Row, in_struct, lo, hi)
#define MONACA_INT(name, Row, in_settings, in_struct, lo, hi, unit, section, help) \
    MONACA_RANGE(name, Row, in_struct, lo, hi)
#define MONACA_BOOL(name, Row, in_settings, in_struct, section, help)
#define MONACA_CHOICE(name, Row, in_settings, in_struct, values, section, help)                 \
    if constexpr (std::is_same_v<Struct, Row>) {                                                \
        const auto allowed = {MONACA_UNPAREN values};                                            \
        if (std::find(allowed.begin(), allowed.end(), s.in_struct) == allowed.end()) {          \
            std::vector<std::string> names;                                                      \
            for (auto v : allowed) names.emplace_back(to_string(v));                             \
            throw SettingsError(name, "unknown value (" + std::to_string(static_cast<int>(s.in_struct)) + \
                                          "); expected " + either(names));                       \
        }                                                                                        \
    }
#include "settings.def"
#undef MONACA_CHOICE
#undef MONACA_BOOL
#undef MONACA_INT
#undef MONACA_FLOAT
#undef MONACA_RANGE
#undef MONACA_UNPAREN
}

template void check_rows(const KeyposeSettings&);
template void check_rows(const TposeGuardSettings&);
template void check_rows(const ExtremeSettings&);
template void check_rows(const DefectSettings&);
template void check_rows(const ContactSettings&);
template void check_rows(const ViewSettings&);
template void check_rows(const CutSettings&);
template void check_rows(const InbetweenSettings&);
template void check_rows(const FastMotionSettings&);
template void check_rows(const PoseEditSettings&);

}  // namespace detail

void TimingSettings::validate() const { detail::check_rows(*this); }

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
    timing.validate();
    pose_edit.validate();
    if (camera) camera->validate();
    for (std::size_t c = 0; c < cut_plan.size(); ++c) {
        const std::string p = "cuts.plan[" + std::to_string(c) + "]";
        if (camera) throw SettingsError("cuts.plan", "cannot be combined with camera (one camera for every cut)");
        if (cut_plan[c].first_frame < 0) throw SettingsError(p + ".first_frame", "must be a frame (0 or more)");
        if (c > 0 && cut_plan[c].first_frame <= cut_plan[c - 1].first_frame)
            throw SettingsError(p + ".first_frame", "cuts must start at increasing frames: " +
                                                        std::to_string(cut_plan[c].first_frame) + " follows " +
                                                        std::to_string(cut_plan[c - 1].first_frame));
        try {
            cut_plan[c].camera.validate();
        } catch (const SettingsError& e) {
            throw SettingsError(p + "." + e.parameter(), std::string(e.what()).substr(e.parameter().size() + 2));
        }
    }
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        const IntervalOverride& o = intervals[i];
        const std::string p = "intervals[" + std::to_string(i) + "]";
        if (o.interval < 0) throw SettingsError(p + ".interval", "must name an interval (0 or more)");
        if (o.koma) require_range((p + ".koma").c_str(), *o.koma, 1, 4);
        if (o.count) require_range((p + ".count").c_str(), *o.count, -1, 100000);
        if (o.omission) require_range((p + ".omission").c_str(), *o.omission, 0.0, 0.999);
    }
}

namespace {

Json settings_json(const Settings& s) {
    Json root = Json::object();
    for (const Field& f : fields()) {
        const std::string& n = f.info.name;
        const std::size_t dot = n.find('.');
        if (dot == std::string::npos) root[n] = to_json(f.get(s));
        else root[n.substr(0, dot)][n.substr(dot + 1)] = to_json(f.get(s));
    }
    root["keyposes"]["fixed"] = s.fixed_keyposes;
    root["keyposes"]["frames"] = s.keyposes_frames;
    root["camera"] = s.camera ? camera_to_json(*s.camera) : Json();
    Json& plan = root["cuts"]["plan"] = Json::array();
    for (const HostCut& c : s.cut_plan) plan.push_back(Json{{"first_frame", c.first_frame}, {"camera", camera_to_json(c.camera)}});
    root["face"] = Json{{"joint", s.face_joint}, {"axis", vec3(s.face_axis)}};
    Json& spans = root["contacts"]["spans"];
    if (s.contact_spans) {
        spans = Json::array();
        for (const auto& foot : *s.contact_spans) {
            Json one = Json::array();
            for (const FrameRange& r : foot) one.push_back(Json::array({r.first, r.last}));
            spans.push_back(std::move(one));
        }
    }
    root["roles"] = Json::object();
    for (const auto& [k, v] : s.roles) root["roles"][k] = v;
    Json ivs = Json::array();
    for (const IntervalOverride& o : s.intervals) {
        Json j = Json::object();
        j["interval"] = o.interval;
        if (o.koma) j["koma"] = *o.koma;
        if (o.count) j["count"] = *o.count;
        if (o.hold) j["hold"] = to_string(*o.hold);
        if (o.curve) j["curve"] = to_string(*o.curve);
        if (o.spacing) j["spacing"] = to_string(*o.spacing);
        if (o.fast) j["fast"] = *o.fast;
        if (o.omission) j["omission"] = *o.omission;
        if (o.twist_omission) j["twist_omission"] = *o.twist_omission;
        if (o.hand_pinning) j["hand_pinning"] = *o.hand_pinning;
        if (o.foot_pinning) j["foot_pinning"] = *o.foot_pinning;
        ivs.push_back(std::move(j));
    }
    root["intervals"] = std::move(ivs);
    return root;
}

Settings settings_from(const Json& j) {
    Settings s;
    if (!j.is_object()) throw SettingsError("settings", "expected an object of setting groups");
    for (const auto& gv : j.items()) {
        const std::string& group = gv.key();
        const Json& value = gv.value();
        if (group == "camera") {
            if (value.is_null()) continue;
            if (!value.is_object()) throw SettingsError("camera", "expected an object or null");
            s.camera = camera_from(value, "camera");
            s.camera->validate();
        } else if (group == "face") {
            if (!value.is_object()) throw SettingsError("face", "expected {\"joint\": name, \"axis\": [x, y, z]}");
            for (const auto& kv : value.items()) {
                const std::string& k = kv.key();
                const Json& v = kv.value();
                if (k == "joint" && v.is_string()) s.face_joint = v.get<std::string>();
                else if (k == "axis") s.face_axis = vec_from(v, "face.axis");
                else throw SettingsError("face." + k, "unknown field or wrong type");
            }
            if (!(glm::length(s.face_axis) > 0.0)) throw SettingsError("face.axis", "must not be zero");
        } else if (group == "roles") {
            if (!value.is_object()) throw SettingsError("roles", "expected an object of role: joint name");
            for (const auto& kv : value.items()) {
                if (!kv.value().is_string()) throw SettingsError("roles." + kv.key(), "expected a joint name");
                s.roles[kv.key()] = kv.value().get<std::string>();
            }
        } else if (group == "intervals") {
            if (!value.is_array()) throw SettingsError("intervals", "expected a list of per-interval overrides");
            for (std::size_t i = 0; i < value.size(); ++i) {
                const Json& o = value[i];
                const std::string p = "intervals[" + std::to_string(i) + "]";
                if (!o.is_object()) throw SettingsError(p, "expected an object");
                IntervalOverride ov;
                for (const auto& kv : o.items()) {
                    const std::string& k = kv.key();
                    const Json& v = kv.value();
                    const std::string n = p + "." + k;
                    auto num = [&] {
                        if (!v.is_number()) throw SettingsError(n, "expected a number");
                        return v.get<double>();
                    };
                    auto whole = [&] {
                        const double x = num();
                        if (x != std::floor(x) || std::abs(x) > 1e9) throw SettingsError(n, "expected a whole number");
                        return static_cast<int>(x);
                    };
                    auto flag = [&] {
                        if (!v.is_boolean()) throw SettingsError(n, "expected true or false");
                        return v.get<bool>();
                    };
                    auto name = [&] {
                        if (!v.is_string()) throw SettingsError(n, "expected a name");
                        return v.get<std::string>();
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
            for (const auto& kv : value.items()) {
                const std::string& k = kv.key();
                const Json& v = kv.value();
                if (group == "contacts" && k == "spans") {
                    if (v.is_null()) continue;
                    if (!v.is_array() || v.size() != 2)
                        throw SettingsError("contacts.spans", "expected null or two lists (left, right) of [first, last]");
                    std::array<std::vector<FrameRange>, 2> feet;
                    for (std::size_t side = 0; side < 2; ++side) {
                        if (!v[side].is_array()) throw SettingsError("contacts.spans", "expected a list of [first, last] per foot");
                        for (const Json& span : v[side]) {
                            const std::vector<int> r = ints_from(span, "contacts.spans");
                            if (r.size() != 2 || r[1] < r[0])
                                throw SettingsError("contacts.spans", "each span is [first, last] with first <= last");
                            feet[side].push_back(FrameRange{r[0], r[1]});
                        }
                    }
                    s.contact_spans = feet;
                } else if (group == "cuts" && k == "plan") {
                    if (!v.is_array()) throw SettingsError("cuts.plan", "expected a list of {\"first_frame\": frame, \"camera\": {…}}");
                    for (std::size_t c = 0; c < v.size(); ++c) {
                        const std::string p = "cuts.plan[" + std::to_string(c) + "]";
                        if (!v[c].is_object()) throw SettingsError(p, "expected {\"first_frame\": frame, \"camera\": {…}}");
                        HostCut cut;
                        bool has_frame = false, has_camera = false;
                        for (const auto& item : v[c].items()) {
                            if (item.key() == "first_frame") {
                                const std::vector<int> f = ints_from(Json::array({item.value()}), p + ".first_frame");
                                cut.first_frame = f[0];
                                has_frame = true;
                            } else if (item.key() == "camera") {
                                cut.camera = camera_from(item.value(), p + ".camera");
                                has_camera = true;
                            } else {
                                throw SettingsError(p + "." + item.key(), "unknown field; a cut has first_frame and camera");
                            }
                        }
                        if (!has_frame) throw SettingsError(p + ".first_frame", "is required");
                        if (!has_camera) throw SettingsError(p + ".camera", "is required");
                        s.cut_plan.push_back(cut);
                    }
                } else if (group == "keyposes" && k == "fixed") s.fixed_keyposes = ints_from(v, "keyposes.fixed");
                else if (group == "keyposes" && k == "frames") s.keyposes_frames = ints_from(v, "keyposes.frames");
                else set_from_json(s, group + "." + k, v);
            }
        } else {
            set_from_json(s, group, value);
        }
    }
    s.validate();
    return s;
}

}  // namespace

std::string format_settings(const Settings& settings) { return detail::dump_json(settings_json(settings)); }

Settings parse_settings(const std::string& text, const std::string& source_name) {
    return settings_from(detail::parse_json(text, source_name));
}

}  // namespace monaca
