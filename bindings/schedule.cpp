// The schedule (spec §6) as read-only classes over the C++ struct (issue 19: one definition
// of the format, in schedule.hpp; validated once, in C++): monaca.Schedule and its parts
// Drawing, Interval, Cut, CutCamera, Source, ScheduleDefect. The parts are values (equal
// and hashable by their fields, as frozen dataclasses); a Schedule builds each sequence's
// tuple once and keeps it, so that reading `schedule.drawings[i]` in a loop costs no copy.
// Its `settings` is a dict the caller may edit: to_json() writes the edited settings.
#include "bindings.hpp"
#include "repr.hpp"

#include "monaca/bvh.hpp"
#include "monaca/schedule.hpp"
#include "monaca/timing.hpp"

#include <algorithm>

namespace py = pybind11;
using namespace monaca;

namespace {

/// A Schedule with the Python views of its parts, made on first use.
struct PySchedule {
    Schedule schedule;
    std::string canonical;  // format_schedule(schedule), once made
    py::object drawings, intervals, cuts, defects, settings, settings_read;

    const std::string& text() {
        if (canonical.empty()) canonical = format_schedule(schedule);
        return canonical;
    }
};

template <class T>
py::tuple tuple_of(const std::vector<T>& v) {
    py::tuple t(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) t[i] = py::cast(v[i]);
    return t;
}

py::tuple range_tuple(const FrameRange& r) { return py::make_tuple(r.first, r.last); }

/// ==, hash and repr of a value class from its fields (read through its properties).
template <class C>
void value_class(C& cls, std::initializer_list<const char*> fields) {
    std::vector<std::string> names(fields.begin(), fields.end());
    auto key = [names](const py::handle& self) {
        py::tuple t(names.size());
        for (std::size_t i = 0; i < names.size(); ++i) t[i] = self.attr(names[i].c_str());
        return t;
    };
    {
        py::options options;  // the signature written out, for the stubs
        options.disable_function_signatures();
        cls.def(
            "__eq__",
            [key](const py::object& a, const py::object& b) -> py::object {
                if (!py::type::of(a).is(py::type::of(b))) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
                return py::bool_(key(a).equal(key(b)));
            },
            py::is_operator(), "__eq__(self, other: object) -> bool\n\nEqual when every field is.");
    }
    cls.def("__hash__", [key](const py::object& self) { return py::hash(key(self)); })
        .def("__repr__", monaca_py::fields_repr(fields));
}

py::tuple vec3_tuple(const Vec3& v) { return py::make_tuple(v.x, v.y, v.z); }

}  // namespace

void bind_schedule(py::module_& m) {
    using Ints = py::typing::Tuple<int, py::ellipsis>;
    using Frames = py::typing::Tuple<int, int>;
    using Vec3T = py::typing::Tuple<float, float, float>;

    py::class_<Drawing> drawing(m, "Drawing", "One drawing on the output timeline: shown on out_frame .. out_end - 1.");
    drawing.def_readonly("source_frame", &Drawing::source_frame, "the source pose, working-rate frame")
        .def_readonly("out_frame", &Drawing::out_frame, "first output frame showing it")
        .def_readonly("hold", &Drawing::hold, "output frames it is shown")
        .def_property_readonly("role", [](const Drawing& d) { return std::string(to_string(d.role)); },
                               "\"key\", \"inbetween\" or \"obake\"")
        .def_readonly("interval", &Drawing::interval, "its key interval (a key: the interval it starts)")
        .def_readonly("cut", &Drawing::cut, "its cut")
        .def_property_readonly("out_end", [](const Drawing& d) { return d.out_frame + d.hold; },
                               "one past the last output frame showing it");
    value_class(drawing, {"source_frame", "out_frame", "hold", "role", "interval", "cut"});

    py::class_<IntervalSchedule> interval(m, "Interval", "One key interval [start, end] (source frames of two keys).");
    interval.def_readonly("start", &IntervalSchedule::start)
        .def_readonly("end", &IntervalSchedule::end)
        .def_readonly("koma", &IntervalSchedule::koma)
        .def_property_readonly("inbetweens", [](const IntervalSchedule& i) -> Ints { return tuple_of(i.inbetweens); },
                               "source frames, increasing, inside (start, end)")
        .def_readonly("fast", &IntervalSchedule::fast)
        .def_property_readonly(
            "omitted",
            [](const IntervalSchedule& i) -> std::optional<Frames> {
                if (!i.omitted) return std::nullopt;
                return Frames(range_tuple(*i.omitted));
            },
            "the omitted span (first, last) of a fast interval, or None")
        .def_property_readonly("obake", [](const IntervalSchedule& i) -> Ints { return tuple_of(i.obake); },
                               "source frames of the ghost drawings, inside the omitted span")
        .def_readonly("spacing", &IntervalSchedule::spacing, "\"tsume\" | \"even\" (or a baseline's name)")
        .def_readonly("curve", &IntervalSchedule::curve)
        .def_readonly("hold", &IntervalSchedule::hold)
        .def_readonly("count_capped", &IntervalSchedule::count_capped, "the automatic count was stopped by the koma slots")
        .def_readonly("requested", &IntervalSchedule::requested, "in-betweens asked for (fixed, or the automatic count's)")
        .def_readonly("relaxation", &IntervalSchedule::relaxation,
                      "why fewer were placed: \"none\", \"fewer\", \"budget\" or \"free_allocation\"");
    value_class(interval, {"start", "end", "koma", "inbetweens", "fast", "omitted", "obake", "spacing", "curve", "hold",
                           "count_capped", "requested", "relaxation"});

    py::class_<Camera> camera(m, "CutCamera", "A cut's camera (world units, Y up), as the schedule file holds it.");
    camera.def_property_readonly("position", [](const Camera& c) -> Vec3T { return Vec3T(vec3_tuple(c.position)); })
        .def_property_readonly("target", [](const Camera& c) -> Vec3T { return Vec3T(vec3_tuple(c.target)); })
        .def_property_readonly("up", [](const Camera& c) -> Vec3T { return Vec3T(vec3_tuple(c.up)); })
        .def_readonly("fov_deg", &Camera::fov_deg)
        .def_readonly("orthographic", &Camera::orthographic)
        .def_readonly("ortho_scale", &Camera::ortho_scale)
        .def(
            "to_dict",
            [](const Camera& c) {
                monaca_py::AnyDict d;
                d["position"] = py::list(vec3_tuple(c.position));
                d["target"] = py::list(vec3_tuple(c.target));
                d["up"] = py::list(vec3_tuple(c.up));
                d["fov_deg"] = c.fov_deg;
                d["orthographic"] = c.orthographic;
                d["ortho_scale"] = c.ortho_scale;
                return d;
            },
            "As the schedule file's \"camera\" (lists of floats): what monaca.view.project takes.");
    value_class(camera, {"position", "target", "up", "fov_deg", "orthographic", "ortho_scale"});

    py::class_<Cut> cut(m, "Cut", "A cut on the output frames [out_start, out_end) and its camera.");
    cut.def_readonly("out_start", &Cut::out_start).def_readonly("out_end", &Cut::out_end).def_readonly("camera", &Cut::camera);
    value_class(cut, {"out_start", "out_end", "camera"});

    py::class_<ScheduleSource> source(m, "Source", "The source the schedule was made from.");
    source.def_readonly("path", &ScheduleSource::path)
        .def_readonly("fps", &ScheduleSource::fps, "the working rate every source frame counts at")
        .def_readonly("num_frames", &ScheduleSource::num_frames, "at the working rate")
        .def_readonly("height", &ScheduleSource::height, "the character height H")
        .def_readonly("file_fps", &ScheduleSource::file_fps)
        .def_readonly("file_frames", &ScheduleSource::file_frames)
        .def_readonly("first_frame", &ScheduleSource::first_frame, "1 when a synthetic T-pose frame 0 was excluded");
    value_class(source, {"path", "fps", "num_frames", "height", "file_fps", "file_frames", "first_frame"});

    py::class_<ScheduleDefect> defect(m, "ScheduleDefect",
                                      "A capture defect the conversion found (spec §6 defects): kind \"spike\", "
                                      "\"seam\", \"tpose\" or \"frozen\"; frames (first, last) at the working rate; "
                                      "action \"repaired\", \"split\", \"excluded\" or \"held\".");
    defect.def_readonly("kind", &ScheduleDefect::kind)
        .def_property_readonly("frames", [](const ScheduleDefect& d) -> Frames { return Frames(range_tuple(d.frames)); })
        .def_readonly("action", &ScheduleDefect::action);
    value_class(defect, {"kind", "frames", "action"});

    const auto cached = [](py::object& slot, auto make) -> py::object {
        if (!slot) slot = make();
        return slot;
    };
    py::class_<PySchedule> schedule(m, "Schedule",
                           "Which source pose is drawn at which output frame, for how long (spec §6): the schedule "
                           "file field for field. Frames in keyposes and intervals count at source.fps (the working "
                           "rate), out_frame at fps_out.");
    schedule.def_property_readonly("source", [](const PySchedule& s) { return s.schedule.source; })
        .def_property_readonly("fps_out", [](const PySchedule& s) { return s.schedule.fps_out; })
        .def_property_readonly("method", [](const PySchedule& s) { return s.schedule.method; })
        .def_property_readonly("keyposes", [](const PySchedule& s) -> Ints { return tuple_of(s.schedule.keyposes); })
        .def_property_readonly(
            "keyposes_kind",
            [](const PySchedule& s) -> py::typing::Tuple<py::str, py::ellipsis> { return tuple_of(s.schedule.keyposes_kind); },
            "per key pose: \"valley\", \"extreme\", \"fixed\" or \"contact\" (empty in older files)")
        .def_property_readonly(
            "takes",
            [](const PySchedule& s) -> py::typing::Tuple<Frames, py::ellipsis> {
                py::tuple t(s.schedule.takes.size());
                for (std::size_t i = 0; i < t.size(); ++i) t[i] = range_tuple(s.schedule.takes[i]);
                return t;
            },
            "the takes the clip was converted as, (first, last)")
        .def_property_readonly("defects",
                               [cached](PySchedule& s) -> py::typing::Tuple<ScheduleDefect, py::ellipsis> {
                                   return cached(s.defects, [&] { return tuple_of(s.schedule.defects); });
                               })
        .def_property_readonly("intervals",
                               [cached](PySchedule& s) -> py::typing::Tuple<IntervalSchedule, py::ellipsis> {
                                   return cached(s.intervals, [&] { return tuple_of(s.schedule.intervals); });
                               })
        .def_property_readonly("drawings",
                               [cached](PySchedule& s) -> py::typing::Tuple<Drawing, py::ellipsis> {
                                   return cached(s.drawings, [&] { return tuple_of(s.schedule.drawings); });
                               })
        .def_property_readonly("cuts",
                               [cached](PySchedule& s) -> py::typing::Tuple<Cut, py::ellipsis> {
                                   return cached(s.cuts, [&] { return tuple_of(s.schedule.cuts); });
                               })
        .def_property_readonly(
            "settings",
            [cached](PySchedule& s) -> monaca_py::AnyDict {
                return cached(s.settings, [&] {
                    py::object loads = py::module_::import("json").attr("loads");
                    s.settings_read = loads(s.schedule.settings_json);
                    return loads(s.schedule.settings_json);
                });
            },
            "every setting the conversion used (a dict: edits are written by to_json)")
        .def_property_readonly("notices",
                               [](const PySchedule& s) -> py::typing::Tuple<py::str, py::ellipsis> {
                                   return tuple_of(s.schedule.notices);
                               })
        .def_property_readonly("num_out_frames", [](const PySchedule& s) { return s.schedule.num_out_frames(); },
                               "output length in frames: the end of the last drawing")
        .def("source_frames", [](const PySchedule& s) { return s.schedule.source_frame_per_out_frame(); },
             "The source frame shown at every output frame.")
        .def(
            "to_json",
            [](PySchedule& s) -> std::string {
                // The canonical text, unless the settings dict was edited since it was read.
                if (!s.settings || s.settings.equal(s.settings_read)) return s.text();
                Schedule edited = s.schedule;
                edited.settings_json = py::module_::import("json").attr("dumps")(s.settings).cast<std::string>();
                return format_schedule(parse_schedule(format_schedule(edited), "<schedule>"));
            },
            "The schedule file's text, in the core's canonical layout (validated).")
        .def(
            "to_dict", [](py::object self) -> monaca_py::AnyDict {
                return py::module_::import("json").attr("loads")(self.attr("to_json")());
            },
            "The schedule file's JSON as plain Python values.")
        .def_static(
            "from_json",
            [](const std::string& text, const std::string& source_name) {
                PySchedule s;
                s.schedule = parse_schedule(text, source_name);
                return s;
            },
            py::arg("text"), py::arg("source_name") = "<string>",
            "Parses and validates schedule JSON (ParseError naming the field and line).")
        .def(py::pickle([](py::object self) { return self.attr("to_json")().cast<std::string>(); },
                        [](const std::string& text) {
                            PySchedule s;
                            s.schedule = parse_schedule(text, "<pickle>");
                            return s;
                        }));
    {
        py::options options;  // these signatures written out, for the stubs
        options.disable_function_signatures();
        schedule.def(
            "drawing_at",  // signature below: the drawing is the one of `drawings`, not a copy
            [](py::object self, int out_frame) -> py::object {
                PySchedule& s = self.cast<PySchedule&>();
                const std::vector<Drawing>& d = s.schedule.drawings;
                if (out_frame < 0 || out_frame >= s.schedule.num_out_frames())
                    throw py::index_error("output frame " + std::to_string(out_frame) + " is outside 0.." +
                                          std::to_string(s.schedule.num_out_frames() - 1));
                const auto it = std::upper_bound(d.begin(), d.end(), out_frame,
                                                 [](int f, const Drawing& x) { return f < x.out_frame; });
                py::tuple all = self.attr("drawings");
                return all[static_cast<std::size_t>(it - d.begin()) - 1];
            },
            py::arg("out_frame"),
            "drawing_at(self, out_frame: int) -> Drawing\n\nThe drawing shown at an output frame (IndexError "
            "outside the output).")
        .def(
            "__eq__",
            [](py::object a, const py::object& b) -> py::object {
                if (!py::isinstance<PySchedule>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
                return py::bool_(a.attr("to_json")().equal(b.attr("to_json")()));
            },
            py::is_operator(), "__eq__(self, other: object) -> bool\n\nEqual when the files' texts are.");
    }

    m.def("read_schedule", [](const std::string& path) {
        PySchedule s;
        s.schedule = read_schedule(path);
        return s;
    }, py::arg("path"), "Reads and validates a schedule file.");
    m.def("normalize_schedule", [](const std::string& text, const std::string& source_name) {
        return format_schedule(parse_schedule(text, source_name));
    }, py::arg("text"), py::arg("source_name") = "<string>",
       "Parses and validates schedule JSON; returns it in the canonical layout.");
    m.def("write_file_text_atomic", [](const std::string& path, const std::string& text) {
        py::gil_scoped_release release;
        write_file_atomic(path, text);
    }, py::arg("path"), py::arg("text"));
    m.def("key_out_frames", &key_out_frames, py::arg("keys"), py::arg("komas"), py::arg("fps_in"), py::arg("fps_out"));
}

/// A conversion's schedule as the Python class, moved.
py::object schedule_object(Schedule&& schedule) {
    PySchedule s;
    s.schedule = std::move(schedule);
    return py::cast(std::move(s));
}
