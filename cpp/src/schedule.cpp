#include "monaca/schedule.hpp"

#include "monaca/bvh.hpp"
#include "monaca/error.hpp"
#include "json_text.hpp"
#include "sha256.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <sstream>

namespace monaca {

const char* to_string(DrawingRole role) {
    switch (role) {
        case DrawingRole::Key: return "key";
        case DrawingRole::Inbetween: return "inbetween";
        case DrawingRole::Obake: return "obake";
    }
    return "?";
}

int Schedule::num_out_frames() const {
    return drawings.empty() ? 0 : drawings.back().out_frame + drawings.back().hold;
}

std::vector<int> Schedule::drawing_per_out_frame() const {
    std::vector<int> out(static_cast<std::size_t>(std::max(0, num_out_frames())), -1);
    for (std::size_t d = 0; d < drawings.size(); ++d)
        for (int f = drawings[d].out_frame; f < drawings[d].out_frame + drawings[d].hold; ++f)
            if (f >= 0 && f < static_cast<int>(out.size())) out[static_cast<std::size_t>(f)] = static_cast<int>(d);
    return out;
}

std::vector<int> Schedule::source_frame_per_out_frame() const {
    std::vector<int> idx = drawing_per_out_frame();
    for (int& i : idx) i = i >= 0 ? drawings[static_cast<std::size_t>(i)].source_frame : -1;
    return idx;
}

void Schedule::validate() const {
    auto fail = [](const std::string& what) { throw InputError("schedule: " + what); };
    if (drawings.empty()) fail("it has no drawings");
    if (intervals.empty()) fail("it has no key intervals");
    if (keyposes.size() != intervals.size() + 1) fail("keyposes must number one more than the intervals");
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        const IntervalSchedule& iv = intervals[i];
        const std::string at = "interval " + std::to_string(i);
        if (iv.start != keyposes[i] || iv.end != keyposes[i + 1]) fail(at + " does not span keyposes " + std::to_string(i) + ", " + std::to_string(i + 1));
        if (iv.koma < 1 || iv.koma > 4) fail(at + ": koma " + std::to_string(iv.koma) + " is outside [1, 4]");
        int prev = iv.start;
        for (int f : iv.inbetweens) {
            if (f <= prev || f >= iv.end) fail(at + ": in-betweens must increase strictly inside (start, end)");
            prev = f;
        }
        for (int f : iv.obake)
            if (!iv.omitted || !iv.omitted->contains(f)) fail(at + ": obake frame " + std::to_string(f) + " is not inside the omitted span");
    }
    int expect = 0;
    for (std::size_t d = 0; d < drawings.size(); ++d) {
        const Drawing& dr = drawings[d];
        const std::string at = "drawing " + std::to_string(d);
        if (dr.out_frame != expect) fail(at + " starts at output frame " + std::to_string(dr.out_frame) + ", expected " + std::to_string(expect) + " (drawings must tile the timeline)");
        if (dr.hold < 1) fail(at + " has a hold of " + std::to_string(dr.hold));
        if (static_cast<long long>(dr.out_frame) + dr.hold > BvhLimits::max_frames)  // the stepped BVH's limit
            fail(at + " ends after output frame " + std::to_string(BvhLimits::max_frames) + ", the limit of the output length");
        if (dr.interval < 0 || dr.interval >= static_cast<int>(intervals.size())) fail(at + " names interval " + std::to_string(dr.interval));
        if (dr.cut < 0 || dr.cut >= static_cast<int>(std::max<std::size_t>(cuts.size(), 1))) fail(at + " names cut " + std::to_string(dr.cut));
        if (dr.source_frame < 0 || (source.num_frames > 0 && dr.source_frame >= source.num_frames)) fail(at + ": source frame " + std::to_string(dr.source_frame) + " is outside the source");
        expect = dr.out_frame + dr.hold;
    }
    // Grid: each interval's first drawing is its key; non-obake drawings start on key + m·koma.
    std::vector<int> key_out(intervals.size(), -1);
    for (const Drawing& dr : drawings)
        if (dr.role == DrawingRole::Key && key_out[static_cast<std::size_t>(dr.interval)] < 0 && dr.source_frame == intervals[static_cast<std::size_t>(dr.interval)].start)
            key_out[static_cast<std::size_t>(dr.interval)] = dr.out_frame;
    for (std::size_t d = 0; d < drawings.size(); ++d) {
        const Drawing& dr = drawings[d];
        const int base = key_out[static_cast<std::size_t>(dr.interval)];
        if (base < 0) fail("interval " + std::to_string(dr.interval) + " has no key drawing at its start");
        const int k = intervals[static_cast<std::size_t>(dr.interval)].koma;
        if (dr.role != DrawingRole::Obake && (dr.out_frame - base) % k != 0)
            fail("drawing " + std::to_string(d) + " is not on its interval's koma grid");
    }
    if (!keyposes_kind.empty()) {
        if (keyposes_kind.size() != keyposes.size()) fail("keyposes_kind must have one entry per key pose");
        for (std::size_t i = 0; i < keyposes_kind.size(); ++i) {
            const std::string& k = keyposes_kind[i];
            if (k != "valley" && k != "extreme" && k != "fixed" && k != "contact")
                fail("keyposes_kind[" + std::to_string(i) + "] is '" + k + "'; expected valley, extreme, fixed or contact");
        }
    }
    for (std::size_t t = 0; t < takes.size(); ++t) {
        const FrameRange& r = takes[t];
        const std::string at = "takes[" + std::to_string(t) + "]";
        if (r.last < r.first || r.first < 0 || (source.num_frames > 0 && r.last >= source.num_frames))
            fail(at + " [" + std::to_string(r.first) + ", " + std::to_string(r.last) + "] is not a range of source frames");
        if (t > 0 && r.first <= takes[t - 1].last) fail(at + " does not begin after the take before it");
        for (int f : {r.first, r.last})
            if (!std::binary_search(keyposes.begin(), keyposes.end(), f))
                fail(at + ": frame " + std::to_string(f) + " (an end of the take) is not a key pose");
    }
    for (std::size_t i = 0; i < defects.size(); ++i) {
        const ScheduleDefect& d = defects[i];
        const std::string at = "defects[" + std::to_string(i) + "]";
        if (d.kind != "spike" && d.kind != "seam" && d.kind != "tpose" && d.kind != "frozen")
            fail(at + ".kind is '" + d.kind + "'; expected spike, seam, tpose or frozen");
        if (d.action != "repaired" && d.action != "split" && d.action != "excluded" && d.action != "held")
            fail(at + ".action is '" + d.action + "'; expected repaired, split, excluded or held");
        if (d.frames.last < d.frames.first || d.frames.first < 0) fail(at + ".frames must be [first, last], 0 <= first <= last");
    }
    const Drawing& last = drawings.back();
    if (last.role != DrawingRole::Key || last.source_frame != keyposes.back() || last.hold != intervals.back().koma)
        fail("the last drawing must be the last key held for one koma");
    if (!cuts.empty()) {
        int c_expect = 0;
        for (std::size_t c = 0; c < cuts.size(); ++c) {
            if (cuts[c].out_start != c_expect || cuts[c].out_end <= cuts[c].out_start) fail("cut " + std::to_string(c) + " does not continue the previous one");
            c_expect = cuts[c].out_end;
        }
        if (c_expect != num_out_frames()) fail("the cuts do not cover the output");
        for (std::size_t d = 0; d < drawings.size(); ++d) {
            const Cut& c = cuts[static_cast<std::size_t>(drawings[d].cut)];
            if (drawings[d].out_frame < c.out_start || drawings[d].out_frame >= c.out_end) fail("drawing " + std::to_string(d) + " is outside its cut");
        }
    }
}

namespace {

using detail::Json;

Json frame_range(const FrameRange& r) { return Json::array({r.first, r.last}); }
Json vec3(const Vec3& v) { return Json::array({v.x, v.y, v.z}); }

Json camera_json(const Camera& c) {
    return Json{{"position", vec3(c.position)}, {"target", vec3(c.target)}, {"up", vec3(c.up)},
                {"fov_deg", c.fov_deg},        {"orthographic", c.orthographic}, {"ortho_scale", c.ortho_scale}};
}

bool whole(const Json& v) {
    if (!v.is_number()) return false;
    const double x = v.get<double>();
    return x == std::floor(x) && std::abs(x) <= 2e9;
}

std::string join(const std::string& path, const std::string& key) { return path.empty() ? key : path + "." + key; }
std::string item(const std::string& path, std::size_t i) { return path + "[" + std::to_string(i) + "]"; }

// Field access that names the file, the line and the field in every error.
struct Reader {
    const std::string& file;
    const std::string& text;

    [[noreturn]] void fail(const std::string& field, const std::string& what) const {
        throw ParseError(file, detail::json_line(text, field), "field '" + field + "': " + what);
    }
    const Json& member(const Json& obj, const std::string& key, const std::string& path) const {
        if (!obj.is_object()) fail(path.empty() ? "(top)" : path, "expected an object");
        const auto it = obj.find(key);
        if (it == obj.end()) fail(join(path, key), "missing");
        return *it;
    }
    double number(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_number()) fail(join(path, key), "expected a number");
        return v.get<double>();
    }
    int integer(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!whole(v)) fail(join(path, key), "expected a whole number");
        return static_cast<int>(v.get<double>());
    }
    std::string string(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_string()) fail(join(path, key), "expected a string");
        return v.get<std::string>();
    }
    bool boolean(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_boolean()) fail(join(path, key), "expected true or false");
        return v.get<bool>();
    }
    const Json& array(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_array()) fail(join(path, key), "expected an array");
        return v;
    }
    std::vector<int> ints(const Json& obj, const std::string& key, const std::string& path) const {
        std::vector<int> out;
        const Json& a = array(obj, key, path);
        for (std::size_t i = 0; i < a.size(); ++i) {
            if (!whole(a[i])) fail(item(join(path, key), i), "expected whole numbers");
            out.push_back(static_cast<int>(a[i].get<double>()));
        }
        return out;
    }
    Vec3 vec(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& a = array(obj, key, path);
        if (a.size() != 3) fail(join(path, key), "expected 3 numbers");
        Vec3 v;
        for (std::size_t i = 0; i < 3; ++i) {
            if (!a[i].is_number()) fail(item(join(path, key), i), "expected 3 numbers");
            v[static_cast<int>(i)] = a[i].get<double>();
        }
        return v;
    }
};

Json schedule_json(const Schedule& s) {
    Json j = Json::object();
    j["format"] = "monaca.schedule";
    j["version"] = 1;
    j["source"] = Json{{"path", s.source.path},         {"fps", s.source.fps},
                       {"num_frames", s.source.num_frames}, {"height", s.source.height},
                       {"file_fps", s.source.file_fps}, {"file_frames", s.source.file_frames},
                       {"first_frame", s.source.first_frame}};
    j["fps_out"] = s.fps_out;
    j["method"] = s.method;
    j["keyposes"] = s.keyposes;
    j["keyposes_kind"] = s.keyposes_kind;
    Json takes = Json::array();
    for (const FrameRange& t : s.takes) takes.push_back(frame_range(t));
    j["takes"] = std::move(takes);
    Json defects = Json::array();
    for (const ScheduleDefect& d : s.defects)
        defects.push_back(Json{{"kind", d.kind}, {"frames", frame_range(d.frames)}, {"action", d.action}});
    j["defects"] = std::move(defects);
    Json ivs = Json::array();
    for (const IntervalSchedule& iv : s.intervals)
        ivs.push_back(Json{{"start", iv.start},
                           {"end", iv.end},
                           {"koma", iv.koma},
                           {"inbetweens", iv.inbetweens},
                           {"fast", iv.fast},
                           {"omitted", iv.omitted ? frame_range(*iv.omitted) : Json()},
                           {"obake", iv.obake},
                           {"spacing", iv.spacing},
                           {"curve", iv.curve},
                           {"hold", iv.hold},
                           {"count_capped", iv.count_capped},
                           {"requested", iv.requested},
                           {"relaxation", iv.relaxation}});
    j["intervals"] = std::move(ivs);
    Json ds = Json::array();
    for (const Drawing& d : s.drawings)
        ds.push_back(Json{{"source_frame", d.source_frame}, {"out_frame", d.out_frame}, {"hold", d.hold},
                          {"role", to_string(d.role)},      {"interval", d.interval},   {"cut", d.cut}});
    j["drawings"] = std::move(ds);
    Json cs = Json::array();
    for (const Cut& c : s.cuts)
        cs.push_back(Json{{"out_start", c.out_start}, {"out_end", c.out_end}, {"camera", camera_json(c.camera)}});
    j["cuts"] = std::move(cs);
    j["settings"] = detail::parse_json(s.settings_json, "the schedule's settings");
    j["notices"] = s.notices;
    return j;
}

Schedule schedule_from(const Json& j, const std::string& text, const std::string& file) {
    Reader r{file, text};
    Schedule s;
    if (!j.is_object()) r.fail("(top)", "expected a JSON object");
    if (r.string(j, "format", "") != "monaca.schedule") r.fail("format", "expected \"monaca.schedule\"");
    const int version = r.integer(j, "version", "");
    if (version != 1) r.fail("version", "version " + std::to_string(version) + " is not supported (this reader knows version 1)");
    const Json& src = r.member(j, "source", "");
    s.source.path = r.string(src, "path", "source");
    s.source.fps = r.number(src, "fps", "source");
    s.source.num_frames = r.integer(src, "num_frames", "source");
    s.source.height = r.number(src, "height", "source");
    s.source.file_fps = r.number(src, "file_fps", "source");
    s.source.file_frames = r.integer(src, "file_frames", "source");
    if (src.contains("first_frame")) s.source.first_frame = r.integer(src, "first_frame", "source");
    if (!(s.source.fps > 0)) r.fail("source.fps", "must be greater than 0");
    s.fps_out = r.number(j, "fps_out", "");
    if (!(s.fps_out >= 1 && s.fps_out <= 1000)) r.fail("fps_out", "must be in [1, 1000]");
    s.method = r.string(j, "method", "");
    s.keyposes = r.ints(j, "keyposes", "");
    // Additions to version 1 (spec §6): optional for a reader.
    if (j.contains("keyposes_kind")) {
        const Json& kinds = r.array(j, "keyposes_kind", "");
        for (std::size_t i = 0; i < kinds.size(); ++i) {
            if (!kinds[i].is_string()) r.fail(item("keyposes_kind", i), "expected strings");
            s.keyposes_kind.push_back(kinds[i].get<std::string>());
        }
    }
    if (j.contains("takes")) {
        const Json& takes = r.array(j, "takes", "");
        for (std::size_t i = 0; i < takes.size(); ++i) {
            const std::string p = item("takes", i);
            if (!takes[i].is_array() || takes[i].size() != 2) r.fail(p, "expected [first, last]");
            for (std::size_t e = 0; e < 2; ++e)
                if (!whole(takes[i][e])) r.fail(item(p, e), "expected whole numbers");
            s.takes.push_back(FrameRange{static_cast<int>(takes[i][0].get<double>()), static_cast<int>(takes[i][1].get<double>())});
        }
    }
    if (j.contains("defects")) {
        const Json& defects = r.array(j, "defects", "");
        for (std::size_t i = 0; i < defects.size(); ++i) {
            const std::string p = item("defects", i);
            ScheduleDefect d;
            d.kind = r.string(defects[i], "kind", p);
            d.action = r.string(defects[i], "action", p);
            const std::vector<int> v = r.ints(defects[i], "frames", p);
            if (v.size() != 2) r.fail(p + ".frames", "expected [first, last]");
            d.frames = FrameRange{v[0], v[1]};
            s.defects.push_back(d);
        }
    }
    const Json& ivs = r.array(j, "intervals", "");
    for (std::size_t i = 0; i < ivs.size(); ++i) {
        const std::string p = item("intervals", i);
        const Json& o = ivs[i];
        IntervalSchedule iv;
        iv.start = r.integer(o, "start", p);
        iv.end = r.integer(o, "end", p);
        iv.koma = r.integer(o, "koma", p);
        iv.inbetweens = r.ints(o, "inbetweens", p);
        iv.fast = r.boolean(o, "fast", p);
        if (!r.member(o, "omitted", p).is_null()) {
            std::vector<int> v = r.ints(o, "omitted", p);
            if (v.size() != 2 || v[1] < v[0]) r.fail(p + ".omitted", "expected null or [first, last]");
            iv.omitted = FrameRange{v[0], v[1]};
        }
        iv.obake = r.ints(o, "obake", p);
        iv.spacing = r.string(o, "spacing", p);
        if (o.contains("curve")) iv.curve = r.string(o, "curve", p);
        if (o.contains("hold")) iv.hold = r.string(o, "hold", p);
        if (o.contains("count_capped")) iv.count_capped = r.boolean(o, "count_capped", p);
        iv.requested = o.contains("requested") ? r.integer(o, "requested", p) : static_cast<int>(iv.inbetweens.size());
        if (o.contains("relaxation")) iv.relaxation = r.string(o, "relaxation", p);
        s.intervals.push_back(iv);
    }
    const Json& ds = r.array(j, "drawings", "");
    for (std::size_t i = 0; i < ds.size(); ++i) {
        const std::string p = item("drawings", i);
        Drawing d;
        d.source_frame = r.integer(ds[i], "source_frame", p);
        d.out_frame = r.integer(ds[i], "out_frame", p);
        d.hold = r.integer(ds[i], "hold", p);
        const std::string role = r.string(ds[i], "role", p);
        if (role == "key") d.role = DrawingRole::Key;
        else if (role == "inbetween") d.role = DrawingRole::Inbetween;
        else if (role == "obake") d.role = DrawingRole::Obake;
        else r.fail(p + ".role", "expected \"key\", \"inbetween\" or \"obake\"");
        d.interval = r.integer(ds[i], "interval", p);
        d.cut = r.integer(ds[i], "cut", p);
        s.drawings.push_back(d);
    }
    const Json& cs = r.array(j, "cuts", "");
    for (std::size_t i = 0; i < cs.size(); ++i) {
        const std::string p = item("cuts", i);
        Cut c;
        c.out_start = r.integer(cs[i], "out_start", p);
        c.out_end = r.integer(cs[i], "out_end", p);
        const Json& cam = r.member(cs[i], "camera", p);
        const std::string cp = p + ".camera";
        c.camera.position = r.vec(cam, "position", cp);
        c.camera.target = r.vec(cam, "target", cp);
        c.camera.up = r.vec(cam, "up", cp);
        c.camera.fov_deg = r.number(cam, "fov_deg", cp);
        if (cam.contains("orthographic")) c.camera.orthographic = r.boolean(cam, "orthographic", cp);
        if (cam.contains("ortho_scale")) c.camera.ortho_scale = r.number(cam, "ortho_scale", cp);
        try {
            c.camera.validate();
        } catch (const SettingsError& e) {
            r.fail(cp, e.what());
        }
        s.cuts.push_back(c);
    }
    // The settings are kept as written: the file of another version may name other ones.
    if (j.contains("settings")) s.settings_json = detail::dump_json(j["settings"]);
    if (j.contains("notices"))
        for (const Json& n : r.array(j, "notices", ""))
            if (n.is_string()) s.notices.push_back(n.get<std::string>());
    try {
        s.validate();
    } catch (const InputError& e) {
        throw ParseError(file, 1, e.what());
    }
    return s;
}

}  // namespace

std::string format_schedule(const Schedule& schedule) { return detail::dump_json(schedule_json(schedule)); }

Schedule parse_schedule(const std::string& text, const std::string& source_name) {
    return schedule_from(detail::parse_json(text, source_name), text, source_name);
}

std::string schedule_id(const Schedule& schedule) { return detail::sha256_hex(format_schedule(schedule)); }

void write_schedule(const Schedule& schedule, const std::string& path) {
    write_file_atomic(path, format_schedule(schedule));
}

Schedule read_schedule(const std::string& path) {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw IoError(path + ": cannot open the file (" + std::strerror(errno) + ")");
    std::ostringstream ss;
    ss << in.rdbuf();
    return parse_schedule(ss.str(), path);
}

}  // namespace monaca
