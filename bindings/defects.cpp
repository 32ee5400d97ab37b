// Capture defects and extremes (spec §3.1, issues 16 and 20): the detectors take and return
// dicts (Defect and Extreme are also bound, read-only, for a conversion's analysis); the
// algorithms are in cpp/src/defects.cpp and extremes.cpp. Settings cross as the classes of
// stage_settings.cpp.
#include "bindings.hpp"
#include "repr.hpp"

#include "monaca/defects.hpp"
#include "monaca/extremes.hpp"

#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace monaca;

namespace {

// The standalone detectors' results as dicts (monaca/defects.py and extremes.py make their
// dataclasses from them); a conversion's analysis holds the bound classes instead.
py::dict defect_dict(const Defect& d) {
    monaca_py::AnyDict o;
    o["kind"] = std::string(to_string(d.kind));
    o["frames"] = py::make_tuple(d.frames.first, d.frames.last);
    o["action"] = std::string(to_string(d.action));
    o["joint"] = d.joint;
    o["size"] = d.size;
    return o;
}

py::dict extreme_dict(const Extreme& e) {
    monaca_py::AnyDict o;
    o["frame"] = e.frame;
    o["joint"] = e.joint;
    o["apex"] = e.apex;
    o["prominence"] = e.prominence;
    o["value"] = e.value;
    o["selected"] = e.selected;
    return o;
}

py::list ranges(const std::vector<FrameRange>& v) {
    py::list out;
    for (const FrameRange& r : v) out.append(py::make_tuple(r.first, r.last));
    return out;
}

monaca_py::AnyDict report_dict(const DefectReport& r) {
    monaca_py::AnyDict d;
    py::list defects;
    for (const Defect& x : r.defects) defects.append(defect_dict(x));
    d["defects"] = defects;
    d["takes"] = ranges(r.takes);
    d["spikes"] = ranges(r.spikes);
    d["holds"] = ranges(r.holds);
    d["jump_thresholds"] = r.jump_thresholds;
    return d;
}

monaca_py::DictList extreme_list(const std::vector<Extreme>& v) {
    monaca_py::DictList out;
    for (const Extreme& e : v) out.append(extreme_dict(e));
    return out;
}

}  // namespace

void bind_defects(py::module_& m) {
    py::class_<Defect>(m, "Defect", "A capture defect (defects.hpp): kind, frames (first, last), action, joint, size.")
        .def_property_readonly("kind", [](const Defect& d) { return std::string(to_string(d.kind)); })
        .def_property_readonly("frames", [](const Defect& d) { return std::make_pair(d.frames.first, d.frames.last); })
        .def_property_readonly("action", [](const Defect& d) { return std::string(to_string(d.action)); })
        .def_readonly("joint", &Defect::joint)
        .def_readonly("size", &Defect::size)
        .def("__repr__", monaca_py::fields_repr({"kind", "frames", "action", "joint", "size"}));
    py::class_<Extreme>(m, "Extreme", "A limb extreme or a root apex (extremes.hpp); `selected`: it became a key pose.")
        .def_readonly("frame", &Extreme::frame)
        .def_readonly("joint", &Extreme::joint)
        .def_readonly("apex", &Extreme::apex)
        .def_readonly("prominence", &Extreme::prominence)
        .def_readonly("value", &Extreme::value)
        .def_readonly("selected", &Extreme::selected)
        .def("__repr__", monaca_py::fields_repr({"frame", "joint", "apex", "prominence", "value", "selected"}));
    m.def(
        "detect_defects",
        [](const Motion& motion, const monaca_py::PositionsArg& world, double height,
           const DefectSettings& s, int first_frame) {
            const auto arg = monaca_py::frames_joints_arg<Positions>(world, 3, "world");
            const Positions& p = arg.get();
            DefectReport r;
            {
                py::gil_scoped_release release;
                r = detect_defects(motion, p, height, s, first_frame);
            }
            return report_dict(r);
        },
        py::arg("motion"), py::arg("world"), py::arg("height"), py::arg("settings") = DefectSettings{},
        py::arg("first_frame") = 0);
    m.def(
        "limb_extremes",
        [](const monaca_py::PositionsArg& world, double fps, double height, const std::vector<int>& limbs, int hips,
           int first, int last, const ExtremeSettings& s) {
            const auto arg = monaca_py::frames_joints_arg<Positions>(world, 3, "world");
            const Positions& p = arg.get();
            std::vector<Extreme> r;
            {
                py::gil_scoped_release release;
                r = limb_extremes(p, fps, height, limbs, hips, FrameRange{first, last}, s);
            }
            return extreme_list(r);
        },
        py::arg("world"), py::arg("fps"), py::arg("height"), py::arg("limbs"), py::arg("hips"), py::arg("first"),
        py::arg("last"), py::arg("settings") = ExtremeSettings{});
    m.def(
        "root_apexes",
        [](const monaca_py::PositionsArg& world, double fps, double height, int hips, int first, int last,
           const std::vector<std::vector<std::pair<int, int>>>& contact_spans, const ExtremeSettings& s) {
            const auto arg = monaca_py::frames_joints_arg<Positions>(world, 3, "world");
            const Positions& p = arg.get();
            std::vector<FootContacts> contacts;
            for (const auto& foot : contact_spans) {
                FootContacts c;
                for (const auto& [a, b] : foot) c.spans.push_back(FrameRange{a, b});
                contacts.push_back(c);
            }
            std::vector<Extreme> r;
            {
                py::gil_scoped_release release;
                r = root_apexes(p, fps, height, hips, FrameRange{first, last}, contacts, s);
            }
            return extreme_list(r);
        },
        py::arg("world"), py::arg("fps"), py::arg("height"), py::arg("hips"), py::arg("first"), py::arg("last"),
        py::arg("contact_spans") = std::vector<std::vector<std::pair<int, int>>>{}, py::arg("settings") = ExtremeSettings{});
    m.def(
        "peak_prominences",
        [](const std::vector<double>& x, const std::vector<int>& peaks) {
            return peak_prominences(x, peaks, 0, static_cast<int>(x.size()) - 1);
        },
        py::arg("x"), py::arg("peaks"), "Topographic prominences of peaks of x (as scipy.signal.peak_prominences).");
}
