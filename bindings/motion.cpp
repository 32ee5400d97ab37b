// Skeleton, Motion, forward kinematics, resampling, height.
#include "bindings.hpp"

#include "monaca/motion.hpp"

namespace py = pybind11;
using namespace monaca;
using monaca_py::CArray;

namespace {

RotationOrder order_from_string(const std::string& s) {
    static const char* names[] = {"XYZ", "XZY", "YXZ", "YZX", "ZXY", "ZYX"};
    for (int i = 0; i < 6; ++i)
        if (s == names[i]) return static_cast<RotationOrder>(i);
    throw SettingsError("rotation_orders", "unknown rotation order '" + s + "'; expected one of XYZ, XZY, YXZ, YZX, ZXY, ZYX");
}

Channel channel_from_string(const std::string& s) {
    static const char* names[] = {"Xposition", "Yposition", "Zposition", "Xrotation", "Yrotation", "Zrotation"};
    for (int i = 0; i < 6; ++i)
        if (s == names[i]) return static_cast<Channel>(i);
    throw SettingsError("channels", "unknown channel '" + s + "'");
}

monaca_py::Array<double, 0, 3> vec3_list(const std::vector<Vec3>& v) {
    py::array_t<double> out({static_cast<py::ssize_t>(v.size()), py::ssize_t(3)});
    auto w = out.mutable_unchecked<2>();
    for (std::size_t i = 0; i < v.size(); ++i)
        for (int a = 0; a < 3; ++a) w(static_cast<py::ssize_t>(i), a) = v[i][a];
    return out;
}

}  // namespace

void bind_skeleton(py::module_& m) {
    py::class_<Skeleton>(m, "Skeleton", "Joint names, hierarchy (parent < child), rest offsets, channels.")
        .def_property_readonly("num_joints", &Skeleton::num_joints)
        .def_property_readonly("joint_names", &Skeleton::names)
        .def_property_readonly("parents", &Skeleton::parents)
        .def_property_readonly("offsets", [](const Skeleton& s) {
            std::vector<Vec3> v;
            for (const Joint& j : s.joints()) v.push_back(j.offset);
            return vec3_list(v);
        })
        .def_property_readonly("rotation_orders", [](const Skeleton& s) {
            std::vector<std::string> v;
            for (const Joint& j : s.joints()) v.emplace_back(to_string(j.rotation_order));
            return v;
        })
        .def_property_readonly("channels", [](const Skeleton& s) {
            std::vector<std::vector<std::string>> v;
            for (const Joint& j : s.joints()) {
                std::vector<std::string> c;
                for (Channel ch : j.channels) c.emplace_back(to_string(ch));
                v.push_back(c);
            }
            return v;
        })
        .def("find", &Skeleton::find, py::arg("name"), "Index of the joint with this name, or -1.")
        .def("depth", &Skeleton::depth, py::arg("joint"));
}

void bind_motion(py::module_& m) {
    py::class_<Motion>(m, "Motion")
        .def_static(
            "from_arrays",
            [](const std::vector<std::string>& names, const std::vector<int>& parents, const CArray& offsets,
               double fps, const monaca_py::RotationsArg& rotations, const std::vector<int>& translated_joints,
               const monaca_py::PositionsArg& translations, const std::vector<std::string>& rotation_orders,
               const std::string& convention) {
                const std::size_t J = names.size();
                if (parents.size() != J) throw SettingsError("parents", "needs one entry per joint name");
                if (offsets.ndim() != 2 || offsets.shape(0) != static_cast<py::ssize_t>(J) || offsets.shape(1) != 3)
                    throw SettingsError("offsets", "expected shape (joints, 3)");
                if (!rotation_orders.empty() && rotation_orders.size() != J)
                    throw SettingsError("rotation_orders", "needs one entry per joint (or none)");
                std::vector<Joint> joints(J);
                auto off = offsets.unchecked<2>();
                for (std::size_t j = 0; j < J; ++j) {
                    Joint& jt = joints[j];
                    jt.name = names[j];
                    jt.parent = parents[j];
                    jt.offset = Vec3(off(static_cast<py::ssize_t>(j), 0), off(static_cast<py::ssize_t>(j), 1), off(static_cast<py::ssize_t>(j), 2));
                    jt.rotation_order = rotation_orders.empty() ? RotationOrder::ZXY : order_from_string(rotation_orders[j]);
                    const bool translated = std::find(translated_joints.begin(), translated_joints.end(), static_cast<int>(j)) != translated_joints.end();
                    if (translated) jt.channels = {Channel::Xposition, Channel::Yposition, Channel::Zposition};
                    int ax[3];
                    axes_of(jt.rotation_order, ax);
                    for (int a : ax) jt.channels.push_back(static_cast<Channel>(3 + a));
                }
                Skeleton sk(std::move(joints));
                Rotations rot = monaca_py::frames_joints_from_numpy<Rotations>(rotations, 4, "rotations");
                Positions tr = monaca_py::frames_joints_from_numpy<Positions>(translations, 3, "translations");
                if (convention != "replace" && convention != "add")
                    throw SettingsError("convention", "expected 'replace' or 'add', got '" + convention + "'");
                return Motion(std::move(sk), fps, std::move(rot), translated_joints, std::move(tr),
                              convention == "add" ? RootConvention::Add : RootConvention::Replace);
            },
            py::arg("joint_names"), py::arg("parents"), py::arg("offsets"), py::arg("fps"), py::arg("rotations"),
            py::arg("translated_joints"), py::arg("translations"), py::arg("rotation_orders") = std::vector<std::string>{},
            py::arg("convention") = "replace")
        .def_property_readonly("skeleton", [](const Motion& mo) { return mo.skeleton(); })
        .def_property_readonly("joint_names", [](const Motion& mo) { return mo.skeleton().names(); })
        .def_property_readonly("parents", [](const Motion& mo) { return mo.skeleton().parents(); })
        .def_property_readonly("fps", &Motion::fps)
        .def_property_readonly("num_frames", &Motion::num_frames)
        .def_property_readonly("num_joints", &Motion::num_joints)
        .def_property_readonly("duration", &Motion::duration)
        .def_property_readonly("convention", [](const Motion& mo) { return std::string(to_string(mo.convention())); })
        .def_property_readonly("translated_joints", &Motion::translated_joints)
        .def_property_readonly("rotations", [](py::object self) -> monaca_py::Array<double, 0, 0, 4> {
            Motion& mo = self.cast<Motion&>();
            return monaca_py::view_frames_joints(mo.rotations(), 4, self);
        })
        .def_property_readonly("translations", [](py::object self) -> monaca_py::Array<double, 0, 0, 3> {
            Motion& mo = self.cast<Motion&>();
            return monaca_py::view_frames_joints(mo.translations(), 3, self);
        })
        .def("world_positions", [](const Motion& mo) -> monaca_py::Array<double, 0, 0, 3> {
            Positions p;
            {
                py::gil_scoped_release release;
                p = world_positions(mo);
            }
            return monaca_py::to_numpy(std::move(p), 3);
        })
        .def("world_rotations", [](const Motion& mo) -> monaca_py::Array<double, 0, 0, 4> {
            Rotations r;
            {
                py::gil_scoped_release release;
                r = world_rotations(mo);
            }
            return monaca_py::to_numpy(std::move(r), 4);
        })
        .def("resample", [](const Motion& mo, double fps) {
            py::gil_scoped_release release;
            return resample(mo, fps);
        }, py::arg("fps"))
        .def("select_frames", &Motion::select_frames, py::arg("frames"), py::arg("fps"));

    m.def("character_height", [](const monaca_py::PositionsArg& positions) {
        const auto p = monaca_py::frames_joints_arg<Positions>(positions, 3, "positions");  // in place when it can
        return character_height(p.get());
    }, py::arg("positions"));
}
