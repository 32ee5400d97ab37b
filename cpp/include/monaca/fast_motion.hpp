// Fast motion (spec §3.5, paper §5.3): (a) omission of the fastest part of an interval,
// (b) obake (ghost) drawings inside the omitted span, (c) tame/tsume — the drawings before
// and after the omitted span spaced to decelerate into and out of it.
#pragma once

#include "monaca/partition.hpp"
#include "monaca/types.hpp"

#include <optional>
#include <vector>

namespace monaca {

struct FastMotionSettings {
    /// Apply the fast-motion techniques to intervals detected as fast.
    bool enabled = true;
    /// Detection (decision; the paper says only "a peak speed above a constant"): an interval
    /// is fast when its peak 3D speed is at least `threshold` × the clip's peak speed, range
    /// [0, 1], and at least `min_speed` character heights per second, range [0, 1000]. The
    /// second condition keeps a walk's quickest step from counting as a fast action.
    double threshold = 0.75;
    double min_speed = 1.5;
    /// Eq. (3): the omitted (maximum) segment is widened until d_max / Σd > omission;
    /// range [0, 1). 0 keeps the tsume-wari partition as it is.
    double omission = 0.5;
    /// Obake drawings per omitted span, range [0, 4].
    int obake = 1;
    void validate() const;  ///< SettingsError naming "fast.threshold", "fast.omission", …
};

/// Whether an interval [first, last] of the clip is fast by the settings' rule. `speed` is
/// the per-frame 3D speed S of the clip in units/s, `height` is H.
bool is_fast_interval(const std::vector<double>& speed, FrameRange interval, double height,
                      const FastMotionSettings& settings);
/// The same with the clip's peak speed (the maximum of `speed`) given: for testing every
/// interval of a clip without a pass over the whole clip each time (that pass made the
/// pipeline's fast test O(frames × intervals): a second at an hour-long capture).
bool is_fast_interval(const std::vector<double>& speed, FrameRange interval, double height,
                      const FastMotionSettings& settings, double clip_peak);

struct FastMotionResult {
    std::vector<int> frames;        ///< local frames 0 = L_0 < … < L_m = N of the non-obake drawings
    std::vector<double> distances;  ///< D per segment of `frames` (Algorithm 1), Σ = 1
    FrameRange omitted;             ///< local frames [a, b] of the omitted span (a, b are drawings)
    int omitted_segment = 0;        ///< index of the segment [a, b] in `frames`
    std::vector<int> obake;         ///< local frames of obake, strictly inside (a, b), increasing
    double omitted_share = 0.0;     ///< D of the omitted segment (Eq. (3)'s left side)
    bool share_reached = true;      ///< Eq. (3) holds (false only if the span reached both keys)
    int layouts = 0;                ///< full re-layouts (Algorithm 2 on both sides) it took
};

/// Applies (a)–(c) to one interval's 2D trajectories (local frames 0..N) with `count`
/// in-betweens (the obake come on top). Starting from the tsume-wari maximum segment around
/// the fastest frame, the span is widened one frame at a time toward the faster neighbour
/// until Eq. (3) holds; the in-betweens not bounding the span are shared between the parts
/// before and after it in proportion to their durations (paper: "対応するフレーム長がなるべく
/// 均等に分割されるように") and placed by Algorithm 2 so that both parts decelerate in time
/// ("減速するようにツメ割り"): before the span D shrinks toward it (the motion slows into the
/// burst, "tame"), after it D shrinks toward the end key ("tsume"). Obake are chosen like Eq. (2): the frame of the span farthest
/// from both its ends, recursively in the widest remaining gap. Bounded by N widening steps.
/// `tsume` (optional) is the interval's tsume-wari partition for `count` when the caller
/// already has it (the pipeline does), so it is not computed again.
FastMotionResult apply_fast_motion(const Positions2D& interval, int count,
                                   const FastMotionSettings& settings,
                                   const InbetweenSettings& inbetween_settings,
                                   const std::vector<double>& weights = {},
                                   const InbetweenResult* tsume = nullptr);

}  // namespace monaca
