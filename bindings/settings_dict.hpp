// Settings from Python dicts, shared by the binding files: a setting is taken out of a copy of
// the dict as it is read, so whatever is left is a name no setting has (an error that names it
// under its section, e.g. "keyposes.windw"). A stage's settings struct crosses as a dict of its
// members' names, and which members those are comes from the rows of cpp/src/settings.def
// (fill_from_dict, struct_dict): a member is listed once, there.
#pragma once

#include "monaca/error.hpp"
#include "monaca/settings.hpp"

#include "stub_types.hpp"

#include <pybind11/pybind11.h>

#include <string>
#include <type_traits>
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

/// A choice given by name (its enumerators' to_string), as take() does for the others.
template <class E>
bool take_choice(py::dict& d, const char* key, E& field, const std::vector<E>& values, const std::string& prefix) {
    std::string name = monaca::to_string(field);
    if (!take(d, key, name, prefix)) return false;
    std::string names;
    for (E e : values) {
        if (name == monaca::to_string(e)) {
            field = e;
            return true;
        }
        names += (names.empty() ? "" : ", ") + std::string(monaca::to_string(e));
    }
    throw monaca::SettingsError(prefix + key, "unknown value '" + name + "'; expected one of " + names);
}

#define MONACA_UNPAREN(...) __VA_ARGS__

/// Takes every member of `s` that a row of settings.def declares for Struct out of d (by the
/// member's name); the caller rejects what is left.
template <class Struct>
void fill_from_dict(py::dict& d, Struct& s, const std::string& prefix) {
#define MONACA_FLOAT(name, S, in_settings, in_struct, lo, hi, unit, section, help) \
    if constexpr (std::is_same_v<Struct, monaca::S>) take(d, #in_struct, s.in_struct, prefix);
#define MONACA_INT MONACA_FLOAT
#define MONACA_BOOL(name, S, in_settings, in_struct, section, help) \
    if constexpr (std::is_same_v<Struct, monaca::S>) take(d, #in_struct, s.in_struct, prefix);
#define MONACA_CHOICE(name, S, in_settings, in_struct, values, section, help)                      \
    if constexpr (std::is_same_v<Struct, monaca::S>) {                                              \
        using namespace monaca;                                                                      \
        take_choice(d, #in_struct, s.in_struct, std::vector{MONACA_UNPAREN values}, prefix);         \
    }
#include "../cpp/src/settings.def"
#undef MONACA_CHOICE
#undef MONACA_BOOL
#undef MONACA_INT
#undef MONACA_FLOAT
}

/// The members of `s` that rows of settings.def declare for Struct, by their names.
template <class Struct>
AnyDict struct_dict(const Struct& s) {
    AnyDict d;
#define MONACA_FLOAT(name, S, in_settings, in_struct, lo, hi, unit, section, help) \
    if constexpr (std::is_same_v<Struct, monaca::S>) d[#in_struct] = s.in_struct;
#define MONACA_INT MONACA_FLOAT
#define MONACA_BOOL(name, S, in_settings, in_struct, section, help) \
    if constexpr (std::is_same_v<Struct, monaca::S>) d[#in_struct] = s.in_struct;
#define MONACA_CHOICE(name, S, in_settings, in_struct, values, section, help) \
    if constexpr (std::is_same_v<Struct, monaca::S>) d[#in_struct] = std::string(monaca::to_string(s.in_struct));
#include "../cpp/src/settings.def"
#undef MONACA_CHOICE
#undef MONACA_BOOL
#undef MONACA_INT
#undef MONACA_FLOAT
    return d;
}

/// A stage's settings from a dict: the members settings.def declares for Struct, and an
/// error naming prefix + key for any other key.
template <class Struct>
Struct struct_from_dict(const py::dict& in, const std::string& prefix, const std::string& what = "") {
    py::dict d = copy_of(in);
    Struct s{};
    fill_from_dict(d, s, prefix);
    reject_rest(d, prefix, what);
    return s;
}

}  // namespace monaca_py
