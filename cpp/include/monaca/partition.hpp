// In-between selection inside one key interval (spec §3.4–3.5, paper §5.1–5.2, Algorithms 1
// and 2, Eq. (2), Figure 2): the combined curve-length distance D per segment, the
// curve-length distribution ("tsume-wari") recursive in the number of in-betweens with a final
// pass that guarantees the two spacing conditions, even spacing ("kin-tou-wari"), and the
// automatic in-between count by DTW.
//
// Everything here works on ONE key interval: a Positions2D of its frames 0..N (local frame
// numbers; frame 0 and frame N are the two key poses), in units relative to the character
// height H (spec §3.2). Frame numbers in and out are local; the caller adds the key's source
// frame.
//
// Conventions used throughout (decisions, stated once here):
// - The 2D speed at frame k is measured over the step from frame k−1 to frame k (paper §4.1:
//   "the speed at frame k is the distance moved from the previous frame"). The fastest frame
//   k_h is therefore a frame in [1, N] naming the step (k_h − 1, k_h), and "the segment
//   containing k_h" (conditions C1/C2) is the one segment s with L_s < k_h ≤ L_{s+1}. This
//   removes the ambiguity of a k_h that is itself a chosen frame.
// - Conditions (spec §3.5): (C1) the segment containing k_h has the largest D; (C2) D does not
//   increase from that segment toward either key. C2 implies C1 (D is then unimodal with its
//   peak at that segment). Comparisons allow an absolute slack of kDistanceTolerance on D
//   (D sums to 1), so that two segments of equal length do not flip on rounding.
#pragma once

#include "monaca/curves.hpp"
#include "monaca/types.hpp"

#include <limits>
#include <string>
#include <vector>

namespace monaca {

/// Absolute slack on D used by every C1/C2 comparison (D sums to 1 over an interval).
constexpr double kDistanceTolerance = 1e-12;

/// The two spacing modes of cel in-betweening (paper §5, spec §3.5).
enum class Spacing {
    /// "tsume-wari": the segment containing the fastest frame is the longest and the spacing
    /// shrinks toward both keys (conditions C1, C2).
    Tsume,
    /// "kin-tou-wari": every segment has the same D (within `even_tolerance`).
    Even,
};
/// "tsume", "even": the names settings, the bindings and the schedule file use.
const char* to_string(Spacing spacing);
/// The inverse of to_string; throws SettingsError naming `parameter` for an unknown name.
Spacing spacing_from_string(const std::string& name, const char* parameter = "inbetweens.spacing");

/// Settings of the in-between stage (spec §3.5). Every distance is relative to H.
struct InbetweenSettings {
    /// The curve rebuilt through the chosen frames (paper §5.1). Default natural cubic, the
    /// paper's "highly exaggerating" choice.
    CurveType curve = CurveType::NaturalCubic;
    /// Spacing mode. Default tsume-wari.
    Spacing spacing = Spacing::Tsume;
    /// Number of in-betweens per interval; −1 = automatic by DTW (spec §3.5). Range
    /// [−1, 100000]. A fixed count above N − 1 (an interval of N frame steps has only N − 1
    /// free frames) is an error at the call, naming "inbetweens.count".
    int count = -1;
    /// Automatic count: in-betweens are added until the DTW error falls to this value or
    /// below. The error is the DTW distance between the interval's original 2D trajectories
    /// and the curves rebuilt from the chosen frames (sampled at every frame 0..N), divided by
    /// sqrt((N + 1) · J): a root-mean-square joint distance per frame along the warping path,
    /// in units of H, so the same threshold works for any interval length and joint count
    /// (decision). Range [1e-6, 1]. Default 0.005 H (about 8 mm on a 1.7 m character).
    double dtw_threshold = 0.005;
    /// Sakoe–Chiba band of the DTW in frames (0 = exact, no band). Range [0, 100000].
    int dtw_window = 0;
    /// Eq. (2)'s "not extreme" rule (spec §3.5 decision): no two adjacent segments whose D
    /// differ by more than this ratio when a point is re-placed. Range [1, 1000]. Default 3.
    double max_adjacent_ratio = 3.0;
    /// An interval whose every joint's 2D path (sum of frame-to-frame displacements) is at
    /// most this is still: it gets no in-between under the automatic count and its D is
    /// uniform. Range [0, 1]. Default 1e-3 H.
    double still_threshold = 1e-3;
    /// Even mode: the segments' D count as equal when max D ≤ (1 + even_tolerance) · min D.
    /// Range [0.001, 1]. Default 0.1 (spec: "differ by less than 10%").
    double even_tolerance = 0.1;

    /// Throws SettingsError naming "inbetweens.<field>" and its range.
    void validate() const;
};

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
/// The mean is over those intervals. Throws SettingsError ("keyframes") for fewer than two
/// keys, keys outside the clip or not strictly increasing.
JointWeighting joint_weighting(const Positions2D& clip, const std::vector<int>& keyframes);

/// W_j = A_j^(1 − H_j) for one interval (spec §3.4 decision), where A_j = joint j's raw 2D
/// path length in `interval` divided by its clip mean `mean_interval_path[j]`. A joint with
/// no path in the interval gets W_j = 0 (it is left out of D, see segment_distances); a joint
/// whose clip mean is 0 gets 0 as well. An empty `weighting` gives W_j = 1 for every joint
/// (plain mean of the normalized lengths). Throws SettingsError ("weighting") when the joint
/// counts differ.
std::vector<double> joint_weights(const Positions2D& interval, const JointWeighting& weighting);

/// Per-frame 2D speed of the interval for k_h, in units of H per frame: the weighted mean
/// joint displacement with the per-frame sigmoid joint weighting of spec §3.1 (z-score of
/// each joint's displacement among the joints of that frame, w = 1/(1 + e^(−z))), the same
/// formula as weighted_speed in speed.hpp without the fps factor; d_j(0) := d_j(1).
/// Unfiltered: a caller that wants a low-passed k_h passes its own fastest frame.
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
/// Lengths of the same cubics as Curve2D by Gauss–Legendre panels whose order follows from an
/// a-priori error bound (the speed |P'| of a cubic is analytic except at the complex roots of
/// P', which fix the Bernstein ellipse of each panel; see partition.cpp), at most 1e-13
/// relative per panel, so D matches Curve2D::segment_length to about 1e-12 (tests compare
/// them at 1e-9). `weights` empty = every W_j = 1. Throws SettingsError ("frames",
/// "weights") for bad frames or a weights vector of the wrong size.
std::vector<double> segment_distances(const Positions2D& interval, const std::vector<int>& frames,
                                      CurveType curve, const std::vector<double>& weights = {});

/// The curves of `curve` type through the chosen frames, sampled at every frame 0..N
/// ((N + 1) × J): what the automatic count compares with the original by DTW.
Positions2D rebuild_trajectories(const Positions2D& interval, const std::vector<int>& frames,
                                 CurveType curve);

/// The DTW error of the automatic count (see InbetweenSettings::dtw_threshold): the DTW
/// distance between `interval` and rebuild_trajectories(...) divided by sqrt((N + 1) · J).
double rebuild_error(const Positions2D& interval, const std::vector<int>& frames, CurveType curve,
                     int dtw_window = 0);

/// Why conditions C1/C2 (tsume) could not be met.
///
/// NotFound on the shared clips (mocap test, both curves): none of the 1753 (interval, n)
/// cases per curve. With the natural cubic (default settings) 35 ended NotFound before phases
/// 2b/2c of the final pass, 14 before phase 2d (an exact program on a four-knot model of D,
/// partition.cpp) and 1 before phase 2e (2d with windows of ±4 … ±6 frames and, for the
/// natural spline, far knots that follow their neighbours): 002_08.bvh [1224, 1498] at
/// n = 53, the interval's maximum (5.07 frames per segment; koma 1 at 24 fps from 120 fps), a
/// 60 fps capture resampled, so frame steps come in pairs of equal length, with a nearly flat
/// speed over 200 frames and two nearly still end frames whose spline overshoots; 2d's best
/// placement left four pairs reversed (by 0.01%, 0.1%, 2.2% and 3.6%), 2e meets C1/C2 there
/// in about 0.8 s. Under Catmull-Rom (the conversion's default) 8 before phase 2d, 3 before
/// phase 2e (05_02.bvh [95, 219] n = 22, 23, where the motion speeds up into the end key, and
/// 002_08.bvh n = 53), met by 2e in 0.1–0.4 s each. NotFound is not a proof of infeasibility
/// (the final pass is a search; 2d and 2e are exact only on their model and within their
/// windows); it remains the verdict when the search fails, reported, never hidden.
enum class Infeasibility {
    None,        ///< They hold.
    NoFreedom,   ///< n = N − 1: every frame is chosen, so the D are fixed by the motion.
    NotFound,    ///< The final pass (descent and its constructive fallbacks) found no placement.
};
/// "none", "no_freedom", "not_found".
const char* to_string(Infeasibility reason);

/// One interval's in-betweens.
struct InbetweenResult {
    /// Chosen local frames, keys included: 0 = L_0 < L_1 < … < L_{n+1} = N.
    std::vector<int> frames;
    /// D per segment (n + 1 values, sum 1), of `frames` with the settings' curve type.
    std::vector<double> distances;
    /// k_h in [1, N] (step k_h − 1 → k_h), the frame of maximum 2D speed.
    int fastest_frame = 1;
    /// Index of the segment containing k_h.
    int fastest_segment = 0;
    /// n, the number of in-betweens.
    int count = 0;
    Spacing spacing = Spacing::Tsume;
    /// Every joint's path is at most still_threshold (D uniform, frames evenly spaced).
    bool still = false;
    /// Conditions C1 and C2 on `distances` (reported in both spacing modes).
    bool c1 = true;
    bool c2 = true;
    /// Tsume: why C1/C2 could not be met (None when they hold). Even: always None.
    Infeasibility infeasible = Infeasibility::None;
    /// Tsume: the final pass's accepted moves (each shifts one or more chosen frames by one
    /// frame), 0 when the greedy Algorithm 2 already met C1 and C2.
    int final_moves = 0;
    /// Tsume: Σ_i |L_i(final) − L_i(greedy)| in frames, how far the final pass moved points.
    int final_shift = 0;
    /// Tsume: the final pass needed its constructive fallback (see partition_tsume).
    bool fallback = false;
    /// Even: max D / min D − 1, and whether it is within even_tolerance.
    double even_spread = 0.0;
    bool even_ok = true;
    /// Even: ρ, the largest change of a segment's D when one chosen frame moves by one frame,
    /// relative to the mean D 1/(n + 1). Whole frames guarantee no better than
    /// max D / min D ≤ (1 + ρ)/(1 − ρ) (each boundary within half a frame of its ideal place),
    /// so the 10% target is reachable "where integer frames allow": ρ small enough.
    double even_resolution = 0.0;
    /// choose_inbetweens with the automatic count: the DTW error of `frames` (see
    /// dtw_threshold); NaN otherwise (a fixed count, partition_tsume, partition_even).
    double dtw_error = std::numeric_limits<double>::quiet_NaN();
    /// The count was limited by the caller's slots (max_count) or by N − 1 before the DTW
    /// error reached the threshold (or, for a fixed count, the count was above max_count).
    bool cap_hit = false;
    /// Inner chosen frames (the in-betweens alone).
    std::vector<int> inbetweens() const {
        return frames.size() < 2 ? std::vector<int>{}
                                 : std::vector<int>(frames.begin() + 1, frames.end() - 1);
    }
};

/// Whether D (one value per segment) is unimodal with its peak at `segment`: C1 and C2.
/// Writes each condition to c1 / c2 when given.
bool spacing_conditions(const std::vector<double>& distances, int segment, bool* c1 = nullptr,
                        bool* c2 = nullptr);

/// Algorithm 2 (tsume-wari) for n = 1..max_count in one go: element i is the result for
/// n = i + 1. PARTITION(n) starts from the result for n − 1 (final pass included), so each
/// step adds one in-between to an arrangement that already meets C1/C2. See partition.cpp
/// for the steps and their readings of the paper. The searches compare an estimate of D
/// (fixed Gauss–Legendre panels, within about 1e-5 of D); every reported D and the verdict
/// on C1/C2 are segment_distances' (the verdict re-runs the final pass on D itself when the
/// estimate accepted a placement that D does not). `fastest` < 0: k_h =
/// fastest_frame(interval). Throws SettingsError ("inbetweens.count") when max_count > N − 1
/// or < 0.
std::vector<InbetweenResult> partition_tsume_sequence(const Positions2D& interval, int max_count,
                                                      const InbetweenSettings& settings = {},
                                                      const std::vector<double>& weights = {},
                                                      int fastest = -1);

/// Algorithm 2 for one n (the last element of partition_tsume_sequence).
InbetweenResult partition_tsume(const Positions2D& interval, int count,
                                const InbetweenSettings& settings = {},
                                const std::vector<double>& weights = {}, int fastest = -1);

/// Even spacing (kin-tou-wari) for one n: segments of equal D as far as whole frames allow.
InbetweenResult partition_even(const Positions2D& interval, int count,
                               const InbetweenSettings& settings = {},
                               const std::vector<double>& weights = {}, int fastest = -1);

/// The in-betweens of one interval as the settings ask: a fixed count (settings.count ≥ 0,
/// clipped to max_count with cap_hit set) or the automatic count: a still interval gets 0,
/// otherwise n = 1, 2, … until rebuild_error ≤ dtw_threshold, at most min(max_count, N − 1)
/// (cap_hit when that limit stopped it). `max_count` < 0 means no slot limit. The errors are
/// rebuild_error's to the last bit, computed by a pruned DTW (cells above the diagonal
/// path's cost, or above the threshold's while only "above it?" matters, cannot be on the
/// optimal path). Throws SettingsError for invalid settings or a fixed count above N − 1.
InbetweenResult choose_inbetweens(const Positions2D& interval, int max_count,
                                  const InbetweenSettings& settings = {},
                                  const std::vector<double>& weights = {}, int fastest = -1);

}  // namespace monaca
