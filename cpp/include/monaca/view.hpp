// Optimal viewpoint (paper §4.2, spec §3.2): the pose triangle of every frame, the face
// direction, Eq. (1) over a frame range, a camera on the circle at the root's height that
// frames the character, and the 2D projection the in-between stages work on.
//
// Conventions (spec §2): world is right-handed with Y up; the character height H is passed
// in by the caller, and 2D coordinates are in units of H so that thresholds stay scale-free.
#pragma once

#include "monaca/roles.hpp"
#include "monaca/types.hpp"

#include <array>
#include <memory>
#include <vector>

namespace monaca {

/// The 10 joints whose triangles describe a pose's silhouette (§4.2): head (1), arms (4:
/// elbows, wrists), legs (4: knees, ankles) and the hips, which are the end point when
/// sitting. Order: head, L/R elbow, L/R wrist, L/R knee, L/R ankle, hips.
constexpr int kNumPoseTriangleJoints = 10;
std::array<int, kNumPoseTriangleJoints> pose_triangle_joints(const RoleMap& roles);

/// A normal whose horizontal part is shorter than this (|n_h| < sin 10°, i.e. within 10° of
/// vertical) gives no usable viewing direction on the horizontal camera circle; its frame's
/// candidate view falls back to the face direction (spec §3.2 decision).
constexpr double kVerticalNormalHorizontal = 0.17364817766693033;  // sin(10°)

/// The largest-area triangle of one frame.
struct PoseTriangle {
    std::array<int, 3> joints{{-1, -1, -1}};  // joint indices (into the positions) of the vertices
    double area = 0.0;                        // 3D area a_k, in the positions' units squared
    Vec3 normal{0.0, 0.0, 1.0};               // unit normal n_k with n_k · f_k >= 0
};

/// Default face direction per frame (spec §2, §3.2): the horizontal normal of the shoulder
/// line, f = normalize(horizontal((L − R) × Y)) with L, R the left and right shoulders.
///
/// How the sign is decided: by the rig's left/right labelling, not by the head. A character
/// facing +Z with Y up has its left side at +X, and (+X) × (+Y) = +Z, so the cross product of
/// the left-minus-right line with up points where the character faces, for every rig whose
/// roles are labelled anatomically. The head joint position was checked as the cue the spec
/// suggests and rejected: on the shared walks the head joint sits *behind* the shoulder
/// midpoint in CMU 02_01 (93 % of frames) and Bandai walk 1 (100 %) but ahead in Bandai
/// walk 2, while (L − R) × Y agrees with the walking direction to within 6° on all three.
///
/// When the shoulder line is within about 6° of vertical (|horizontal part| < 0.1 · length,
/// e.g. a cartwheel), the hip line (thighs) is used; when both are, the frame takes the
/// direction of the nearest frame that has one. Throws InputError when no frame has one, or
/// when a shoulder or thigh position is not finite (naming the frame). Returns unit
/// horizontal vectors (y = 0).
std::vector<Vec3> face_directions(const Positions& world, const RoleMap& roles);

/// Face direction from a host face bone (paper §6 (D): "the face bone and its direction"):
/// `world_rotations(f, joint) * axis`, projected to the horizontal plane. Frames where the
/// axis points within about 6° of straight up or down take the nearest frame's direction. Throws
/// SettingsError for a joint index outside the array or a zero axis, InputError when no
/// frame gives a horizontal direction.
std::vector<Vec3> face_directions_from_bone(const Rotations& world_rotations, int joint,
                                            const Vec3& axis);

/// The largest-area triangle among all C(10, 3) = 120 triangles of the pose-triangle joints
/// at every frame, its normal oriented so that n_k · f_k >= 0 (§4.2: of the two normals of
/// the triangle, the one making the smaller angle with the face direction). `face` holds
/// one direction per frame (any length; a caller-given one is used as is). A degenerate
/// frame (all joints collinear) gets area 0 and n_k = the horizontal face direction. Ties
/// keep the first triangle in lexicographic joint order. Throws InputError on a non-finite
/// joint position or a `face` of the wrong size, RoleError on a role index outside the
/// positions.
std::vector<PoseTriangle> pose_triangles(const Positions& world, const RoleMap& roles,
                                         const std::vector<Vec3>& face);
/// The same on `threads` threads (0 = one per CPU), frames split in ranges: equal to the
/// one-thread result to the bit, errors naming the same frame. SettingsError outside [0, kMaxThreads].
std::vector<PoseTriangle> pose_triangles(const Positions& world, const RoleMap& roles,
                                         const std::vector<Vec3>& face, int threads);

/// Everything Eq. (1) needs per frame, computed once per clip (linear in frames).
struct ViewAnalysis {
    std::vector<PoseTriangle> triangles;  // per frame
    std::vector<Vec3> face;               // per frame, unit horizontal face direction f_k
    /// Per frame, the candidate view of §4.2 on the horizontal camera circle: n_k projected
    /// to the horizontal plane and renormalized, or f_k when n_k is within 10° of vertical.
    /// Because n_k · f_k >= 0 and f_k is horizontal, every candidate faces its own frame's
    /// face side: the camera "shows the face front preferentially" as §4.2 asks.
    std::vector<Vec3> candidates;
    int num_frames() const { return static_cast<int>(triangles.size()); }
};

/// Computes the ViewAnalysis of a clip. `face_directions` empty: the default face
/// direction (see face_directions); otherwise one direction per frame given by the caller
/// (e.g. from face_directions_from_bone), used as is for the triangle orientation and
/// projected to the horizontal plane for the candidate fallback.
ViewAnalysis analyse_views(const Positions& world, const RoleMap& roles,
                           const std::vector<Vec3>& face_directions = {});
/// The same on `threads` threads (0 = one per CPU) for the per-frame triangles: equal to the
/// one-thread result to the bit. SettingsError ("threads") outside [0, kMaxThreads].
ViewAnalysis analyse_views(const Positions& world, const RoleMap& roles,
                           const std::vector<Vec3>& face_directions, int threads);

/// Score of a viewing direction v over frames [first, last] (the sum in Eq. (1)):
/// Σ_k a_k · |n_k · v| · S_3D(k). |n_k · v| · a_k is the area of triangle k projected on the
/// plane perpendicular to v, P(v, A_3D(k)) in the paper. `v` need not be horizontal.
double view_score(const ViewAnalysis& analysis, const std::vector<double>& speed,
                  FrameRange frames, const Vec3& v);

/// Eq. (1): V(i, j) = argmax over v ∈ {candidates[i..j]} of view_score(v).
///
/// Exact: every candidate of the range is accounted for, as Eq. (1) states. For a horizontal
/// v, Σ_k |h_k · v| with h_k = a_k S_k (n_k)_horizontal equals v · (2 Σ_{h_k·v > 0} h_k − Σ_k h_k)
/// once every h_k is folded into the upper half-plane (|h·v| = |−h·v|); with the folded h_k
/// sorted by angle, each candidate's half-plane sum is one run of the sorted array. (Chosen
/// over subsampling candidates or an angular grid because it loses nothing.)
///
/// The sums are taken in fixed point (each h_k rounded to a unit of about 2^-60 of the clip's
/// largest component, added in 128-bit integers), so a candidate's score does not depend on
/// the order in which the terms are added: a range's view is the same however the range was assembled
/// (RangeView::merged) and whichever search found it. The winner: among the candidates whose
/// score is within 1e-12 of the total weight Σ_k |h_k| of the best score, the earliest frame's
/// (identical poses tie exactly; the earliest keeps cuts stable). O(F) for the clip's
/// fixed-point unit, then O(L log L) for a range of L frames.
///
/// When every weight a_k S_k in the range is zero (the character is still), the speed is
/// left out (a_k alone: the widest silhouette); when no frame has a triangle with a
/// horizontal component (every area zero or every normal vertical), the result is the
/// normalized mean face direction. Returns a unit horizontal vector. Throws InputError
/// for a speed vector of the wrong size or a negative / non-finite speed, SettingsError for a
/// range outside the clip.
Vec3 optimal_view(const ViewAnalysis& analysis, const std::vector<double>& speed,
                  FrameRange frames);

/// Eq. (1) over a frame range in a form that merges with the next range cheaply, for
/// Algorithm 3 (§5.5), which merges key intervals one pair at a time and recomputes Eq. (1)
/// over every merged range. When one cut absorbs its neighbours one by one (a long clip of
/// similar views), re-merging and re-sweeping the whole range at every merge is O(K · F);
/// here a merge costs about O(smaller side · log F) and the view of the merged range is found
/// by branch and bound, not by scoring every candidate:
/// - The frames sit in sorted runs (by angle) of distinct size classes, with fixed-point
///   prefix sums; a merge concatenates the run lists and merges runs of equal class (the
///   logarithmic method), so a frame is re-merged at most log2 F times and a range has at
///   most log2 F + 2 runs. A half-plane sum is one binary search per run.
/// - Branch and bound over the candidates' angles: over an arc [θ0, θ1], every candidate's
///   score is at most max_θ u(θ) · V(θ0) + 2 · sin(θ1 − θ0) · W_cross, V(θ0) the signed sum at θ0
///   and W_cross the weight of the terms whose sign changes inside the arc. The error of that
///   bound is second order in the arc's width, so the search visits few arcs; an arc is
///   dropped only when its bound is below the best score found minus the tie tolerance, so
///   the result is exactly optimal_view's (fixed-point scores make it bit for bit).
/// `best_view()` of any RangeView equals optimal_view over its frames, bit for bit.
/// Holds pointers to `analysis` and `speed`, which must outlive it.
class RangeView {
public:
    /// What every RangeView of one clip shares: the clip's arrays and its fixed-point units
    /// (a function of the whole clip, so that every range quantizes a frame alike).
    struct Clip {
        const ViewAnalysis* analysis = nullptr;
        const std::vector<double>* speed = nullptr;
        int exponent_weighted = 0;  // unit 2^e of a_k S_k (n_k)_h, and of a_k (n_k)_h
        int exponent_area = 0;
    };
    /// The shared part of a clip's RangeViews, O(F) once. Throws as optimal_view (size).
    static std::shared_ptr<const Clip> clip(const ViewAnalysis& analysis,
                                            const std::vector<double>& speed);

    /// Throws as optimal_view.
    RangeView(const ViewAnalysis& analysis, const std::vector<double>& speed, FrameRange frames);
    RangeView(std::shared_ptr<const Clip> clip, FrameRange frames);
    /// The range [a.first, b.last]. `b` must start at a.last (sharing the key frame, as key
    /// intervals do) or at a.last + 1, and come from the same analysis and speed; otherwise
    /// SettingsError. The rvalue form reuses the larger side's storage.
    static RangeView merged(const RangeView& a, const RangeView& b);
    static RangeView merged(RangeView&& a, RangeView&& b);

    FrameRange frames() const { return frames_; }
    /// How best_view finds the winner: scoring every candidate (a sweep, O(L · runs)), the
    /// branch and bound, or (Automatic) the sweep below 4096 frames and the search above.
    /// All three give the same result, bit for bit; the choice is only for speed (and tests).
    enum class Search { Automatic, Sweep, BranchAndBound };
    /// Eq. (1) over frames(): see optimal_view.
    Vec3 best_view(Search search = Search::Automatic) const;
    /// Sorted runs held (at most log2(frames) + 2); for tests of the merging.
    int num_runs() const { return static_cast<int>(runs_.size()); }

    struct Run;  // a sorted run of frames with its prefix sums (defined in view.cpp)

private:
    RangeView() = default;
    void add_run(std::shared_ptr<Run> run);
    void requantize();

    std::shared_ptr<const Clip> clip_;
    FrameRange frames_;
    // Frames [frames_.first, frames_.last − 1] in runs; the last frame apart, so that a range
    // merged with the next one (which starts with that frame) drops it instead of holding it
    // twice.
    std::vector<std::shared_ptr<Run>> runs_;
    std::shared_ptr<Run> last_;
    bool any_speed_weight_ = false;  // some frame has a_k S_k > 0: weights a_k S_k, else a_k
    bool has_items_ = false;         // some frame has a_k (n_k)_h != 0
};

/// A camera. The 2D coordinates of §5 come from it through `project`. A camera given by
/// the caller (a host camera) is used as is.
struct Camera {
    Vec3 position{0.0, 0.0, 1.0};
    Vec3 target{0.0};
    Vec3 up{0.0, 1.0, 0.0};
    /// Full angle of view across the frame's shorter side, in degrees (perspective).
    double fov_deg = 40.0;
    bool orthographic = false;
    /// Orthographic only: the world extent the view covers across the frame's shorter side.
    /// Framing only — `project` does not depend on it (see there).
    double ortho_scale = 1.0;

    /// Throws SettingsError ("camera.position" …) for a non-finite field, position ==
    /// target, an up vector parallel to the viewing direction, fov_deg outside [1, 170] or a
    /// non-positive ortho_scale.
    void validate() const;
    /// Unit viewing axis target − position.
    Vec3 forward() const;
};

/// Settings of the automatic camera (spec §3.2).
struct ViewSettings {
    /// Full angle of view across the frame's shorter side, degrees; range [1, 170]. 40° is
    /// a normal lens (about 33 mm on a full-frame sensor's short side).
    double fov_deg = 40.0;
    /// Orthographic instead of perspective projection.
    bool orthographic = false;
    /// Free space kept around the interval's bounding box on every side, relative to the
    /// character height H; range [0, 10].
    double margin = 0.1;

    /// Throws SettingsError naming "view.fov_deg" or "view.margin" and the range.
    void validate() const;
};

/// A camera looking from direction `view` (horizontal, from the character toward the
/// camera) at the character over `frames`:
/// - target = (centre x of the bounding box, mean hips height, centre z of the bounding
///   box) — the root's height as §4.2 says, and the box centre horizontally so that a
///   character that travels stays in frame;
/// - position = target + r · view, on the circle at the root's height, up = +Y;
/// - r is the smallest radius at which all 8 corners of the bounding box of every joint
///   over `frames`, padded by margin · H, lie inside the field of view (half-angle
///   fov/2 both horizontally and vertically, so the box fits a frame of any aspect ratio).
///   Inside a cone is a convex condition, so fitting the corners fits the whole box.
/// - orthographic: same position, ortho_scale = the box's largest extent across the view.
/// Throws SettingsError for bad settings, a non-positive height or a range outside the clip;
/// InputError for a non-finite position.
Camera fit_camera(const Positions& world, const RoleMap& roles, FrameRange frames,
                  const Vec3& view, double height, const ViewSettings& settings = {});

/// Projects every joint through `camera` to 2D, in units of `height` (H):
/// x to the camera's right, y up the image. Perspective: the point is scaled onto the plane
/// through the target perpendicular to the view axis (x, y) · (d_target / depth) / H, so a
/// point at the target's depth keeps its world size; orthographic: (x, y) / H. Both modes
/// therefore agree on that plane, and neither depends on fov or ortho_scale (those frame
/// the image; distances along 2D trajectories do not need them). Throws InputError naming
/// the frame and joint when a point is not in front of a perspective camera (depth <= 1e-9
/// · d_target) or is not finite; SettingsError for a bad camera or height.
Positions2D project(const Positions& world, const Camera& camera, double height);

/// One point, as `project`.
Vec2 project_point(const Vec3& point, const Camera& camera, double height);

}  // namespace monaca
