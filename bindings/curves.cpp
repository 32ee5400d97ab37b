// Trajectory curves and DTW (spec §3.4, §3.5). Arrays in, arrays out; the algorithms are
// in cpp/src/curves.cpp and cpp/src/dtw.cpp.
#include "bindings.hpp"

#include "monaca/curves.hpp"
#include "monaca/dtw.hpp"

#include <cstring>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace monaca;
using monaca_py::CArray;

namespace {

std::vector<double> doubles_1d(const py::handle& obj, const char* what) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError(what, "expected an array of float64");
    if (arr.ndim() != 1)
        throw SettingsError(what, "expected a 1-D array, got ndim " + std::to_string(arr.ndim()));
    return std::vector<double>(arr.data(), arr.data() + arr.size());
}

template <int D>
std::vector<glm::vec<D, double>> points_from_numpy(const py::handle& obj) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError("points", "expected an array of float64");
    if (arr.ndim() != 2 || arr.shape(1) != D)
        throw SettingsError("points", "expected shape (points, " + std::to_string(D) + ")");
    std::vector<glm::vec<D, double>> out(static_cast<std::size_t>(arr.shape(0)));
    // glm::vec<D, double> is D plain doubles (no GLM_FORCE_* alignment), as (n, D) C order.
    std::memcpy(reinterpret_cast<double*>(out.data()), arr.data(),
                sizeof(double) * static_cast<std::size_t>(arr.size()));
    return out;
}

template <int D>
monaca_py::Array<double, 0, D> points_to_numpy(const std::vector<glm::vec<D, double>>& v) {
    py::array_t<double> out({static_cast<py::ssize_t>(v.size()), static_cast<py::ssize_t>(D)});
    std::memcpy(out.mutable_data(), reinterpret_cast<const double*>(v.data()),
                sizeof(double) * D * v.size());
    return out;
}

template <class F>
monaca_py::Array<double, 0> per_time(const std::vector<double>& ts, F&& f) {
    py::array_t<double> out(static_cast<py::ssize_t>(ts.size()));
    double* w = out.mutable_data();
    {
        py::gil_scoped_release release;
        for (std::size_t k = 0; k < ts.size(); ++k) w[k] = f(ts[k]);
    }
    return out;
}

template <int D>
void bind_curve(py::module_& m, const char* name) {
    using C = Curve<D>;
    using PointsArg =
        monaca_py::ArrayLike<std::conditional_t<D == 2, monaca_py::ShapePoints2, monaca_py::ShapePoints3>>;
    py::class_<C>(m, name, "A curve through points at strictly increasing knots (frames).")
        .def(py::init([](const std::string& kind, const monaca_py::ValuesArg& knots,
                         const PointsArg& points) {
                 return C(curve_type_from_string(kind, "kind"), doubles_1d(knots, "knots"),
                          points_from_numpy<D>(points));
             }),
             py::arg("kind"), py::arg("knots"), py::arg("points"))
        .def_property_readonly("kind", [](const C& c) { return std::string(to_string(c.type())); })
        .def_property_readonly("knots", [](const C& c) -> monaca_py::Array<double, 0> {
            return py::array_t<double>(static_cast<py::ssize_t>(c.knots().size()),
                                       c.knots().data());
        })
        .def_property_readonly("points", [](const C& c) { return points_to_numpy<D>(c.points()); })
        .def_property_readonly("num_segments", &C::num_segments)
        .def_property_readonly("t_min", &C::t_min)
        .def_property_readonly("t_max", &C::t_max)
        .def("evaluate",
             [](const C& c, const monaca_py::ValuesArg& ts, int order) {
                 const std::vector<double> t = doubles_1d(ts, "t");
                 std::vector<typename C::Point> p;
                 {
                     py::gil_scoped_release release;
                     p = c.sample(t, order);
                 }
                 return points_to_numpy<D>(p);
             },
             py::arg("t"), py::arg("order") = 0, "(n,) frame times -> (n, D) values.")
        .def("speed",
             [](const C& c, const monaca_py::ValuesArg& ts) {
                 return per_time(doubles_1d(ts, "t"), [&c](double t) { return c.speed(t); });
             },
             py::arg("t"))
        .def("curvature",
             [](const C& c, const monaca_py::ValuesArg& ts) {
                 return per_time(doubles_1d(ts, "t"), [&c](double t) { return c.curvature(t); });
             },
             py::arg("t"))
        .def("segment_length", &C::segment_length, py::arg("segment"),
             py::call_guard<py::gil_scoped_release>())
        .def("segment_lengths",
             [](const C& c) -> monaca_py::Array<double, 0> {
                 std::vector<double> v;
                 {
                     py::gil_scoped_release release;
                     v = c.segment_lengths();
                 }
                 return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
             })
        .def("arc_length", &C::arc_length, py::arg("a"), py::arg("b"),
             py::call_guard<py::gil_scoped_release>());
}

}  // namespace

void bind_curves(py::module_& m) {
    bind_curve<2>(m, "Curve2D");
    bind_curve<3>(m, "Curve3D");
    m.def(
        "dtw_distance",
        [](const monaca_py::SequenceArg& a, const monaca_py::SequenceArg& b, int window) {
            const auto as_frames = [](const py::object& obj, const char* what) {
                CArray arr = CArray::ensure(obj);
                if (!arr) throw SettingsError(what, "expected an array of float64");
                if (arr.ndim() != 2)
                    throw SettingsError(what, "expected shape (frames, dim), got ndim " +
                                                  std::to_string(arr.ndim()));
                return arr;
            };
            const CArray aa = as_frames(a, "a"), bb = as_frames(b, "b");
            const SequenceView va{aa.data(), static_cast<int>(aa.shape(0)),
                                  static_cast<int>(aa.shape(1))};
            const SequenceView vb{bb.data(), static_cast<int>(bb.shape(0)),
                                  static_cast<int>(bb.shape(1))};
            py::gil_scoped_release release;
            return dtw_distance(va, vb, window);
        },
        py::arg("a"), py::arg("b"), py::arg("window") = 0,
        "(n, dim) and (m, dim) float64 sequences -> DTW distance (dtaidistance's definition).");
}
