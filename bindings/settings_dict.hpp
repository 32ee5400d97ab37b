// Values from Python dicts, shared by the binding files (a camera, a per-interval override):
// a key is taken out of a copy of the dict as it is read, so whatever is left is a name no
// field has (an error that names it under its section, e.g. "camera.fov"). The stages'
// settings cross as classes instead (stage_settings.cpp).
#pragma once

#include "monaca/error.hpp"
#include "stub_types.hpp"

#include <pybind11/pybind11.h>

#include <string>
#include <vector>

namespace monaca_py {

namespace py = pybind11;

/// A real copy (py::dict(d) would share the object): `take` consumes keys.
inline py::dict copy_of(const py::dict& d) { return py::reinterpret_steal<py::dict>(PyDict_Copy(d.ptr())); }

/// Moves d[key] into `field` when present (true), removing it from d; a value of the wrong
/// type is a SettingsError naming prefix + key.
template <class T>
bool take(py::dict& d, const char* key, T& field, const std::string& prefix) {
    if (!d.contains(key)) return false;
    try {
        field = d[key].template cast<T>();
    } catch (const py::cast_error&) {
        throw monaca::SettingsError(prefix + key, "has the wrong type");
    }
    PyDict_DelItemString(d.ptr(), key);
    return true;
}

/// A SettingsError for the first key left in d: "is not a setting of <what>" (default: the
/// section, `prefix` without its dot).
inline void reject_rest(const py::dict& d, const std::string& prefix, const std::string& what = "") {
    for (auto item : d)
        throw monaca::SettingsError(prefix + py::str(item.first).cast<std::string>(),
                                    "is not a setting of " + (what.empty() ? prefix.substr(0, prefix.size() - 1) : what));
}

}  // namespace monaca_py
