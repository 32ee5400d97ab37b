// The automatic in-between count (spec §3.5, paper §5.2: "元の曲線との近似誤差 … DTW … 閾値を
// 下回るまで中割りポーズ数を追加"): the smallest count whose curves through the chosen frames
// rebuild the interval's trajectories within the DTW threshold, and choose_inbetweens, the
// stage's entry point (a fixed count or the automatic one, then the solver of partition.hpp).
#pragma once

#include "monaca/partition.hpp"

namespace monaca {

/// The automatic count's error: the DTW distance between `interval` and
/// rebuild_trajectories(interval, frames, curve), divided by sqrt((N + 1) · J): a
/// root-mean-square joint distance per frame along the warping path, in units of H, so the
/// same threshold works for any interval length and joint count (decision).
double rebuild_error(const Positions2D& interval, const std::vector<int>& frames, CurveType curve,
                     int dtw_window = 0);

/// The count of one interval as choose_inbetweens decides it, without placing it.
struct InbetweenCount {
    int count = 0;
    /// The DTW error of the count's placement (NaN for a fixed count).
    double dtw_error = 0.0;
    /// The slots, N − 1 or the solver's budget stopped the automatic count above the
    /// threshold (or a fixed count was above max_count).
    bool cap_hit = false;
    bool still = false;
};

/// The count choose_inbetweens places (it solves the count to know it: the threshold is
/// checked on the solution). For callers that place the frames otherwise: the baselines,
/// which take MoNACA's counts (spec §4), and fast intervals (fast_motion.hpp).
InbetweenCount count_inbetweens(const Positions2D& interval, int max_count, const InbetweenSettings& settings = {},
                                const std::vector<double>& weights = {}, int fastest = -1);

/// The in-betweens of one interval as the settings ask: a fixed count (settings.count ≥ 0,
/// clipped to max_count with cap_hit set) or the automatic count. Automatic: a still
/// interval gets none; otherwise one pass of the solver over every count up to
/// min(max_count, N − 1) (`max_count` < 0: no slot limit) gives every count's placement, and
/// the count is the smallest whose rebuild_error is at most dtw_threshold, found by doubling
/// and bisection (O(log n) DTW evaluations, each pruned above the threshold's cost; the error
/// is taken as decreasing in n). That count is then solved as partition_tsume (or
/// partition_even) solves it, starting from the pass's placement; when the solution the
/// verdict accepts is above the threshold (it may differ from the pass's placement), one more
/// in-between, at most twice. Throws SettingsError for invalid settings or a fixed count
/// above N − 1.
InbetweenResult choose_inbetweens(const Positions2D& interval, int max_count, const InbetweenSettings& settings = {},
                                  const std::vector<double>& weights = {}, int fastest = -1);

}  // namespace monaca
