// The glTF writer and reader. The schedule crosses as its JSON text, as everywhere (bindings/schedule.cpp):
// the core parses and validates it once.
#include "bindings.hpp"

#include "monaca/gltf.hpp"
#include "monaca/schedule.hpp"

namespace py = pybind11;
using namespace monaca;

namespace {
GltfOptions options_from(bool binary, bool mesh, double scale) {
    GltfOptions o;
    o.binary = binary;
    o.mesh = mesh;
    o.scale = scale;
    return o;
}
}  // namespace

void bind_gltf(py::module_& m) {
    m.def("format_gltf", [](const Motion& drawings, const std::string& schedule_text, bool binary, bool mesh,
                            double scale) {
        std::string bytes;
        {
            py::gil_scoped_release release;
            bytes = format_gltf(parse_schedule(schedule_text, "<schedule>"), drawings, options_from(binary, mesh, scale));
        }
        return py::bytes(bytes);
    }, py::arg("drawings"), py::arg("schedule_text"), py::arg("binary") = true, py::arg("mesh") = true,
       py::arg("scale") = 1.0);
    m.def("write_gltf", [](const Motion& drawings, const std::string& schedule_text, const std::string& path, bool mesh,
                           double scale) {
        py::gil_scoped_release release;
        write_gltf(parse_schedule(schedule_text, "<schedule>"), drawings, path, options_from(true, mesh, scale));
    }, py::arg("drawings"), py::arg("schedule_text"), py::arg("path"), py::arg("mesh") = true, py::arg("scale") = 1.0);
    m.def("read_gltf", [](const std::string& path, double fps, int skin, int animation) {
        GltfReadOptions o;
        o.fps = fps;
        o.skin = skin;
        o.animation = animation;
        py::gil_scoped_release release;
        return read_gltf(path, o);
    }, py::arg("path"), py::arg("fps") = 0.0, py::arg("skin") = 0, py::arg("animation") = 0);
    m.def("schedule_id", [](const std::string& schedule_text) {
        return schedule_id(parse_schedule(schedule_text, "<schedule>"));
    }, py::arg("schedule_text"));
}
