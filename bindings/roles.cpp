#include "bindings.hpp"

#include "monaca/roles.hpp"

namespace py = pybind11;
using namespace monaca;

void bind_roles(py::module_& m) {
    py::class_<RoleMap>(m, "RoleMap", "Joint index per role, and the torso chain (hips ... head).")
        .def("__getitem__", [](const RoleMap& r, const std::string& name) { return r[role_from_string(name)]; })
        .def("as_dict", [](const RoleMap& r) {
            py::typing::Dict<py::str, py::int_> d;
            for (int i = 0; i < kNumRoles; ++i) d[to_string(static_cast<Role>(i))] = r.joints[static_cast<std::size_t>(i)];
            return d;
        })
        .def_readonly("torso_chain", &RoleMap::torso_chain);
    m.def("detect_roles", &detect_roles, py::arg("skeleton"), py::arg("overrides") = std::map<std::string, std::string>{});
    m.def("role_names", [] {
        std::vector<std::string> v;
        for (int i = 0; i < kNumRoles; ++i) v.emplace_back(to_string(static_cast<Role>(i)));
        return v;
    });
    m.def("name_tokens", &name_tokens, py::arg("name"));
}
