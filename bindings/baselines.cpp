// Baselines (spec §4): arrays in, frames out; the algorithms are in cpp/src/baselines.cpp.
// Poses cross as C-contiguous (frames, joints, dim) float64 arrays viewed without a copy
// (any dim: 3 for world positions, 2 for a projection).
#include "bindings.hpp"

#include "monaca/baselines.hpp"

#include <string>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace monaca;
using monaca_py::CArray;

namespace {

/// The array (kept alive by the caller's CArray) and a view over it.
std::pair<CArray, PoseView> poses_from_numpy(const py::handle& obj, const char* what) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError(what, "expected an array of float64");
    if (arr.ndim() != 3)
        throw SettingsError(what, "expected shape (frames, joints, dim), got ndim " +
                                      std::to_string(arr.ndim()));
    const PoseView view{arr.data(), static_cast<int>(arr.shape(0)), static_cast<int>(arr.shape(1)),
                        static_cast<int>(arr.shape(2))};
    return {std::move(arr), view};
}

RobertsOptions roberts_options(const std::string& error, double time_scale, const std::string& table = "gram") {
    RobertsOptions o;
    o.error = roberts_error_from_string(error, "error");
    o.table = roberts_table_from_string(table, "table");
    o.time_scale = time_scale;
    return o;
}

monaca_py::Array<int, 0> ints_to_numpy(const std::vector<int>& v) {
    return py::array_t<int>(static_cast<py::ssize_t>(v.size()), v.data());
}

py::typing::Tuple<monaca_py::Array<int, 0>, py::float_> selection_to_python(const BaselineSelection& s) {
    return py::make_tuple(ints_to_numpy(s.frames), s.objective);
}

}  // namespace

void bind_baselines(py::module_& m) {
    m.attr("ROBERTS_MAX_FRAMES") = kRobertsMaxFrames;
    m.attr("MORISHIMA_MAX_FRAMES") = kMorishimaMaxFrames;
    m.def("downsample_frames", [](int first, int last, int count) {
        return ints_to_numpy(downsample_frames(first, last, count));
    }, py::arg("first"), py::arg("last"), py::arg("count"));

    m.def("morishima_pose_distance", [](const monaca_py::PosesArg& poses, int a, int b) {
        const auto [arr, view] = poses_from_numpy(poses, "poses");
        return morishima_pose_distance(view, a, b);
    }, py::arg("poses"), py::arg("a"), py::arg("b"));
    m.def("morishima_objective", [](const monaca_py::PosesArg& poses, const std::vector<int>& frames) {
        const auto [arr, view] = poses_from_numpy(poses, "poses");
        py::gil_scoped_release release;
        return morishima_objective(view, frames);
    }, py::arg("poses"), py::arg("frames"));
    m.def("morishima_inbetweens", [](const monaca_py::PosesArg& poses, int first, int last, int count) {
        const auto [arr, view] = poses_from_numpy(poses, "poses");
        BaselineSelection s;
        {
            py::gil_scoped_release release;
            s = morishima_inbetweens(view, first, last, count);
        }
        return selection_to_python(s);
    }, py::arg("poses"), py::arg("first"), py::arg("last"), py::arg("count"),
       "-> (frames incl. both ends, sum of pose distances)");

    m.def("roberts_segment_error", [](const monaca_py::PosesArg& points, int i, int j,
                                      const std::string& error, double time_scale) {
        const auto [arr, view] = poses_from_numpy(points, "points");
        const RobertsOptions o = roberts_options(error, time_scale);
        py::gil_scoped_release release;
        return roberts_segment_error(view, i, j, o);
    }, py::arg("points"), py::arg("i"), py::arg("j"), py::arg("error") = "max",
       py::arg("time_scale") = 1.0);
    m.def("roberts_selection_error", [](const monaca_py::PosesArg& points, const std::vector<int>& frames,
                                        const std::string& error, double time_scale) {
        const auto [arr, view] = poses_from_numpy(points, "points");
        const RobertsOptions o = roberts_options(error, time_scale);
        py::gil_scoped_release release;
        return roberts_selection_error(view, frames, o);
    }, py::arg("points"), py::arg("frames"), py::arg("error") = "max", py::arg("time_scale") = 1.0);
    m.def("roberts_error_table", [](const monaca_py::PosesArg& points, int first, int last,
                                    const std::string& error, double time_scale, const std::string& table)
                                    -> monaca_py::Array<double, 0, 0> {
        const auto [arr, view] = poses_from_numpy(points, "points");
        const RobertsOptions o = roberts_options(error, time_scale, table);
        std::vector<double> t;
        {
            py::gil_scoped_release release;
            t = roberts_error_table(view, first, last, o);
        }
        const py::ssize_t L = static_cast<py::ssize_t>(last - first + 1);
        py::array_t<double> out({L, L});
        std::copy(t.begin(), t.end(), out.mutable_data());
        return out;
    }, py::arg("points"), py::arg("first"), py::arg("last"), py::arg("error") = "max",
       py::arg("time_scale") = 1.0, py::arg("table") = "gram");
    m.def("roberts_inbetweens", [](const monaca_py::PosesArg& points, int first, int last, int count,
                                   const std::string& error, double time_scale, const std::string& table) {
        const auto [arr, view] = poses_from_numpy(points, "points");
        const RobertsOptions o = roberts_options(error, time_scale, table);
        BaselineSelection s;
        {
            py::gil_scoped_release release;
            s = roberts_inbetweens(view, first, last, count, o);
        }
        return selection_to_python(s);
    }, py::arg("points"), py::arg("first"), py::arg("last"), py::arg("count"),
       py::arg("error") = "max", py::arg("time_scale") = 1.0, py::arg("table") = "gram",
       "-> (frames incl. both ends, selection error)");
    m.def("roberts_keyframes", [](const monaca_py::PosesArg& points, int num_keyframes,
                                  const std::string& error, double time_scale) {
        const auto [arr, view] = poses_from_numpy(points, "points");
        const RobertsOptions o = roberts_options(error, time_scale);
        BaselineSelection s;
        {
            py::gil_scoped_release release;
            s = roberts_keyframes(view, num_keyframes, o);
        }
        return selection_to_python(s);
    }, py::arg("points"), py::arg("num_keyframes"), py::arg("error") = "max",
       py::arg("time_scale") = 1.0, "-> (frames incl. 0 and F - 1, selection error)");
}
