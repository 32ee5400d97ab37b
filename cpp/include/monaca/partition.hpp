// In-between placement inside one key interval (spec §3.5, paper §5.2 and Eq. (2)): the
// solver of tsume-wari and kin-tou-wari spacing. D and the conditions are distance.hpp's
// (Algorithm 1); the automatic count is inbetween_count.hpp's; fast intervals go through the
// same solver with their own conditions (fast_motion.hpp).
//
// The solver (spec §3.5 "Solver", a decision beyond the paper's greedy Algorithm 2):
//
//   Constraints on D per segment s = 0..n of the placement 0 = L_0 < L_1 < … < L_{n+1} = N,
//   with h the segment containing k_h (L_h < k_h ≤ L_{h+1}):
//     tsume  (C1, C2) D_0 ≤ … ≤ D_h ≥ … ≥ D_n, and the not-extreme bound of Eq. (2):
//            max(D_s, D_{s+1}) ≤ r · min(D_s, D_{s+1}) for every adjacent pair
//            (r = max_adjacent_ratio; the paper: "極端な距離差にならない範囲内で");
//     even   none (its objective equalizes D);
//     fast   fast_motion.hpp.
//   Objective: tsume and fast minimize the stepped reconstruction error Σ_k |C(k) − C(L(k))|²
//     over the interval's frames and every joint, L(k) the drawing at the nearer end of k's
//     segment in source time: what a viewer of the held drawings sees (quality.py's stepped
//     DTW error is at most this); even minimizes Σ_s D_s², which for Σ D = 1 is least when
//     every D_s is equal.
//   Method: an exact dynamic programme over the segments (i, j) of a surrogate D̃, additive
//     over segments: D̃(i, j) = Σ_j w_j · len_j(i, j) with len the segment's chord
//     (Catmull-Rom, linear) or its natural cubic under the calibrating spline's curvature,
//     w_j = W_j / (T_j Σ W) with T_j the same model's total over a calibrating placement
//     (placement.cpp), first the evenly spaced frames (the fast rule: its own start,
//     fast_motion.hpp). The constraints bound D̃ of a segment by a window around its
//     neighbour's, so each state's best predecessor is a sliding-window minimum.
//   Verdict on the exact D: every result is checked on Algorithm 1's D of its own curves.
//     Every inequality carries a margin μ: Catmull-Rom and linear pass first with μ = 2%
//     (their chord surrogate is within 1.9% of D at the shared clips' solutions), the
//     natural cubic with none. When the check fails, the surrogate is calibrated on the
//     failed placement and solved again (the natural cubic twice), then solved with margins
//     μ = 2%, 5%, 10%, 20%; measured on the shared clips, every Catmull-Rom case passes by
//     the first calibration.
//   Relaxation (spec §3.5, in this order): when no placement of n in-betweens passes, n is
//     lowered to the largest count that does (a held key is what an animator draws); the
//     result records the requested count and why (Relaxation). n = 0 always passes.
//   Complexity: with G candidate frames and segments of at most B frames, the tables cost
//     O(G·B·J) and each pass O(n·G·B) time and O(n·G·B) memory (2 bytes a state). A count
//     is solved exactly over every placement (G = N + 1, B = N) when its (n + 1)·N·(N + 1)
//     states fit 3·10⁶ (the fast rule: three times as many states), e.g. N ≤ 321 frames with
//     28 in-betweens, N ≤ 547 with 9. Up to 6·10⁶ states every frame still fits, but the
//     first attempt takes every second frame, with tsume segments of at most 8 times the
//     mean segment (the fast rule's omitted span is long by design), and refines at every
//     frame within three of its knots (exact over those windows); every frame and length
//     gets its turn only if no placement passes there. Beyond 6·10⁶, candidates are every g-th frame, the smallest g that fits,
//     refined within g − 1 of the knots. Only where even a grid does not fit (hundreds of
//     in-betweens in one interval) are segments limited to a band of at least 8 times the
//     mean segment. Measured on the 119 intervals dumped from the shared clips with 2 or more
//     in-betweens: the coarse first attempt changes 4 of them, their stepped error by 0–10%
//     (the total by 0.05%, each still below even spacing's); 05_02's 432-frame interval with
//     28 in-betweens takes a fifth of the time it takes at every frame.
#pragma once

#include "monaca/curves.hpp"
#include "monaca/distance.hpp"
#include "monaca/types.hpp"

#include <limits>
#include <string>
#include <vector>

namespace monaca {

/// The two spacing modes of cel in-betweening (paper §5, spec §3.5).
enum class Spacing {
    /// "tsume-wari": the segment containing the fastest frame is the longest and the spacing
    /// shrinks toward both keys (conditions C1, C2) without extreme jumps.
    Tsume,
    /// "kin-tou-wari": every segment has the same D as far as whole frames allow.
    Even,
};
/// "tsume", "even": the names settings, the bindings and the schedule file use.
const char* to_string(Spacing spacing);
/// The inverse of to_string; throws SettingsError naming `parameter` for an unknown name.
Spacing spacing_from_string(const std::string& name, const char* parameter = "inbetweens.spacing");

/// Settings of the in-between stage (spec §3.5). Every distance is relative to H.
struct InbetweenSettings {
    /// The curve rebuilt through the chosen frames (paper §5.1). Default Catmull-Rom (no
    /// cusps or self-intersections), as the conversion's; natural cubic is the paper's
    /// "highly exaggerating" choice.
    CurveType curve = CurveType::CatmullRom;
    /// Spacing mode. Default tsume-wari.
    Spacing spacing = Spacing::Tsume;
    /// Number of in-betweens per interval; −1 = automatic by DTW (spec §3.5). Range
    /// [−1, 100000]. A fixed count above N − 1 (an interval of N frame steps has only N − 1
    /// free frames) is an error at the call, naming "inbetweens.count".
    int count = -1;
    /// Automatic count: the smallest count whose DTW error is at most this
    /// (inbetween_count.hpp). Range [1e-6, 1]. Default 0.005 H (about 8 mm on a 1.7 m
    /// character).
    double dtw_threshold = 0.005;
    /// Sakoe–Chiba band of the DTW in frames (0 = exact, no band). Range [0, 100000].
    int dtw_window = 0;
    /// Eq. (2)'s "not extreme" bound: no two adjacent segments whose D differ by more than
    /// this ratio. Range [1, 1000]. Default 3.
    double max_adjacent_ratio = 3.0;
    /// An interval whose every joint's 2D path (sum of frame-to-frame displacements) is at
    /// most this is still: it gets no in-between under the automatic count and its frames
    /// are evenly spaced. Range [0, 1]. Default 1e-3 H.
    double still_threshold = 1e-3;
    /// Even mode: the segments' D count as equal when max D ≤ (1 + even_tolerance) · min D.
    /// Range [0.001, 1]. Default 0.1.
    double even_tolerance = 0.1;

    /// Throws SettingsError naming "inbetweens.<field>" and its range.
    void validate() const;
};

/// Why a result has fewer in-betweens than asked (spec §3.5 relaxation order).
enum class Relaxation {
    None,             ///< the requested count
    Fewer,            ///< no placement of the requested count meets the conditions on D
    Budget,           ///< the requested count does not fit the solver's budgets
    FreeAllocation,   ///< fast motion: the duration-proportional split was dropped to meet them
};
/// "none", "fewer", "budget", "free_allocation".
const char* to_string(Relaxation relaxation);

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
    /// n, the number of in-betweens, and the number asked for (fixed, or the automatic
    /// count's choice) before any relaxation.
    int count = 0;
    int requested = 0;
    Relaxation relaxation = Relaxation::None;
    Spacing spacing = Spacing::Tsume;
    /// Every joint's path is at most still_threshold (D uniform, frames evenly spaced).
    bool still = false;
    /// Conditions C1 and C2 on `distances` (reported in both spacing modes), the largest
    /// adjacent ratio of `distances` and whether it is within max_adjacent_ratio.
    bool c1 = true;
    bool c2 = true;
    double adjacent_ratio = 1.0;
    bool ratio_ok = true;
    /// RMS of the stepped reconstruction error the solver minimizes (see the file comment),
    /// sqrt(cost / ((N + 1) J)), units of H.
    double stepped_error = 0.0;
    /// Even: max D / min D − 1, and whether it is within even_tolerance.
    double even_spread = 0.0;
    bool even_ok = true;
    /// choose_inbetweens with the automatic count: the DTW error of `frames`; NaN otherwise.
    double dtw_error = std::numeric_limits<double>::quiet_NaN();
    /// The count was limited by the caller's slots (max_count) or by N − 1 before the DTW
    /// error reached the threshold (or, for a fixed count, the count was above max_count).
    bool cap_hit = false;
    /// How it was found: programme passes, the margin μ of the accepted pass, and its
    /// resolution (candidates every `grid` frames, segments of at most `band` frames).
    int passes = 0;
    double margin = 0.0;
    int grid = 1;
    int band = 0;
    /// Inner chosen frames (the in-betweens alone).
    std::vector<int> inbetweens() const {
        return frames.size() < 2 ? std::vector<int>{} : std::vector<int>(frames.begin() + 1, frames.end() - 1);
    }
};

/// Tsume-wari with `count` in-betweens (see the file comment). `fastest` < 0: k_h =
/// fastest_frame(interval). A still interval gets evenly spaced frames. Throws SettingsError
/// ("inbetweens.count") for a count outside [0, N − 1], and for bad settings or weights.
InbetweenResult partition_tsume(const Positions2D& interval, int count, const InbetweenSettings& settings = {},
                                const std::vector<double>& weights = {}, int fastest = -1);

/// The result fields of a given placement `frames` (0 … N, strictly increasing) with the
/// settings' curve and spacing: D, C1/C2, the adjacent ratio, the stepped error. What the
/// pipeline records for the baselines' frames and for fast intervals.
InbetweenResult measure_inbetweens(const Positions2D& interval, const std::vector<int>& frames,
                                   const InbetweenSettings& settings = {}, const std::vector<double>& weights = {},
                                   int fastest = -1);

/// Kin-tou-wari with `count` in-betweens: equal D as far as whole frames allow.
InbetweenResult partition_even(const Positions2D& interval, int count, const InbetweenSettings& settings = {},
                               const std::vector<double>& weights = {}, int fastest = -1);

}  // namespace monaca
