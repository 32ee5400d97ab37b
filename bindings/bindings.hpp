// Shared helpers of the binding files: numpy <-> FrameJointArray conversions, written once.
#pragma once

#include "monaca/error.hpp"
#include "monaca/types.hpp"

#include "stub_types.hpp"

#include "huge_pages.hpp"  // private to the core (cpp/src): CMakeLists.txt gives _core its path

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstring>
#include <stdexcept>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace monaca {
struct CutPlan;
}

namespace monaca_py {

namespace py = pybind11;
using CArray = py::array_t<double, py::array::c_style | py::array::forcecast>;

/// An (F, J, K) float64 array viewing a FrameJointArray's storage. glm::dvecK and dquat are
/// K plain doubles (no padding: GLM_FORCE_* alignment options are not used), so the storage
/// is exactly F·J·K doubles. The array keeps `owner` (a py::object holding the C++ value)
/// alive, so no copy is made. Note the quaternion layout: GLM stores (x, y, z, w).
template <class Arr>
py::array view_frames_joints(Arr& a, int k, py::handle owner) {
    using T = typename decltype(a.data)::value_type;
    // GLM_FORCE_CTOR_INIT makes the copy constructors user-provided, so the types are not
    // "trivially copyable" in the standard's sense, but their storage is still plain doubles.
    static_assert(std::is_standard_layout_v<T> && sizeof(T) % sizeof(double) == 0);
    if (static_cast<std::size_t>(k) * sizeof(double) != sizeof(T))
        throw std::logic_error("view_frames_joints: element size mismatch");
    auto* ptr = reinterpret_cast<double*>(a.data.data());
    const py::ssize_t F = a.num_frames, J = a.num_joints;
    const py::ssize_t K = k, d = static_cast<py::ssize_t>(sizeof(double));
    return py::array_t<double>(std::vector<py::ssize_t>{F, J, K},
                               std::vector<py::ssize_t>{J * K * d, K * d, d}, ptr, owner);
}

/// The name of the capsule owning a FrameJointArray of K-doubles elements handed to numpy,
/// so that the array is recognized when it comes back (frames_joints_arg).
inline const char* frames_joints_capsule_name(int k) {
    switch (k) {
        case 1: return "monaca.FrameJointArray.1";
        case 2: return "monaca.FrameJointArray.2";
        case 3: return "monaca.FrameJointArray.3";
        case 4: return "monaca.FrameJointArray.4";
        default: return nullptr;
    }
}

/// Moves a FrameJointArray onto the heap and returns an (F, J, K) float64 array over its
/// storage, owned by a capsule: results cross into Python without an element copy.
template <class Arr>
py::array to_numpy(Arr&& a, int k) {
    using A = std::decay_t<Arr>;
    auto* heap = new A(std::forward<Arr>(a));
    py::capsule owner(heap, frames_joints_capsule_name(k), [](void* p) { delete static_cast<A*>(p); });
    return view_frames_joints(*heap, k, owner);
}

namespace detail {
inline void release_capsule_context(PyObject* capsule) {
    Py_XDECREF(static_cast<PyObject*>(PyCapsule_GetContext(capsule)));
}
}  // namespace detail

/// A read-only (F, J, K) float64 view of a FrameJointArray that lives inside `owner` (the
/// Python object holding the C++ value that contains it, e.g. a conversion's Analysis): no
/// copy. The array's base is a capsule named as to_numpy's, pointing at `a` and holding a
/// reference to `owner`, so the storage lives as long as the array and frames_joints_arg
/// takes it back without a copy. Read-only because every access views the same storage.
template <class Arr>
py::array member_view(const Arr& a, int k, py::handle owner) {
    PyObject* raw = PyCapsule_New(const_cast<Arr*>(&a), frames_joints_capsule_name(k), &detail::release_capsule_context);
    if (raw == nullptr) throw py::error_already_set();
    auto capsule = py::reinterpret_steal<py::capsule>(raw);
    if (PyCapsule_SetContext(raw, owner.inc_ref().ptr()) != 0) {
        owner.dec_ref();
        throw py::error_already_set();
    }
    py::array out = view_frames_joints(const_cast<Arr&>(a), k, capsule);
    out.attr("setflags")(py::arg("write") = false);
    return out;
}

/// A read-only (n,) view of a vector that lives inside `owner` (as member_view).
template <class T>
Array<T, 0> vector_view(const std::vector<T>& v, py::handle owner) {
    py::array_t<T> out(std::vector<py::ssize_t>{static_cast<py::ssize_t>(v.size())},
                       std::vector<py::ssize_t>{static_cast<py::ssize_t>(sizeof(T))}, v.data(), owner);
    out.attr("setflags")(py::arg("write") = false);
    return py::reinterpret_steal<Array<T, 0>>(out.release());
}

/// Copies an (F, J, K) array into a FrameJointArray of K-vectors, checking the shape and
/// naming `what` in the error.
template <class Arr>
Arr frames_joints_from_numpy(const py::handle& obj, int k, const char* what) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw monaca::SettingsError(what, "expected an array of float64");
    if (arr.ndim() != 3 || arr.shape(2) != k)
        throw monaca::SettingsError(
            what, "expected shape (frames, joints, " + std::to_string(k) + "), got ndim " +
                      std::to_string(arr.ndim()));
    // Copy-constructed from the buffer in one pass, on huge pages (cpp/src/huge_pages.hpp):
    // sizing the vector first would zero-fill it and then overwrite it, two passes over (at
    // 100,000 frames) 53 MB of fresh memory.
    using T = typename decltype(std::declval<Arr&>().data)::value_type;
    static_assert(std::is_standard_layout_v<T> && sizeof(T) % sizeof(double) == 0);
    Arr out;
    out.num_frames = static_cast<int>(arr.shape(0));
    out.num_joints = static_cast<int>(arr.shape(1));
    if (static_cast<std::size_t>(k) * sizeof(double) != sizeof(T))
        throw std::logic_error("frames_joints_from_numpy: element size mismatch");
    const T* first = reinterpret_cast<const T*>(arr.data());
    const auto n = static_cast<std::size_t>(arr.shape(0) * arr.shape(1));
    monaca::detail::reserve_huge(out.data, n);
    out.data.assign(first, first + n);
    return out;
}

/// A FrameJointArray argument: the array's own storage when it is one this module handed out
/// (to_numpy: e.g. Motion.world_positions()) and still covers all of it, else a copy.
/// Why: a clip's positions go back and forth through every analysis stage; at 100,000 frames
/// a copy is 53 MB per call, above glibc's mmap threshold, so each call also page-faults
/// fresh memory in, a cost that grew faster than the clip (issue 3's benchmark).
template <class Arr>
class FramesJointsArg {
public:
    const Arr& get() const { return held_ != nullptr ? *held_ : copy_; }

private:
    template <class A>
    friend FramesJointsArg<A> frames_joints_arg(const py::handle& obj, int k, const char* what);
    const Arr* held_ = nullptr;
    py::object keep_;  // the array, alive while its storage is used
    Arr copy_;
};

/// See FramesJointsArg. The same checks and errors as frames_joints_from_numpy.
template <class Arr>
FramesJointsArg<Arr> frames_joints_arg(const py::handle& obj, int k, const char* what) {
    FramesJointsArg<Arr> out;
    using Exact = py::array_t<double, py::array::c_style>;
    const char* name = frames_joints_capsule_name(k);
    if (name != nullptr && Exact::check_(obj)) {
        const auto arr = py::reinterpret_borrow<py::array>(obj);
        // Views of a view share the owner: follow the bases to the object owning the memory.
        py::object base = arr.base();
        while (base && py::isinstance<py::array>(base)) base = py::reinterpret_borrow<py::array>(base).base();
        if (arr.ndim() == 3 && arr.shape(2) == k && base && PyCapsule_CheckExact(base.ptr())) {
            const char* base_name = PyCapsule_GetName(base.ptr());
            if (base_name != nullptr && std::strcmp(base_name, name) == 0) {
                const auto* held = static_cast<const Arr*>(PyCapsule_GetPointer(base.ptr(), base_name));
                if (held != nullptr && static_cast<const void*>(held->data.data()) == arr.data() &&
                    held->num_frames == arr.shape(0) && held->num_joints == arr.shape(1)) {
                    out.held_ = held;
                    out.keep_ = py::reinterpret_borrow<py::object>(obj);
                    return out;
                }
            }
        }
    }
    out.copy_ = frames_joints_from_numpy<Arr>(obj, k, what);
    return out;
}

/// A cut plan as plan_cuts returns it (view.cpp): cuts (frames, intervals, view, camera,
/// duration) and the imaginary line.
AnyDict plan_dict(const monaca::CutPlan& plan);

}  // namespace monaca_py
