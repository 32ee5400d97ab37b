// Types that only name what crosses the boundary, for the stubs (python/monaca/_core.pyi,
// written by scripts/make_stubs.sh from the signatures pybind11 generates): an argument read
// as an array, an array result with its shape, a dict of settings or results. Each is the
// py::object / py::array / py::dict it replaces, with the same checks and conversions, and a
// Python annotation as its name; nothing is converted on the way.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/typing.h>

namespace monaca_py {

namespace py = pybind11;

namespace stub_detail {

// A dimension: 0 for any length (int), k > 0 for exactly k (typing.Literal[k]).
template <int D>
constexpr auto dim_name() {
    if constexpr (D == 0)
        return py::detail::const_name("int");
    else
        return py::detail::const_name("typing.Literal[") + py::detail::const_name<static_cast<std::size_t>(D)>() +
               py::detail::const_name("]");
}

inline bool any_object(PyObject*) { return true; }

// The dtype's name in the stubs: numpy's own, but numpy.bool_ for bool, the name both numpy
// 1.x and 2.x stubs know (pybind11 writes numpy.bool, which numpy 1.x lacks).
template <class T>
struct dtype_name {
    static constexpr auto name = py::detail::npy_format_descriptor<T>::name;
};
template <>
struct dtype_name<bool> {
    static constexpr auto name = py::detail::const_name("numpy.bool_");
};

}  // namespace stub_detail

/// An array result of element T and shape D... (0: any length), e.g. Array<double, 0, 0, 3>
/// for (frames, joints, 3); in the stubs numpy.ndarray[tuple[int, int, Literal[3]],
/// numpy.dtype[numpy.float64]], the shape type numpy's own annotations use.
template <class T, int... D>
class Array : public py::array {
public:
    PYBIND11_OBJECT_DEFAULT(Array, py::array, py::detail::npy_api::get().PyArray_Check_)
};

/// An argument read as an array by the binding's own code (any array-like object: the
/// binding checks the shape and names the parameter in its error); `Shape` is a type whose
/// `name` is the shape in words, e.g. "(frames, joints, 3)". In the stubs
/// Annotated[numpy.typing.ArrayLike, numpy.float64, "<shape>"]; with `optional`, None too
/// (the parameters whose default is None).
template <class Shape, bool optional = false>
class ArrayLike : public py::object {
public:
    PYBIND11_OBJECT_DEFAULT(ArrayLike, py::object, stub_detail::any_object)
};

/// The shapes of the arguments, in words (the docs' and the errors' names).
#define MONACA_PY_SHAPE(Name, text)                                              \
    struct Name {                                                                \
        static constexpr auto name = py::detail::const_name("\"" text "\"");      \
    }
MONACA_PY_SHAPE(ShapeFramesJoints3, "(frames, joints, 3)");
MONACA_PY_SHAPE(ShapeFramesJoints4, "(frames, joints, 4)");
MONACA_PY_SHAPE(ShapeFramesJoints2, "(frames, joints, 2)");
MONACA_PY_SHAPE(ShapeFramesJoints2or3, "(frames, joints, 2 | 3)");
MONACA_PY_SHAPE(ShapeFramesJoints, "(frames, joints)");
MONACA_PY_SHAPE(ShapeFrames, "(frames,)");
MONACA_PY_SHAPE(ShapeFrames3, "(frames, 3)");
MONACA_PY_SHAPE(ShapeJoints, "(joints,)");
MONACA_PY_SHAPE(ShapeN, "(n,)");
MONACA_PY_SHAPE(ShapeND, "(n, dim)");
MONACA_PY_SHAPE(ShapePoints2, "(points, 2)");
MONACA_PY_SHAPE(ShapePoints3, "(points, 3)");
MONACA_PY_SHAPE(ShapeVec3, "(3,)");
MONACA_PY_SHAPE(ShapeFramesJointsDim, "(frames, joints, dim)");
#undef MONACA_PY_SHAPE

using PositionsArg = ArrayLike<ShapeFramesJoints3>;            // world positions
using RotationsArg = ArrayLike<ShapeFramesJoints4>;            // quaternions (x, y, z, w)
using Positions2DArg = ArrayLike<ShapeFramesJoints2>;          // projected positions
using Positions2Dor3DArg = ArrayLike<ShapeFramesJoints2or3>;
using PosesArg = ArrayLike<ShapeFramesJointsDim>;
using FramesArg = ArrayLike<ShapeFrames>;                      // a value per frame (speed …)
using OptionalFrames3Arg = ArrayLike<ShapeFrames3, true>;      // a direction per frame, or None
using JointsArg = ArrayLike<ShapeJoints>;                      // a value per joint
using OptionalJointsArg = ArrayLike<ShapeJoints, true>;
using ValuesArg = ArrayLike<ShapeN>;
using SequenceArg = ArrayLike<ShapeND>;
using Vec3Arg = ArrayLike<ShapeVec3>;

/// An int argument that may be None (e.g. `last`: None for the clip's last frame). Written
/// here rather than as py::typing::Optional, which pybind11 2.12 (the floor) lacks.
class OptionalInt : public py::object {
public:
    PYBIND11_OBJECT_DEFAULT(OptionalInt, py::object, stub_detail::any_object)
};

/// Settings and results that cross as dicts: dict[str, Any] in the stubs.
using AnyDict = py::typing::Dict<py::str, py::object>;
using DictList = py::typing::List<AnyDict>;
/// Frame ranges (first, last) as a list of pairs.
using SpanList = py::typing::List<py::typing::Tuple<py::int_, py::int_>>;

/// A list whose items are a bound class T or None: list[T | None] in the stubs (written here
/// rather than with py::typing::Optional, which pybind11 2.12 lacks).
template <class T>
class OptionalList : public py::list {
public:
    PYBIND11_OBJECT_DEFAULT(OptionalList, py::list, PyList_Check)
};

}  // namespace monaca_py

namespace pybind11 {
namespace detail {

template <class T, int... D>
struct handle_type_name<monaca_py::Array<T, D...>> {
    static constexpr auto name = const_name("numpy.ndarray[tuple[") +
                                 concat(monaca_py::stub_detail::dim_name<D>()...) + const_name("], numpy.dtype[") +
                                 monaca_py::stub_detail::dtype_name<T>::name + const_name("]]");
};

template <class T>
struct handle_type_name<monaca_py::OptionalList<T>> {
    static constexpr auto name = const_name("list[") + make_caster<T>::name + const_name(" | None]");
};

template <>
struct handle_type_name<monaca_py::OptionalInt> {
    static constexpr auto name = const_name("int | None");
};

template <class Shape, bool optional>
struct handle_type_name<monaca_py::ArrayLike<Shape, optional>> {
    static constexpr auto name = const_name("typing.Annotated[numpy.typing.ArrayLike") +
                                 const_name<optional>(" | None", "") + const_name(", numpy.float64, ") + Shape::name +
                                 const_name("]");
};

}  // namespace detail
}  // namespace pybind11
