// Fast motion (spec §3.5, paper §5.3): (a) omission of the fastest part of an interval,
// (b) obake (ghost) drawings inside the omitted span, (c) tame/tsume — the drawings before
// and after the omitted span spaced to decelerate into and out of it.
//
// A fast interval's in-betweens come from the solver of partition.hpp (the same programme,
// objective and verdict loop) under the fast rule. Its conditions on D per segment, with h
// the omitted segment [a, b] (decisions, reading §5.3):
//   (F1) a < k_h ≤ b: the span holds the fastest step, and D_h > omission (Eq. (3): "最大
//        距離区間をより大きく確保…d_{l_h}/Σd > thr_h"), and D_h is at least each neighbour;
//   (F2) tame and tsume: D does not increase in time before the span (D_0 ≥ … ≥ D_{h−1}:
//        the motion slows into the burst) nor after it (D_{h+1} ≥ … ≥ D_n: it slows into the
//        end key): "減速するようにツメ割り";
//   (F3) the not-extreme bound (max_adjacent_ratio) between adjacent segments of each part;
//        the span's own ends are exempt (the omission is the jump);
//   (F4) the in-betweens that do not bound the span are split between the parts in
//        proportion to the parts' durations, within one ("前後のポーズ数は、対応するフレーム長が
//        なるべく均等に分割されるように"); dropped if no placement meets F1–F4
//        (Relaxation::FreeAllocation); if none meets F1–F3 with the count, the rule is not
//        applied (FastMotionResult::applied).
// The objective is the stepped error over the whole interval, the span included, so the span
// is as short as Eq. (3) allows (the paper widens the maximum segment only until Eq. (3)
// holds). Fast intervals use this rule in either spacing mode: the techniques are a spacing
// of their own. The first pass is calibrated on a start of the rule's own shape rather than
// on evenly spaced frames: the span around k_h of least stepped cost whose chord share, with
// every frame outside it drawn, exceeds the omission share, and the other in-betweens evenly
// spaced by F4. From evenly spaced frames the chord model's totals are far from any placement
// the rule accepts (the span's chord stands in for a long stretch of the path): measured on
// the shared clips' fast intervals, 05_02's [653, 913] with 15 in-betweens then meets the rule
// at its third grid pass, at more than twice the time, and from this start at its first; the
// placements of the 56 intervals whose frames the start changes have a 6% lower stepped error
// (geometric mean; 52 lower, 4 higher by at most 13%), and one fast interval the rule could
// not place from even frames it places.
#pragma once

#include "monaca/partition.hpp"
#include "monaca/types.hpp"

#include <vector>

namespace monaca {

struct FastMotionSettings {
    /// Apply the fast-motion techniques to intervals detected as fast.
    bool enabled = true;
    /// Detection (decision; the paper says only "a peak speed above a constant"): an interval
    /// is fast when its peak 3D speed is at least `threshold` × the clip's reference speed,
    /// range [0, 1], and at least `min_speed` character heights per second, range [0, 1000].
    /// The second condition keeps a walk's quickest step from counting as a fast action. The
    /// reference is the 99th percentile of S over the clip (or the take), not its maximum
    /// (issue 16: one glitch frame sets the maximum); on the shared takes it is 0.78–1.0 of
    /// the maximum and no interval changes its verdict.
    double threshold = 0.75;
    double min_speed = 1.5;
    /// Eq. (3): the omitted segment's share of D must exceed this; range [0, 1).
    double omission = 0.5;
    /// Obake drawings per omitted span, range [0, 4].
    int obake = 1;
    void validate() const;  ///< SettingsError naming "fast.threshold", "fast.omission", …
};

/// The percentile of S that is a clip's reference speed for the fast test.
constexpr double kFastReferencePercentile = 99.0;

/// The reference speed of frames [first, last] of `speed`: its kFastReferencePercentile-th
/// percentile (0 for an empty range). O(n).
double fast_reference_speed(const std::vector<double>& speed, FrameRange frames);

/// Whether an interval [first, last] of the clip is fast by the settings' rule. `speed` is
/// the per-frame 3D speed S of the clip in units/s, `height` is H; the reference is
/// fast_reference_speed over the whole of `speed`.
bool is_fast_interval(const std::vector<double>& speed, FrameRange interval, double height,
                      const FastMotionSettings& settings);
/// The same with the clip's reference speed given: for testing every interval of a clip
/// without a pass over the whole clip each time (that pass made the pipeline's fast test
/// O(frames × intervals): a second at an hour-long capture).
bool is_fast_interval(const std::vector<double>& speed, FrameRange interval, double height,
                      const FastMotionSettings& settings, double reference);

struct FastMotionResult {
    std::vector<int> frames;        ///< local frames 0 = L_0 < … < L_m = N of the non-obake drawings
    std::vector<double> distances;  ///< D per segment of `frames` (Algorithm 1), Σ = 1
    FrameRange omitted;             ///< local frames [a, b] of the omitted span (a, b are drawings)
    int omitted_segment = 0;        ///< index of the segment [a, b] in `frames`
    std::vector<int> obake;         ///< local frames of obake, strictly inside (a, b), increasing
    double omitted_share = 0.0;     ///< D of the omitted segment (Eq. (3)'s left side)
    int count = 0;                  ///< in-betweens (obake not counted), and the number asked
    int requested = 0;
    Relaxation relaxation = Relaxation::None;
    bool conditions = true;         ///< F1–F3 hold on `distances`
    /// False when no placement of the `count` in-betweens meets F1–F3 (no span around k_h
    /// reaches Eq. (3)'s share on the curves through its ends with that many drawings, as in a
    /// motion of even speed, which is no burst to omit): the interval is then drawn as an
    /// ordinary one (the pipeline says so) rather than with fewer drawings around a long
    /// omission. The fast techniques are the paper's emphasis of a burst, so they are what
    /// gives way, not the count.
    bool applied = true;
    int passes = 0;                 ///< solver passes (partition.hpp)
    double margin = 0.0;
};

/// Applies (a)–(c) to one interval's 2D trajectories (local frames 0..N) with `count`
/// in-betweens (the obake come on top): the solver places the drawings under F1–F4, then
/// the obake are chosen like Eq. (2): the frame of the span farthest from both its ends,
/// recursively in the widest remaining gap. `applied` says whether it could. `fastest` < 0: k_h = fastest_frame(interval).
/// Throws SettingsError for invalid settings, InputError for fewer than two frames.
FastMotionResult apply_fast_motion(const Positions2D& interval, int count, const FastMotionSettings& settings,
                                   const InbetweenSettings& inbetween_settings,
                                   const std::vector<double>& weights = {}, int fastest = -1);

}  // namespace monaca
