// __repr__ of the read-only result classes, from their own properties: "Name(a=1, b=(2, 3))",
// as the dicts they replace printed (issue 19).
#pragma once

#include <pybind11/pybind11.h>

#include <initializer_list>
#include <string>
#include <vector>

namespace monaca_py {

namespace py = pybind11;

/// A __repr__ for a class whose `fields` are attributes: each shown as its Python repr.
inline auto fields_repr(std::initializer_list<const char*> fields) {
    return [names = std::vector<std::string>(fields.begin(), fields.end())](py::handle self) {
        std::string out = py::str(py::type::of(self).attr("__name__")).cast<std::string>() + "(";
        for (std::size_t i = 0; i < names.size(); ++i) {
            if (i > 0) out += ", ";
            out += names[i] + "=" + py::repr(self.attr(names[i].c_str())).cast<std::string>();
        }
        return out + ")";
    };
}

}  // namespace monaca_py
