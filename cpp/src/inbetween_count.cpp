#include "monaca/inbetween_count.hpp"

#include "monaca/baselines.hpp"
#include "monaca/dtw.hpp"
#include "monaca/error.hpp"

#include "kernel.hpp"
#include "placement.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
#include <emmintrin.h>
#endif

namespace monaca {

using namespace detail;

double rebuild_error(const Positions2D& interval, const std::vector<int>& frames, CurveType curve, int dtw_window) {
    const Positions2D rebuilt = rebuild_trajectories(interval, frames, curve);
    const double d = dtw_distance(interval, rebuilt, dtw_window);
    return d / std::sqrt(static_cast<double>(interval.num_frames) * interval.num_joints);
}

namespace {

// Exact DTW cost C(n−1, n−1) of two sequences of the same length (the recurrence, inner
// distance and summation order of dtw.cpp, so the value is the same to the last bit), with the
// cells whose cumulative cost exceeds `bound` pruned (PrunedDTW, Silva & Batista 2016): such a
// cell cannot lie on a path of cost ≤ bound, and a cell of cost ≤ bound has its minimizing
// predecessor ≤ bound, so every cell ≤ bound keeps its exact value. Returns +inf when the cost
// exceeds `bound`. `window` is dtw.cpp's Sakoe–Chiba band (0 = none).
double pruned_dtw_cost(const Positions2D& a, const Positions2D& b, int window, double bound) {
    const int n = a.num_frames, J = a.num_joints;
    const double inf = std::numeric_limits<double>::infinity();
    // |a_i − b_j|² for four columns j0 … j0 + 3 at once (the same sum, term by term, per
    // column: two columns per SSE2 register).
    double block[4];
    int block_i = -1, block_j = -4;
    auto fill_block = [&](int i, int j0) {
        const Vec2* x = &a.data[static_cast<std::size_t>(i) * J];
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
        const Vec2* y[4];
        for (int c = 0; c < 4; ++c) y[c] = &b.data[static_cast<std::size_t>(std::min(j0 + c, n - 1)) * J];
        __m128d s01 = _mm_setzero_pd(), s23 = _mm_setzero_pd();
        for (int k = 0; k < J; ++k) {
            const __m128d xx = _mm_set1_pd(x[k].x), xy = _mm_set1_pd(x[k].y);
            const __m128d dx01 = _mm_sub_pd(xx, _mm_set_pd(y[1][k].x, y[0][k].x));
            const __m128d dx23 = _mm_sub_pd(xx, _mm_set_pd(y[3][k].x, y[2][k].x));
            s01 = _mm_add_pd(s01, _mm_mul_pd(dx01, dx01));
            s23 = _mm_add_pd(s23, _mm_mul_pd(dx23, dx23));
            const __m128d dy01 = _mm_sub_pd(xy, _mm_set_pd(y[1][k].y, y[0][k].y));
            const __m128d dy23 = _mm_sub_pd(xy, _mm_set_pd(y[3][k].y, y[2][k].y));
            s01 = _mm_add_pd(s01, _mm_mul_pd(dy01, dy01));
            s23 = _mm_add_pd(s23, _mm_mul_pd(dy23, dy23));
        }
        _mm_storeu_pd(block, s01);
        _mm_storeu_pd(block + 2, s23);
#else
        for (int c = 0; c < 4; ++c) {
            const Vec2* y = &b.data[static_cast<std::size_t>(std::min(j0 + c, n - 1)) * J];
            double sum = 0.0;
            for (int k = 0; k < J; ++k) {
                const double dx = x[k].x - y[k].x;
                sum += dx * dx;
                const double dy = x[k].y - y[k].y;
                sum += dy * dy;
            }
            block[c] = sum;
        }
#endif
        block_i = i;
        block_j = j0;
    };
    auto sqd = [&](int i, int j) {
        if (i != block_i || j < block_j || j >= block_j + 4) fill_block(i, j);
        return block[j - block_j];
    };
    const int w = window == 0 ? n : window;
    // Buffer index j + 1 holds column j, index 0 the column before the first (as dtw.cpp).
    std::vector<double> prev(static_cast<std::size_t>(n) + 1, inf), cur(static_cast<std::size_t>(n) + 1, inf);
    prev[0] = 0.0;
    int plo = 0, phi = 0;   // finite entries of prev: buffer indices [plo, phi]
    int clo = 1, chi = 0;   // entries of cur that may be finite (reset before reuse)
    for (int i = 0; i < n; ++i) {
        for (int k = clo; k <= chi; ++k) cur[static_cast<std::size_t>(k)] = inf;
        cur[0] = inf;
        const int band_lo = std::max(0, i - w + 1), band_hi = std::min(n, i + w);  // columns [lo, hi)
        int lo = -1, hi = -1;
        for (int j = std::max(band_lo, plo - 1); j < band_hi; ++j) {
            const double left = cur[static_cast<std::size_t>(j)];
            if (j > phi && left == inf) break;  // nothing to the right is reachable
            const double best = std::min({prev[static_cast<std::size_t>(j)], prev[static_cast<std::size_t>(j) + 1], left});
            if (best == inf) continue;
            const double v = sqd(i, j) + best;
            if (v > bound) continue;
            cur[static_cast<std::size_t>(j) + 1] = v;
            if (lo < 0) lo = j + 1;
            hi = j + 1;
        }
        if (lo < 0) return inf;
        std::swap(prev, cur);
        clo = plo;
        chi = phi;
        plo = lo;
        phi = hi;
    }
    return phi == n ? prev[static_cast<std::size_t>(n)] : inf;
}

// The DTW error of chosen frames, equal to rebuild_error's: exact() always; if_within()
// exact when the error is at most the threshold and +inf otherwise (cheaper: cells above the
// threshold's cost are pruned). Both prune above the diagonal path's cost, which bounds the
// DTW from above (the diagonal is a warping path, and rounding is monotone, so the recurrence
// never exceeds that running sum).
class CountError {
public:
    CountError(const Positions2D& interval, const InbetweenSettings& s)
        : interval_(interval), s_(s), curves_(interval, s.curve),
          scale_(std::sqrt(static_cast<double>(interval.num_frames) * interval.num_joints)) {}

    double exact(const std::vector<int>& frames) { return run(frames, false); }
    double if_within(const std::vector<int>& frames) { return run(frames, true); }

private:
    double run(const std::vector<int>& frames, bool cut) {
        curves_.rebuild(frames, rebuilt_);
        const int n = interval_.num_frames, J = interval_.num_joints;
        double diagonal = 0.0;
        for (int i = 0; i < n; ++i) {
            double sum = 0.0;
            for (int k = 0; k < J; ++k) {
                const double dx = interval_.at(i, k).x - rebuilt_.at(i, k).x;
                sum += dx * dx;
                const double dy = interval_.at(i, k).y - rebuilt_.at(i, k).y;
                sum += dy * dy;
            }
            diagonal = sum + diagonal;
        }
        double bound = diagonal;
        if (cut) {
            const double t = s_.dtw_threshold * scale_;
            bound = std::min(bound, t * t * (1.0 + 1e-9));
        }
        const double cost = pruned_dtw_cost(interval_, rebuilt_, s_.dtw_window, bound);
        return std::sqrt(cost) / scale_;
    }

    const Positions2D& interval_;
    const InbetweenSettings& s_;
    JointCurves curves_;
    double scale_;
    Positions2D rebuilt_;
};

void check_count(int count, int N) {
    if (count < 0 || count > N - 1) {
        std::ostringstream os;
        os << "value " << count << " is outside the allowed range [0, " << std::max(0, N - 1)
           << "]: an interval of " << N << " frame steps has " << std::max(0, N - 1) << " frames between its keys";
        throw SettingsError("inbetweens.count", os.str());
    }
}

struct Choice {
    InbetweenCount count;
    InbetweenResult result;
};

Choice choose(const Positions2D& interval, int max_count, const InbetweenSettings& settings,
              const std::vector<double>& weights, int fastest, bool place) {
    settings.validate();
    check_interval(interval);
    const int N = interval.num_frames - 1;
    const std::vector<double> W = checked_weights(interval, weights);
    const int kh = checked_fastest(interval, fastest);
    const int limit = std::max(0, std::min(max_count < 0 ? N - 1 : max_count, N - 1));
    Choice c;
    c.count.still = is_still(interval, settings.still_threshold);
    c.count.dtw_error = std::numeric_limits<double>::quiet_NaN();
    const bool fixed = settings.count >= 0;  // a setting or a per-interval override
    if (fixed) {
        check_count(settings.count, N);
        c.count.count = std::min(settings.count, limit);
        c.count.cap_hit = c.count.count < settings.count;
        if (!place) return c;  // known without a solver
    }

    SpacingRule rule;
    rule.kind = settings.spacing == Spacing::Even ? SpacingRule::Kind::Even : SpacingRule::Kind::Tsume;
    rule.fastest = kh;
    rule.max_ratio = settings.max_adjacent_ratio;
    PlacementSolver solver(interval, W, settings.curve);
    JointCurves curves(interval, settings.curve, solver.identical());
    CountError err(interval, settings);
    bool use_pass = false;

    if (!fixed && (c.count.still || limit < 1)) {  // a still interval gets none (spec §3.5); no slot for one
        c.count.count = 0;
        c.count.dtw_error = err.exact({0, N});
    } else if (!fixed) {
        // One pass over the counts up to the limit (the largest that fits the budgets).
        int top = limit;
        if (!solver.fits(top + 1, 1)) {  // fits() is monotone in the number of layers
            int ok = 1, bad = top;
            while (bad - ok > 1) {
                const int mid = (ok + bad) / 2;
                (solver.fits(mid + 1, 1) ? ok : bad) = mid;
            }
            top = ok;
        }
        {
            std::vector<int> ref{0};
            for (int f : downsample_frames(0, N, top)) ref.push_back(f);
            ref.push_back(N);
            solver.calibrate(ref, settings.curve == CurveType::NaturalCubic);
        }
        solver.begin(rule, top + 1, 0.0);
        Placement p;
        auto passes = [&](int n) {
            solver.extend(n + 1);
            return solver.placement(n, p) && err.if_within(p.frames) <= settings.dtw_threshold;
        };
        // Doubling, then bisection between the last count above the threshold and the first
        // within it.
        int lo = 0, hi = -1;
        for (int n = 1;; n = std::min(2 * n, top)) {
            if (passes(n)) {
                hi = n;
                break;
            }
            lo = n;
            if (n == top) break;
        }
        if (hi < 0) {
            c.count.count = top;
            c.count.cap_hit = true;
        } else {
            while (hi - lo > 1) {
                const int mid = (lo + hi) / 2;
                (passes(mid) ? hi : lo) = mid;
            }
            c.count.count = hi;
        }
        if (solver.placement(c.count.count, p)) c.count.dtw_error = err.exact(p.frames);
        use_pass = true;
    }
    // A fixed count is known without placing it; the automatic one is checked on its solution.
    const int n = c.count.count;
    if (c.count.still) {
        c.result = still_result(interval, n, settings, kh);
    } else {
        // Even spacing's objective is the count's own (its target share), not the pass's.
        SpacingRule final_rule = rule;
        if (rule.kind == SpacingRule::Kind::Even) {
            final_rule.count = n;
            use_pass = false;
        }
        c.result = make_result(solve_count(solver, curves, W, final_rule, n, settings.even_tolerance, use_pass),
                               interval, settings, kh, false);
    }
    c.result.cap_hit = c.count.cap_hit;
    if (settings.count < 0) {
        c.result.dtw_error = err.exact(c.result.frames);
        // The count's pass placed n within the threshold, and the solution the verdict accepts
        // may differ from that placement: if it is above the threshold, one more in-between,
        // at most twice (the threshold is the user's measure of fidelity).
        for (int extra = 0; extra < 2 && !c.count.still && c.result.dtw_error > settings.dtw_threshold &&
                            !c.count.cap_hit && c.result.count < limit && c.result.relaxation == Relaxation::None;
             ++extra) {
            SpacingRule next_rule = rule;
            const int m = c.result.count + 1;
            if (rule.kind == SpacingRule::Kind::Even) next_rule.count = m;
            InbetweenResult r = make_result(solve_count(solver, curves, W, next_rule, m, settings.even_tolerance),
                                            interval, settings, kh, false);
            r.dtw_error = err.exact(r.frames);
            r.passes += c.result.passes;
            c.result = std::move(r);
            c.count.count = c.result.count;
        }
        c.result.cap_hit = c.result.dtw_error > settings.dtw_threshold;
        c.count.dtw_error = c.result.dtw_error;
    }
    return c;
}

}  // namespace

InbetweenCount count_inbetweens(const Positions2D& interval, int max_count, const InbetweenSettings& settings,
                                const std::vector<double>& weights, int fastest) {
    // The count choose_inbetweens places, to the in-between (the threshold is checked on the
    // solution, which may add one): the same count for the baselines and for fast motion.
    const Choice c = choose(interval, max_count, settings, weights, fastest, false);
    if (settings.count >= 0) return c.count;
    InbetweenCount out = c.count;
    out.count = c.result.count;
    out.dtw_error = c.result.dtw_error;
    out.cap_hit = c.result.cap_hit;
    return out;
}

InbetweenResult choose_inbetweens(const Positions2D& interval, int max_count, const InbetweenSettings& settings,
                                  const std::vector<double>& weights, int fastest) {
    return choose(interval, max_count, settings, weights, fastest, true).result;
}

}  // namespace monaca
