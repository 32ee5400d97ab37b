// Algorithm 1 (spec §3.4, paper §5.1): the curve-length distance D between chosen frames of
// one key interval, its joint weighting, the interval's speed and fastest frame, and the
// curves rebuilt through the chosen frames. This is the in-between engine's kernel: the
// solver (partition.hpp), the automatic count (inbetween_count.hpp) and fast motion
// (fast_motion.hpp) measure every placement with these functions, on the same curves as
// Curve2D (curves.hpp).
//
// Everything here works on ONE key interval: a Positions2D of its frames 0..N (local frame
// numbers; frame 0 and frame N are the two key poses), in units relative to the character
// height H (spec §3.2).
//
// Conventions (decisions, stated once here):
// - The 2D speed at frame k is measured over the step from frame k−1 to frame k (paper §4.1:
//   "the speed at frame k is the distance moved from the previous frame"). The fastest frame
//   k_h is therefore a frame in [1, N] naming the step (k_h − 1, k_h), and "the segment
//   containing k_h" (conditions C1/C2) is the one segment s with L_s < k_h ≤ L_{s+1}.
// - Conditions (spec §3.5): (C1) the segment containing k_h has the largest D; (C2) D does not
//   increase from that segment toward either key. C2 implies C1. Comparisons allow an
//   absolute slack of kDistanceTolerance on D (D sums to 1), so that two segments of equal
//   length do not flip on rounding.
#pragma once

#include "monaca/curves.hpp"
#include "monaca/types.hpp"

#include <vector>

namespace monaca {

/// Absolute slack on D used by every comparison of the spacing conditions (D sums to 1).
constexpr double kDistanceTolerance = 1e-12;

/// Clip-level statistics behind the joint weights W_j of Algorithm 1 (spec §3.4 decision).
struct JointWeighting {
    /// H_j in [0, 1]: normalized Shannon entropy of joint j's 2D speed over the whole clip.
    std::vector<double> entropy;
    /// Joint j's mean raw 2D path length per key interval over the clip (units of H).
    std::vector<double> mean_interval_path;
    int num_joints() const { return static_cast<int>(entropy.size()); }
};

/// H_j of every joint over a whole clip's 2D positions (F × J).
///
/// Reading of §5.1's "information entropy of each joint's speed distribution over the whole
/// motion" (decision): the per-frame speeds d_j(k) = |C_j(k) − C_j(k−1)|, k = 1..F−1, are
/// treated as a probability distribution over frames, p_k = d_j(k) / Σ_k d_j(k), and
/// H_j = −Σ p_k ln p_k / ln(F − 1). A joint moving at constant speed (the hips of a walk)
/// scores 1; one that moves in a few bursts (a foot with ground contacts) scores low. No
/// histogram of speed values is involved, so there is no bin width to choose and the value is
/// scale-free. A joint that never moves, and every joint of a clip of fewer than 3 frames,
/// gets H_j = 1 (its weight then does not depend on its activity). Throws InputError naming
/// the frame and joint of a non-finite position.
std::vector<double> joint_entropy(const Positions2D& clip);

/// H_j and the mean interval path of every joint, for a clip cut by `keyframes` (strictly
/// increasing frames of `clip`; the intervals are [keyframes[i], keyframes[i+1]]).
/// Throws SettingsError ("keyframes") for fewer than two keys, keys outside the clip or not
/// strictly increasing.
JointWeighting joint_weighting(const Positions2D& clip, const std::vector<int>& keyframes);

/// W_j = A_j^(1 − H_j) for one interval (spec §3.4 decision), where A_j = joint j's raw 2D
/// path length in `interval` divided by its clip mean `mean_interval_path[j]`. A joint with
/// no path in the interval gets W_j = 0 (it is left out of D, see segment_distances); a joint
/// whose clip mean is 0 gets 0 as well. An empty `weighting` gives W_j = 1 for every joint
/// (plain mean of the normalized lengths). Throws SettingsError ("weighting") when the joint
/// counts differ.
std::vector<double> joint_weights(const Positions2D& interval, const JointWeighting& weighting);

/// Per-frame 2D speed of the interval for k_h, in units of H per frame: the weighted mean
/// joint displacement with the per-frame sigmoid joint weighting of spec §3.1, the same
/// formula as speed_distribution in speed.hpp without the fps factor; d_j(0) := d_j(1).
std::vector<double> interval_speed(const Positions2D& interval);

/// k_h: the frame in [1, N] of maximum interval_speed (the first on ties; 1 for a still or
/// one-step interval). Throws SettingsError ("interval") for fewer than 2 frames.
int fastest_frame(const Positions2D& interval);

/// Algorithm 1 (spec §3.4): D per segment of the chosen frames `frames` (strictly increasing,
/// frames.front() = 0, frames.back() = N). For every joint j with W_j > 0, the curve of
/// `curve` type through (L_i, C_j(L_i)) gives segment lengths ℓ_j(s) and R_j(s) = ℓ_j(s) /
/// Σ_s ℓ_j(s); D(s) = Σ_j W_j R_j(s) / Σ_j W_j, so Σ_s D(s) = 1.
/// Joints left out (decision): W_j = 0, and a joint whose curve through the chosen frames has
/// total length ≤ 1e-12 (its points there coincide: R_j is undefined). When every joint is
/// left out (a still interval) D is uniform, 1 / (number of segments).
/// The lengths are Curve2D::segment_length's (the same cubics, the same adaptive quadrature,
/// 1e-12 relative). `weights` empty = every W_j = 1. Throws SettingsError ("frames",
/// "weights") for bad frames or a weights vector of the wrong size.
std::vector<double> segment_distances(const Positions2D& interval, const std::vector<int>& frames,
                                      CurveType curve, const std::vector<double>& weights = {});

/// The curves of `curve` type through the chosen frames, sampled at every frame 0..N
/// ((N + 1) × J): what the automatic count compares with the original by DTW.
Positions2D rebuild_trajectories(const Positions2D& interval, const std::vector<int>& frames,
                                 CurveType curve);

/// Whether D (one value per segment) is unimodal with its peak at `segment`: C1 and C2.
/// Writes each condition to c1 / c2 when given.
bool spacing_conditions(const std::vector<double>& distances, int segment, bool* c1 = nullptr,
                        bool* c2 = nullptr);

/// The "not extreme" measure of Eq. (2) (spec §3.5): the largest ratio max/min of two
/// adjacent segments' D; 1 for fewer than two segments, two zero segments count as equal, a
/// zero beside a positive segment as +inf.
double adjacent_ratio(const std::vector<double>& distances);

}  // namespace monaca
