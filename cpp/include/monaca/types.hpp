// Small value types shared by every stage of the pipeline.
#pragma once

#include <glm/glm.hpp>
#include <glm/gtc/quaternion.hpp>

#include <cstddef>
#include <vector>

namespace monaca {

using Vec2 = glm::dvec2;
using Vec3 = glm::dvec3;
using Quat = glm::dquat;  // glm stores (x, y, z, w) but constructs as Quat(w, x, y, z)
using Mat3 = glm::dmat3;  // column-major, as GLM is
using Mat4 = glm::dmat4;

/// A frames × joints table stored frame-major (row-major): `at(f, j) == data[f * J + j]`.
/// This is the layout numpy sees as an (F, J, k) C-contiguous array, so the bindings can
/// hand it over without copying element by element.
template <class T>
struct FrameJointArray {
    int num_frames = 0;
    int num_joints = 0;
    std::vector<T> data;

    FrameJointArray() = default;
    FrameJointArray(int frames, int joints, const T& fill = T{})
        : num_frames(frames), num_joints(joints),
          data(static_cast<std::size_t>(frames) * static_cast<std::size_t>(joints), fill) {}

    T& at(int f, int j) { return data[static_cast<std::size_t>(f) * num_joints + j]; }
    const T& at(int f, int j) const { return data[static_cast<std::size_t>(f) * num_joints + j]; }
    T* frame(int f) { return data.data() + static_cast<std::size_t>(f) * num_joints; }
    const T* frame(int f) const { return data.data() + static_cast<std::size_t>(f) * num_joints; }
    bool empty() const { return data.empty(); }
};

/// The largest `threads` any stage accepts (convert, FK, the pose triangles, the pose edits).
constexpr int kMaxThreads = 256;

/// World (or local) joint positions, F × J.
using Positions = FrameJointArray<Vec3>;
/// Joint positions projected by a camera, F × J (units relative to the character height).
using Positions2D = FrameJointArray<Vec2>;
/// Rotations per frame and joint, F × J.
using Rotations = FrameJointArray<Quat>;

/// An inclusive range of frames [first, last].
struct FrameRange {
    int first = 0;
    int last = 0;
    int length() const { return last - first + 1; }
    bool contains(int f) const { return f >= first && f <= last; }
    bool operator==(const FrameRange& o) const { return first == o.first && last == o.last; }
};

}  // namespace monaca
