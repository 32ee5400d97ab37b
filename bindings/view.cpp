// Optimal viewpoint, cameras, projection and cuts (spec §3.2, §3.3). Arrays and dicts in,
// arrays and dicts out; the algorithms are in cpp/src/view.cpp and cpp/src/cuts.cpp.
// Settings cross as the classes of stage_settings.cpp, cameras as plain dicts of the C++
// field names (monaca/view.py's Camera takes its defaults from the C++ struct).
#include "bindings.hpp"
#include "settings_dict.hpp"

#include "monaca/cuts.hpp"
#include "monaca/view.hpp"

#include <cstring>
#include <string>
#include <vector>

namespace py = pybind11;
using namespace monaca;
using monaca_py::CArray;

namespace {

using monaca_py::copy_of;
using monaca_py::reject_rest;
using monaca_py::take;

// --- arrays -----------------------------------------------------------------------------

std::vector<double> doubles_1d(const py::handle& obj, const char* what) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError(what, "expected an array of float64");
    if (arr.ndim() != 1)
        throw SettingsError(what, "expected a 1-D array, got ndim " + std::to_string(arr.ndim()));
    return std::vector<double>(arr.data(), arr.data() + arr.size());
}

Vec3 vec3_from(const py::handle& obj, const char* what) {
    CArray arr = CArray::ensure(obj);
    if (!arr || arr.size() != 3) throw SettingsError(what, "expected 3 numbers (x, y, z)");
    return {arr.data()[0], arr.data()[1], arr.data()[2]};
}

monaca_py::Array<double, 3> vec3_to(const Vec3& v) {
    py::array_t<double> out(3);
    double* w = out.mutable_data();
    w[0] = v.x, w[1] = v.y, w[2] = v.z;
    return out;
}

// (N, 3) <-> std::vector<Vec3>: glm::dvec3 is 3 plain doubles, the same as a C-order row.
std::vector<Vec3> vec3s_from(const py::handle& obj, const char* what) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError(what, "expected an array of float64");
    if (arr.ndim() != 2 || arr.shape(1) != 3)
        throw SettingsError(what, "expected shape (frames, 3)");
    std::vector<Vec3> out(static_cast<std::size_t>(arr.shape(0)));
    std::memcpy(reinterpret_cast<double*>(out.data()), arr.data(),
                sizeof(double) * static_cast<std::size_t>(arr.size()));
    return out;
}

monaca_py::Array<double, 0, 3> vec3s_to(const std::vector<Vec3>& v) {
    py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
    std::memcpy(out.mutable_data(), reinterpret_cast<const double*>(v.data()),
                sizeof(double) * 3 * v.size());
    return out;
}

monaca_py::Array<double, 0> to_array(const std::vector<double>& v) {
    py::array_t<double> out(static_cast<py::ssize_t>(v.size()));
    std::copy(v.begin(), v.end(), out.mutable_data());
    return out;
}

// In place when the array is one this module handed out (bindings.hpp), else a copy.
monaca_py::FramesJointsArg<Positions> positions_from(const py::handle& obj) {
    return monaca_py::frames_joints_arg<Positions>(obj, 3, "positions");
}

// --- settings and cameras <-> dict ------------------------------------------------------
void take_vec3(py::dict& d, const char* key, Vec3& field, const std::string& prefix) {
    if (!d.contains(key)) return;
    field = vec3_from(d[key], (prefix + key).c_str());
    PyDict_DelItemString(d.ptr(), key);
}

Camera camera_from(const py::dict& in) {
    py::dict d = copy_of(in);
    Camera c;
    const std::string p = "camera.";
    take_vec3(d, "position", c.position, p);
    take_vec3(d, "target", c.target, p);
    take_vec3(d, "up", c.up, p);
    take(d, "fov_deg", c.fov_deg, p);
    take(d, "orthographic", c.orthographic, p);
    take(d, "ortho_scale", c.ortho_scale, p);
    reject_rest(d, p);
    return c;
}

monaca_py::AnyDict camera_dict(const Camera& c) {
    monaca_py::AnyDict d;
    d["position"] = vec3_to(c.position);
    d["target"] = vec3_to(c.target);
    d["up"] = vec3_to(c.up);
    d["fov_deg"] = c.fov_deg;
    d["orthographic"] = c.orthographic;
    d["ortho_scale"] = c.ortho_scale;
    return d;
}

monaca_py::AnyDict line_dict(const ImaginaryLine& l) {
    monaca_py::AnyDict d;
    d["direction"] = vec3_to(l.direction);
    d["camera_side"] = vec3_to(l.camera_side);
    return d;
}

FrameRange range_of(const ViewAnalysis& a, int first, const py::object& last) {
    return {first, last.is_none() ? a.num_frames() - 1 : last.cast<int>()};
}

}  // namespace

// Outside the anonymous namespace: the Conversion's cut plan (conversion.cpp) crosses as
// the same dict as plan_cuts, so monaca.view reads both alike.
namespace monaca_py {
AnyDict plan_dict(const CutPlan& plan) {
    py::list cuts;
    for (const PlannedCut& c : plan.cuts) {
        AnyDict d;
        d["frames"] = py::make_tuple(c.frames.first, c.frames.last);
        d["intervals"] = py::make_tuple(c.intervals.first, c.intervals.last);
        d["view"] = vec3_to(c.view);
        d["camera"] = camera_dict(c.camera);
        d["duration"] = c.duration;
        cuts.append(d);
    }
    AnyDict out;
    out["cuts"] = cuts;
    out["line"] = line_dict(plan.line);
    return out;
}

}  // namespace monaca_py

void bind_view(py::module_& m) {
    m.def("camera_defaults", [] { return camera_dict(Camera{}); });
    m.def(
        "validate_camera", [](const monaca_py::AnyDict& d) { camera_from(d).validate(); }, py::arg("camera"));

    py::class_<ViewAnalysis>(m, "ViewAnalysis",
                             "Per-frame pose triangles, face directions and candidate views "
                             "(spec §3.2); arrays are copies.")
        .def_property_readonly("num_frames", &ViewAnalysis::num_frames)
        .def_property_readonly("triangle_joints",
                               [](const ViewAnalysis& a) -> monaca_py::Array<int, 0, 3> {
                                   py::array_t<int> out({static_cast<py::ssize_t>(a.triangles.size()),
                                                         py::ssize_t(3)});
                                   int* w = out.mutable_data();
                                   for (const PoseTriangle& t : a.triangles)
                                       for (int v : t.joints) *w++ = v;
                                   return out;
                               })
        .def_property_readonly("areas",
                               [](const ViewAnalysis& a) {
                                   std::vector<double> v;
                                   v.reserve(a.triangles.size());
                                   for (const PoseTriangle& t : a.triangles) v.push_back(t.area);
                                   return to_array(v);
                               })
        .def_property_readonly("normals",
                               [](const ViewAnalysis& a) {
                                   std::vector<Vec3> v;
                                   v.reserve(a.triangles.size());
                                   for (const PoseTriangle& t : a.triangles) v.push_back(t.normal);
                                   return vec3s_to(v);
                               })
        .def_property_readonly("face", [](const ViewAnalysis& a) { return vec3s_to(a.face); })
        .def_property_readonly("candidates",
                               [](const ViewAnalysis& a) { return vec3s_to(a.candidates); });

    m.def(
        "face_directions",
        [](const monaca_py::PositionsArg& positions, const RoleMap& roles) {
            const auto arg = positions_from(positions);
            const Positions& p = arg.get();
            std::vector<Vec3> f;
            {
                py::gil_scoped_release release;
                f = face_directions(p, roles);
            }
            return vec3s_to(f);
        },
        py::arg("positions"), py::arg("roles"));

    m.def(
        "face_directions_from_bone",
        [](const monaca_py::RotationsArg& world_rotations, int joint, const monaca_py::Vec3Arg& axis) {
            // (F, J, 4) scalar-last quaternions = GLM's dquat storage (x, y, z, w).
            const auto arg = monaca_py::frames_joints_arg<Rotations>(world_rotations, 4, "world_rotations");
            const Rotations& r = arg.get();
            const Vec3 a = vec3_from(axis, "face_axis");
            std::vector<Vec3> f;
            {
                py::gil_scoped_release release;
                f = face_directions_from_bone(r, joint, a);
            }
            return vec3s_to(f);
        },
        py::arg("world_rotations"), py::arg("joint"), py::arg("axis"));

    m.def(
        "analyse_views",
        [](const monaca_py::PositionsArg& positions, const RoleMap& roles, const monaca_py::OptionalFrames3Arg& face) {
            const auto arg = positions_from(positions);
            const Positions& p = arg.get();
            const std::vector<Vec3> f =
                face.is_none() ? std::vector<Vec3>{} : vec3s_from(face, "face_directions");
            py::gil_scoped_release release;
            return analyse_views(p, roles, f);
        },
        py::arg("positions"), py::arg("roles"), py::arg("face_directions") = py::none());

    m.def(
        "optimal_view",
        [](const ViewAnalysis& a, const monaca_py::FramesArg& speed, int first,
           const monaca_py::OptionalInt& last) {
            const std::vector<double> s = doubles_1d(speed, "speed");
            const FrameRange r = range_of(a, first, last);
            Vec3 v;
            {
                py::gil_scoped_release release;
                v = optimal_view(a, s, r);
            }
            return vec3_to(v);
        },
        py::arg("analysis"), py::arg("speed"), py::arg("first") = 0, py::arg("last") = py::none());

    m.def(
        "view_score",
        [](const ViewAnalysis& a, const monaca_py::FramesArg& speed, const monaca_py::Vec3Arg& view, int first,
           const monaca_py::OptionalInt& last) {
            return view_score(a, doubles_1d(speed, "speed"), range_of(a, first, last),
                              vec3_from(view, "view"));
        },
        py::arg("analysis"), py::arg("speed"), py::arg("view"), py::arg("first") = 0,
        py::arg("last") = py::none());

    m.def(
        "fit_camera",
        [](const monaca_py::PositionsArg& positions, const RoleMap& roles, const monaca_py::Vec3Arg& view,
           double height, int first, const monaca_py::OptionalInt& last, const ViewSettings& s) {
            const auto arg = positions_from(positions);
            const Positions& p = arg.get();
            const Vec3 v = vec3_from(view, "view");
            const FrameRange r{first, last.is_none() ? p.num_frames - 1 : last.cast<int>()};
            Camera c;
            {
                py::gil_scoped_release release;
                c = fit_camera(p, roles, r, v, height, s);
            }
            return camera_dict(c);
        },
        py::arg("positions"), py::arg("roles"), py::arg("view"), py::arg("height"),
        py::arg("first") = 0, py::arg("last") = py::none(), py::arg("settings") = ViewSettings{});

    m.def(
        "project",
        [](const monaca_py::PositionsArg& positions, const monaca_py::AnyDict& camera,
           double height) -> monaca_py::Array<double, 0, 0, 2> {
            const auto arg = positions_from(positions);
            const Positions& p = arg.get();
            const Camera c = camera_from(camera);
            Positions2D q;
            {
                py::gil_scoped_release release;
                q = project(p, c, height);
            }
            return monaca_py::to_numpy(std::move(q), 2);
        },
        py::arg("positions"), py::arg("camera"), py::arg("height"),
        "(F, J, 3) world positions -> (F, J, 2) in units of H.");

    m.def(
        "imaginary_line",
        [](const ViewAnalysis& a, const monaca_py::FramesArg& speed) {
            return line_dict(imaginary_line(a, doubles_1d(speed, "speed")));
        },
        py::arg("analysis"), py::arg("speed"));

    m.def(
        "plan_cuts",
        [](const monaca_py::PositionsArg& positions, const RoleMap& roles, const monaca_py::FramesArg& speed,
           const std::vector<int>& keyposes, double fps, double height, const CutSettings& cs,
           const ViewSettings& vs, const monaca_py::OptionalFrames3Arg& face) {
            const auto arg = positions_from(positions);
            const Positions& p = arg.get();
            const std::vector<double> s = doubles_1d(speed, "speed");
            const std::vector<Vec3> f =
                face.is_none() ? std::vector<Vec3>{} : vec3s_from(face, "face_directions");
            CutPlan plan;
            {
                py::gil_scoped_release release;
                plan = plan_cuts(p, roles, s, keyposes, fps, height, cs, vs, f);
            }
            return monaca_py::plan_dict(plan);
        },
        py::arg("positions"), py::arg("roles"), py::arg("speed"), py::arg("keyposes"),
        py::arg("fps"), py::arg("height"), py::arg("cuts") = CutSettings{},
        py::arg("view") = ViewSettings{}, py::arg("face_directions") = py::none());

    m.def(
        "single_camera_plan",
        [](const monaca_py::AnyDict& camera, int num_frames, const std::vector<int>& keyposes, double fps) {
            return monaca_py::plan_dict(single_camera_plan(camera_from(camera), num_frames, keyposes, fps));
        },
        py::arg("camera"), py::arg("num_frames"), py::arg("keyposes"), py::arg("fps"));
}
