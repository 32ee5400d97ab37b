#include "monaca/schedule.hpp"

#include "monaca/bvh.hpp"
#include "monaca/error.hpp"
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

Json vec3(const Vec3& v) { return Json(Json::Array{Json(v.x), Json(v.y), Json(v.z)}); }

Json camera_json(const Camera& c) {
    Json j = Json::object();
    j.set("position", vec3(c.position));
    j.set("target", vec3(c.target));
    j.set("up", vec3(c.up));
    j.set("fov_deg", c.fov_deg);
    j.set("orthographic", c.orthographic);
    j.set("ortho_scale", c.ortho_scale);
    return j;
}

// Field access that names the file, the line and the field in every error.
struct Reader {
    const std::string& file;

    [[noreturn]] void fail(const Json& at, const std::string& field, const std::string& what) const {
        throw ParseError(file, at.line(), "field '" + field + "': " + what);
    }
    const Json& member(const Json& obj, const std::string& key, const std::string& path) const {
        if (!obj.is_object()) fail(obj, path, "expected an object");
        const Json* v = obj.find(key);
        if (!v) fail(obj, path + "." + key, "missing");
        return *v;
    }
    double number(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_number()) fail(v, path + "." + key, "expected a number");
        return v.as_number();
    }
    int integer(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_number() || v.as_number() != std::floor(v.as_number()) || std::abs(v.as_number()) > 2e9)
            fail(v, path + "." + key, "expected a whole number");
        return static_cast<int>(v.as_number());
    }
    std::string string(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_string()) fail(v, path + "." + key, "expected a string");
        return v.as_string();
    }
    bool boolean(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_bool()) fail(v, path + "." + key, "expected true or false");
        return v.as_bool();
    }
    const Json::Array& array(const Json& obj, const std::string& key, const std::string& path) const {
        const Json& v = member(obj, key, path);
        if (!v.is_array()) fail(v, path + "." + key, "expected an array");
        return v.as_array();
    }
    std::vector<int> ints(const Json& obj, const std::string& key, const std::string& path) const {
        std::vector<int> out;
        for (const Json& v : array(obj, key, path)) {
            if (!v.is_number() || v.as_number() != std::floor(v.as_number()) || std::abs(v.as_number()) > 2e9)
                fail(v, path + "." + key, "expected whole numbers");
            out.push_back(static_cast<int>(v.as_number()));
        }
        return out;
    }
    Vec3 vec(const Json& obj, const std::string& key, const std::string& path) const {
        const Json::Array& a = array(obj, key, path);
        if (a.size() != 3) fail(member(obj, key, path), path + "." + key, "expected 3 numbers");
        Vec3 v;
        for (int i = 0; i < 3; ++i) {
            if (!a[static_cast<std::size_t>(i)].is_number()) fail(a[static_cast<std::size_t>(i)], path + "." + key, "expected 3 numbers");
            v[i] = a[static_cast<std::size_t>(i)].as_number();
        }
        return v;
    }
};

}  // namespace

Json schedule_to_json(const Schedule& s) {
    Json j = Json::object();
    j.set("format", "monaca.schedule");
    j.set("version", 1);
    Json src = Json::object();
    src.set("path", s.source.path);
    src.set("fps", s.source.fps);
    src.set("num_frames", s.source.num_frames);
    src.set("height", s.source.height);
    src.set("file_fps", s.source.file_fps);
    src.set("file_frames", s.source.file_frames);
    src.set("first_frame", s.source.first_frame);
    j.set("source", src);
    j.set("fps_out", s.fps_out);
    j.set("method", s.method);
    j.set("keyposes", Json::array_of(s.keyposes));
    {
        Json kinds = Json::array();
        for (const std::string& k : s.keyposes_kind) kinds.push_back(Json(k));
        j.set("keyposes_kind", kinds);
        Json takes = Json::array();
        for (const FrameRange& t : s.takes) takes.push_back(Json(Json::Array{Json(t.first), Json(t.last)}));
        j.set("takes", takes);
        Json defects = Json::array();
        for (const ScheduleDefect& d : s.defects) {
            Json o = Json::object();
            o.set("kind", d.kind);
            o.set("frames", Json(Json::Array{Json(d.frames.first), Json(d.frames.last)}));
            o.set("action", d.action);
            defects.push_back(o);
        }
        j.set("defects", defects);
    }
    Json ivs = Json::array();
    for (const IntervalSchedule& iv : s.intervals) {
        Json o = Json::object();
        o.set("start", iv.start);
        o.set("end", iv.end);
        o.set("koma", iv.koma);
        o.set("inbetweens", Json::array_of(iv.inbetweens));
        o.set("fast", iv.fast);
        o.set("omitted", iv.omitted ? Json(Json::Array{Json(iv.omitted->first), Json(iv.omitted->last)}) : Json());
        o.set("obake", Json::array_of(iv.obake));
        o.set("spacing", iv.spacing);
        o.set("curve", iv.curve);
        o.set("hold", iv.hold);
        o.set("count_capped", iv.count_capped);
        o.set("requested", iv.requested);
        o.set("relaxation", iv.relaxation);
        ivs.push_back(o);
    }
    j.set("intervals", ivs);
    Json ds = Json::array();
    for (const Drawing& d : s.drawings) {
        Json o = Json::object();
        o.set("source_frame", d.source_frame);
        o.set("out_frame", d.out_frame);
        o.set("hold", d.hold);
        o.set("role", to_string(d.role));
        o.set("interval", d.interval);
        o.set("cut", d.cut);
        ds.push_back(o);
    }
    j.set("drawings", ds);
    Json cs = Json::array();
    for (const Cut& c : s.cuts) {
        Json o = Json::object();
        o.set("out_start", c.out_start);
        o.set("out_end", c.out_end);
        o.set("camera", camera_json(c.camera));
        cs.push_back(o);
    }
    j.set("cuts", cs);
    j.set("settings", s.settings);
    j.set("notices", Json::array_of(s.notices));
    return j;
}

Schedule schedule_from_json(const Json& j, const std::string& file) {
    Reader r{file};
    Schedule s;
    if (!j.is_object()) r.fail(j, "(top)", "expected a JSON object");
    if (r.string(j, "format", "") != "monaca.schedule") r.fail(r.member(j, "format", ""), "format", "expected \"monaca.schedule\"");
    const int version = r.integer(j, "version", "");
    if (version != 1) r.fail(r.member(j, "version", ""), "version", "version " + std::to_string(version) + " is not supported (this reader knows version 1)");
    const Json& src = r.member(j, "source", "");
    s.source.path = r.string(src, "path", "source");
    s.source.fps = r.number(src, "fps", "source");
    s.source.num_frames = r.integer(src, "num_frames", "source");
    s.source.height = r.number(src, "height", "source");
    s.source.file_fps = r.number(src, "file_fps", "source");
    s.source.file_frames = r.integer(src, "file_frames", "source");
    if (src.find("first_frame")) s.source.first_frame = r.integer(src, "first_frame", "source");
    if (!(s.source.fps > 0)) r.fail(r.member(src, "fps", "source"), "source.fps", "must be greater than 0");
    s.fps_out = r.number(j, "fps_out", "");
    if (!(s.fps_out >= 1 && s.fps_out <= 1000)) r.fail(r.member(j, "fps_out", ""), "fps_out", "must be in [1, 1000]");
    s.method = r.string(j, "method", "");
    s.keyposes = r.ints(j, "keyposes", "");
    // Additions to version 1 (spec §6): optional for a reader.
    if (j.find("keyposes_kind")) {
        const Json::Array& kinds = r.array(j, "keyposes_kind", "");
        for (const Json& k : kinds) {
            if (!k.is_string()) r.fail(k, "keyposes_kind", "expected strings");
            s.keyposes_kind.push_back(k.as_string());
        }
    }
    if (j.find("takes")) {
        const Json::Array& takes = r.array(j, "takes", "");
        for (std::size_t i = 0; i < takes.size(); ++i) {
            const std::string p = "takes[" + std::to_string(i) + "]";
            if (!takes[i].is_array() || takes[i].as_array().size() != 2) r.fail(takes[i], p, "expected [first, last]");
            int v[2];
            for (int e = 0; e < 2; ++e) {
                const Json& x = takes[i].as_array()[static_cast<std::size_t>(e)];
                if (!x.is_number() || x.as_number() != std::floor(x.as_number()) || std::abs(x.as_number()) > 2e9)
                    r.fail(x, p, "expected whole numbers");
                v[e] = static_cast<int>(x.as_number());
            }
            s.takes.push_back(FrameRange{v[0], v[1]});
        }
    }
    if (j.find("defects")) {
        const Json::Array& defects = r.array(j, "defects", "");
        for (std::size_t i = 0; i < defects.size(); ++i) {
            const std::string p = "defects[" + std::to_string(i) + "]";
            ScheduleDefect d;
            d.kind = r.string(defects[i], "kind", p);
            d.action = r.string(defects[i], "action", p);
            const std::vector<int> v = r.ints(defects[i], "frames", p);
            if (v.size() != 2) r.fail(r.member(defects[i], "frames", p), p + ".frames", "expected [first, last]");
            d.frames = FrameRange{v[0], v[1]};
            s.defects.push_back(d);
        }
    }
    const Json::Array& ivs = r.array(j, "intervals", "");
    for (std::size_t i = 0; i < ivs.size(); ++i) {
        const std::string p = "intervals[" + std::to_string(i) + "]";
        IntervalSchedule iv;
        iv.start = r.integer(ivs[i], "start", p);
        iv.end = r.integer(ivs[i], "end", p);
        iv.koma = r.integer(ivs[i], "koma", p);
        iv.inbetweens = r.ints(ivs[i], "inbetweens", p);
        iv.fast = r.boolean(ivs[i], "fast", p);
        const Json& om = r.member(ivs[i], "omitted", p);
        if (!om.is_null()) {
            std::vector<int> v = r.ints(ivs[i], "omitted", p);
            if (v.size() != 2 || v[1] < v[0]) r.fail(om, p + ".omitted", "expected null or [first, last]");
            iv.omitted = FrameRange{v[0], v[1]};
        }
        iv.obake = r.ints(ivs[i], "obake", p);
        iv.spacing = r.string(ivs[i], "spacing", p);
        if (ivs[i].find("curve")) iv.curve = r.string(ivs[i], "curve", p);
        if (ivs[i].find("hold")) iv.hold = r.string(ivs[i], "hold", p);
        if (ivs[i].find("count_capped")) iv.count_capped = r.boolean(ivs[i], "count_capped", p);
        iv.requested = ivs[i].find("requested") ? r.integer(ivs[i], "requested", p) : static_cast<int>(iv.inbetweens.size());
        if (ivs[i].find("relaxation")) iv.relaxation = r.string(ivs[i], "relaxation", p);
        s.intervals.push_back(iv);
    }
    const Json::Array& ds = r.array(j, "drawings", "");
    for (std::size_t i = 0; i < ds.size(); ++i) {
        const std::string p = "drawings[" + std::to_string(i) + "]";
        Drawing d;
        d.source_frame = r.integer(ds[i], "source_frame", p);
        d.out_frame = r.integer(ds[i], "out_frame", p);
        d.hold = r.integer(ds[i], "hold", p);
        const std::string role = r.string(ds[i], "role", p);
        if (role == "key") d.role = DrawingRole::Key;
        else if (role == "inbetween") d.role = DrawingRole::Inbetween;
        else if (role == "obake") d.role = DrawingRole::Obake;
        else r.fail(r.member(ds[i], "role", p), p + ".role", "expected \"key\", \"inbetween\" or \"obake\"");
        d.interval = r.integer(ds[i], "interval", p);
        d.cut = r.integer(ds[i], "cut", p);
        s.drawings.push_back(d);
    }
    const Json::Array& cs = r.array(j, "cuts", "");
    for (std::size_t i = 0; i < cs.size(); ++i) {
        const std::string p = "cuts[" + std::to_string(i) + "]";
        Cut c;
        c.out_start = r.integer(cs[i], "out_start", p);
        c.out_end = r.integer(cs[i], "out_end", p);
        const Json& cam = r.member(cs[i], "camera", p);
        const std::string cp = p + ".camera";
        c.camera.position = r.vec(cam, "position", cp);
        c.camera.target = r.vec(cam, "target", cp);
        c.camera.up = r.vec(cam, "up", cp);
        c.camera.fov_deg = r.number(cam, "fov_deg", cp);
        if (cam.find("orthographic")) c.camera.orthographic = r.boolean(cam, "orthographic", cp);
        if (cam.find("ortho_scale")) c.camera.ortho_scale = r.number(cam, "ortho_scale", cp);
        try {
            c.camera.validate();
        } catch (const SettingsError& e) {
            r.fail(cam, cp, e.what());
        }
        s.cuts.push_back(c);
    }
    if (const Json* st = j.find("settings")) s.settings = *st;
    if (j.find("notices"))
        for (const Json& n : r.array(j, "notices", ""))
            if (n.is_string()) s.notices.push_back(n.as_string());
    try {
        s.validate();
    } catch (const InputError& e) {
        throw ParseError(file, 1, e.what());
    }
    return s;
}

std::string format_schedule(const Schedule& schedule) { return schedule_to_json(schedule).dump(2); }

Schedule parse_schedule(const std::string& text, const std::string& source_name) {
    return schedule_from_json(Json::parse(text, source_name), source_name);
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
