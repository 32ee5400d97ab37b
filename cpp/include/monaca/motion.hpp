// A motion: a skeleton and its per-frame local transforms; forward kinematics, resampling
// and the character height H that every distance threshold is relative to (spec §2).
#pragma once

#include "monaca/skeleton.hpp"
#include "monaca/types.hpp"

#include <vector>

namespace monaca {

/// How a BVH position channel combines with the joint's OFFSET. Blender and MotionBuilder
/// read the channel as the joint's whole local translation (Replace); the Character Creator
/// exports in ../shared/mocap add it to the OFFSET (Add).
enum class RootConvention { Replace, Add };
const char* to_string(RootConvention convention);

class Motion {
public:
    Motion() = default;
    /// `rotations` is F × J local rotations; `translations` is F × T local translations of
    /// the joints listed in `translated_joints` (increasing joint indices; every other joint
    /// sits at its rest offset). Throws InputError on inconsistent sizes, fps <= 0, or a
    /// non-finite value (naming the frame and joint).
    Motion(Skeleton skeleton, double fps, Rotations rotations,
           std::vector<int> translated_joints, Positions translations,
           RootConvention convention = RootConvention::Replace);

    const Skeleton& skeleton() const { return skeleton_; }
    double fps() const { return fps_; }
    int num_frames() const { return rotations_.num_frames; }
    int num_joints() const { return skeleton_.num_joints(); }
    double duration() const { return num_frames() > 0 ? (num_frames() - 1) / fps_ : 0.0; }

    const Rotations& rotations() const { return rotations_; }
    Rotations& rotations() { return rotations_; }
    const std::vector<int>& translated_joints() const { return translated_joints_; }
    const Positions& translations() const { return translations_; }
    Positions& translations() { return translations_; }
    /// The convention the translations were read with; the BVH writer uses it to write them
    /// back the same way.
    RootConvention convention() const { return convention_; }

    /// Local translation of joint j at frame f (its offset when it is not translated).
    Vec3 local_translation(int f, int j) const;
    /// Column in `translations()` of joint j, or -1.
    int translation_slot(int j) const { return slot_of_[static_cast<std::size_t>(j)]; }

    /// A motion made of the given frames of this one, in order (frames may repeat).
    Motion select_frames(const std::vector<int>& frames, double fps) const;

private:
    Skeleton skeleton_;
    double fps_ = 0.0;
    Rotations rotations_;
    std::vector<int> translated_joints_;
    Positions translations_;
    RootConvention convention_ = RootConvention::Replace;
    std::vector<int> slot_of_;
};

/// World positions of every joint at every frame (F × J), in the motion's own axes/units.
Positions world_positions(const Motion& motion);
/// The same positions computed on `threads` threads (0 = one per CPU), frames split in
/// ranges: equal to the serial result to the bit. SettingsError outside [0, kMaxThreads].
Positions world_positions(const Motion& motion, int threads);
/// World rotations of every joint at every frame (F × J).
Rotations world_rotations(const Motion& motion);
/// Both at once (one pass).
void forward_kinematics(const Motion& motion, Positions* positions, Rotations* rotations);
/// World positions at a single frame, J entries.
std::vector<Vec3> world_positions_at(const Motion& motion, int frame);

/// Character height H (spec §2): the 95th percentile over frames of the vertical (Y) extent
/// of the joints. Robust to crouches, a synthetic T-pose frame and rest poses that are not
/// upright. Returns 0 for an empty motion.
double character_height(const Positions& world);

/// The motion at another frame rate, covering the same duration: frame k of the result is
/// at time k / fps; rotations are slerped and translations lerped between the two nearest
/// source frames. A 30 fps clip of F frames becomes 4(F − 1) + 1 frames at 120 fps, so that
/// source frame k is working frame 4k exactly (spec §6).
Motion resample(const Motion& motion, double fps);

/// Quaternion from Euler angles in degrees given in channel order (a, b, c) of `order`.
Quat euler_to_quat(RotationOrder order, const double degrees[3]);
/// Euler angles in degrees, in channel order of `order`, reproducing q.
void quat_to_euler(RotationOrder order, const Quat& q, double degrees[3]);

}  // namespace monaca
