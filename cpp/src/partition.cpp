// The in-between solver's verdict loop and relaxation (partition.hpp's file comment), and the
// public tsume / even entry points. The dynamic programme itself is placement.cpp.
#include "monaca/partition.hpp"

#include "monaca/baselines.hpp"
#include "monaca/error.hpp"

#include "kernel.hpp"
#include "placement.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <iterator>
#include <sstream>

namespace monaca {

const char* to_string(Spacing spacing) {
    switch (spacing) {
        case Spacing::Tsume: return "tsume";
        case Spacing::Even: return "even";
    }
    return "unknown";
}

Spacing spacing_from_string(const std::string& name, const char* parameter) {
    for (Spacing s : {Spacing::Tsume, Spacing::Even})
        if (name == to_string(s)) return s;
    throw SettingsError(parameter, "unknown spacing '" + name + "'; expected tsume or even");
}

const char* to_string(Relaxation r) {
    switch (r) {
        case Relaxation::None: return "none";
        case Relaxation::Fewer: return "fewer";
        case Relaxation::Budget: return "budget";
        case Relaxation::FreeAllocation: return "free_allocation";
    }
    return "unknown";
}

void InbetweenSettings::validate() const {
    detail::check_rows(*this);
}

namespace detail {

namespace {

double spread(const std::vector<double>& D) {
    if (D.empty()) return 0.0;
    const auto [lo, hi] = std::minmax_element(D.begin(), D.end());
    if (*hi <= kDistanceTolerance) return 0.0;
    return *lo > 0.0 ? *hi / *lo - 1.0 : std::numeric_limits<double>::infinity();
}

// Even spacing enumerates every placement when there are at most this many.
constexpr double kEnumerated = 5000.0;

// Window passes after a grid pass (each costs about one grid pass over n·(2w + 1) frames).
constexpr int kRefineRounds = 4;

// The states of a first, coarse attempt (solve_count, partition.hpp "Complexity"): 05_02's
// 432-frame interval with 28 in-betweens, 5.4·10⁶ states at every frame and two passes there,
// is solved on every second frame with its windows in a fifth of the time.
constexpr double kQuickStates = 3e6;

// Attempts (partition.hpp): the first pass; then, calibrated on the failed placement, once
// more (twice for the natural cubic, whose model depends most on the placement), then with
// larger margins. `curve`: recalibrate with the curve's own model (placement.cpp), else with
// chords.
struct Attempt {
    bool recalibrate, curve;
    double margin;
};
// The first chord pass's margin: adjacent D of a long tsume interval rise by a few percent a
// segment, so a surrogate error of that size reorders them and a pass without a margin
// fails the verdict there (05_02's 892-frame interval with 40 in-betweens: a whole second
// grid pass, a third of its cost); with 2%, all 111 intervals dumped from the shared clips
// pass at once, at the same stepped error.
constexpr double kFirstChordMargin = 0.02;
// Catmull-Rom and linear: chords, calibrated on the failed placement next, the curve model
// only after that. The first pass's margin is first_pass_margin's, then 2% at once, since
// the chord surrogate is within 1.9% of D at the shared clips' solutions. The natural cubic
// models the spline throughout, without a margin until calibrated twice.
constexpr Attempt kChordAttempts[] = {{false, false, kFirstChordMargin}, {true, false, 0.02}, {true, true, 0.02},
                                      {true, true, 0.05},                {true, true, 0.1},   {true, true, 0.2}};
constexpr Attempt kSplineAttempts[] = {{false, true, 0.0},  {true, true, 0.0}, {true, true, 0.0}, {true, true, 0.02},
                                       {true, true, 0.05}, {true, true, 0.1}, {true, true, 0.2}};

bool within_ratio(double a, double b, double r) {
    const double lo = std::min(a, b), hi = std::max(a, b);
    return hi <= kDistanceTolerance || hi <= r * lo * (1.0 + 1e-9);
}

std::vector<int> evenly_spaced(int N, int n) {
    std::vector<int> L{0};
    if (n > 0)
        for (int f : downsample_frames(0, N, n)) L.push_back(f);
    L.push_back(N);
    return L;
}

// No margin where the surrogate is proportional to D, so that the verdict cannot fail and the
// programme is exact over every placement: one weighted joint on linear curves (D is its
// polyline length over the total). The natural cubic's first pass has none either
// (kSplineAttempts).
double first_pass_margin(CurveType curve, const std::vector<double>& W, int joints) {
    if (curve == CurveType::NaturalCubic) return kSplineAttempts[0].margin;
    const long weighted = W.empty() ? joints : std::count_if(W.begin(), W.end(), [](double w) { return w > 0.0; });
    return curve == CurveType::Linear && weighted <= 1 ? 0.0 : kChordAttempts[0].margin;
}

}  // namespace

// Kin-tou-wari (spec §3.5): equal D as far as whole frames allow. Exact by enumeration when
// the interval has at most kEnumerated placements of n. Otherwise its criterion, max/min, is
// not additive and D's landscape has several basins when segments are long, so: passes from
// three starts (the chord model on the evenly spaced frames, the curve model on them and on
// the raw path's quantiles), each recalibrated on its placement until it repeats; the most
// even placement is then polished on the exact D by coordinate descent (D of an upsampled
// capture is jagged frame to frame, so each in-between scans a mean segment either side).
// The count is kept; even_ok reports the tolerance.
Solved solve_even(PlacementSolver& solver, JointCurves& curves, const std::vector<double>& W, const SpacingRule& rule,
                  int n, double even_tolerance) {
    const int N = solver.steps();
    Solved out;
    out.requested = out.count = n;
    Placement best;
    std::vector<double> best_D;
    double best_spread = std::numeric_limits<double>::infinity();
    // Few placements (few in-betweens in a short interval: its segments are long, and their D
    // furthest from any model and jagged frame to frame in upsampled captures): all of them,
    // on the exact D.
    double placements = 1.0;
    for (int k = 0; k < n; ++k) placements = placements * (N - 1 - k) / (k + 1);
    if (placements <= kEnumerated) {
        std::vector<int> L(static_cast<std::size_t>(n) + 2, 0);
        L.back() = N;
        std::function<void(int, int)> place = [&](int k, int from) {
            if (k > n) {
                std::vector<double> D = curves.distances(L, W);
                if (spread(D) < best_spread) {
                    best_spread = spread(D);
                    best.frames = L;
                    best_D = std::move(D);
                }
                return;
            }
            for (int f = from; f <= N - 1 - (n - k); ++f) {
                L[static_cast<std::size_t>(k)] = f;
                place(k + 1, f + 1);
            }
        };
        place(1, 1);
        out.placement = best;
        out.distances = std::move(best_D);
        out.meets = best_spread <= even_tolerance;
        out.stepped_cost = solver.stepped_cost(best.frames);
        out.band = N;
        return out;
    }
    for (int start = 0; start < 3; ++start) {
        solver.calibrate(start == 2 ? solver.path_quantiles(n) : evenly_spaced(N, n), start > 0);
        Placement last;
        for (int round = 0; round < 3; ++round) {
            if (round > 0) solver.calibrate(last.frames, true);
            if (!solver.begin(rule, n + 1, 0.0)) break;
            solver.extend(n + 1);
            ++out.passes;
            Placement p;
            if (!solver.placement(n, p)) break;
            const bool repeated = p.frames == last.frames;
            last = p;
            std::vector<double> D = curves.distances(last.frames, W);
            if (spread(D) < best_spread) {
                best_spread = spread(D);
                best = last;
                best_D = std::move(D);
                out.grid = solver.grid();
                out.band = solver.band();
            }
            if (repeated) break;
        }
    }
    if (best.frames.empty()) {
        best.frames = evenly_spaced(N, n);
        best_D = curves.distances(best.frames, W);
        best_spread = spread(best_D);
    }
    // Coordinate descent on the exact D: each in-between in turn to the best frame within a
    // mean segment of where it is, by Σ ((n + 1) D_s − 1)^4 (smooth, and self-normalized as
    // the exact D sums to 1; the spread max/min itself has plateaus where no single move
    // helps), sweeps until one changes nothing (each accepted move lowers it, so it ends; at
    // most 2n + 2 sweeps). The spread is what is kept and reported.
    const auto deviation = [n](const std::vector<double>& D) {
        double v = 0.0;
        for (double d : D) {
            const double x = (n + 1) * d - 1.0;
            v += x * x * x * x;
        }
        return v;
    };
    const int reach = std::max(1, N / (n + 1));
    Placement walk = best;
    double walk_dev = deviation(best_D);
    for (int sweep = 0; sweep < 2 * n + 2; ++sweep) {
        bool moved = false;
        for (int i = 1; i <= n; ++i) {
            std::vector<int> trial = walk.frames;
            const std::size_t u = static_cast<std::size_t>(i);
            const int lo = std::max(walk.frames[u - 1] + 1, walk.frames[u] - reach);
            const int hi = std::min(walk.frames[u + 1] - 1, walk.frames[u] + reach);
            for (int f = lo; f <= hi; ++f) {
                if (f == walk.frames[u]) continue;
                trial[u] = f;
                std::vector<double> D = curves.distances(trial, W);
                const double dev = deviation(D);
                if (dev < walk_dev - 1e-15) {
                    walk_dev = dev;
                    walk.frames = trial;
                    moved = true;
                    if (spread(D) < best_spread) {
                        best_spread = spread(D);
                        best.frames = trial;
                        best_D = std::move(D);
                    }
                }
            }
        }
        if (!moved) break;
    }
    out.placement = best;
    out.distances = std::move(best_D);
    out.meets = best_spread <= even_tolerance;
    out.stepped_cost = solver.stepped_cost(best.frames);
    if (out.band == 0) out.band = N;
    return out;
}

bool meets_rule(const SpacingRule& rule, const Placement& p, const std::vector<double>& D, double even_tolerance) {
    const int m = static_cast<int>(D.size());
    switch (rule.kind) {
        case SpacingRule::Kind::Even: return spread(D) <= even_tolerance;
        case SpacingRule::Kind::Tsume: {
            if (!spacing_conditions(D, segment_of(p.frames, rule.fastest))) return false;
            for (int s = 0; s + 1 < m; ++s)
                if (!within_ratio(D[s], D[s + 1], rule.max_ratio)) return false;
            return true;
        }
        case SpacingRule::Kind::Fast: {
            const int h = p.span;
            if (h < 0 || h >= m) return false;
            if (!(p.frames[h] < rule.fastest && rule.fastest <= p.frames[h + 1])) return false;
            if (!(D[h] > rule.omission)) return false;
            if (h > 0 && D[h - 1] > D[h] + kDistanceTolerance) return false;
            if (h + 1 < m && D[h + 1] > D[h] + kDistanceTolerance) return false;
            // Both parts decelerate in time (tame into the span, tsume into the end key).
            for (int s = 0; s + 1 < m; ++s) {
                if (s == h - 1 || s == h) continue;  // pairs across the span's ends
                if (D[s + 1] > D[s] + kDistanceTolerance) return false;
                if (!within_ratio(D[s], D[s + 1], rule.max_ratio)) return false;
            }
            return true;
        }
    }
    return false;
}

Solved solve_count(PlacementSolver& solver, JointCurves& curves, const std::vector<double>& W, const SpacingRule& rule,
                   int n, double even_tolerance, bool use_pass, bool relax) {
    const int N = solver.steps();
    const int phases = rule.kind == SpacingRule::Kind::Fast ? 3 : 1;
    Solved out;
    out.requested = n;
    auto finish = [&](const Placement& p, std::vector<double> D, int count) {
        out.placement = p;
        out.distances = std::move(D);
        out.count = count;
        out.stepped_cost = solver.stepped_cost(p.frames);
        if (out.band == 0) {
            out.grid = solver.grid();
            out.band = solver.band();
        }
        return out;
    };
    if (n == 0) {
        Placement p{{0, N}, rule.kind == SpacingRule::Kind::Fast ? 0 : -1};
        std::vector<double> D{1.0};
        out.meets = meets_rule(rule, p, D, even_tolerance);
        out.grid = 1;
        out.band = N;
        return finish(p, D, 0);
    }
    if (!solver.fits(n + 1, phases)) {
        // The count does not fit the budgets: the largest that does (fits is monotone in n).
        int lo = 0, hi = n;
        while (hi - lo > 1) {
            const int mid = (lo + hi) / 2;
            (solver.fits(mid + 1, phases) ? lo : hi) = mid;
        }
        Solved s = solve_count(solver, curves, W, rule, lo, even_tolerance, false, relax);
        s.requested = n;
        if (s.relaxation == Relaxation::None) s.relaxation = Relaxation::Budget;
        return s;
    }

    if (rule.kind == SpacingRule::Kind::Even) return solve_even(solver, curves, W, rule, n, even_tolerance);
    // Coarse first: where a pass at every frame fits kStateBudget but not kQuickStates, the
    // count is solved on the grid that fits the latter (with its window refinement); only if
    // no placement passes there does every frame get its turn, before any relaxation.
    int quick_passes = 0;
    if (!use_pass && solver.coarser(kQuickStates, n + 1, phases) && solver.exact_at(n + 1, phases)) {
        solver.set_state_budget(kQuickStates);
        solver.set_banded(rule.kind == SpacingRule::Kind::Tsume);
        Solved quick = solve_count(solver, curves, W, rule, n, even_tolerance, false, false);
        solver.set_state_budget(kStateBudget);
        solver.set_banded(false);
        if (quick.meets && quick.count == n && quick.relaxation == Relaxation::None) return quick;
        quick_passes = quick.passes;
    }
    out.passes = quick_passes;
    const bool spline = curves.curve() == CurveType::NaturalCubic;
    const Attempt* attempts = spline ? kSplineAttempts : kChordAttempts;
    const int n_attempts = spline ? static_cast<int>(std::size(kSplineAttempts)) : static_cast<int>(std::size(kChordAttempts));
    const double first_margin = first_pass_margin(curves.curve(), W, curves.joints());
    const bool reuse = use_pass && solver.layers() >= n + 1 && solver.same_resolution(n + 1);
    // A reused pass (the automatic count's, with no margin: the count is read off the
    // programme's own placements) is the first attempt, with its margin.
    const auto margin_of = [&](int a) { return a > 0 ? attempts[a].margin : reuse ? solver.margin() : first_margin; };

    // The first pass models the natural cubic as a spline from the start (its segments are far
    // from their chords); Catmull-Rom and linear start on chords; every recalibration models
    // the curve. The fast rule's first calibration is its own start (fast_motion.hpp).
    if (!reuse) {
        std::vector<int> start;
        if (rule.kind == SpacingRule::Kind::Fast) start = solver.fast_start(rule, n, first_margin);
        solver.calibrate(start.empty() ? evenly_spaced(N, n) : start, spline);
    }
    Placement last;
    bool have_pass = reuse;
    for (int a = 0; a < n_attempts; ++a) {
        if (a > 0 || !reuse) {
            if (attempts[a].recalibrate) {
                if (last.frames.empty()) break;  // no placement on the surrogate: margins cannot help
                solver.calibrate(last.frames, attempts[a].curve);
            }
            if (!solver.begin(rule, n + 1, margin_of(a))) break;
            solver.extend(n + 1);
            ++out.passes;
            have_pass = true;
        }
        if (!solver.placement(n, last)) {
            last.frames.clear();
            break;
        }
        out.grid = solver.grid();
        out.band = solver.band();
        std::vector<double> D = curves.distances(last.frames, W);
        if (!meets_rule(rule, last, D, even_tolerance)) continue;
        // On a grid: refine at every frame within a grid step of its solution, and again
        // around each refinement until it stops moving (each window pass is exact over its
        // windows, which hold the previous placement, so the objective never rises); a
        // refinement is kept when its exact D passes too.
        // The coarse first attempt's windows reach a whole grid step past the next knot (on
        // 05_02's 432-frame interval: half the stepped-error gap to every frame's solution).
        const int window = solver.state_budget() < kStateBudget ? 2 * solver.grid() - 1 : solver.grid() - 1;
        for (int round = 0; window > 0 && round < kRefineRounds; ++round) {
            if (!solver.refine(rule, last, margin_of(a), window)) break;
            ++out.passes;
            Placement fine;
            if (!solver.placement(n, fine) || fine.frames == last.frames) break;
            std::vector<double> fine_D = curves.distances(fine.frames, W);
            if (!meets_rule(rule, fine, fine_D, even_tolerance)) break;
            last = std::move(fine);
            D = std::move(fine_D);
        }
        out.margin = margin_of(a);
        return finish(last, std::move(D), n);
    }
    if (rule.kind == SpacingRule::Kind::Fast && rule.allocation >= 0) {
        SpacingRule free = rule;
        free.allocation = -1;
        Solved s = solve_count(solver, curves, W, free, n, even_tolerance, false, relax);
        s.passes += out.passes;
        if (s.count == n && s.meets) s.relaxation = Relaxation::FreeAllocation;
        return s;
    }
    if (!relax) {
        out.meets = false;
        return out;
    }
    // Fewer in-betweens. A lower bound first: the largest count the last pass places so that
    // the exact D passes (n = 0 always does). Then each count from n − 1 down to it, solved as
    // above, four of them, and bisection on the count below those. Feasibility is not
    // monotone in the count (a count may fail where a larger one passes), so the nearest
    // counts are tried one by one. Bounded by 4 + log2(n) solves.
    Placement low{{0, N}, rule.kind == SpacingRule::Kind::Fast ? 0 : -1};
    std::vector<double> low_D{1.0};
    int lo = 0;
    if (have_pass)
        for (int k = n - 1; k >= 1; --k) {
            Placement p;
            if (!solver.placement(k, p)) continue;
            std::vector<double> D = curves.distances(p.frames, W);
            if (meets_rule(rule, p, D, even_tolerance)) {
                lo = k;
                low = p;
                low_D = std::move(D);
                break;
            }
        }
    Solved fewer = finish(low, std::move(low_D), lo);
    const auto take = [&](Solved s, int spent) {
        s.passes = spent;
        s.requested = n;
        s.relaxation = Relaxation::Fewer;
        return s;
    };
    int spent = out.passes;
    int hi = n;
    for (int k = n - 1; k > lo && k > n - 5; --k, hi = k + 1) {
        Solved s = solve_count(solver, curves, W, rule, k, even_tolerance, false, false);
        spent += s.passes;
        if (s.meets) return take(std::move(s), spent);
    }
    while (hi - lo > 1) {
        const int mid = (lo + hi) / 2;
        Solved s = solve_count(solver, curves, W, rule, mid, even_tolerance, false, false);
        spent += s.passes;
        if (s.meets) {
            lo = mid;
            fewer = std::move(s);
        } else {
            hi = mid;
        }
    }
    return take(std::move(fewer), spent);
}

}  // namespace detail

using namespace detail;

namespace {

void check_count(int count, int N) {
    if (count < 0 || count > N - 1) {
        std::ostringstream os;
        os << "value " << count << " is outside the allowed range [0, " << std::max(0, N - 1)
           << "]: an interval of " << N << " frame steps has " << std::max(0, N - 1) << " frames between its keys";
        throw SettingsError("inbetweens.count", os.str());
    }
}

}  // namespace

namespace detail {

bool is_still(const Positions2D& interval, double threshold) {
    for (int j = 0; j < interval.num_joints; ++j) {
        double path = 0.0;
        for (int k = 1; k < interval.num_frames; ++k) path += glm::length(interval.at(k, j) - interval.at(k - 1, j));
        if (path > threshold) return false;
    }
    return true;
}

InbetweenResult make_result(const Solved& s, const Positions2D& interval, const InbetweenSettings& settings, int kh,
                            bool still) {
    InbetweenResult r;
    r.frames = s.placement.frames;
    r.distances = s.distances;
    r.fastest_frame = kh;
    r.fastest_segment = segment_of(r.frames, kh);
    r.count = s.count;
    r.requested = s.requested;
    r.relaxation = s.relaxation;
    r.spacing = settings.spacing;
    r.still = still;
    spacing_conditions(r.distances, r.fastest_segment, &r.c1, &r.c2);
    r.adjacent_ratio = adjacent_ratio(r.distances);
    r.ratio_ok = r.adjacent_ratio <= settings.max_adjacent_ratio * (1.0 + 1e-9);
    r.stepped_error = std::sqrt(s.stepped_cost / (static_cast<double>(interval.num_frames) * interval.num_joints));
    r.even_spread = still ? 0.0 : spread(r.distances);
    r.even_ok = r.even_spread <= settings.even_tolerance;
    r.passes = s.passes;
    r.margin = s.margin;
    r.grid = s.grid;
    r.band = s.band;
    return r;
}

InbetweenResult measured_result(const Positions2D& interval, const std::vector<int>& frames, std::vector<double> D,
                                double stepped_cost, const InbetweenSettings& settings, int kh, bool still) {
    Solved s;
    s.placement.frames = frames;
    s.count = s.requested = static_cast<int>(frames.size()) - 2;
    s.distances = std::move(D);
    s.band = interval.num_frames - 1;
    s.stepped_cost = stepped_cost;
    return make_result(s, interval, settings, kh, still);
}

InbetweenResult still_result(const Positions2D& interval, int n, const InbetweenSettings& settings, int kh) {
    Solved s;
    const int N = interval.num_frames - 1;
    s.placement.frames = evenly_spaced(N, n);
    s.distances.assign(static_cast<std::size_t>(n) + 1, 1.0 / (n + 1));
    s.count = s.requested = n;
    s.band = N;
    return make_result(s, interval, settings, kh, true);
}

}  // namespace detail

namespace {

InbetweenResult partition(const Positions2D& interval, int count, const InbetweenSettings& settings,
                          const std::vector<double>& weights, int fastest, Spacing spacing) {
    InbetweenSettings s = settings;
    s.spacing = spacing;
    s.validate();
    check_interval(interval);
    const int N = interval.num_frames - 1;
    check_count(count, N);
    const std::vector<double> W = checked_weights(interval, weights);
    const int kh = checked_fastest(interval, fastest);
    if (is_still(interval, s.still_threshold)) return still_result(interval, count, s, kh);
    PlacementSolver solver(interval, W, s.curve);
    JointCurves curves(interval, s.curve, solver.identical());
    SpacingRule rule;
    rule.kind = spacing == Spacing::Even ? SpacingRule::Kind::Even : SpacingRule::Kind::Tsume;
    rule.fastest = kh;
    rule.max_ratio = s.max_adjacent_ratio;
    rule.count = count;
    return make_result(solve_count(solver, curves, W, rule, count, s.even_tolerance), interval, s, kh, false);
}

}  // namespace

InbetweenResult measure_inbetweens(const Positions2D& interval, const std::vector<int>& frames,
                                   const InbetweenSettings& settings, const std::vector<double>& weights, int fastest) {
    settings.validate();
    check_interval(interval);
    check_frames(frames, interval.num_frames - 1);
    const std::vector<double> W = checked_weights(interval, weights);
    const int kh = checked_fastest(interval, fastest);
    const bool still = is_still(interval, settings.still_threshold);
    const PlacementSolver solver(interval, W, settings.curve);
    std::vector<double> D = still ? std::vector<double>(frames.size() - 1, 1.0 / static_cast<double>(frames.size() - 1))
                                  : JointCurves(interval, settings.curve, solver.identical()).distances(frames, W);
    return detail::measured_result(interval, frames, std::move(D), solver.stepped_cost(frames), settings, kh, still);
}

InbetweenResult partition_tsume(const Positions2D& interval, int count, const InbetweenSettings& settings,
                                const std::vector<double>& weights, int fastest) {
    return partition(interval, count, settings, weights, fastest, Spacing::Tsume);
}

InbetweenResult partition_even(const Positions2D& interval, int count, const InbetweenSettings& settings,
                               const std::vector<double>& weights, int fastest) {
    return partition(interval, count, settings, weights, fastest, Spacing::Even);
}

}  // namespace monaca
