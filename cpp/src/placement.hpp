// The in-between solver's dynamic programme (spec §3.5 "Solver"; objective, constraints and
// complexity are stated in partition.hpp). Private: the public entry points are
// partition_tsume / partition_even (partition.hpp), choose_inbetweens (inbetween_count.hpp)
// and apply_fast_motion (fast_motion.hpp), which all place frames through this one class.
#pragma once

#include "monaca/curves.hpp"
#include "monaca/fast_motion.hpp"
#include "monaca/partition.hpp"
#include "monaca/types.hpp"

#include <algorithm>
#include <cstdint>
#include <memory>
#include <vector>

namespace monaca {
namespace detail {

/// Budget of one pass in states (layers × phases × candidates × band; 2 bytes each, so
/// 12 MB at most): a pass that does not fit with every frame a candidate takes every g-th
/// frame (PlacementSolver::begin).
constexpr double kStateBudget = 6e6;

/// What a placement must satisfy (spec §3.5).
struct SpacingRule {
    enum class Kind {
        Tsume,  ///< C1, C2 and the not-extreme bound around the segment containing k_h
        Even,   ///< no constraint; the objective is Σ D² (equal D)
        Fast,   ///< omission span (Eq. (3)), decelerating parts before and after it (tame/tsume)
    };
    Kind kind = Kind::Tsume;
    int fastest = 1;            ///< k_h in [1, N]
    double max_ratio = 3.0;     ///< not-extreme bound on adjacent D (Tsume, Fast)
    double omission = 0.5;      ///< Fast: the span's D must exceed this share
    int allocation = -1;        ///< Fast: n, for the duration-proportional split; −1 = free
    /// Even: the count whose share 1/(n + 1) every D should have (the objective
    /// Σ (D/share − 1)^8, close to the largest deviation's); −1 (the automatic count's pass
    /// over every count): Σ D².
    int count = -1;
};

/// A placement found by a pass: the local frames 0 = L_0 < … < L_{n+1} = N and, for the
/// fast rule, the index of the omitted segment.
struct Placement {
    std::vector<int> frames;
    int span = -1;
};

/// One key interval's tables and dynamic programme. Usage: calibrate() from a reference
/// placement, begin() a pass for a rule and a number of layers (segments), extend() it layer
/// by layer, read placement(n) for any n below the layers computed; calibrate again from a
/// placement found and start another pass.
class PlacementSolver {
public:
    /// `weights` W_j (empty = all 1, spec §3.4); the interval is checked by the caller.
    PlacementSolver(const Positions2D& interval, const std::vector<double>& weights, CurveType curve);

    int steps() const { return N_; }
    /// first_identical_joint of the interval (kernel.hpp), for its JointCurves.
    const std::vector<int>& identical() const { return identical_; }
    /// The frames where the weighted, per-joint normalized raw 2D path of the interval
    /// reaches s/(n + 1), s = 1..n (keys included): a start for even spacing.
    std::vector<int> path_quantiles(int n) const;
    /// A start for the fast rule (fast_motion.hpp): the span around k_h of least stepped cost
    /// whose chord share, with every frame outside it a drawing, exceeds the omission share
    /// times (1 + `margin`), and the other in-betweens evenly spaced before and after it by
    /// the allocation; empty when no span or split qualifies.
    std::vector<int> fast_start(const SpacingRule& rule, int n, double margin) const;

    /// Sets the surrogate's normalization from the curves through `frames`, and with
    /// `curve_model` its model of the curve (placement.cpp, "Surrogate").
    void calibrate(const std::vector<int>& frames, bool curve_model);

    /// Starts a pass with up to `max_layers` segments under `rule`, with the relative margin
    /// `margin` on every inequality of the rule. Chooses the candidate grid and band that
    /// fit the budgets; false when none fits (`max_layers` is then too many).
    bool begin(const SpacingRule& rule, int max_layers, double margin);
    /// A pass over every frame within ±`window` of the inner frames of `coarse` (after a grid
    /// pass: window = grid − 1), computed to all its layers; the window shrinks until the pass
    /// fits the budgets. False when none fits.
    bool refine(const SpacingRule& rule, const Placement& coarse, double margin, int window);
    /// Whether a pass of `max_layers` segments fits the budgets at all.
    bool fits(int max_layers, int phases) const;
    /// The budget in states of the passes begun from now on (kStateBudget unless set).
    void set_state_budget(double states) { state_budget_ = states; }
    double state_budget() const { return state_budget_; }
    /// With `banded`, the passes begun from now on limit segments to the band of kBandFactor
    /// × the mean segment (placement.cpp), as the budgets otherwise do only when a grid does
    /// not fit.
    void set_banded(bool banded) { banded_ = banded; }
    /// Whether a pass of `max_layers` under `state_budget` would fit, and be coarser than
    /// under the current budget.
    bool coarser(double state_budget, int max_layers, int phases) const;
    /// Whether a pass of `max_layers` under the current budget has every frame a candidate
    /// and no band (exact over every placement).
    bool exact_at(int max_layers, int phases) const;
    /// Whether a pass of `max_layers` would have the current pass's resolution.
    bool same_resolution(int max_layers) const;
    /// Computes the layers up to `layers` (≤ the pass's max_layers).
    void extend(int layers);
    int layers() const { return layers_; }
    /// The pass's optimal placement with n in-betweens (n + 1 ≤ layers()); false if none
    /// meets the rule on the surrogate.
    bool placement(int n, Placement& out) const;

    /// The pass's resolution: candidates every `grid()` frames (1 = every frame), segments
    /// at most `band()` frames long (N = no limit). Exact over all placements when both are.
    int grid() const { return g_; }
    /// The current pass's margin μ.
    double margin() const { return margin_; }
    int band() const { return std::min(N_, B_ * g_); }
    /// Σ over the interval's frames of the squared distance (every joint, units of H²) to
    /// the drawing at the nearer end of its segment: the objective of the tsume and fast rules.
    double stepped_cost(const std::vector<int>& frames) const;

private:
    using Index = std::size_t;
    /// The raw 2D path of each lane from frame 0 to each frame, path[f·lanes + q].
    std::vector<double> lane_paths() const;
    double surrogate(int fi, int fj) const;
    double lane_length(int fi, int fj, std::size_t lane) const;
    double cross_at(int f, int mid) const;
    double objective(int fi, int fj, double cross_i, double cross_j) const;
    double objective(int fi, int fj) const;
    void build_tables();
    void record_terminal();
    void index_by_end();
    bool allocation_ok(int m, int fj, int fk) const;
    bool resolution(int max_layers, int phases, int& g, int& B) const;
    bool resolution(double state_budget, int max_layers, int phases, int& g, int& B) const;
    void start(const SpacingRule& rule, int max_layers, double margin, std::vector<int> frames, int B, int g,
               bool refining);

    // The interval: positions per distinct trajectory ("lane": joints that move identically,
    // such as BVH zero-offset joints, share one), frame-major.
    int N_ = 0, lanes_ = 0;
    CurveType curve_;
    std::vector<int> identical_;
    std::vector<double> x_, y_;          // (N + 1) × lanes
    std::vector<float> xf_, yf_;         // the same less frame 0's, in single precision (surrogate)
    std::vector<double> weight_;         // Σ W_j of the lane's joints
    std::vector<double> multiplicity_;   // joints in the lane
    // Prefix sums of the objective: S1 per lane and coordinate, S2 and |C|² per frame; the
    // positions times the lane's multiplicity, and per frame f their dot products with S1 at
    // f (the frames before f) and at f + 1.
    std::vector<double> s1x_, s1y_, s2_, c2_;
    std::vector<double> wx_, wy_, at_self_, at_next_;
    // Calibration: D̃ of a segment = Σ_lanes norm · its length in the model; the curve models
    // read a field per frame and lane (natural cubic: second derivatives; Catmull-Rom:
    // tangents per grid unit).
    enum class Model { Chord, NaturalSpline, CatmullRom };
    Model model_ = Model::Chord;
    std::vector<double> norm_;
    std::vector<float> normf_;
    std::vector<double> fx_, fy_;
    std::vector<float> fxf_, fyf_;       // the same in single precision (surrogate)
    mutable std::vector<float> lane_len_;  // surrogate()'s per-lane lengths
    int calibration_ = 0;                // bumps when the calibration changes

    double state_budget_ = kStateBudget;
    bool banded_ = false;
    // The pass.
    SpacingRule rule_;
    double margin_ = 0.0;
    int g_ = 1, M_ = 0, B_ = 0, max_layers_ = 0, layers_ = 0, phases_ = 1;
    // Tables of the segments on the candidates (frame: candidate index → frame): d[j·B + o]
    // is D̃ of (j − o − 1, j) (by end), ds and obj[i·B + t] of (i, i + t + 1) (by start); per
    // j the offsets of the segments ending (in) and starting (out) there sorted by D̃; what
    // they were built for. Layer values and backpointers are indexed by start, like ds.
    // Grid passes and window passes keep tables of their own (t_ and other_, swapped), so
    // that the grid's objective, which no calibration changes, survives the window passes.
    struct Tables {
        std::vector<int> frame;
        std::vector<float> d, ds, obj;
        std::vector<std::uint16_t> in, out;
        int grid_id = 0, built_grid = -1, built_B = 0, built_calibration = -1, built_kind = -1;
        bool built_ends_only = false;
    };
    Tables t_, other_;
    int grid_ids_ = 0;
    bool window_tables_ = false;
    bool refined_ = false;
    // Layer values (current and next), backpointers per layer, best terminal per layer.
    std::vector<float> cur_, next_, by_end_;
    std::vector<std::unique_ptr<std::uint16_t[]>> back_;
    std::vector<std::size_t> back_size_;  // entries each back_ layer holds
    struct Terminal {
        float value;
        int phase, offset;
    };
    std::vector<Terminal> terminal_;
    // Work buffers of a transition.
    std::vector<float> cand_d_, cand_f_, suffix_f_;
    std::vector<int> cand_o_;
    std::vector<std::uint32_t> suffix_at_;
};

class JointCurves;

/// One count solved under a rule (the verdict loop and the relaxation order of partition.hpp).
struct Solved {
    Placement placement;
    std::vector<double> distances;  ///< exact D of the placement
    int count = 0, requested = 0;
    Relaxation relaxation = Relaxation::None;
    bool meets = true;              ///< the exact D meets the rule (even: within the tolerance)
    int passes = 0;
    double margin = 0.0;
    int grid = 1, band = 0;
    double stepped_cost = 0.0;      ///< PlacementSolver::stepped_cost of the frames
};

/// Whether exact D of `p` meets `rule` (even: max/min − 1 ≤ even_tolerance).
bool meets_rule(const SpacingRule& rule, const Placement& p, const std::vector<double>& D, double even_tolerance);

/// n in-betweens under `rule`: passes of `solver` calibrated from the evenly spaced frames
/// (the fast rule: from PlacementSolver::fast_start where it has one),
/// checked on the exact D of `curves` (weights W), recalibrated and given margins as
/// partition.hpp says, relaxed to fewer in-betweens when none passes (with `relax`;
/// otherwise `meets` is false). With `use_pass`, the solver's current pass (same rule, same
/// resolution) is the first attempt.
Solved solve_count(PlacementSolver& solver, JointCurves& curves, const std::vector<double>& W, const SpacingRule& rule,
                   int n, double even_tolerance, bool use_pass = false, bool relax = true);

/// Every joint's 2D path in the interval is at most `threshold` (spec §3.5 "still").
bool is_still(const Positions2D& interval, double threshold);
/// The public result of a solved count (conditions, ratio and stepped error re-measured).
InbetweenResult make_result(const Solved& s, const Positions2D& interval, const InbetweenSettings& settings, int kh,
                            bool still);
/// A still interval: n evenly spaced frames, D uniform.
InbetweenResult still_result(const Positions2D& interval, int n, const InbetweenSettings& settings, int kh);
/// measure_inbetweens of `frames` (partition.hpp) from their D and stepped cost (a solved
/// placement's own, when the caller has them).
InbetweenResult measured_result(const Positions2D& interval, const std::vector<int>& frames, std::vector<double> D,
                                double stepped_cost, const InbetweenSettings& settings, int kh, bool still);
/// apply_fast_motion (fast_motion.hpp); where the techniques apply and the interval is not
/// still, `measured` (if given) is set to measure_inbetweens of the result's frames, from the
/// solve's own D and stepped cost.
FastMotionResult fast_motion(const Positions2D& c, int count, const FastMotionSettings& fs, const InbetweenSettings& is,
                             const std::vector<double>& weights, int fastest, InbetweenResult* measured);

}  // namespace detail
}  // namespace monaca
