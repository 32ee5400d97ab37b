// The whole conversion and the settings table. Settings cross as JSON text (one parser,
// one validator: parse_settings); results come back as the schedule's JSON text, the
// two motions, and the intermediate analysis as a read-only Analysis (moved, not copied).
#include "bindings.hpp"
#include "repr.hpp"

#include "monaca/pipeline.hpp"

#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace monaca;

namespace {

py::dict info_dict(const SettingInfo& i) {
    py::dict d;
    d["name"] = i.name;
    d["type"] = i.type;
    d["default"] = std::visit([](const auto& v) { return py::cast(v); }, i.default_value);
    d["min"] = i.min;
    d["max"] = i.max;
    d["choices"] = i.choices;
    d["help"] = i.help;
    d["unit"] = i.unit;
    d["section"] = i.section;
    return d;
}

using monaca_py::Array;

const Analysis& of(const py::handle& self) { return self.cast<const Analysis&>(); }

/// The items of `v` as Python objects referring into `owner`'s Analysis (no copy; each keeps
/// the Analysis alive).
template <class T>
py::typing::List<T> refs(const std::vector<T>& v, py::handle owner) {
    py::typing::List<T> out;
    for (const T& x : v) out.append(py::cast(&x, py::return_value_policy::reference_internal, owner));
    return out;
}

Array<bool, 0> bools(const std::vector<bool>& v) {
    py::array_t<bool> out(static_cast<py::ssize_t>(v.size()));
    auto w = out.mutable_unchecked<1>();
    for (std::size_t i = 0; i < v.size(); ++i) w(static_cast<py::ssize_t>(i)) = v[i];
    out.attr("setflags")(py::arg("write") = false);
    return py::reinterpret_steal<Array<bool, 0>>(out.release());
}

std::vector<std::pair<int, int>> ranges(const std::vector<FrameRange>& v) {
    std::vector<std::pair<int, int>> out;
    out.reserve(v.size());
    for (const FrameRange& r : v) out.emplace_back(r.first, r.last);
    return out;
}

/// Rows of equal length as one (rows, n) float64 array (a copy: small).
Array<double, 0, 0> rows(const std::vector<std::vector<double>>& v, std::size_t n) {
    for (const auto& r : v)
        if (r.size() != n) throw std::logic_error("Analysis: rows of unequal length");
    py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(v.size()), static_cast<py::ssize_t>(n)});
    auto w = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < v.size(); ++i)
        for (std::size_t j = 0; j < n; ++j) w(static_cast<py::ssize_t>(i), static_cast<py::ssize_t>(j)) = v[i][j];
    out.attr("setflags")(py::arg("write") = false);
    return py::reinterpret_steal<Array<double, 0, 0>>(out.release());
}

void bind_analysis_class(py::module_& m) {
    py::class_<StageTime>(m, "StageTime", "One stage of a conversion and the wall time it took.")
        .def_readonly("stage", &StageTime::stage)
        .def_readonly("seconds", &StageTime::seconds)
        .def("__repr__", monaca_py::fields_repr({"stage", "seconds"}));

    // Read-only: a conversion's own result, moved here once. Arrays are read-only numpy views
    // of its storage (each keeps the Analysis alive) where the C++ field is a flat array of
    // numbers, copies where it is small or packed (bools, per-interval rows); objects in
    // lists refer to its items. Frames are working-rate frames, as in the schedule.
    py::class_<Analysis>(m, "Analysis",
                         "The intermediate results of a conversion (ConversionResult.analysis): read-only.")
        .def_readonly("height", &Analysis::height, "H, the character height (units)")
        .def_readonly("roles", &Analysis::roles)
        .def_property_readonly("world", [](py::object self) -> Array<double, 0, 0, 3> {
            return py::reinterpret_steal<Array<double, 0, 0, 3>>(monaca_py::member_view(of(self).world, 3, self).release());
        }, "(frames, joints, 3) world positions of the working motion (spikes repaired)")
        .def_property_readonly("keyposes", [](py::object self) { return monaca_py::vector_view(of(self).keyposes.keyposes, self); },
                               "(keys,) the final key poses")
        .def_property_readonly("automatic_keyposes", [](py::object self) {
            return monaca_py::vector_view(of(self).keyposes.automatic, self);
        }, "(n,) the automatically selected valleys")
        .def_property_readonly("fixed_keyposes", [](py::object self) { return monaca_py::vector_view(of(self).keyposes.fixed, self); },
                               "(n,) the fixed key poses (first and last frame, user's)")
        .def_property_readonly("first_usable_frame", [](const Analysis& a) { return a.keyposes.first_usable_frame; })
        .def_property_readonly("speed", [](py::object self) { return monaca_py::vector_view(of(self).keyposes.speed, self); },
                               "(frames,) the 3D speed distribution, units per second")
        .def_property_readonly("filtered_speed", [](py::object self) {
            return monaca_py::vector_view(of(self).keyposes.filtered_speed, self);
        }, "(frames,) the speed after the Gaussian filter")
        .def_property_readonly("candidates", [](py::object self) { return refs(of(self).keyposes.candidates, self); })
        .def_property_readonly("contacts", [](const Analysis& a) {
            py::typing::List<monaca_py::SpanList> out;
            for (const FootContacts& f : a.contacts) out.append(py::cast(ranges(f.spans)));
            return out;
        }, "per foot (left, right): the contact spans (first, last)")
        .def_property_readonly("projected", [](py::object self) -> Array<double, 0, 0, 2> {
            return py::reinterpret_steal<Array<double, 0, 0, 2>>(monaca_py::member_view(of(self).projected, 2, self).release());
        }, "(frames, joints, 2) every frame through its cut's camera, in units of H")
        .def_property_readonly("interval_ends", [](py::object self) -> Array<double, 0, 0, 2> {
            return py::reinterpret_steal<Array<double, 0, 0, 2>>(
                monaca_py::member_view(of(self).interval_ends, 2, self).release());
        }, "(intervals, joints, 2) row i: interval i's end key through interval i's own camera")
        .def_property_readonly("fast", [](const Analysis& a) { return bools(a.fast); }, "(intervals,) fast intervals")
        .def_property_readonly("keyposes_kind", [](const Analysis& a) {
            std::vector<std::string> out;
            for (KeyKind k : a.keypose_kinds) out.emplace_back(to_string(k));
            return out;
        }, "per key pose: valley, extreme, fixed or contact")
        .def_property_readonly("extremes", [](py::object self) { return refs(of(self).extremes, self); })
        .def_property_readonly("defects", [](py::object self) { return refs(of(self).defects.defects, self); })
        .def_property_readonly("takes", [](const Analysis& a) { return ranges(a.defects.takes); })
        .def_property_readonly("spikes", [](const Analysis& a) { return ranges(a.defects.spikes); })
        .def_property_readonly("holds", [](const Analysis& a) { return ranges(a.defects.holds); })
        .def_property_readonly("held", [](const Analysis& a) { return bools(a.held); },
                               "(intervals,) drawn as one held key (a seam between takes, a frozen span)")
        .def_property_readonly("inbetweens", [](py::object self) { return refs(of(self).inbetweens, self); },
                               "per interval: the in-between result (MoNACA's measure of the chosen frames)")
        .def_property_readonly("fast_motion", [](py::object self) {
            monaca_py::OptionalList<FastMotionResult> out;
            for (const FastMotionResult& f : of(self).fast_motion)
                out.append(f.frames.empty() ? py::none()
                                            : py::cast(&f, py::return_value_policy::reference_internal, self));
            return out;
        }, "per interval: the fast-motion result, None when the interval is not drawn as fast")
        .def_property_readonly("weights", [](const Analysis& a) {
            return rows(a.weights, static_cast<std::size_t>(a.projected.num_joints));
        }, "(intervals, joints) Algorithm 1's joint weights W_j per interval")
        .def_property_readonly("twists", [](const Analysis& a) {
            py::array_t<double> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(a.pose_edit.drawings.size()), 2});
            auto w = out.mutable_unchecked<2>();
            for (std::size_t i = 0; i < a.pose_edit.drawings.size(); ++i) {
                w(static_cast<py::ssize_t>(i), 0) = a.pose_edit.drawings[i].twist_original;
                w(static_cast<py::ssize_t>(i), 1) = a.pose_edit.drawings[i].twist;
            }
            out.attr("setflags")(py::arg("write") = false);
            return py::reinterpret_steal<Array<double, 0, 2>>(out.release());
        }, "(drawings, 2) per drawing: the source frame's torso twist and the planned one, degrees")
        .def_property_readonly("unreachable", [](const Analysis& a) { return a.pose_edit.unreachable; },
                               "limb solves whose target was out of reach")
        .def_property_readonly("stages", [](py::object self) { return refs(of(self).stages, self); },
                               "the stages in the order they ran, with their wall time")
        .def_property_readonly("stage_seconds", [](const Analysis& a) {
            py::typing::Dict<py::str, py::float_> out;
            for (const StageTime& t : a.stages) out[py::str(t.stage)] = t.seconds;
            return out;
        }, "wall time per stage name, seconds");
}

}  // namespace

py::object schedule_object(Schedule&& schedule);  // schedule.cpp

/// The dict _core.convert returns (also the Conversion's results, conversion.cpp).
monaca_py::AnyDict result_dict(ConversionResult&& r, const py::object& motion_obj) {
    py::dict out;
    out["schedule"] = schedule_object(std::move(r.schedule));
    out["motion"] = std::move(r.motion);
    out["drawings"] = std::move(r.drawings);
    // The working motion: the caller's own object when it already was at the working rate.
    if (r.analysis.working_is_input)
        out["working"] = motion_obj;
    else
        out["working"] = std::move(r.analysis.working);
    out["analysis"] = py::cast(std::move(r.analysis), py::return_value_policy::move);
    return out;
}

void bind_pipeline(py::module_& m) {
    bind_analysis_class(m);
    m.def("setting_infos", []() -> monaca_py::DictList {
        py::list out;
        for (const SettingInfo& i : setting_infos()) out.append(info_dict(i));
        return out;
    });
    m.def("normalize_settings", [](const std::string& text) {
        return format_settings(parse_settings(text, "settings"));
    }, py::arg("settings_json"), "Validates settings JSON; returns every setting with its value.");
    m.def("convert", [](const py::object& motion_obj, const std::string& settings_json, const std::string& source_path,
                        int threads) -> monaca_py::AnyDict {
        if (!py::isinstance<Motion>(motion_obj))
            throw py::type_error("convert: motion must be a monaca.Motion, got " +
                                 std::string(py::str(py::type::of(motion_obj).attr("__name__"))));
        const Motion& motion = motion_obj.cast<const Motion&>();
        ConversionResult r;
        {
            py::gil_scoped_release release;
            const Settings s = parse_settings(settings_json, "settings");
            r = convert(motion, s, source_path, threads);
        }
        return result_dict(std::move(r), motion_obj);
    }, py::arg("motion"), py::arg("settings_json") = "{}", py::arg("source_path") = "", py::arg("threads") = 0);
}
