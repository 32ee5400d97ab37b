// In-between selection (spec §3.4–3.5): arrays in, results out; the algorithms are in
// cpp/src/distance.cpp (Algorithm 1), partition.cpp and placement.cpp (the solver) and
// inbetween_count.cpp (the automatic count). Positions cross as (frames, joints, 2) float64 arrays.
#include "bindings.hpp"
#include "repr.hpp"

#include "monaca/distance.hpp"
#include "monaca/fast_motion.hpp"
#include "monaca/inbetween_count.hpp"
#include "monaca/partition.hpp"

#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace monaca;
using monaca_py::CArray;

namespace {

Positions2D positions(const py::handle& obj, const char* what) {
    return monaca_py::frames_joints_from_numpy<Positions2D>(obj, 2, what);
}

std::vector<double> doubles(const py::handle& obj, const char* what) {
    if (obj.is_none()) return {};
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError(what, "expected an array of float64");
    if (arr.ndim() != 1)
        throw SettingsError(what, "expected a 1-D array, got ndim " + std::to_string(arr.ndim()));
    return std::vector<double>(arr.data(), arr.data() + arr.size());
}

monaca_py::Array<int, 0> ints_to_numpy(const std::vector<int>& v) {
    return py::array_t<int>(static_cast<py::ssize_t>(v.size()), v.data());
}

monaca_py::Array<double, 0> doubles_to_numpy(const std::vector<double>& v) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

}  // namespace

void bind_partition(py::module_& m) {
    py::class_<InbetweenResult>(m, "InbetweenResult")
        .def_property_readonly("frames", [](const InbetweenResult& r) { return ints_to_numpy(r.frames); })
        .def_property_readonly("inbetweens", [](const InbetweenResult& r) { return ints_to_numpy(r.inbetweens()); })
        .def_property_readonly("distances", [](const InbetweenResult& r) { return doubles_to_numpy(r.distances); })
        .def_readonly("fastest_frame", &InbetweenResult::fastest_frame)
        .def_readonly("fastest_segment", &InbetweenResult::fastest_segment)
        .def_readonly("count", &InbetweenResult::count)
        .def_property_readonly("spacing", [](const InbetweenResult& r) { return std::string(to_string(r.spacing)); })
        .def_readonly("still", &InbetweenResult::still)
        .def_readonly("c1", &InbetweenResult::c1)
        .def_readonly("c2", &InbetweenResult::c2)
        .def_readonly("requested", &InbetweenResult::requested)
        .def_property_readonly("relaxation", [](const InbetweenResult& r) { return std::string(to_string(r.relaxation)); })
        .def_readonly("adjacent_ratio", &InbetweenResult::adjacent_ratio)
        .def_readonly("ratio_ok", &InbetweenResult::ratio_ok)
        .def_readonly("stepped_error", &InbetweenResult::stepped_error)
        .def_readonly("even_spread", &InbetweenResult::even_spread)
        .def_readonly("even_ok", &InbetweenResult::even_ok)
        .def_readonly("passes", &InbetweenResult::passes)
        .def_readonly("margin", &InbetweenResult::margin)
        .def_readonly("grid", &InbetweenResult::grid)
        .def_readonly("band", &InbetweenResult::band)
        .def_readonly("dtw_error", &InbetweenResult::dtw_error)
        .def_readonly("cap_hit", &InbetweenResult::cap_hit);

    py::class_<FastMotionResult>(m, "FastMotionResult",
                                 "One fast interval's drawings (fast_motion.hpp); frames are local to the interval.")
        .def_property_readonly("frames", [](const FastMotionResult& r) { return ints_to_numpy(r.frames); },
                               "(drawings,) local frames of the non-obake drawings, keys included")
        .def_property_readonly("distances", [](const FastMotionResult& r) { return doubles_to_numpy(r.distances); },
                               "(drawings - 1,) D per segment of frames (Algorithm 1)")
        .def_property_readonly("omitted", [](const FastMotionResult& r) { return std::make_pair(r.omitted.first, r.omitted.last); },
                               "(a, b): local frames of the omitted span's ends (both drawings)")
        .def_readonly("omitted_segment", &FastMotionResult::omitted_segment)
        .def_property_readonly("obake", [](const FastMotionResult& r) { return ints_to_numpy(r.obake); },
                               "(obake,) local frames of the ghost drawings, strictly inside the span")
        .def_readonly("omitted_share", &FastMotionResult::omitted_share)
        .def_readonly("count", &FastMotionResult::count)
        .def_readonly("requested", &FastMotionResult::requested)
        .def_property_readonly("relaxation", [](const FastMotionResult& r) { return std::string(to_string(r.relaxation)); })
        .def_readonly("conditions", &FastMotionResult::conditions)
        .def_readonly("applied", &FastMotionResult::applied)
        .def_readonly("passes", &FastMotionResult::passes)
        .def_readonly("margin", &FastMotionResult::margin)
        .def("__repr__", monaca_py::fields_repr({"frames", "omitted", "obake", "omitted_share", "count", "requested",
                                                 "relaxation", "conditions", "applied"}));

    m.def("joint_entropy", [](const monaca_py::Positions2DArg& clip) {
        const Positions2D p = positions(clip, "clip");
        py::gil_scoped_release release;
        return joint_entropy(p);
    }, py::arg("clip"));
    m.def("joint_weighting", [](const monaca_py::Positions2DArg& clip, const std::vector<int>& keys)
                                 -> py::typing::Tuple<monaca_py::Array<double, 0>, monaca_py::Array<double, 0>> {
        const Positions2D p = positions(clip, "clip");
        JointWeighting w;
        {
            py::gil_scoped_release release;
            w = joint_weighting(p, keys);
        }
        return py::make_tuple(doubles_to_numpy(w.entropy), doubles_to_numpy(w.mean_interval_path));
    }, py::arg("clip"), py::arg("keyframes"));
    m.def("joint_weights", [](const monaca_py::Positions2DArg& interval, const monaca_py::JointsArg& entropy,
                              const monaca_py::JointsArg& mean_path) {
        const Positions2D p = positions(interval, "interval");
        JointWeighting w{doubles(entropy, "entropy"), doubles(mean_path, "mean_interval_path")};
        py::gil_scoped_release release;
        return joint_weights(p, w);
    }, py::arg("interval"), py::arg("entropy"), py::arg("mean_interval_path"));
    m.def("interval_speed", [](const monaca_py::Positions2DArg& interval) {
        const Positions2D p = positions(interval, "interval");
        py::gil_scoped_release release;
        return interval_speed(p);
    }, py::arg("interval"));
    m.def("fastest_frame", [](const monaca_py::Positions2DArg& interval) {
        const Positions2D p = positions(interval, "interval");
        py::gil_scoped_release release;
        return fastest_frame(p);
    }, py::arg("interval"));
    m.def("segment_distances", [](const monaca_py::Positions2DArg& interval, const std::vector<int>& frames,
                                  const std::string& curve, const monaca_py::OptionalJointsArg& weights) {
        const Positions2D p = positions(interval, "interval");
        const CurveType type = curve_type_from_string(curve, "curve");
        const std::vector<double> w = doubles(weights, "weights");
        py::gil_scoped_release release;
        return segment_distances(p, frames, type, w);
    }, py::arg("interval"), py::arg("frames"), py::arg("curve"), py::arg("weights") = py::none());
    m.def("rebuild_trajectories", [](const monaca_py::Positions2DArg& interval, const std::vector<int>& frames,
                                     const std::string& curve) -> monaca_py::Array<double, 0, 0, 2> {
        const Positions2D p = positions(interval, "interval");
        const CurveType type = curve_type_from_string(curve, "curve");
        Positions2D out;
        {
            py::gil_scoped_release release;
            out = rebuild_trajectories(p, frames, type);
        }
        return monaca_py::to_numpy(std::move(out), 2);
    }, py::arg("interval"), py::arg("frames"), py::arg("curve"));
    m.def("rebuild_error", [](const monaca_py::Positions2DArg& interval, const std::vector<int>& frames,
                              const std::string& curve, int window) {
        const Positions2D p = positions(interval, "interval");
        const CurveType type = curve_type_from_string(curve, "curve");
        py::gil_scoped_release release;
        return rebuild_error(p, frames, type, window);
    }, py::arg("interval"), py::arg("frames"), py::arg("curve"), py::arg("dtw_window") = 0);
    m.def("spacing_conditions", [](const std::vector<double>& d, int segment) {
        bool c1 = true, c2 = true;
        spacing_conditions(d, segment, &c1, &c2);
        return py::make_tuple(c1, c2);
    }, py::arg("distances"), py::arg("segment"));

    m.def("partition_tsume", [](const monaca_py::Positions2DArg& interval, int count, const InbetweenSettings& s,
                                const monaca_py::OptionalJointsArg& weights, int fastest) {
        const Positions2D p = positions(interval, "interval");
        const std::vector<double> w = doubles(weights, "weights");
        py::gil_scoped_release release;
        return partition_tsume(p, count, s, w, fastest);
    }, py::arg("interval"), py::arg("count"), py::arg("settings"), py::arg("weights") = py::none(),
          py::arg("fastest") = -1);
    m.def("measure_inbetweens", [](const monaca_py::Positions2DArg& interval, const std::vector<int>& frames,
                                   const InbetweenSettings& s, const monaca_py::OptionalJointsArg& weights,
                                   int fastest) {
        const Positions2D p = positions(interval, "interval");
        const std::vector<double> w = doubles(weights, "weights");
        py::gil_scoped_release release;
        return measure_inbetweens(p, frames, s, w, fastest);
    }, py::arg("interval"), py::arg("frames"), py::arg("settings"), py::arg("weights") = py::none(),
          py::arg("fastest") = -1);
    m.def("count_inbetweens", [](const monaca_py::Positions2DArg& interval, int max_count, const InbetweenSettings& s,
                                 const monaca_py::OptionalJointsArg& weights, int fastest) {
        const Positions2D p = positions(interval, "interval");
        const std::vector<double> w = doubles(weights, "weights");
        InbetweenCount c;
        {
            py::gil_scoped_release release;
            c = count_inbetweens(p, max_count, s, w, fastest);
        }
        return py::make_tuple(c.count, c.dtw_error, c.cap_hit, c.still);
    }, py::arg("interval"), py::arg("max_count"), py::arg("settings"), py::arg("weights") = py::none(),
          py::arg("fastest") = -1);
    m.def("apply_fast_motion", [](const monaca_py::Positions2DArg& interval, int count, double omission, int obake,
                                  const InbetweenSettings& s, const monaca_py::OptionalJointsArg& weights,
                                  int fastest) {
        const Positions2D p = positions(interval, "interval");
        const std::vector<double> w = doubles(weights, "weights");
        FastMotionSettings fs;
        fs.omission = omission;
        fs.obake = obake;
        FastMotionResult r;
        {
            py::gil_scoped_release release;
            r = apply_fast_motion(p, count, fs, s, w, fastest);
        }
        monaca_py::AnyDict d;
        d["frames"] = ints_to_numpy(r.frames);
        d["distances"] = doubles_to_numpy(r.distances);
        d["omitted"] = py::make_tuple(r.omitted.first, r.omitted.last);
        d["omitted_segment"] = r.omitted_segment;
        d["obake"] = ints_to_numpy(r.obake);
        d["omitted_share"] = r.omitted_share;
        d["count"] = r.count;
        d["requested"] = r.requested;
        d["relaxation"] = std::string(to_string(r.relaxation));
        d["conditions"] = r.conditions;
        d["applied"] = r.applied;
        d["passes"] = r.passes;
        return d;
    }, py::arg("interval"), py::arg("count"), py::arg("omission"), py::arg("obake"), py::arg("settings"),
          py::arg("weights") = py::none(), py::arg("fastest") = -1);
    m.def("adjacent_ratio", [](const std::vector<double>& d) { return adjacent_ratio(d); }, py::arg("distances"));
    m.def("partition_even", [](const monaca_py::Positions2DArg& interval, int count, const InbetweenSettings& s,
                               const monaca_py::OptionalJointsArg& weights, int fastest) {
        const Positions2D p = positions(interval, "interval");
        const std::vector<double> w = doubles(weights, "weights");
        py::gil_scoped_release release;
        return partition_even(p, count, s, w, fastest);
    }, py::arg("interval"), py::arg("count"), py::arg("settings"), py::arg("weights") = py::none(),
          py::arg("fastest") = -1);
    m.def("choose_inbetweens", [](const monaca_py::Positions2DArg& interval, int max_count, const InbetweenSettings& s,
                                  const monaca_py::OptionalJointsArg& weights, int fastest) {
        const Positions2D p = positions(interval, "interval");
        const std::vector<double> w = doubles(weights, "weights");
        py::gil_scoped_release release;
        return choose_inbetweens(p, max_count, s, w, fastest);
    }, py::arg("interval"), py::arg("max_count"), py::arg("settings"), py::arg("weights") = py::none(),
          py::arg("fastest") = -1);
}
