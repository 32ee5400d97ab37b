// monaca._core: the private pybind11 module. Thin by design (STYLE.md habit 1): each area
// has its own bind_*.cpp file that converts numpy arrays to core types and back; no
// algorithm lives here. Add one declaration and one call per area below.
#include "bindings.hpp"

namespace py = pybind11;

void bind_errors(py::module_& m);
void bind_stage_settings(py::module_& m);
void bind_skeleton(py::module_& m);
void bind_motion(py::module_& m);
void bind_bvh(py::module_& m);
void bind_roles(py::module_& m);
void bind_curves(py::module_& m);
void bind_partition(py::module_& m);
void bind_analysis(py::module_& m);
void bind_defects(py::module_& m);
void bind_view(py::module_& m);
void bind_schedule(py::module_& m);
void bind_pipeline(py::module_& m);
void bind_pose_edit(py::module_& m);
void bind_baselines(py::module_& m);
void bind_gltf(py::module_& m);
void bind_conversion(py::module_& m);

PYBIND11_MODULE(_core, m) {
    m.doc() = "MoNACA C++ core (private; use the monaca package)";
    bind_errors(m);
    bind_stage_settings(m);  // first: the functions below take these classes
    bind_skeleton(m);
    bind_motion(m);
    bind_bvh(m);
    bind_roles(m);
    bind_curves(m);
    bind_partition(m);
    bind_analysis(m);
    bind_defects(m);
    bind_view(m);
    bind_schedule(m);
    bind_pipeline(m);
    bind_conversion(m);  // after bind_pipeline: it returns the Analysis class
    bind_pose_edit(m);
    bind_baselines(m);
    bind_gltf(m);
}
