// Pose editing of the drawings (spec §3.6): minute torso rotation omission (paper §5.4) and
// IK pinning of hands and feet, including feet in contact (paper §6). Runs on the drawings
// of a schedule — key poses and in-betweens in output order — and returns one edited pose
// per drawing, before the converted motion is laid on the koma grid and written out.
//
// The paper, §5.4 (read in full, since the spec leans on it): hand-drawn in-betweens are
// often drawn flat ("tap-wari", "sen-wari") rather than re-drawn in 3D ("dessin-wari"), so
// MoNACA removes minute rotations of the torso about the body axis between in-betweens; a
// rotation is minute below φ = 15°. First the torso rotation between neighbouring drawings
// (keys included) is measured. If every step between drawings is below φ and the change
// between the two keys is below φ, the interval is taken to have no torso rotation and all
// of it is removed. Otherwise the rotation between in-betweens whose step is below φ is
// removed: a dynamic programme searches the combination of torso angles whose smallest
// rotation is largest, trying fewer rotating poses first and adding one at a time, and adopts
// the first combination whose smallest rotation is at least φ. A pose whose rotation is
// removed copies the torso angle of the pose before or after it, whichever differs less from
// its own. (Decision, see plan_interval_twist: only minute rotation is removed — no
// in-between moves further than a bound, φ by default, from its own twist.) Because the
// torso holds the root bone, the hands and feet move; IK fixes them at their positions in
// the original pose. Paper §6: feet in contact are fixed by IK at the
// mean of the foot position over the contact.
#pragma once

#include "monaca/ik.hpp"
#include "monaca/motion.hpp"
#include "monaca/roles.hpp"
#include "monaca/types.hpp"

#include <array>
#include <optional>
#include <vector>

namespace monaca {

// --- torso twist ------------------------------------------------------------------------

/// An angle in degrees brought to (−180, 180].
double wrap_degrees(double degrees);

/// Torso twist per frame, in degrees: the heading about +Y of the torso's forward direction.
///
/// Decision (spec §3.6 "yaw of the hips/shoulder frame", §2 "face direction"): the torso's
/// lateral direction is the sum of the unit vectors from the right to the left shoulder
/// (upper-arm joints) and from the right to the left thigh, so shoulders and hips count
/// equally and a line that tilts toward vertical counts less; forward is that lateral
/// direction crossed with up, (L − R) × Y, which in a right-handed Y-up world is the way the
/// character faces (left at +X when facing +Z). The twist is atan2(forward.x, forward.z):
/// 0 facing +Z, 90 facing +X. No head test is needed to orient it: only differences of twist
/// are used, and the handedness never flips within a clip. A turn of the whole body about
/// the vertical axis by Δ changes the twist by exactly Δ, which is what lets the root
/// correction realise a planned twist exactly.
///
/// Frames where the lateral direction is (nearly) vertical — lying on one's side — have no
/// heading; they take the twist of the nearest earlier frame that has one (of the first
/// later one at the start; 0 if no frame has one). The result is unwrapped along the frames
/// (no jumps of 360), so a pirouette reads as a steadily growing angle.
std::vector<double> torso_twist(const Positions& world, const RoleMap& roles);

// --- the rule for one interval ----------------------------------------------------------

enum class TwistPlanKind {
    /// Every step and the key-to-key change are below φ: all in-between twist is removed.
    Minute,
    /// The fewest changes, each at least φ, with every in-between within the deviation bound
    /// of its own twist (the dynamic programme found such a combination).
    Changes,
    /// No combination has every change ≥ φ and every in-between within the deviation bound:
    /// the keys force a last change below φ, or the in-betweens cannot follow the turn that
    /// closely. The plan is the one without the bound (fewest changes each ≥ φ if there are
    /// such, else the combination whose smallest change is largest) and is reported.
    Forced,
    /// Omission is switched off for the interval: every drawing keeps its own twist.
    Off,
};
const char* to_string(TwistPlanKind kind);

/// The twist of each drawing of one interval after omission.
struct TwistPlan {
    TwistPlanKind kind = TwistPlanKind::Changes;
    /// New twist per drawing, degrees; every value is one of the input values (copies).
    std::vector<double> twist;
    /// The drawings that keep their own twist ("changing drawings"), increasing; the two keys
    /// (first and last index) always.
    std::vector<int> changing;
    /// Smallest non-zero change between consecutive drawings of the plan (wrapped, degrees);
    /// 0 when the plan has no change at all.
    double smallest_change = 0.0;
    /// Number of non-zero changes between consecutive drawings of the plan.
    int changes = 0;
    /// True when a non-zero change below φ remains (Minute with keys that differ, Forced):
    /// the keys force it. Reported by edit_drawings.
    bool below_threshold = false;
    /// The deviation bound used, degrees (max_deviation_deg, or φ when that is 0).
    double deviation_bound = 0.0;
    /// Largest |wrap(new − own twist)| over the drawings of the plan, degrees (0 at keys).
    double largest_deviation = 0.0;
    /// True when largest_deviation > deviation_bound (Minute drawings far from both keys,
    /// Forced). Reported by edit_drawings.
    bool above_deviation_bound = false;
};

/// The minute-rotation rule and the dynamic programme of paper §5.4 on one interval.
/// `twist_deg` is the twist of each drawing of the interval in order: the start key, the
/// in-betweens, the end key (at least the two keys). Differences are measured wrapped to
/// (−180, 180], so a full turn counts as no turn (the drawings would look the same).
///
/// Minute rule: if every |step| < φ and |key-to-key| < φ, every in-between copies a key
/// (one switch, as below, without a deviation bound: the paper removes all of it).
///
/// Otherwise (decision: the paper's search, formalised): choose the changing drawings
/// 0 = i₀ < i₁ < … < i_c = n−1 (the keys and some in-betweens). Every other drawing copies the
/// twist of the changing drawing before or after it; within one gap the copies switch once,
/// from the earlier value to the later, at the place that minimises the summed
/// |copy − own twist| (the paper's "whichever differs less", kept to one switch per gap so
/// the number of changes is exactly c; when each drawing's nearer neighbour already switches
/// once, this is the same choice; ties hold the earlier value). So the plan changes exactly
/// at the c edges |t(i_{k+1}) − t(i_k)|.
///
/// Deviation bound (decision): every in-between must stay within B of its own twist,
/// |wrap(new − own)| ≤ B, where B = `max_deviation_deg`, or φ when that is 0 (the default).
/// Why: read literally, "the fewest rotating poses" satisfies any interval whose keys
/// differ by ≥ φ with ONE change — the keys alone — so on a steady 90° turn over six
/// in-betweens every in-between copies a key and the body turns in a single 90° jump, and
/// in a spin (keys 174° apart) the in-betweens are turned by up to ±81°, which moves the
/// root so far that the IK can no longer reach the original hands and feet. That is not
/// what §5.4 is for: it removes only *minute* rotation ("the rotation between in-betweens
/// whose per-pose rotation is below φ") and copies "whichever neighbour differs less from
/// the original pose", i.e. each drawing stays near its own twist. A drawing moved by no
/// more than φ has lost at most a minute rotation, hence B = φ by default. So a gap
/// (p, q) is admissible only if some switch place keeps all of its drawings within B of the
/// value they copy; the copy rule above then picks, among those switch places, the one of
/// least summed deviation. The programme takes, among plans with every change ≥ φ and every
/// deviation ≤ B, the fewest changes and among those the largest smallest change:
///   best[c][i] = max over admissible p < i of min(best[c−1][p], |t_i − t_p|),  best[0][0] = +∞,
/// tried for c = 1, 2, … until best[c][n−1] ≥ φ. A steady turn then becomes a staircase of
/// changes of at least φ (0, 0, 45, 45, 45, 90, 90 for 0, 15, …, 90), and a fast spin keeps
/// its drawings' own twists (every step ≥ φ and no in-between can copy a neighbour).
/// When no c succeeds (the keys force a last change < φ, or the in-betweens cannot stay
/// within B), the plan is the one without the bound — exactly the programme above with every
/// gap admissible, which was the behaviour before the bound: the fewest changes each ≥ φ if
/// there are such, else the c with the largest best[c][n−1] (smallest c among equals) — of
/// kind Forced, and edit_drawings reports it. B = 180 admits every gap, so it reproduces that
/// bound-free plan everywhere.
/// Time O(n³) worst case (O(n²) per c tried, at most twice), memory O(n²); n is the
/// interval's drawings.
///
/// Throws SettingsError for φ outside [0, 180] ("pose_edit.twist_threshold_deg") or the
/// bound outside [0, 180] ("pose_edit.max_deviation_deg") and InputError for fewer than two
/// drawings or a non-finite twist.
TwistPlan plan_interval_twist(const std::vector<double>& twist_deg, double threshold_deg,
                              double max_deviation_deg = 0.0);

// --- settings ---------------------------------------------------------------------------

/// Settings of pose editing, all switchable per interval (PoseEditOverride), as the paper's
/// interface allows (§6).
struct PoseEditSettings {
    /// φ: a torso rotation below this is minute (paper §5.4: 15°, after its refs [31, 32]).
    /// Range [0, 180] degrees. Default 15. φ only bounds the changes that remain from below;
    /// to keep every drawing's own twist switch `twist_omission` off.
    double twist_threshold_deg = 15.0;
    /// B: the largest change of an in-between's twist from its own that omission may make,
    /// degrees; 0 means B = φ (the default). Range [0, 180]; 180 is no bound (every in-between
    /// may copy a key, the literal "fewest changes"). See plan_interval_twist.
    double max_deviation_deg = 0.0;
    /// Minute torso rotation omission (paper §5.4). Default on.
    bool twist_omission = true;
    /// Pin wrists back at their original world positions by two-bone IK after the twist
    /// correction. Off: the arms turn with the body. Default on.
    bool hand_pinning = true;
    /// Pin ankles back at their original world positions after the twist correction, and
    /// feet inside a contact span at the span's mean ankle position (on every drawing, keys
    /// included, whatever the twist). Off: the legs turn with the body. Default on.
    bool foot_pinning = true;

    /// Throws SettingsError naming the parameter ("pose_edit.twist_threshold_deg",
    /// "pose_edit.max_deviation_deg") and its range.
    void validate() const;
};

/// A per-interval override: fields that are set replace the global setting in that interval.
struct PoseEditOverride {
    int interval = -1;  ///< the DrawingRef::interval it applies to
    std::optional<double> twist_threshold_deg;
    std::optional<double> max_deviation_deg;
    std::optional<bool> twist_omission;
    std::optional<bool> hand_pinning;
    std::optional<bool> foot_pinning;
};

// --- editing the drawings ---------------------------------------------------------------

/// One drawing of the schedule, in output order.
struct DrawingRef {
    int source_frame = 0;  ///< frame of the source motion the drawing shows
    int interval = 0;      ///< key interval it belongs to (a key: the interval it starts)
    bool key = false;      ///< a key pose ("genga"); in-betweens and obake are not keys
};

enum class Limb { LeftArm = 0, RightArm = 1, LeftLeg = 2, RightLeg = 3 };
constexpr int kNumLimbs = 4;
/// "left_arm", "right_arm", "left_leg", "right_leg".
const char* to_string(Limb limb);

/// What happened to one limb of one drawing.
struct LimbEdit {
    bool pinned = false;         ///< two-bone IK ran (pinning on and something moved the limb)
    bool contact = false;        ///< the target was a contact span's mean (feet only)
    bool reached = true;         ///< the end joint reached its target (false: straightened or folded toward it)
    bool pole_fallback = false;  ///< the original limb was straight, no bend side from the pole
    Vec3 target{0.0};            ///< where the end joint was pinned (world)
    double error = 0.0;          ///< |end − target| in the edited pose (forward kinematics), units
};

/// What happened to one drawing.
struct DrawingEdit {
    double twist_original = 0.0;  ///< torso twist of the source frame, degrees (unwrapped along the clip)
    double twist = 0.0;           ///< planned twist, degrees (one of the interval's original twists)
    double yaw_correction = 0.0;  ///< applied root yaw, wrap(twist − twist_original), degrees
    std::array<LimbEdit, kNumLimbs> limbs{};
};

/// One key interval of the drawings.
struct IntervalEdit {
    int interval = 0;       ///< DrawingRef::interval
    int first_drawing = 0;  ///< index of the start key in the drawings
    int last_drawing = 0;   ///< index of the end key
    PoseEditSettings settings;  ///< effective settings (global + override)
    TwistPlan plan;         ///< kind Off (twist unchanged) when settings.twist_omission is off
    /// With omission on, the plan breaks one of its guarantees because the drawings force it:
    /// a non-zero twist change below φ remains between consecutive drawings
    /// (plan.below_threshold), or an in-between is further than the deviation bound from its
    /// own twist (plan.above_deviation_bound).
    bool forced = false;
};

struct PoseEditResult {
    /// One frame per drawing, same skeleton and translations as the source frames; only
    /// local rotations of the hips and of the limb joints change.
    Motion motion;
    std::vector<DrawingEdit> drawings;
    std::vector<IntervalEdit> intervals;
    /// Indices into `intervals` of the forced ones (to report to the user).
    std::vector<int> forced_intervals;
    /// Number of limb solves whose target was out of reach.
    int unreachable = 0;
};

/// Edits the drawings (spec §3.6). Application order per drawing:
///  1. the interval's twist plan gives the drawing a new twist; the correction Δ =
///     wrap(new − original) is applied at the hips joint (Role::Hips) as a pure yaw about the
///     vertical axis through it: new world rotation = yaw(Δ) · old, its translation unchanged,
///     so the whole body below the hips turns and lean and bend are kept (spec: "yaw only").
///     The torso twist of the result is then the planned one exactly.
///  2. two-bone IK on each arm (shoulder–elbow–wrist) and leg (thigh–knee–ankle) puts the end
///     joint back at its original world position — or, for a foot inside one of its contact
///     spans, at the span's mean ankle position. The reference chain is the limb's original
///     world pose carried along with its (moved) upper joint, so a limb keeps its original
///     orientation as far as the pinning allows instead of inheriting the turn and being
///     turned back. Pole (decision, "the original elbow/knee as pole"): the original mid
///     joint pushed out along its original bend direction by one limb length, like an
///     animator's pole target in front of the knee; a pole at the joint itself would swing
///     the bend plane of a nearly straight limb by tens of degrees when the hip or shoulder
///     moves a few centimetres.
///  3. the end joint (wrist/ankle) keeps its original world rotation, so hands and feet do
///     not spin; its local rotation is adjusted for the new parent.
/// A limb is solved only when its pinning is on and either Δ ≠ 0 or (feet) a contact pins
/// it; otherwise it is left as the turn put it (exactly the source pose when Δ = 0).
///
/// Intervals: a key drawing starts an interval that runs to the next key drawing (which
/// belongs to both); the first and the last drawing must be keys. `foot_contacts` are the
/// left and right foot's contact spans in source frames (contacts.hpp gives them; any user
/// edit is fine). `per_interval` overrides settings per DrawingRef::interval. The result
/// motion has the given fps. `world`: the motion's world positions (world_positions) when
/// the caller has them already, so they are not computed again (InputError when its size is
/// not the motion's). `threads`: drawings edited on that many threads (0 = one per CPU; the
/// result does not depend on it), SettingsError outside [0, kMaxThreads].
///
/// Throws SettingsError for bad settings or overrides (naming "pose_edit.*"), InputError for
/// drawings that are not as described (naming the drawing), a source frame or contact span
/// outside the motion; RoleError when a limb's joints are not a chain (elbow under shoulder,
/// wrist under elbow, …) or the hips are not above the limbs.
PoseEditResult edit_drawings(const Motion& motion, const RoleMap& roles,
                             const std::vector<DrawingRef>& drawings,
                             const std::array<std::vector<FrameRange>, 2>& foot_contacts,
                             const PoseEditSettings& settings = {},
                             const std::vector<PoseEditOverride>& per_interval = {},
                             double fps = 1.0, const Positions* world = nullptr, int threads = 1);

}  // namespace monaca
