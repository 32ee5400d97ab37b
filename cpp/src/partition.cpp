// In-between selection (spec §3.4–3.5, paper §5.1–5.2). See partition.hpp for the API and the
// conventions (k_h names the step k_h − 1 → k_h; C2 implies C1).
//
// Structure of this file:
//   1. settings and names;
//   2. clip statistics (entropy, activity) and the interval speed;
//   3. Measure: Algorithm 1's D for a list of chosen frames on the same cubics as Curve2D,
//      accurately (error-bounded quadrature: every reported D) and as an estimate (fixed
//      panels, all joints at once in single precision: what the searches compare, thousands
//      of times per interval), both remembered per placement;
//   4. Tsume: Algorithm 2's greedy steps and the final pass that restores C1/C2 (or says
//      why it could not);
//   5. even spacing;
//   6. the automatic count (a pruned DTW equal to rebuild_error's).
//
// Speed (benchmarks/bench_partition.py, this machine): the paper-sized case took 13–17 ms
// with the adaptive 8-point scheme on every evaluation; the estimate, the error-bounded
// quadrature, the memo and the pruned DTW bring it near 1.5 ms (choosing the same frames
// there).
#include "monaca/partition.hpp"

#include "monaca/dtw.hpp"
#include "monaca/error.hpp"
#include "monaca/speed.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <initializer_list>
#include <limits>
#include <numeric>
#include <sstream>
#include <string>
#include <utility>

#if defined(__SSE2__) || defined(_M_X64)
#include <emmintrin.h>
#endif
#if (defined(__GNUC__) || defined(__clang__)) && (defined(__x86_64__) || defined(__i386__))
#include <immintrin.h>
#define MONACA_PARTITION_AVX 1  // an AVX path chosen at run time (estimate()'s node loop)
#endif

namespace monaca {

// ---------------------------------------------------------------------------------------
// 1. Settings and names
// ---------------------------------------------------------------------------------------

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

const char* to_string(Infeasibility reason) {
    switch (reason) {
        case Infeasibility::None: return "none";
        case Infeasibility::NoFreedom: return "no_freedom";
        case Infeasibility::NotFound: return "not_found";
    }
    return "unknown";
}

void InbetweenSettings::validate() const {
    require_range("inbetweens.count", count, -1, 100000);
    require_range("inbetweens.dtw_threshold", dtw_threshold, 1e-6, 1.0);
    require_range("inbetweens.dtw_window", dtw_window, 0, 100000);
    require_range("inbetweens.max_adjacent_ratio", max_adjacent_ratio, 1.0, 1000.0);
    require_range("inbetweens.still_threshold", still_threshold, 0.0, 1.0);
    require_range("inbetweens.even_tolerance", even_tolerance, 0.001, 1.0);
    switch (curve) {
        case CurveType::NaturalCubic:
        case CurveType::CatmullRom:
        case CurveType::Linear: break;
        default: throw SettingsError("inbetweens.curve", "unknown curve type");
    }
    switch (spacing) {
        case Spacing::Tsume:
        case Spacing::Even: break;
        default: throw SettingsError("inbetweens.spacing", "unknown spacing");
    }
}

namespace {

void check_finite(const Positions2D& p, const char* what) {
    // x − x is 0 for a finite x and NaN otherwise: one branch-free pass, then the search
    // for the culprit only when there is one.
    // Four sums, so that the additions do not wait on each other.
    double probe[4] = {0.0, 0.0, 0.0, 0.0};
    const std::size_t count = p.data.size();
    for (std::size_t i = 0; i + 1 < count; i += 2) {
        const Vec2 &u = p.data[i], &v = p.data[i + 1];
        probe[0] += u.x - u.x;
        probe[1] += u.y - u.y;
        probe[2] += v.x - v.x;
        probe[3] += v.y - v.y;
    }
    if (count % 2 == 1) probe[0] += (p.data[count - 1].x - p.data[count - 1].x) + (p.data[count - 1].y - p.data[count - 1].y);
    if (probe[0] + probe[1] + probe[2] + probe[3] == 0.0) return;
    for (int f = 0; f < p.num_frames; ++f)
        for (int j = 0; j < p.num_joints; ++j) {
            const Vec2& v = p.at(f, j);
            if (!std::isfinite(v.x) || !std::isfinite(v.y))
                throw InputError(std::string(what) + ": position of joint " + std::to_string(j) +
                                 " at frame " + std::to_string(f) + " is not finite");
        }
}

void check_interval(const Positions2D& interval) {
    if (interval.num_frames < 2)
        throw SettingsError("interval", "a key interval needs at least 2 frames (its two keys), got " +
                                            std::to_string(interval.num_frames));
    if (interval.num_joints < 1) throw SettingsError("interval", "no joint");
    check_finite(interval, "interval");
}

// Raw 2D path of every joint over frames [first, last]: Σ |C(k) − C(k−1)|.
std::vector<double> joint_paths(const Positions2D& p, int first, int last) {
    std::vector<double> path(static_cast<std::size_t>(p.num_joints), 0.0);
    for (int k = first + 1; k <= last; ++k)
        for (int j = 0; j < p.num_joints; ++j) path[j] += glm::length(p.at(k, j) - p.at(k - 1, j));
    return path;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// 2. Clip statistics and the interval speed
// ---------------------------------------------------------------------------------------

std::vector<double> joint_entropy(const Positions2D& clip) {
    check_finite(clip, "clip");
    const int J = clip.num_joints, F = clip.num_frames;
    std::vector<double> H(static_cast<std::size_t>(J), 1.0);
    if (F < 3) return H;
    const double log_n = std::log(static_cast<double>(F - 1));
    std::vector<double> d(static_cast<std::size_t>(F - 1));
    for (int j = 0; j < J; ++j) {
        double sum = 0.0;
        for (int k = 1; k < F; ++k) sum += (d[k - 1] = glm::length(clip.at(k, j) - clip.at(k - 1, j)));
        if (!(sum > 0.0)) continue;  // never moves: H = 1 (documented)
        double h = 0.0;
        for (double x : d)
            if (x > 0.0) {
                const double p = x / sum;
                h -= p * std::log(p);
            }
        H[j] = std::clamp(h / log_n, 0.0, 1.0);
    }
    return H;
}

JointWeighting joint_weighting(const Positions2D& clip, const std::vector<int>& keyframes) {
    if (keyframes.size() < 2)
        throw SettingsError("keyframes", "at least two key frames are needed, got " +
                                             std::to_string(keyframes.size()));
    for (std::size_t i = 0; i < keyframes.size(); ++i) {
        if (keyframes[i] < 0 || keyframes[i] >= clip.num_frames)
            throw SettingsError("keyframes", "key frame " + std::to_string(keyframes[i]) +
                                                 " is outside the clip [0, " +
                                                 std::to_string(clip.num_frames - 1) + "]");
        if (i > 0 && keyframes[i] <= keyframes[i - 1])
            throw SettingsError("keyframes", "key frames must be strictly increasing");
    }
    JointWeighting w;
    w.entropy = joint_entropy(clip);
    const std::vector<double> path = joint_paths(clip, keyframes.front(), keyframes.back());
    const double intervals = static_cast<double>(keyframes.size() - 1);
    w.mean_interval_path.resize(path.size());
    for (std::size_t j = 0; j < path.size(); ++j) w.mean_interval_path[j] = path[j] / intervals;
    return w;
}

std::vector<double> joint_weights(const Positions2D& interval, const JointWeighting& weighting) {
    check_finite(interval, "interval");
    const int J = interval.num_joints;
    if (weighting.entropy.empty() && weighting.mean_interval_path.empty())
        return std::vector<double>(static_cast<std::size_t>(J), 1.0);
    if (weighting.num_joints() != J ||
        static_cast<int>(weighting.mean_interval_path.size()) != J)
        throw SettingsError("weighting", "clip statistics have " +
                                             std::to_string(weighting.num_joints()) +
                                             " joints, the interval has " + std::to_string(J));
    const std::vector<double> path = joint_paths(interval, 0, interval.num_frames - 1);
    std::vector<double> W(static_cast<std::size_t>(J), 0.0);
    for (int j = 0; j < J; ++j) {
        const double mean = weighting.mean_interval_path[j];
        if (!(path[j] > 0.0) || !(mean > 0.0)) continue;  // no motion here: left out of D
        const double activity = path[j] / mean;
        W[j] = std::pow(activity, 1.0 - std::clamp(weighting.entropy[j], 0.0, 1.0));
    }
    return W;
}

// The spec §3.1 speed of the 2D positions (speed.hpp's distribution at one frame per unit).
std::vector<double> interval_speed(const Positions2D& interval) {
    check_interval(interval);
    return speed_distribution(interval, 1.0);
}

namespace {
// k_h of a checked interval (the search's callers have checked it already).
int fastest_of_checked(const Positions2D& interval) {
    const std::vector<double> s = speed_distribution(interval, 1.0);
    int best = 1;
    for (int k = 2; k < static_cast<int>(s.size()); ++k)
        if (s[k] > s[best]) best = k;
    return best;
}
}  // namespace

int fastest_frame(const Positions2D& interval) {
    check_interval(interval);
    return fastest_of_checked(interval);
}

namespace {

// ---------------------------------------------------------------------------------------
// 3. Measure: D for chosen frames (Algorithm 1)
// ---------------------------------------------------------------------------------------

// Segment lengths: ∫₀¹ |P'(s)| ds for P'(s) = a + b s + q s² (a joint's cubic on one segment,
// local parameter s as Curve's segments), by Gauss–Legendre panels whose order comes from an
// a-priori error bound instead of comparing two rules (the old scheme needed about 60 speed
// evaluations per segment on the paper-sized case, this one about 20, for errors below
// 1e-13 relative instead of 1e-10).
//
// The bound (Trefethen, "Is Gauss quadrature better than Clenshaw–Curtis?", SIAM Rev. 2008,
// Thm 4.5; ATAP Thm 19.3): if g is analytic in the open Bernstein ellipse E_ρ of [−1, 1]
// and |g| ≤ M there, the k-point Gauss rule errs by at most (64/15) M ρ^(2−2k) / (ρ² − 1).
// Here g(τ) = |p(τ)| on a panel mapped to τ ∈ [−1, 1], p = V + Bτ + Qτ² written as a complex
// quadratic (x + iy for each 2D vector). For real τ, |p(τ)|² = p(τ)·p̄(τ) with p̄ the
// polynomial with conjugated coefficients, so g extends analytically as sqrt(p p̄), whose
// only singularities are the roots z₁, z₂ of p and their conjugates (the roots of p̄). Hence:
//   - ρ: the ellipse through the nearest root: semi-major axis a with
//     a² = (1 + |z|² + sqrt((1 + |z|²)² − 4 Re(z)²)) / 2, and ρ² ≥ 4a² − 3;
//   - M ≤ |Q| Π (a + |zᵢ|) (|τ| ≤ a on the ellipse), and the panel's length
//     L = |Q| ∫ Π|τ − zᵢ| dτ ≥ 2 |Q| Π dᵢ, dᵢ = distance of zᵢ from [−1, 1]
//     (one root and |B| in place of |Q| when q = 0);
//   - the smallest k ≤ kMaxOrder with (64/15)(M/L) ρ^(2−2k)/(ρ² − 1) ≤ kLengthTolerance is
//     used; when none suffices (a root close to the panel: the speed nearly vanishes, the
//     joint turns back) the panel is bisected, at most kMaxDepth times (a panel of 2^-12
//     around a true cusp then gets kMaxOrder points; |P'| is only Lipschitz there and that
//     panel's share of the length is negligible).
// The roots are found once per segment; each panel costs two square roots besides its nodes.
constexpr int kMaxOrder = 20;
constexpr int kMaxDepth = 12;
constexpr double kLengthTolerance = 1e-13;

struct GaussRule {
    double x[kMaxOrder] = {};
    double w[kMaxOrder] = {};
};

// Gauss–Legendre nodes and weights on [−1, 1] for k = 1..kMaxOrder (Newton on P_k from the
// usual cosine guesses; accurate to rounding), computed once.
const GaussRule* gauss_rules() {
    static const std::vector<GaussRule> rules = [] {
        std::vector<GaussRule> r(kMaxOrder + 1);
        const double pi = std::acos(-1.0);
        for (int k = 1; k <= kMaxOrder; ++k)
            for (int i = 0; i < k; ++i) {
                double z = std::cos(pi * (i + 0.75) / (k + 0.5)), dp = 1.0;
                for (int it = 0; it < 100; ++it) {
                    double p1 = 1.0, p0 = 0.0;
                    for (int j = 1; j <= k; ++j) {
                        const double pm = p0;
                        p0 = p1;
                        p1 = ((2.0 * j - 1.0) * z * p0 - (j - 1.0) * pm) / j;
                    }
                    dp = k * (z * p1 - p0) / (z * z - 1.0);
                    const double step = p1 / dp;
                    z -= step;
                    if (std::abs(step) < 1e-17) break;
                }
                r[k].x[i] = z;
                r[k].w[i] = 2.0 / ((1.0 - z * z) * dp * dp);
            }
        return r;
    }();
    return rules.data();
}

// A segment's speed polynomial and the roots of its complex form (in s).
struct SpeedPoly {
    double ax, ay, bx, by, qx, qy;
    int roots = 0;  // 1 (q = 0) or 2
    double zx[2] = {0.0, 0.0}, zy[2] = {0.0, 0.0};
};

// k-point Gauss–Legendre of |P'| over [sc − hw, sc + hw], two nodes at a time.
template <int K>
double gauss_panel(const SpeedPoly& p, const GaussRule& g, double sc, double hw) {
    double sum = 0.0;
#if defined(__SSE2__) || defined(_M_X64)
    const __m128d vsc = _mm_set1_pd(sc), vhw = _mm_set1_pd(hw);
    const __m128d ax = _mm_set1_pd(p.ax), ay = _mm_set1_pd(p.ay), bx = _mm_set1_pd(p.bx),
                  by = _mm_set1_pd(p.by), qx = _mm_set1_pd(p.qx), qy = _mm_set1_pd(p.qy);
    __m128d acc = _mm_setzero_pd();
    for (int i = 0; i + 1 < K; i += 2) {
        const __m128d t = _mm_add_pd(vsc, _mm_mul_pd(vhw, _mm_loadu_pd(g.x + i)));
        const __m128d vx = _mm_add_pd(ax, _mm_mul_pd(t, _mm_add_pd(bx, _mm_mul_pd(t, qx))));
        const __m128d vy = _mm_add_pd(ay, _mm_mul_pd(t, _mm_add_pd(by, _mm_mul_pd(t, qy))));
        const __m128d speed = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(vx, vx), _mm_mul_pd(vy, vy)));
        acc = _mm_add_pd(acc, _mm_mul_pd(_mm_loadu_pd(g.w + i), speed));
    }
    double lanes[2];
    _mm_storeu_pd(lanes, acc);
    sum = lanes[0] + lanes[1];
    if (K % 2 == 1) {
        const double t = sc + hw * g.x[K - 1];
        const double vx = p.ax + t * (p.bx + t * p.qx), vy = p.ay + t * (p.by + t * p.qy);
        sum += g.w[K - 1] * std::sqrt(vx * vx + vy * vy);
    }
#else
    for (int i = 0; i < K; ++i) {
        const double t = sc + hw * g.x[i];
        const double vx = p.ax + t * (p.bx + t * p.qx), vy = p.ay + t * (p.by + t * p.qy);
        sum += g.w[i] * std::sqrt(vx * vx + vy * vy);
    }
#endif
    return hw * sum;
}

double gauss_panel(const SpeedPoly& p, int k, double sc, double hw) {
    const GaussRule* r = gauss_rules();
    switch (k) {
        case 2: return gauss_panel<2>(p, r[2], sc, hw);
        case 3: return gauss_panel<3>(p, r[3], sc, hw);
        case 4: return gauss_panel<4>(p, r[4], sc, hw);
        case 5: return gauss_panel<5>(p, r[5], sc, hw);
        case 6: return gauss_panel<6>(p, r[6], sc, hw);
        case 7: return gauss_panel<7>(p, r[7], sc, hw);
        case 8: return gauss_panel<8>(p, r[8], sc, hw);
        case 9: return gauss_panel<9>(p, r[9], sc, hw);
        case 10: return gauss_panel<10>(p, r[10], sc, hw);
        case 11: return gauss_panel<11>(p, r[11], sc, hw);
        case 12: return gauss_panel<12>(p, r[12], sc, hw);
        case 13: return gauss_panel<13>(p, r[13], sc, hw);
        case 14: return gauss_panel<14>(p, r[14], sc, hw);
        case 15: return gauss_panel<15>(p, r[15], sc, hw);
        case 16: return gauss_panel<16>(p, r[16], sc, hw);
        case 17: return gauss_panel<17>(p, r[17], sc, hw);
        case 18: return gauss_panel<18>(p, r[18], sc, hw);
        case 19: return gauss_panel<19>(p, r[19], sc, hw);
        default: return gauss_panel<20>(p, r[20], sc, hw);
    }
    static_assert(kMaxOrder == 20, "gauss_panel dispatch covers orders 2..20");
}

// The panel [sc − hw, sc + hw] (inv = 1/hw): the bound's order, or bisection.
double panel_length(const SpeedPoly& p, double sc, double hw, double inv, int depth) {
    double a2 = std::numeric_limits<double>::infinity(), near = 0.0, dist = 1.0, far[2] = {0.0, 0.0};
    for (int i = 0; i < p.roots; ++i) {
        const double x = (p.zx[i] - sc) * inv, y = p.zy[i] * inv;
        const double A = 1.0 + x * x + y * y;
        const double ai = 0.5 * (A + std::sqrt(std::max(0.0, A * A - 4.0 * x * x)));
        const double zn = std::abs(x) + std::abs(y);  // ≥ |z|
        far[i] = zn;
        dist *= std::max(std::abs(y), std::abs(x) - 1.0);
        if (ai < a2) {
            a2 = ai;
            near = zn;
        }
    }
    if (a2 > 1.0 + 1e-9 && dist > 0.0) {
        const double a = near + 1.0;  // ≥ the semi-major axis (|z| + 1 by the triangle inequality)
        double ml = (a + far[0]) / (2.0 * dist);
        if (p.roots == 2) ml *= a + far[1];
        const double r2 = std::min(4.0 * a2 - 3.0, 1e12);  // ≤ ρ²
        if (r2 > 1.0 + 1e-9) {
            const double target = (64.0 / 15.0) * ml / (kLengthTolerance * (r2 - 1.0));
            double power = r2;  // ρ^(2(k−1))
            int k = 2;
            while (power < target && k < kMaxOrder) {
                power *= r2;
                ++k;
            }
            if (power >= target) return gauss_panel(p, k, sc, hw);
        }
    }
    if (depth >= kMaxDepth) return gauss_panel(p, kMaxOrder, sc, hw);
    const double h = 0.5 * hw, i2 = 2.0 * inv;
    return panel_length(p, sc - h, h, i2, depth + 1) + panel_length(p, sc + h, h, i2, depth + 1);
}

/// ∫₀¹ |a + b s + q s²| ds (see above).
double speed_integral(double ax, double ay, double bx, double by, double qx, double qy) {
    const double q2 = qx * qx + qy * qy, b2 = bx * bx + by * by, a2 = ax * ax + ay * ay;
    if (q2 == 0.0 && b2 == 0.0) return std::sqrt(a2);  // a straight, uniformly traversed segment
    SpeedPoly p{ax, ay, bx, by, qx, qy};
    if (q2 > 1e-30 * (a2 + b2)) {
        // Roots of q s² + b s + a = 0 over the complex numbers, without cancellation:
        // t = −(b + √(b² − 4qa))/2 with the root's sign making |b + √·| ≥ |b|; z = t/q, a/t.
        const double wx = bx * bx - by * by - 4.0 * (qx * ax - qy * ay);
        const double wy = 2.0 * bx * by - 4.0 * (qx * ay + qy * ax);
        const double r = std::sqrt(wx * wx + wy * wy);
        double dx = std::sqrt(0.5 * (r + std::abs(wx))), dy = dx > 0.0 ? wy / (2.0 * dx) : 0.0;
        if (wx < 0.0) {  // √w for Re w < 0: swap the roles of the real and imaginary parts
            const double im = std::abs(dy);
            dy = wy < 0.0 ? -dx : dx;
            dx = im;
        }
        if (bx * dx + by * dy < 0.0) {
            dx = -dx;
            dy = -dy;
        }
        const double tx = -0.5 * (bx + dx), ty = -0.5 * (by + dy), t2 = tx * tx + ty * ty;
        p.roots = 2;
        p.zx[0] = (tx * qx + ty * qy) / q2;
        p.zy[0] = (ty * qx - tx * qy) / q2;
        if (t2 > 0.0) {
            p.zx[1] = (ax * tx + ay * ty) / t2;
            p.zy[1] = (ay * tx - ax * ty) / t2;
        }  // else a = b = 0: a double root at s = 0
    } else if (b2 > 1e-30 * a2) {  // q negligible (the bound treats P' as a + b s): one root −a/b
        p.roots = 1;
        p.zx[0] = -(ax * bx + ay * by) / b2;
        p.zy[0] = -(ay * bx - ax * by) / b2;
    } else {
        return std::sqrt(a2);  // b and q negligible: |P'| = |a| to rounding
    }
    return panel_length(p, 0.5, 0.5, 2.0, 0);
}

// A joint's cubic on one segment in the local parameter s ∈ [0, 1] (as Curve's segments):
// P(s) = c0 + c1 s + c2 s² + c3 s³.
struct Cubic {
    Vec2 c0, c1, c2, c3;
};

double cubic_length(const Cubic& c) {
    return speed_integral(c.c1.x, c.c1.y, 2.0 * c.c2.x, 2.0 * c.c2.y, 3.0 * c.c3.x, 3.0 * c.c3.y);
}

// Four floats for the estimate's Catmull-Rom curves and phase 2d's model
// (Measure::local_distance): GCC/Clang vector extensions (SSE where available), else a plain
// struct.
#if defined(__GNUC__) || defined(__clang__)
typedef float F4 __attribute__((vector_size(16)));
inline F4 f4(float v) { return F4{v, v, v, v}; }
inline F4 load4(const float* p) {
    F4 r;
    std::memcpy(&r, p, sizeof r);
    return r;
}
#if defined(__SSE__) || defined(__SSE2__) || defined(_M_X64)
inline F4 sqrt4(F4 v) { return reinterpret_cast<F4>(_mm_sqrt_ps(reinterpret_cast<__m128>(v))); }
inline F4 max4(F4 a, F4 b) { return reinterpret_cast<F4>(_mm_max_ps(reinterpret_cast<__m128>(a), reinterpret_cast<__m128>(b))); }
#else
inline F4 sqrt4(F4 v) { return F4{std::sqrt(v[0]), std::sqrt(v[1]), std::sqrt(v[2]), std::sqrt(v[3])}; }
inline F4 max4(F4 a, F4 b) { return a > b ? a : b; }
#endif
inline F4 positive_or_zero(F4 test, F4 v) { return test > f4(0.0f) ? v : f4(0.0f); }
#else
struct F4 {
    float v[4];
    float operator[](int i) const { return v[i]; }
};
inline F4 f4(float x) { return F4{{x, x, x, x}}; }
inline F4 load4(const float* p) { return F4{{p[0], p[1], p[2], p[3]}}; }
#define MONACA_F4_OP(op)                                                                  \
    inline F4 operator op(F4 a, F4 b) {                                                  \
        return F4{{a.v[0] op b.v[0], a.v[1] op b.v[1], a.v[2] op b.v[2], a.v[3] op b.v[3]}}; \
    }                                                                                     \
    inline F4& operator op##=(F4& a, F4 b) { return a = a op b; }
MONACA_F4_OP(+)
MONACA_F4_OP(-)
MONACA_F4_OP(*)
MONACA_F4_OP(/)
#undef MONACA_F4_OP
inline F4 sqrt4(F4 a) { return F4{{std::sqrt(a.v[0]), std::sqrt(a.v[1]), std::sqrt(a.v[2]), std::sqrt(a.v[3])}}; }
inline F4 max4(F4 a, F4 b) {
    return F4{{std::max(a.v[0], b.v[0]), std::max(a.v[1], b.v[1]), std::max(a.v[2], b.v[2]), std::max(a.v[3], b.v[3])}};
}
inline F4 positive_or_zero(F4 t, F4 a) {
    return F4{{t.v[0] > 0 ? a.v[0] : 0.0f, t.v[1] > 0 ? a.v[1] : 0.0f, t.v[2] > 0 ? a.v[2] : 0.0f, t.v[3] > 0 ? a.v[3] : 0.0f}};
}
#endif

inline void store4(float* p, F4 v) { std::memcpy(p, &v, sizeof v); }
// Four differences of doubles, rounded to floats.
inline F4 diff4(const double* a, const double* b) {
    float t[4];
    for (int i = 0; i < 4; ++i) t[i] = static_cast<float>(a[i] - b[i]);
    return load4(t);
}

/// The interval's trajectories in a layout the inner loops like, and the work buffers for
/// rebuilding the curves through any list of chosen frames. The cubics are those of
/// curves.cpp (natural cubic: the same tridiagonal system, whose factorization depends on
/// the knots only and is therefore done once for all joints; centripetal Catmull-Rom with
/// "natural" end tangents; linear), so D agrees with Curve2D (tests compare them).
class Measure {
public:
    Measure(const Positions2D& interval, const std::vector<double>& weights, CurveType type,
            double still_threshold)
        : type_(type), frames_(interval.num_frames), N_(interval.num_frames - 1) {
        const int J = interval.num_joints;
        const std::vector<double> path = joint_paths(interval, 0, N_);
        double max_path = 0.0;
        for (double p : path) max_path = std::max(max_path, p);
        still_ = !(max_path > still_threshold);
        // Joints whose trajectories in the interval are the same to the bit (a BVH's zero-
        // offset joints: CMU's hips appear four times, its hands and feet three or four) share
        // one active entry with their weights added. D, the curvature and Eq. (2) are linear
        // in the weights, so this is the same measure (up to rounding) on fewer lanes: 21
        // instead of 31 trajectories on the CMU skeleton.
        // (Equal trajectories have equal raw paths to the bit, so only joints of the same
        // path are compared.)
        double wsum = 0.0;
        for (int j = 0; j < J; ++j) {
            const double w = weights.empty() ? 1.0 : weights[j];
            if (!(w > 0.0) || !(path[j] > 0.0)) continue;
            int same = -1;
            for (int a = 0; a < active() && same < 0; ++a) {
                if (path_[a] != path[j]) continue;
                bool equal = true;
                for (int k = 0; k < frames_ && equal; ++k)
                    equal = std::memcmp(&interval.at(k, j), &interval.at(k, joints_[a]), sizeof(Vec2)) == 0;
                if (equal) same = a;
            }
            wsum += w;
            if (same >= 0) {
                weight_[same] += w;
                continue;
            }
            joints_.push_back(j);
            weight_.push_back(w);
            path_.push_back(path[j]);
        }
        for (double& w : weight_) w /= wsum;
        const int A = active();
        pos_.resize(static_cast<std::size_t>(A) * frames_);
        for (int a = 0; a < A; ++a)
            for (int k = 0; k < frames_; ++k) pos_[static_cast<std::size_t>(a) * frames_ + k] = interval.at(k, joints_[a]);
        // Eq. (2) weights: each joint's distances relative to its own travel in the interval,
        // times its W_j, as the normalized lengths R_j of Algorithm 1 (spec §3.5 "weighted
        // over joints as in 3.4").
        for (int a = 0; a < A; ++a) eq2_weight_.push_back(weight_[a] / path_[a]);
        for (int a = 0; a < A; ++a) curv_factor_.push_back(weight_[a] * path_[a]);
        // Frame-major copies for estimate(): the active joints of a frame side by side (padded
        // with still zeros to a multiple of 4, so that four joints go through one SSE lane set).
        lanes_ = (A + 3) / 4 * 4;
        eq2_lanes_.assign(static_cast<std::size_t>(lanes_), 0.0);  // padded with zero weights
        std::copy(eq2_weight_.begin(), eq2_weight_.end(), eq2_lanes_.begin());
        xs_.assign(static_cast<std::size_t>(frames_) * lanes_, 0.0);
        ys_.assign(static_cast<std::size_t>(frames_) * lanes_, 0.0);
        for (int k = 0; k < frames_; ++k)
            for (int a = 0; a < A; ++a) {
                xs_[static_cast<std::size_t>(k) * lanes_ + a] = at(a, k).x;
                ys_[static_cast<std::size_t>(k) * lanes_ + a] = at(a, k).y;
            }
    }

    int N() const { return N_; }
    bool still() const { return still_ || active() == 0; }
    int active() const { return static_cast<int>(joints_.size()); }
    const Vec2& at(int a, int k) const { return pos_[static_cast<std::size_t>(a) * frames_ + k]; }

    /// D per segment of L into `D` (resized): Algorithm 1 with segment lengths accurate to
    /// 1e-13 relative (speed_integral). O(A · m) segment lengths; the last few hundred
    /// placements are remembered (the searches revisit placements), so asking again costs a
    /// hash and a comparison.
    void distances(const std::vector<int>& L, std::vector<double>& D) { lookup(L, D, kExact); }

    /// The same D with each segment length from fixed 8-point Gauss–Legendre panels (see
    /// panels()), all active joints at once in single precision (compute_estimate): 5–10
    /// times cheaper than distances(), and within about 1e-5 of it in the median (relative;
    /// the 99.9th percentile is 2e-4 for Catmull-Rom, and up to 1e-2 on a natural cubic
    /// whose speed nearly vanishes inside a segment, where that joint's share is small).
    /// What the searches of Algorithm 2, the final pass and even spacing compare; every
    /// reported D, and the verdict on C1/C2, is distances().
    void estimate(const std::vector<int>& L, std::vector<double>& D) {
        lookup(L, D, type_ == CurveType::Linear ? kExact : kEstimate);
    }


    /// Weighted, scale-free curvature of the curves through L at knot index i, for the
    /// widening step of Algorithm 2 ("its end with the smaller curvature first"):
    /// Σ_j w_j κ_j(L_i) · P_j with P_j joint j's raw path in the interval (κ·P has no unit,
    /// so a joint that barely moves does not dominate). 0 for linear curves. Only the cubic
    /// of the segment at the knot is needed: no quadrature.
    double curvature(const std::vector<int>& L, int i) {
        if (type_ == CurveType::Linear || still()) return 0.0;
        const int m = static_cast<int>(L.size()) - 1, A = active();
        if (type_ == CurveType::CatmullRom) return curvature_catmull_rom(L, i);
        if (L != curve_frames_) {  // the callers ask for both ends of a segment in turn
            prepare_knots(L);
            curve_cubics_.resize(static_cast<std::size_t>(A) * m);
            for (int a = 0; a < A; ++a) {
                build(L, a);
                std::copy(cubic_.begin(), cubic_.end(), curve_cubics_.begin() + static_cast<std::ptrdiff_t>(a) * m);
            }
            curve_frames_ = L;
        }
        double sum = 0.0;
        for (int a = 0; a < A; ++a) {
            const int seg = std::min(i, m - 1);
            const double u = i < m ? 0.0 : 1.0, h = static_cast<double>(L[seg + 1] - L[seg]);
            const Cubic& c = curve_cubics_[static_cast<std::size_t>(a) * m + seg];
            const Vec2 v = (c.c1 + u * (2.0 * c.c2 + 3.0 * u * c.c3)) / h;
            const Vec2 acc = (2.0 * c.c2 + 6.0 * u * c.c3) / (h * h);
            const double sp = glm::length(v);
            const double cube = sp * sp * sp;
            if (cube > 0.0) sum += weight_[a] * std::abs(v.x * acc.y - v.y * acc.x) / cube * path_[a];
        }
        return sum;
    }

    /// curvature() for Catmull-Rom from the one cubic it reads, built from the (at most four)
    /// knots that cubic depends on, with build()'s expressions, four joints at a time in
    /// single precision from the chords on (as the estimate's curves: the value only ranks
    /// the two ends of a segment), without building every segment of every joint after each
    /// move of the widening steps.
    double curvature_catmull_rom(const std::vector<int>& L, int i) const {
        const int m = static_cast<int>(L.size()) - 1;
        const int seg = std::min(i, m - 1);
        const float u = i < m ? 0.0f : 1.0f, h = static_cast<float>(L[seg + 1] - L[seg]);
        const std::size_t Wz = static_cast<std::size_t>(lanes_);
        // The chords the cubic needs: seg − 1 … seg + 1 (the end tangents look one further in).
        const int c_lo = std::max(0, seg - 1), c_hi = std::min(m - 1, seg + 1);
        auto X = [&](int k, int a) { return &xs_[static_cast<std::size_t>(L[k]) * Wz + a]; };
        auto Y = [&](int k, int a) { return &ys_[static_cast<std::size_t>(L[k]) * Wz + a]; };
        double sum = 0.0;
        for (int a = 0; a < lanes_; a += 4) {
            F4 du[3], sx[3], sy[3], cx[3], cy[3];
            for (int k = c_lo; k <= c_hi; ++k) {
                const int c = k - c_lo;
                cx[c] = diff4(X(k + 1, a), X(k, a));
                cy[c] = diff4(Y(k + 1, a), Y(k, a));
                du[c] = sqrt4(sqrt4(cx[c] * cx[c] + cy[c] * cy[c]));
                const F4 inv = f4(1.0f) / max4(du[c], f4(1e-30f));
                sx[c] = cx[c] * inv;
                sy[c] = cy[c] * inv;
            }
            auto inner = [&](int k, F4& tx, F4& ty) {  // tangent at an interior knot
                const int c0 = k - 1 - c_lo, c1 = k - c_lo;
                const F4 inv = f4(1.0f) / max4(du[c0] + du[c1], f4(1e-30f));
                tx = (du[c1] * sx[c0] + du[c0] * sx[c1]) * inv;
                ty = (du[c1] * sy[c0] + du[c0] * sy[c1]) * inv;
            };
            auto tangent = [&](int k, F4& tx, F4& ty) {
                if (m == 1) {
                    tx = sx[0];
                    ty = sy[0];
                } else if (k == 0) {
                    F4 ix, iy;
                    inner(1, ix, iy);
                    tx = f4(1.5f) * sx[0 - c_lo] - f4(0.5f) * ix;
                    ty = f4(1.5f) * sy[0 - c_lo] - f4(0.5f) * iy;
                } else if (k == m) {
                    F4 ix, iy;
                    inner(m - 1, ix, iy);
                    tx = f4(1.5f) * sx[m - 1 - c_lo] - f4(0.5f) * ix;
                    ty = f4(1.5f) * sy[m - 1 - c_lo] - f4(0.5f) * iy;
                } else {
                    inner(k, tx, ty);
                }
            };
            F4 t0x, t0y, t1x, t1y;
            tangent(seg, t0x, t0y);
            tangent(seg + 1, t1x, t1y);
            const int cs = seg - c_lo;
            const F4 d = du[cs];
            t0x = d * t0x;
            t0y = d * t0y;
            t1x = d * t1x;
            t1y = d * t1y;
            // P = p0 + c1 s + c2 s² + c3 s³ with c1 = t0, c2 = 3Δ − 2t0 − t1, c3 = −2Δ + t0 + t1.
            const F4 c2x = f4(3.0f) * cx[cs] - f4(2.0f) * t0x - t1x, c2y = f4(3.0f) * cy[cs] - f4(2.0f) * t0y - t1y;
            const F4 c3x = t0x + t1x - f4(2.0f) * cx[cs], c3y = t0y + t1y - f4(2.0f) * cy[cs];
            const F4 U = f4(u), ih = f4(1.0f / h), ih2 = f4(1.0f / (h * h));
            const F4 vx = (t0x + U * (f4(2.0f) * c2x + f4(3.0f) * U * c3x)) * ih;
            const F4 vy = (t0y + U * (f4(2.0f) * c2y + f4(3.0f) * U * c3y)) * ih;
            const F4 ax = (f4(2.0f) * c2x + f4(6.0f) * U * c3x) * ih2;
            const F4 ay = (f4(2.0f) * c2y + f4(6.0f) * U * c3y) * ih2;
            const F4 sp2 = vx * vx + vy * vy;
            const F4 cube = sp2 * sqrt4(sp2);
            const F4 cross = vx * ay - vy * ax;
            const F4 kappa = positive_or_zero(cube, max4(cross, f4(0.0f) - cross) / max4(cube, f4(1e-30f)));
            for (int l = 0; l < 4 && a + l < active(); ++l) sum += curv_factor_[a + l] * static_cast<double>(kappa[l]);
        }
        return sum;
    }

    /// Eq. (2)'s scores of the frames k = a + 1 … b − 1 between chosen frames a and b (linear
    /// distances) into out[k − a − 1]: all active joints of a frame at once, from the
    /// frame-major copies.
    void eq2_scores(int a, int b, std::vector<double>& out) const {
        const std::size_t Wz = static_cast<std::size_t>(lanes_);
        out.assign(static_cast<std::size_t>(std::max(0, b - a - 1)), 0.0);
        const double *xa = &xs_[a * Wz], *ya = &ys_[a * Wz], *xb = &xs_[b * Wz], *yb = &ys_[b * Wz];
        const double* w = eq2_lanes_.data();
        for (int k = a + 1; k < b; ++k) {
            const double *xk = &xs_[k * Wz], *yk = &ys_[k * Wz];
#if defined(__SSE2__) || defined(_M_X64)
            __m128d acc = _mm_setzero_pd();
            for (std::size_t l = 0; l < Wz; l += 2) {
                const __m128d px = _mm_loadu_pd(xk + l), py = _mm_loadu_pd(yk + l);
                const __m128d ax = _mm_sub_pd(px, _mm_loadu_pd(xa + l)), ay = _mm_sub_pd(py, _mm_loadu_pd(ya + l));
                const __m128d bx = _mm_sub_pd(px, _mm_loadu_pd(xb + l)), by = _mm_sub_pd(py, _mm_loadu_pd(yb + l));
                const __m128d da = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(ax, ax), _mm_mul_pd(ay, ay)));
                const __m128d db = _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(bx, bx), _mm_mul_pd(by, by)));
                acc = _mm_add_pd(acc, _mm_mul_pd(_mm_loadu_pd(w + l), _mm_add_pd(da, db)));
            }
            double lanes[2];
            _mm_storeu_pd(lanes, acc);
            out[k - a - 1] = lanes[0] + lanes[1];
#else
            double sum[2] = {0.0, 0.0};  // the SSE2 path's two lanes, in its order
            for (std::size_t l = 0; l < Wz; ++l) {
                const double ax = xk[l] - xa[l], ay = yk[l] - ya[l], bx = xk[l] - xb[l], by = yk[l] - yb[l];
                sum[l % 2] += w[l] * (std::sqrt(ax * ax + ay * ay) + std::sqrt(bx * bx + by * by));
            }
            out[k - a - 1] = sum[0] + sum[1];
#endif
        }
    }

    /// The weighted chord of frames u < v: Σ_j (W_j/T_j)·|C_j(v) − C_j(u)| (Eq. (2)'s weights).
    double chord(int u, int v) const {
        double sum = 0.0;
        for (int j = 0; j < active(); ++j) sum += eq2_weight_[j] * glm::length(at(j, v) - at(j, u));
        return sum;
    }

    /// Cumulative raw-path surrogate: F(k) = Σ_j (W_j/T_j) · path_j(0..k), F(N) = 1.
    std::vector<double> cumulative_path() const {
        std::vector<double> F(static_cast<std::size_t>(frames_), 0.0);
        for (int k = 1; k < frames_; ++k) {
            double step = 0.0;
            for (int j = 0; j < active(); ++j) step += eq2_weight_[j] * glm::length(at(j, k) - at(j, k - 1));
            F[k] = F[k - 1] + step;
        }
        return F;
    }

    /// Phase 2d's local model (Tsume::window_program), frozen at placement L: each active
    /// joint's factor W_j / (T_j · Σ W) of Algorithm 1 with T_j its total length through L (0
    /// for a joint left out), and the natural spline's second derivatives at L's knots. False
    /// when every joint is left out (D is uniform: nothing to model).
    bool freeze(const std::vector<int>& L) {
        const int m = static_cast<int>(L.size()) - 1, A = active();
        const std::size_t Wz = static_cast<std::size_t>(lanes_);
        if (xf_.empty()) {  // single-precision copies of xs_, ys_ for local_distance()
            xf_.assign(xs_.begin(), xs_.end());
            yf_.assign(ys_.begin(), ys_.end());
        }
        fscale_.assign(Wz, 0.0f);
        fMx_.assign(Wz * (m + 1), 0.0f);
        fMy_.assign(Wz * (m + 1), 0.0f);
        if (still()) return false;
        prepare_knots(L);
        double used = 0.0;
        std::vector<double> scale(static_cast<std::size_t>(A), 0.0);
        for (int a = 0; a < A; ++a) {
            build(L, a);
            double total = 0.0;
            for (int s = 0; s < m; ++s) total += cubic_length(cubic_[s]);
            if (type_ == CurveType::NaturalCubic && static_cast<int>(M_.size()) == m + 1)
                for (int i = 0; i <= m; ++i) {
                    fMx_[i * Wz + a] = static_cast<float>(M_[i].x);
                    fMy_[i * Wz + a] = static_cast<float>(M_[i].y);
                }
            if (!(total > 1e-12)) continue;  // left out, as in compute()
            scale[a] = weight_[a] / total;
            used += weight_[a];
        }
        if (!(used > 0.0)) return false;
        for (int a = 0; a < A; ++a) fscale_[a] = static_cast<float>(scale[a] / used);
        return true;
    }

    /// The modelled D of the segment [x[2], x[3]] among the knots x[0] … x[5] (frames of the
    /// consecutive knots s − 2 … s + 3 of a placement; −1 beyond a key), knot index `s` of the
    /// frozen placement: Σ_j scale_j · ℓ_j with ℓ_j the length of joint j's curve segment
    /// built from these knots. Exact for Catmull-Rom and linear curves (their segment depends
    /// on x[1] … x[4] only, paper §5.1's curves); for the natural spline the second
    /// derivatives at the inner knots among x[1] … x[4] solve the spline's equations there
    /// (curves.cpp's tridiagonal system, restricted) with those at x[0] and x[5] frozen at the
    /// placement's knots s − 2 and s + 3: a knot's influence decays by about 2 − √3 per knot,
    /// so freezing two knots away errs far less than freezing the neighbours would (measured on
    /// the dense mocap cases: a one-knot move changes a joint's segment length by up to 100%,
    /// frozen neighbours mispredict that by up to 40%, frozen second neighbours by a few %).
    /// Single precision, four joints at a time, lengths by one 8-point Gauss–Legendre panel:
    /// the model is corrected to the measured D at its own placement, so only differences
    /// matter, and those are compared with margins of 1e-3 or more.
    double local_distance(const int* x, int s, int m) const {
        const GaussRule& g = gauss_rules()[8];
        const std::size_t Wz = static_cast<std::size_t>(lanes_);
        const float h = static_cast<float>(x[3] - x[2]);
        // Natural spline: unknowns M_i for the inner knots among x[1..4] (a consecutive run
        // [u0, u1]); the system's factorization depends on the knots only.
        int u0 = 5, u1 = 0;
        float cp[6] = {}, iden[6] = {}, lw[6] = {}, ilo[6] = {}, iup[6] = {}, lo[6] = {}, up[6] = {};
        if (type_ == CurveType::NaturalCubic) {
            for (int i = 1; i <= 4; ++i)
                if (x[i] > 0 && x[i] < N_) {
                    u0 = std::min(u0, i);
                    u1 = std::max(u1, i);
                }
            for (int i = u0; i <= u1; ++i) {
                lo[i] = static_cast<float>(x[i] - x[i - 1]);
                up[i] = static_cast<float>(x[i + 1] - x[i]);
                ilo[i] = 6.0f / lo[i];
                iup[i] = 6.0f / up[i];
                lw[i] = i == u0 ? 0.0f : lo[i];
                const float den = 2.0f * (lo[i] + up[i]) - lw[i] * (i == u0 ? 0.0f : cp[i - 1]);
                iden[i] = 1.0f / den;
                cp[i] = up[i] * iden[i];
            }
        }
        const bool frozen_lo = u0 == 1 && s >= 2, frozen_hi = u1 == 4 && s + 3 <= m;
        const float* mlx = frozen_lo ? &fMx_[(s - 2) * Wz] : nullptr;
        const float* mly = frozen_lo ? &fMy_[(s - 2) * Wz] : nullptr;
        const float* mhx = frozen_hi ? &fMx_[(s + 3) * Wz] : nullptr;
        const float* mhy = frozen_hi ? &fMy_[(s + 3) * Wz] : nullptr;
        // The 8-point rule on [0, 1] in single precision, made once (this is phases 2d/2e's
        // innermost call).
        static const std::array<float, 16> rule = [&g] {
            std::array<float, 16> r{};
            for (int k = 0; k < 8; ++k) {
                r[k] = static_cast<float>(0.5 + 0.5 * g.x[k]);
                r[8 + k] = static_cast<float>(0.5 * g.w[k]);
            }
            return r;
        }();
        const float* node = rule.data();
        const float* weight = rule.data() + 8;
        F4 acc = f4(0.0f);
        for (std::size_t a = 0; a < Wz; a += 4) {
            auto X = [&](int i) { return load4(&xf_[static_cast<std::size_t>(x[i]) * Wz + a]); };
            auto Y = [&](int i) { return load4(&yf_[static_cast<std::size_t>(x[i]) * Wz + a]); };
            const F4 p1x = X(2), p1y = Y(2), p2x = X(3), p2y = Y(3);
            F4 Ax, Ay, Bx = f4(0.0f), By = f4(0.0f), Cx = f4(0.0f), Cy = f4(0.0f);  // P' = A + uB + u²C
            if (type_ == CurveType::Linear) {
                Ax = p2x - p1x;
                Ay = p2y - p1y;
            } else if (type_ == CurveType::NaturalCubic) {
                F4 Mx[6], My[6], rx[6], ry[6];
                for (int i = 0; i < 6; ++i) Mx[i] = My[i] = f4(0.0f);
                for (int i = u0; i <= u1; ++i) {
                    const F4 ax = X(i - 1), ay = Y(i - 1), bx = X(i), by = Y(i), cx = X(i + 1), cy = Y(i + 1);
                    F4 qx = (cx - bx) * f4(iup[i]) - (bx - ax) * f4(ilo[i]);
                    F4 qy = (cy - by) * f4(iup[i]) - (by - ay) * f4(ilo[i]);
                    if (i == u0 && mlx) {
                        qx -= f4(lo[i]) * load4(mlx + a);
                        qy -= f4(lo[i]) * load4(mly + a);
                    }
                    if (i == u1 && mhx) {
                        qx -= f4(up[i]) * load4(mhx + a);
                        qy -= f4(up[i]) * load4(mhy + a);
                    }
                    if (i > u0) {
                        qx -= f4(lw[i]) * rx[i - 1];
                        qy -= f4(lw[i]) * ry[i - 1];
                    }
                    rx[i] = qx * f4(iden[i]);
                    ry[i] = qy * f4(iden[i]);
                }
                if (u0 <= u1) {
                    Mx[u1] = rx[u1];
                    My[u1] = ry[u1];
                    for (int i = u1 - 1; i >= u0; --i) {
                        Mx[i] = rx[i] - f4(cp[i]) * Mx[i + 1];
                        My[i] = ry[i] - f4(cp[i]) * My[i + 1];
                    }
                }
                // The cubic of build(): c1 = Δp − h²(2M1 + M2)/6, c2 = h²M1/2, c3 = h²(M2 − M1)/6.
                const F4 hh = f4(h * h);
                Ax = (p2x - p1x) - hh * (f4(2.0f) * Mx[2] + Mx[3]) * f4(1.0f / 6.0f);
                Ay = (p2y - p1y) - hh * (f4(2.0f) * My[2] + My[3]) * f4(1.0f / 6.0f);
                Bx = hh * Mx[2];
                By = hh * My[2];
                Cx = hh * (Mx[3] - Mx[2]) * f4(0.5f);
                Cy = hh * (My[3] - My[2]) * f4(0.5f);
            } else {
                // Centripetal Catmull-Rom with "natural" end tangents, as build().
                auto slope = [](F4 cx, F4 cy, F4& du, F4& sx, F4& sy) {
                    du = sqrt4(sqrt4(cx * cx + cy * cy));
                    const F4 inv = f4(1.0f) / max4(du, f4(1e-30f));
                    sx = positive_or_zero(du, cx * inv);
                    sy = positive_or_zero(du, cy * inv);
                };
                auto tangent = [](F4 du0, F4 s0x, F4 s0y, F4 du1, F4 s1x, F4 s1y, F4& tx, F4& ty) {
                    const F4 sum = du0 + du1;
                    const F4 inv = f4(1.0f) / max4(sum, f4(1e-30f));
                    tx = positive_or_zero(sum, (du1 * s0x + du0 * s1x) * inv);
                    ty = positive_or_zero(sum, (du1 * s0y + du0 * s1y) * inv);
                };
                F4 du, sx, sy, du0 = f4(0.0f), s0x = f4(0.0f), s0y = f4(0.0f), du2 = f4(0.0f), s2x = f4(0.0f),
                               s2y = f4(0.0f);
                slope(p2x - p1x, p2y - p1y, du, sx, sy);
                if (x[1] >= 0) slope(p1x - X(1), p1y - Y(1), du0, s0x, s0y);
                if (x[4] >= 0) slope(X(4) - p2x, Y(4) - p2y, du2, s2x, s2y);
                F4 t1x = sx, t1y = sy, t2x = sx, t2y = sy;
                if (x[1] >= 0 || x[4] >= 0) {
                    if (x[1] >= 0) tangent(du0, s0x, s0y, du, sx, sy, t1x, t1y);
                    if (x[4] >= 0) tangent(du, sx, sy, du2, s2x, s2y, t2x, t2y);
                    if (x[1] < 0) {
                        t1x = f4(1.5f) * sx - f4(0.5f) * t2x;
                        t1y = f4(1.5f) * sy - f4(0.5f) * t2y;
                    }
                    if (x[4] < 0) {
                        t2x = f4(1.5f) * sx - f4(0.5f) * t1x;
                        t2y = f4(1.5f) * sy - f4(0.5f) * t1y;
                    }
                }
                // c1 = du·T1, c2 = 3Δp − 2c1 − du·T2, c3 = −2Δp + c1 + du·T2.
                const F4 c1x = du * t1x, c1y = du * t1y, v2x = du * t2x, v2y = du * t2y;
                const F4 dx = p2x - p1x, dy = p2y - p1y;
                Ax = c1x;
                Ay = c1y;
                Bx = f4(2.0f) * (f4(3.0f) * dx - f4(2.0f) * c1x - v2x);
                By = f4(2.0f) * (f4(3.0f) * dy - f4(2.0f) * c1y - v2y);
                Cx = f4(3.0f) * (c1x + v2x - f4(2.0f) * dx);
                Cy = f4(3.0f) * (c1y + v2y - f4(2.0f) * dy);
            }
            F4 len = f4(0.0f);
            for (int k = 0; k < 8; ++k) {
                const F4 u = f4(node[k]);
                const F4 vx = Ax + u * (Bx + u * Cx), vy = Ay + u * (By + u * Cy);
                len += f4(weight[k]) * sqrt4(vx * vx + vy * vy);
            }
            acc += load4(&fscale_[a]) * len;
        }
        return static_cast<double>(acc[0]) + acc[1] + acc[2] + acc[3];
    }

private:
    enum Kind { kExact, kEstimate };
    void lookup(const std::vector<int>& L, std::vector<double>& D, Kind kind) {
        const int m = static_cast<int>(L.size()) - 1;
        if (still()) {
            D.assign(static_cast<std::size_t>(m), 1.0 / m);
            return;
        }
        // The searches ask about placements of one size at a time (PARTITION(n) and its final
        // pass), so the table holds entries of the size asked last, in flat arrays (no
        // allocation per entry), and starts afresh when the size changes. A hit returns what
        // compute() would: the estimate does not depend on the order of the calls.
        const std::size_t knots = L.size();
        if (knots != memo_knots_) {
            memo_knots_ = knots;
            memo_kind_.assign(kMemoSlots, -1);
            memo_hash_.assign(kMemoSlots, 0);
            memo_frames_.resize(kMemoSlots * knots);
            memo_distances_.resize(kMemoSlots * (knots - 1));
        }
        std::uint64_t h = 1469598103934665603ull + static_cast<std::uint64_t>(kind);  // FNV-1a
        for (int f : L) h = (h ^ static_cast<std::uint32_t>(f)) * 1099511628211ull;
        const std::size_t slot = h & (kMemoSlots - 1);
        int* frames = &memo_frames_[slot * knots];
        double* distances = &memo_distances_[slot * (knots - 1)];
        if (memo_kind_[slot] == kind && memo_hash_[slot] == h && std::equal(L.begin(), L.end(), frames)) {
            D.assign(distances, distances + m);
            return;
        }
        compute(L, D, kind);
        memo_kind_[slot] = kind;
        memo_hash_[slot] = h;
        std::copy(L.begin(), L.end(), frames);
        std::copy(D.begin(), D.end(), distances);
    }

    void compute(const std::vector<int>& L, std::vector<double>& D, Kind kind) {
        if (kind != kExact) {
            compute_estimate(L, D);
            return;
        }
        const int m = static_cast<int>(L.size()) - 1;
        D.assign(static_cast<std::size_t>(m), 0.0);
        prepare_knots(L);
        len_.resize(static_cast<std::size_t>(m));
        double used = 0.0;
        for (int a = 0; a < active(); ++a) {
            build(L, a);
            double total = 0.0;
            for (int s = 0; s < m; ++s) total += (len_[s] = cubic_length(cubic_[s]));
            if (!(total > 1e-12)) continue;  // R_j undefined: points coincide at the chosen frames
            const double w = weight_[a] / total;
            for (int s = 0; s < m; ++s) D[s] += w * len_[s];
            used += weight_[a];
        }
        if (!(used > 0.0)) {
            std::fill(D.begin(), D.end(), 1.0 / m);
            return;
        }
        for (double& d : D) d /= used;
    }

    // estimate(): the same curves as build(), all active joints at once (joint index fastest),
    // and each segment's length from equal 8-point Gauss–Legendre panels: one per 16 frames of
    // the segment (at most kMaxPanels) on a natural cubic, one on a Catmull-Rom segment.
    // Measured on random placements in the shared clips (relative error of a segment's D,
    // 99.9th percentile): Catmull-Rom with one panel 1.3e-4 … 2.3e-4 whatever the segment's
    // length, 1 to 400 frames (its speed is smooth: no cusps), so more panels on long segments
    // bought nothing; a natural cubic overshoots and its error grows with the length without
    // them (one panel 1.2e-2 beyond 32 frames, the rule 2e-4 beyond 64).
    static constexpr int kFramesPerPanel = 16;
    int panels(int frames) const {
        if (type_ == CurveType::CatmullRom) return 1;
        return std::clamp((frames + kFramesPerPanel - 1) / kFramesPerPanel, 1, kMaxPanels);
    }
    void compute_estimate(const std::vector<int>& L, std::vector<double>& D) {
        const int m = static_cast<int>(L.size()) - 1, A = active(), W = lanes_;
        const std::size_t knots = static_cast<std::size_t>(m) + 1, Wz = static_cast<std::size_t>(W);
        // Catmull-Rom is local: a segment's cubic depends on knots s − 1 … s + 2 only, so
        // against the placement estimated last (the searches try one or two moved knots at a
        // time) only the segments near a changed knot are rebuilt and measured. The others
        // keep their lengths, which are what a full pass would compute from the same knots
        // with the same operations: the estimate does not depend on the order of the calls.
        const bool local = type_ == CurveType::CatmullRom && est_frames_.size() == L.size() && m >= 2;
        knot_dirty_.assign(knots, 1);
        if (local)
            for (std::size_t i = 0; i < knots; ++i) knot_dirty_[i] = L[i] != est_frames_[i];
        est_frames_ = L;
        // Speed polynomial of every (segment, joint), P'(s) = a + b s + q s², in single
        // precision: segment s holds a_x, a_y, b_x, b_y, q_x, q_y, W values each.
        coef_.resize(static_cast<std::size_t>(m) * 6 * Wz);
        // Knot i's positions: the chosen frame's row of the frame-major copies.
        auto X = [&](int i) { return &xs_[static_cast<std::size_t>(L[i]) * Wz]; };
        auto Y = [&](int i) { return &ys_[static_cast<std::size_t>(L[i]) * Wz]; };
        if (type_ == CurveType::NaturalCubic) {
            prepare_knots(L);
            mx_.resize(knots * Wz);
            my_.resize(knots * Wz);
            std::fill_n(&mx_[0], W, 0.0);
            std::fill_n(&my_[0], W, 0.0);
            std::fill_n(&mx_[m * Wz], W, 0.0);
            std::fill_n(&my_[m * Wz], W, 0.0);
            if (m >= 2) {
                rx_.resize(knots * Wz);
                ry_.resize(knots * Wz);
                std::fill_n(&rx_[0], W, 0.0);
                std::fill_n(&ry_[0], W, 0.0);
                for (int i = 1; i < m; ++i) {
                    const double iden = 1.0 / denom_[i];
                    const double ilo = 6.0 * iden / (L[i] - L[i - 1]), iup = 6.0 * iden / (L[i + 1] - L[i]);
                    const double low = lower_[i] * iden;
                    const double* __restrict x0 = X(i - 1);
                    const double* __restrict x1 = X(i);
                    const double* __restrict x2 = X(i + 1);
                    const double* __restrict y0 = Y(i - 1);
                    const double* __restrict y1 = Y(i);
                    const double* __restrict y2 = Y(i + 1);
                    double* __restrict rxi = &rx_[i * Wz];
                    double* __restrict ryi = &ry_[i * Wz];
                    const double* __restrict rxp = &rx_[(i - 1) * Wz];
                    const double* __restrict ryp = &ry_[(i - 1) * Wz];
#if defined(__SSE2__) || defined(_M_X64)
                    const __m128d vup = _mm_set1_pd(iup), vlo = _mm_set1_pd(ilo), vlow = _mm_set1_pd(low);
                    for (int a = 0; a < W; a += 2) {
                        const __m128d p1x = _mm_loadu_pd(x1 + a), p1y = _mm_loadu_pd(y1 + a);
                        _mm_storeu_pd(rxi + a, _mm_sub_pd(_mm_sub_pd(_mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(x2 + a), p1x), vup),
                                                                     _mm_mul_pd(_mm_sub_pd(p1x, _mm_loadu_pd(x0 + a)), vlo)),
                                                          _mm_mul_pd(vlow, _mm_loadu_pd(rxp + a))));
                        _mm_storeu_pd(ryi + a, _mm_sub_pd(_mm_sub_pd(_mm_mul_pd(_mm_sub_pd(_mm_loadu_pd(y2 + a), p1y), vup),
                                                                     _mm_mul_pd(_mm_sub_pd(p1y, _mm_loadu_pd(y0 + a)), vlo)),
                                                          _mm_mul_pd(vlow, _mm_loadu_pd(ryp + a))));
                    }
#else
                    for (int a = 0; a < W; ++a) {
                        rxi[a] = (x2[a] - x1[a]) * iup - (x1[a] - x0[a]) * ilo - low * rxp[a];
                        ryi[a] = (y2[a] - y1[a]) * iup - (y1[a] - y0[a]) * ilo - low * ryp[a];
                    }
#endif
                }
                std::copy_n(&rx_[(m - 1) * Wz], W, &mx_[(m - 1) * Wz]);
                std::copy_n(&ry_[(m - 1) * Wz], W, &my_[(m - 1) * Wz]);
                for (int i = m - 2; i >= 1; --i) {
                    const double cp = cprime_[i];
                    double* __restrict mxi = &mx_[i * Wz];
                    double* __restrict myi = &my_[i * Wz];
                    const double* __restrict mxn = &mx_[(i + 1) * Wz];
                    const double* __restrict myn = &my_[(i + 1) * Wz];
                    const double* __restrict rxi = &rx_[i * Wz];
                    const double* __restrict ryi = &ry_[i * Wz];
#if defined(__SSE2__) || defined(_M_X64)
                    const __m128d vcp = _mm_set1_pd(cp);
                    for (int a = 0; a < W; a += 2) {
                        _mm_storeu_pd(mxi + a, _mm_sub_pd(_mm_loadu_pd(rxi + a), _mm_mul_pd(vcp, _mm_loadu_pd(mxn + a))));
                        _mm_storeu_pd(myi + a, _mm_sub_pd(_mm_loadu_pd(ryi + a), _mm_mul_pd(vcp, _mm_loadu_pd(myn + a))));
                    }
#else
                    for (int a = 0; a < W; ++a) {
                        mxi[a] = rxi[a] - cp * mxn[a];
                        myi[a] = ryi[a] - cp * myn[a];
                    }
#endif
                }
            }
            for (int s = 0; s < m; ++s) {
                const double h = L[s + 1] - L[s], hh = h * h, hh6 = hh / 6.0, hh2 = 0.5 * hh;
                const double* __restrict x0 = X(s);
                const double* __restrict x1 = X(s + 1);
                const double* __restrict y0 = Y(s);
                const double* __restrict y1 = Y(s + 1);
                const double* __restrict m0x = &mx_[s * Wz];
                const double* __restrict m0y = &my_[s * Wz];
                const double* __restrict m1x = &mx_[(s + 1) * Wz];
                const double* __restrict m1y = &my_[(s + 1) * Wz];
                float* __restrict c = &coef_[s * 6 * Wz];
#if defined(__SSE2__) || defined(_M_X64)
                const __m128d v6 = _mm_set1_pd(hh6), vh = _mm_set1_pd(hh), v2 = _mm_set1_pd(hh2), two = _mm_set1_pd(2.0);
                auto store = [](float* out, __m128d lo, __m128d hi) {  // four doubles → four floats
                    _mm_storeu_ps(out, _mm_movelh_ps(_mm_cvtpd_ps(lo), _mm_cvtpd_ps(hi)));
                };
                for (int a = 0; a < W; a += 4) {
                    __m128d ax[2], ay[2], bx[2], by[2], qx[2], qy[2];
                    for (int h2 = 0; h2 < 2; ++h2) {
                        const int b = a + 2 * h2;
                        const __m128d u0x = _mm_loadu_pd(m0x + b), u1x = _mm_loadu_pd(m1x + b);
                        const __m128d u0y = _mm_loadu_pd(m0y + b), u1y = _mm_loadu_pd(m1y + b);
                        ax[h2] = _mm_sub_pd(_mm_sub_pd(_mm_loadu_pd(x1 + b), _mm_loadu_pd(x0 + b)),
                                            _mm_mul_pd(v6, _mm_add_pd(_mm_mul_pd(two, u0x), u1x)));
                        ay[h2] = _mm_sub_pd(_mm_sub_pd(_mm_loadu_pd(y1 + b), _mm_loadu_pd(y0 + b)),
                                            _mm_mul_pd(v6, _mm_add_pd(_mm_mul_pd(two, u0y), u1y)));
                        bx[h2] = _mm_mul_pd(vh, u0x);  // 2 c2
                        by[h2] = _mm_mul_pd(vh, u0y);
                        qx[h2] = _mm_mul_pd(v2, _mm_sub_pd(u1x, u0x));  // 3 c3
                        qy[h2] = _mm_mul_pd(v2, _mm_sub_pd(u1y, u0y));
                    }
                    store(c + a, ax[0], ax[1]);
                    store(c + W + a, ay[0], ay[1]);
                    store(c + 2 * W + a, bx[0], bx[1]);
                    store(c + 3 * W + a, by[0], by[1]);
                    store(c + 4 * W + a, qx[0], qx[1]);
                    store(c + 5 * W + a, qy[0], qy[1]);
                }
#else
                for (int a = 0; a < W; ++a) {
                    c[a] = static_cast<float>((x1[a] - x0[a]) - hh6 * (2.0 * m0x[a] + m1x[a]));
                    c[W + a] = static_cast<float>((y1[a] - y0[a]) - hh6 * (2.0 * m0y[a] + m1y[a]));
                    c[2 * W + a] = static_cast<float>(hh * m0x[a]);                // 2 c2
                    c[3 * W + a] = static_cast<float>(hh * m0y[a]);
                    c[4 * W + a] = static_cast<float>(hh2 * (m1x[a] - m0x[a]));    // 3 c3
                    c[5 * W + a] = static_cast<float>(hh2 * (m1y[a] - m0y[a]));
                }
#endif
            }
        } else {  // centripetal Catmull-Rom, as build(), recomputing only what L changed
            estimate_catmull_rom(L, X, Y);
        }
        // Lengths: equal 8-point panels, all joints of a segment per node, in single precision
        // (the speeds' rounding, ~1e-7 relative, is far below the estimate's own error).
        seglen_.resize(static_cast<std::size_t>(m) * Wz);
        for (int s = 0; s < m; ++s) {
            if (type_ == CurveType::CatmullRom && !seg_dirty_[s]) continue;  // as computed before, or memoized
            const NodeTable& nt = node_table(panels(L[s + 1] - L[s]));
            lengths(&coef_[s * 6 * Wz], nt.t.data(), nt.w.data(), static_cast<int>(nt.t.size()), &seglen_[s * Wz], W);
            if (type_ == CurveType::CatmullRom && seg_slot_[s] >= 0)
                std::copy_n(&seglen_[s * Wz], W, &seg_lengths_[static_cast<std::size_t>(seg_slot_[s]) * Wz]);
        }
        D.assign(static_cast<std::size_t>(m), 0.0);
        total_.assign(Wz, 0.0);
        {
            double* __restrict tot = total_.data();
            const float* __restrict len = seglen_.data();
            for (int s = 0; s < m; ++s)
                for (int a = 0; a < W; ++a) tot[a] += len[s * Wz + a];
        }
        double used = 0.0;
        for (int a = 0; a < A; ++a) {
            if (!(total_[a] > 1e-12)) {  // R_j undefined: points coincide at the chosen frames
                total_[a] = 0.0;
                continue;
            }
            total_[a] = weight_[a] / total_[a];
            used += weight_[a];
        }
        for (int a = A; a < W; ++a) total_[a] = 0.0;
        {
            // Four segments at a time: each D[s] still sums its joints in order (the same
            // value), but four independent sums keep the adder busy instead of one chain.
            const double* __restrict tot = total_.data();
            const float* __restrict len = seglen_.data();
            int s = 0;
            for (; s + 4 <= m; s += 4) {
                const float *l0 = len + s * Wz, *l1 = l0 + Wz, *l2 = l1 + Wz, *l3 = l2 + Wz;
                double d0 = 0.0, d1 = 0.0, d2 = 0.0, d3 = 0.0;
                for (int a = 0; a < A; ++a) {
                    d0 += tot[a] * l0[a];
                    d1 += tot[a] * l1[a];
                    d2 += tot[a] * l2[a];
                    d3 += tot[a] * l3[a];
                }
                D[s] = d0;
                D[s + 1] = d1;
                D[s + 2] = d2;
                D[s + 3] = d3;
            }
            for (; s < m; ++s) {
                const float* l0 = len + s * Wz;
                double d = 0.0;
                for (int a = 0; a < A; ++a) d += tot[a] * l0[a];
                D[s] = d;
            }
        }
        if (!(used > 0.0)) {
            std::fill(D.begin(), D.end(), 1.0 / m);
            return;
        }
        for (double& d : D) d /= used;
    }

    // The Catmull-Rom part of compute_estimate for the knots flagged in knot_dirty_: chord
    // lengths and slopes of the segments touching a changed knot, tangents of the knots
    // within one of one (the end tangents also look two knots in), and the speed polynomial
    // of every segment whose inputs changed (seg_dirty_, which the length loop follows).
    // Single precision from the chords on, four joints at a time: a chord is the difference
    // of two double positions (so no cancellation is left for floats to amplify), and the
    // rest — two square roots, slopes, tangents, coefficients — loses about 1e-7 relative,
    // while the speed polynomial was rounded to single precision anyway. The estimate only
    // ranks placements (every reported D is distances()), and this part of it was a quarter
    // of the in-between search in double precision.
    template <class XF, class YF>
    void estimate_catmull_rom(const std::vector<int>& L, XF X, YF Y) {
        const int m = static_cast<int>(L.size()) - 1, W = lanes_;
        const std::size_t knots = static_cast<std::size_t>(m) + 1, Wz = static_cast<std::size_t>(W);
        const auto dirty = [&](int i) { return i >= 0 && i <= m && knot_dirty_[i]; };
        cxf_.resize(static_cast<std::size_t>(m) * Wz);
        cyf_.resize(static_cast<std::size_t>(m) * Wz);
        duf_.resize(static_cast<std::size_t>(m) * Wz);
        sxf_.resize(static_cast<std::size_t>(m) * Wz);
        syf_.resize(static_cast<std::size_t>(m) * Wz);
        txf_.resize(knots * Wz);
        tyf_.resize(knots * Wz);
        chord_dirty_.assign(static_cast<std::size_t>(m), 0);
        tangent_dirty_.assign(knots, 0);
        seg_dirty_.assign(static_cast<std::size_t>(m), 0);
        for (int s = 0; s < m; ++s) chord_dirty_[s] = dirty(s) || dirty(s + 1);
        for (int i = 1; i < m; ++i) tangent_dirty_[i] = chord_dirty_[i - 1] || chord_dirty_[i];
        if (m == 1) {
            tangent_dirty_[0] = tangent_dirty_[1] = chord_dirty_[0];
        } else {
            tangent_dirty_[0] = chord_dirty_[0] || tangent_dirty_[1];
            tangent_dirty_[m] = chord_dirty_[m - 1] || tangent_dirty_[m - 1];
        }
        for (int s = 0; s < m; ++s) seg_dirty_[s] = chord_dirty_[s] || tangent_dirty_[s] || tangent_dirty_[s + 1];
        // A segment's lengths depend on its four knots only (an end segment on three, marked
        // by −1), so a segment measured before in any placement is copied from the segment
        // memo instead of being rebuilt: the searches keep revisiting the same few knots.
        seglen_.resize(static_cast<std::size_t>(m) * Wz);
        seg_slot_.assign(static_cast<std::size_t>(m), -1);
        if (seg_keys_.empty()) {
            seg_keys_.assign(kSegSlots * 4, -2);
            seg_lengths_.resize(kSegSlots * Wz);
        }
        for (int s = 0; s < m; ++s) {
            if (!seg_dirty_[s]) continue;
            const int k0 = s == 0 ? -1 : L[s - 1], k3 = s + 1 == m ? -1 : L[s + 2];
            std::uint32_t h = 2166136261u;
            for (int k : {k0, L[s], L[s + 1], k3}) h = (h ^ static_cast<std::uint32_t>(k)) * 16777619u;
            const std::size_t slot = (h ^ (h >> 15)) & (kSegSlots - 1);
            int* key = &seg_keys_[slot * 4];
            if (key[0] == k0 && key[1] == L[s] && key[2] == L[s + 1] && key[3] == k3) {
                std::copy_n(&seg_lengths_[slot * Wz], W, &seglen_[s * Wz]);
                seg_dirty_[s] = 0;  // nor its speed polynomial
                continue;
            }
            key[0] = k0;
            key[1] = L[s];
            key[2] = L[s + 1];
            key[3] = k3;
            seg_slot_[s] = static_cast<int>(slot);  // filled once measured
        }

        for (int s = 0; s < m; ++s) {
            if (!chord_dirty_[s]) continue;
            const double *x0 = X(s), *x1 = X(s + 1), *y0 = Y(s), *y1 = Y(s + 1);
            const std::size_t o = s * Wz;
            for (int a = 0; a < W; a += 4) {
                const F4 cx = diff4(x1 + a, x0 + a), cy = diff4(y1 + a, y0 + a);
                const F4 du = sqrt4(sqrt4(cx * cx + cy * cy));
                const F4 inv = f4(1.0f) / max4(du, f4(1e-30f));  // du = 0: the chord is 0 too
                store4(&cxf_[o + a], cx);
                store4(&cyf_[o + a], cy);
                store4(&duf_[o + a], du);
                store4(&sxf_[o + a], cx * inv);
                store4(&syf_[o + a], cy * inv);
            }
        }
        auto S = [&](const std::vector<float>& v, int i, int a) { return load4(&v[i * Wz + a]); };
        if (m == 1) {
            if (tangent_dirty_[0])
                for (int a = 0; a < W; a += 4) {
                    store4(&txf_[a], S(sxf_, 0, a));
                    store4(&txf_[Wz + a], S(sxf_, 0, a));
                    store4(&tyf_[a], S(syf_, 0, a));
                    store4(&tyf_[Wz + a], S(syf_, 0, a));
                }
        } else {
            for (int i = 1; i < m; ++i) {
                if (!tangent_dirty_[i]) continue;
                for (int a = 0; a < W; a += 4) {
                    const F4 d0 = S(duf_, i - 1, a), d1 = S(duf_, i, a);
                    const F4 inv = f4(1.0f) / max4(d0 + d1, f4(1e-30f));
                    store4(&txf_[i * Wz + a], (d1 * S(sxf_, i - 1, a) + d0 * S(sxf_, i, a)) * inv);
                    store4(&tyf_[i * Wz + a], (d1 * S(syf_, i - 1, a) + d0 * S(syf_, i, a)) * inv);
                }
            }
            if (tangent_dirty_[0])
                for (int a = 0; a < W; a += 4) {
                    store4(&txf_[a], f4(1.5f) * S(sxf_, 0, a) - f4(0.5f) * S(txf_, 1, a));
                    store4(&tyf_[a], f4(1.5f) * S(syf_, 0, a) - f4(0.5f) * S(tyf_, 1, a));
                }
            if (tangent_dirty_[m])
                for (int a = 0; a < W; a += 4) {
                    store4(&txf_[m * Wz + a], f4(1.5f) * S(sxf_, m - 1, a) - f4(0.5f) * S(txf_, m - 1, a));
                    store4(&tyf_[m * Wz + a], f4(1.5f) * S(syf_, m - 1, a) - f4(0.5f) * S(tyf_, m - 1, a));
                }
        }
        // c1 = t0, c2 = 3Δ − 2t0 − t1, c3 = −2Δ + t0 + t1 (the speed's coefficients: c1,
        // 2 c2, 3 c3), with the tangents scaled by the segment's parameter length du.
        for (int s = 0; s < m; ++s) {
            if (!seg_dirty_[s]) continue;
            float* c = &coef_[s * 6 * Wz];
            for (int a = 0; a < W; a += 4) {
                const F4 d = S(duf_, s, a), dx = S(cxf_, s, a), dy = S(cyf_, s, a);
                const F4 t0x = d * S(txf_, s, a), t0y = d * S(tyf_, s, a);
                const F4 t1x = d * S(txf_, s + 1, a), t1y = d * S(tyf_, s + 1, a);
                store4(c + a, t0x);
                store4(c + W + a, t0y);
                store4(c + 2 * W + a, f4(2.0f) * (f4(3.0f) * dx - f4(2.0f) * t0x - t1x));
                store4(c + 3 * W + a, f4(2.0f) * (f4(3.0f) * dy - f4(2.0f) * t0y - t1y));
                store4(c + 4 * W + a, f4(3.0f) * (t0x + t1x - f4(2.0f) * dx));
                store4(c + 5 * W + a, f4(3.0f) * (t0y + t1y - f4(2.0f) * dy));
            }
        }
    }

    // Nodes and weights on [0, 1] of `panels` equal 8-point Gauss–Legendre panels.
    static constexpr int kMaxPanels = 8;
    struct NodeTable {
        std::vector<float> t, w;
    };
    static const NodeTable& node_table(int panels) {
        static const std::vector<NodeTable> tables = [] {
            std::vector<NodeTable> v(kMaxPanels + 1);
            const GaussRule& g = gauss_rules()[8];
            for (int P = 1; P <= kMaxPanels; ++P)
                for (int p = 0; p < P; ++p)
                    for (int j = 0; j < 8; ++j) {
                        v[P].t.push_back(static_cast<float>((p + 0.5 * (1.0 + g.x[j])) / P));
                        v[P].w.push_back(static_cast<float>(0.5 * g.w[j] / P));
                    }
            return v;
        }();
        return tables[panels];
    }

#if defined(__SSE2__) || defined(_M_X64)
    // lengths() for the four joints a … a + 3 (SSE); also the tail of lengths_avx.
    static void lengths4(const float* c, int W, int a, const float* t, const float* w, int nodes, float* out) {
        const float *ax = c, *ay = c + W, *bx = c + 2 * W, *by = c + 3 * W, *qx = c + 4 * W, *qy = c + 5 * W;
        const __m128 Ax = _mm_loadu_ps(ax + a), Ay = _mm_loadu_ps(ay + a), Bx = _mm_loadu_ps(bx + a),
                     By = _mm_loadu_ps(by + a), Qx = _mm_loadu_ps(qx + a), Qy = _mm_loadu_ps(qy + a);
        __m128 acc0 = _mm_setzero_ps(), acc1 = _mm_setzero_ps();
        int k = 0;
        for (; k + 1 < nodes; k += 2) {
            const __m128 t0 = _mm_set1_ps(t[k]), t1 = _mm_set1_ps(t[k + 1]);
            const __m128 x0 = _mm_add_ps(Ax, _mm_mul_ps(t0, _mm_add_ps(Bx, _mm_mul_ps(t0, Qx))));
            const __m128 y0 = _mm_add_ps(Ay, _mm_mul_ps(t0, _mm_add_ps(By, _mm_mul_ps(t0, Qy))));
            const __m128 x1 = _mm_add_ps(Ax, _mm_mul_ps(t1, _mm_add_ps(Bx, _mm_mul_ps(t1, Qx))));
            const __m128 y1 = _mm_add_ps(Ay, _mm_mul_ps(t1, _mm_add_ps(By, _mm_mul_ps(t1, Qy))));
            acc0 = _mm_add_ps(acc0, _mm_mul_ps(_mm_set1_ps(w[k]), _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(x0, x0), _mm_mul_ps(y0, y0)))));
            acc1 = _mm_add_ps(acc1, _mm_mul_ps(_mm_set1_ps(w[k + 1]), _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(x1, x1), _mm_mul_ps(y1, y1)))));
        }
        for (; k < nodes; ++k) {
            const __m128 t0 = _mm_set1_ps(t[k]);
            const __m128 x0 = _mm_add_ps(Ax, _mm_mul_ps(t0, _mm_add_ps(Bx, _mm_mul_ps(t0, Qx))));
            const __m128 y0 = _mm_add_ps(Ay, _mm_mul_ps(t0, _mm_add_ps(By, _mm_mul_ps(t0, Qy))));
            acc0 = _mm_add_ps(acc0, _mm_mul_ps(_mm_set1_ps(w[k]), _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(x0, x0), _mm_mul_ps(y0, y0)))));
        }
        _mm_storeu_ps(out + a, _mm_add_ps(acc0, acc1));
    }
#endif

    // out[a] = Σ_k w_k · |a_a + b_a t_k + q_a t_k²| for the W joints of one segment (W a
    // multiple of 4; c holds a_x, a_y, b_x, b_y, q_x, q_y, W values each).
    static void lengths(const float* c, const float* t, const float* w, int nodes, float* out, int W) {
#ifdef MONACA_PARTITION_AVX
        static const bool avx = __builtin_cpu_supports("avx");
        if (avx) {
            lengths_avx(c, t, w, nodes, out, W);
            return;
        }
#endif
#if defined(__SSE2__) || defined(_M_X64)
        for (int a = 0; a < W; a += 4) lengths4(c, W, a, t, w, nodes, out);
#else
        const float *ax = c, *ay = c + W, *bx = c + 2 * W, *by = c + 3 * W, *qx = c + 4 * W, *qy = c + 5 * W;
        for (int a = 0; a < W; ++a) {
            float sum = 0.0f;
            for (int k = 0; k < nodes; ++k) {
                const float vx = ax[a] + t[k] * (bx[a] + t[k] * qx[a]), vy = ay[a] + t[k] * (by[a] + t[k] * qy[a]);
                sum += w[k] * std::sqrt(vx * vx + vy * vy);
            }
            out[a] = sum;
        }
#endif
    }

#ifdef MONACA_PARTITION_AVX
    // lengths() eight joints at a time: the same operations lane by lane (no fused multiply-
    // add), so the values are those of the SSE path to the last bit.
    __attribute__((target("avx"))) static void lengths_avx(const float* c, const float* t, const float* w, int nodes,
                                                          float* out, int W) {
        const float *ax = c, *ay = c + W, *bx = c + 2 * W, *by = c + 3 * W, *qx = c + 4 * W, *qy = c + 5 * W;
        int a = 0;
        for (; a + 8 <= W; a += 8) {
            const __m256 Ax = _mm256_loadu_ps(ax + a), Ay = _mm256_loadu_ps(ay + a), Bx = _mm256_loadu_ps(bx + a),
                         By = _mm256_loadu_ps(by + a), Qx = _mm256_loadu_ps(qx + a), Qy = _mm256_loadu_ps(qy + a);
            __m256 acc0 = _mm256_setzero_ps(), acc1 = _mm256_setzero_ps();
            int k = 0;
            for (; k + 1 < nodes; k += 2) {
                const __m256 t0 = _mm256_set1_ps(t[k]), t1 = _mm256_set1_ps(t[k + 1]);
                const __m256 x0 = _mm256_add_ps(Ax, _mm256_mul_ps(t0, _mm256_add_ps(Bx, _mm256_mul_ps(t0, Qx))));
                const __m256 y0 = _mm256_add_ps(Ay, _mm256_mul_ps(t0, _mm256_add_ps(By, _mm256_mul_ps(t0, Qy))));
                const __m256 x1 = _mm256_add_ps(Ax, _mm256_mul_ps(t1, _mm256_add_ps(Bx, _mm256_mul_ps(t1, Qx))));
                const __m256 y1 = _mm256_add_ps(Ay, _mm256_mul_ps(t1, _mm256_add_ps(By, _mm256_mul_ps(t1, Qy))));
                acc0 = _mm256_add_ps(acc0, _mm256_mul_ps(_mm256_set1_ps(w[k]), _mm256_sqrt_ps(_mm256_add_ps(_mm256_mul_ps(x0, x0), _mm256_mul_ps(y0, y0)))));
                acc1 = _mm256_add_ps(acc1, _mm256_mul_ps(_mm256_set1_ps(w[k + 1]), _mm256_sqrt_ps(_mm256_add_ps(_mm256_mul_ps(x1, x1), _mm256_mul_ps(y1, y1)))));
            }
            for (; k < nodes; ++k) {
                const __m256 t0 = _mm256_set1_ps(t[k]);
                const __m256 x0 = _mm256_add_ps(Ax, _mm256_mul_ps(t0, _mm256_add_ps(Bx, _mm256_mul_ps(t0, Qx))));
                const __m256 y0 = _mm256_add_ps(Ay, _mm256_mul_ps(t0, _mm256_add_ps(By, _mm256_mul_ps(t0, Qy))));
                acc0 = _mm256_add_ps(acc0, _mm256_mul_ps(_mm256_set1_ps(w[k]), _mm256_sqrt_ps(_mm256_add_ps(_mm256_mul_ps(x0, x0), _mm256_mul_ps(y0, y0)))));
            }
            _mm256_storeu_ps(out + a, _mm256_add_ps(acc0, acc1));
        }
        if (a < W) lengths4(c, W, a, t, w, nodes, out);  // four lanes left (W is a multiple of 4)
    }
#endif

    void prepare_knots(const std::vector<int>& L) {
        const int m = static_cast<int>(L.size()) - 1;
        cubic_.resize(static_cast<std::size_t>(m));
        if (type_ != CurveType::NaturalCubic || m < 2) return;
        // Thomas factorization of the natural spline's system (curves.cpp), knots only.
        cprime_.assign(static_cast<std::size_t>(m) + 1, 0.0);
        denom_.assign(static_cast<std::size_t>(m) + 1, 1.0);
        lower_.assign(static_cast<std::size_t>(m) + 1, 0.0);
        for (int i = 1; i < m; ++i) {
            const double lo = L[i] - L[i - 1], up = L[i + 1] - L[i];
            lower_[i] = (i == 1) ? 0.0 : lo;
            denom_[i] = 2.0 * (lo + up) - lower_[i] * cprime_[i - 1];
            cprime_[i] = up / denom_[i];
        }
    }

    void build(const std::vector<int>& L, int a) {
        const int m = static_cast<int>(L.size()) - 1;
        auto P = [&](int i) -> const Vec2& { return at(a, L[i]); };
        switch (type_) {
            case CurveType::Linear:
                for (int i = 0; i < m; ++i) cubic_[i] = {P(i), P(i + 1) - P(i), Vec2(0.0), Vec2(0.0)};
                return;
            case CurveType::NaturalCubic: {
                M_.assign(static_cast<std::size_t>(m) + 1, Vec2(0.0));
                if (m >= 2) {
                    rprime_.assign(static_cast<std::size_t>(m) + 1, Vec2(0.0));
                    for (int i = 1; i < m; ++i) {
                        const double lo = L[i] - L[i - 1], up = L[i + 1] - L[i];
                        const Vec2 rhs = 6.0 * ((P(i + 1) - P(i)) / up - (P(i) - P(i - 1)) / lo);
                        rprime_[i] = (rhs - lower_[i] * rprime_[i - 1]) / denom_[i];
                    }
                    M_[m - 1] = rprime_[m - 1];
                    for (int i = m - 2; i >= 1; --i) M_[i] = rprime_[i] - cprime_[i] * M_[i + 1];
                }
                for (int i = 0; i < m; ++i) {
                    const double h = L[i + 1] - L[i], hh = h * h;
                    cubic_[i] = {P(i), (P(i + 1) - P(i)) - hh * (2.0 * M_[i] + M_[i + 1]) / 6.0,
                                 0.5 * hh * M_[i], hh * (M_[i + 1] - M_[i]) / 6.0};
                }
                return;
            }
            case CurveType::CatmullRom: {
                du_.resize(static_cast<std::size_t>(m));
                slope_.resize(static_cast<std::size_t>(m));
                tangent_.assign(static_cast<std::size_t>(m) + 1, Vec2(0.0));
                for (int i = 0; i < m; ++i) {
                    const Vec2 chord = P(i + 1) - P(i);
                    du_[i] = std::sqrt(glm::length(chord));
                    slope_[i] = du_[i] > 0.0 ? chord / du_[i] : Vec2(0.0);
                }
                if (m == 1) {
                    tangent_[0] = tangent_[1] = slope_[0];
                } else {
                    for (int i = 1; i < m; ++i) {
                        const double sum = du_[i - 1] + du_[i];
                        tangent_[i] = sum > 0.0 ? (du_[i] * slope_[i - 1] + du_[i - 1] * slope_[i]) / sum
                                                : Vec2(0.0);
                    }
                    tangent_[0] = 1.5 * slope_[0] - 0.5 * tangent_[1];
                    tangent_[m] = 1.5 * slope_[m - 1] - 0.5 * tangent_[m - 1];
                }
                for (int i = 0; i < m; ++i) {
                    const Vec2 p0 = P(i), p1 = P(i + 1);
                    const Vec2 t0 = du_[i] * tangent_[i], t1 = du_[i] * tangent_[i + 1];
                    cubic_[i] = {p0, t0, 3.0 * (p1 - p0) - 2.0 * t0 - t1, 2.0 * (p0 - p1) + t0 + t1};
                }
                return;
            }
        }
    }

    CurveType type_;
    int frames_, N_;
    bool still_ = false;
    std::vector<int> joints_;
    std::vector<double> weight_, path_, eq2_weight_, eq2_lanes_, curv_factor_;
    std::vector<Vec2> pos_;
    // Remembered placements of one size (direct-mapped by hash; see lookup()).
    static constexpr std::size_t kMemoSlots = 512;
    std::size_t memo_knots_ = 0;
    std::vector<int> memo_kind_, memo_frames_;
    std::vector<std::uint64_t> memo_hash_;
    std::vector<double> memo_distances_;
    // Work buffers (reused: no allocation in the inner loops once sized).
    std::vector<Cubic> cubic_;
    std::vector<double> len_, cprime_, denom_, lower_, du_;
    // estimate(): frame-major positions and its work arrays (index knot or segment × lanes_).
    int lanes_ = 0;
    std::vector<double> xs_, ys_, rx_, ry_, mx_, my_;
    std::vector<float> coef_, seglen_;
    // Phase 2d's frozen model (freeze()): positions, joint factors, second derivatives.
    std::vector<float> xf_, yf_, fscale_, fMx_, fMy_;
    // estimate()'s Catmull-Rom cache: the placement last estimated and what changed since.
    std::vector<int> est_frames_;
    std::vector<float> cxf_, cyf_, duf_, sxf_, syf_, txf_, tyf_;
    // The segment memo (estimate_catmull_rom): knots (s − 1, s, s + 1, s + 2) → lengths.
    static constexpr std::size_t kSegSlots = 2048;
    std::vector<int> seg_keys_, seg_slot_;
    std::vector<float> seg_lengths_;
    std::vector<char> knot_dirty_, chord_dirty_, tangent_dirty_, seg_dirty_;
    std::vector<double> total_;
    // curvature(): the cubics of the last placement asked about.
    std::vector<int> curve_frames_;
    std::vector<Cubic> curve_cubics_;
    std::vector<Vec2> M_, rprime_, slope_, tangent_;
};

std::vector<double> checked_weights(const Positions2D& interval, const std::vector<double>& weights) {
    if (weights.empty()) return weights;
    if (static_cast<int>(weights.size()) != interval.num_joints)
        throw SettingsError("weights", "expected one weight per joint (" +
                                           std::to_string(interval.num_joints) + "), got " +
                                           std::to_string(weights.size()));
    for (std::size_t j = 0; j < weights.size(); ++j)
        if (!(weights[j] >= 0.0) || !std::isfinite(weights[j]))
            throw SettingsError("weights", "weight of joint " + std::to_string(j) +
                                               " must be finite and >= 0");
    return weights;
}

void check_frames(const std::vector<int>& L, int N) {
    if (L.size() < 2 || L.front() != 0 || L.back() != N)
        throw SettingsError("frames", "chosen frames must start at 0 and end at N = " + std::to_string(N));
    for (std::size_t i = 1; i < L.size(); ++i)
        if (L[i] <= L[i - 1]) throw SettingsError("frames", "chosen frames must be strictly increasing");
}

int checked_fastest(const Positions2D& interval, int fastest) {
    const int N = interval.num_frames - 1;
    if (fastest < 0) return fastest_of_checked(interval);  // its callers checked the interval
    require_range("fastest", fastest, 0, N);
    return std::max(fastest, 1);  // frame 0's speed is frame 1's (d(0) := d(1))
}

// The segment containing step k_h: L_s < k_h <= L_{s+1}.
int segment_of(const std::vector<int>& L, int kh) {
    const auto it = std::lower_bound(L.begin(), L.end(), kh);  // first L_i >= kh
    return std::max(0, static_cast<int>(it - L.begin()) - 1);
}

// Sum of C2 violations (C1 is implied): how far D is from unimodal at segment sh.
double violation(const std::vector<double>& D, int sh) {
    double v = 0.0;
    for (int s = 0; s < sh; ++s) v += std::max(0.0, D[s] - D[s + 1] - kDistanceTolerance);
    for (int s = sh + 1; s < static_cast<int>(D.size()); ++s)
        v += std::max(0.0, D[s] - D[s - 1] - kDistanceTolerance);
    return v;
}

double ratio(double x, double y) {
    const double lo = std::min(x, y), hi = std::max(x, y);
    if (hi <= 0.0) return 1.0;
    return lo > 0.0 ? hi / lo : std::numeric_limits<double>::infinity();
}

// Shifts the chosen frames with indices [lo, hi] by dir (±1), pushing neighbours ahead of the
// moving front along when they would collide (a multi-boundary move). False when a key would
// be reached. Keys (index 0 and the last) never move.
bool shift_block(std::vector<int>& L, int lo, int hi, int dir) {
    const int last = static_cast<int>(L.size()) - 1;
    if (lo < 1 || hi > last - 1 || lo > hi) return false;
    if (dir < 0) {
        int j = lo;  // extend the block down while the frames below are adjacent
        while (j > 1 && L[j] - 1 == L[j - 1]) --j;
        if (L[j] - 1 <= L[j - 1]) return false;
        for (int t = j; t <= hi; ++t) --L[t];
    } else {
        int j = hi;
        while (j < last - 1 && L[j] + 1 == L[j + 1]) ++j;
        if (L[j] + 1 >= L[j + 1]) return false;
        for (int t = lo; t <= j; ++t) ++L[t];
    }
    return true;
}

void evenly_spaced(std::vector<int>& L, int N, int n) {
    L.resize(static_cast<std::size_t>(n) + 2);
    for (int i = 0; i <= n + 1; ++i)
        L[i] = static_cast<int>(std::lround(static_cast<double>(i) * N / (n + 1)));
    for (int i = 1; i <= n + 1; ++i) L[i] = std::max(L[i], L[i - 1] + 1);
    L[n + 1] = N;
    for (int i = n; i >= 1; --i) L[i] = std::min(L[i], L[i + 1] - 1);
}

// ---------------------------------------------------------------------------------------
// 4. Tsume: Algorithm 2 and the final pass
// ---------------------------------------------------------------------------------------

class Tsume {
public:
    Tsume(Measure& measure, int kh, const InbetweenSettings& settings)
        : m_(measure), N_(measure.N()), kh_(kh), settings_(settings) {}

    /// PARTITION(n) from the current arrangement (n − 1 in-betweens); returns the result.
    InbetweenResult next() {
        const int n = static_cast<int>(L_.size()) - 1;  // in-betweens after this step
        if (L_.empty()) {
            L_ = {0, N_};
            return finish(0, L_);
        }
        if (m_.still()) {
            evenly_spaced(L_, N_, n);
            return finish(n, L_);
        }
        if (n == 1)
            first_point();
        else
            add_point();
        const std::vector<int> greedy = L_;
        InbetweenResult r = final_pass();
        int shift = 0;
        for (std::size_t i = 0; i < L_.size(); ++i) shift += std::abs(L_[i] - greedy[i]);
        r.final_shift = shift;
        return r;
    }

private:
    // The greedy steps and the searches compare the estimate of D; the verdicts use D.
    void eval(const std::vector<int>& L) { m_.estimate(L, D_); }
    void estimate(const std::vector<int>& L) { m_.estimate(L, D_); }
    void exact(const std::vector<int>& L) { m_.distances(L, D_); }

    // n = 1 (Algorithm 2 lines 3–6): candidate at k_h, d_p, d_q, then "move the candidate in
    // the direction that swaps their order, to the frame whose ratio of the two new distances
    // is closest to 1/d_p : 1/d_q" (§5.2): the candidate moves into the longer segment, to
    // where the shares cross the target; of the two frames around the crossing the one of
    // least error is chosen (ties: the nearer to k_h), or the last frame before the key when
    // the shares never cross. The error is measured on shares: |d'_0/(d'_0 + d'_1) −
    // d_q/(d_p + d_q)| (decision: bounded, and the same for either orientation of the ratio).
    // The crossing is found by bisection, as the share of segment 0 grows with the
    // candidate's frame (log₂ N evaluations; an earlier version scanned every frame, which
    // gives the same frame wherever the share is monotone, and a walk from k_h took ~N/2).
    void first_point() {
        L_ = {0, std::clamp(kh_, 1, N_ - 1), N_};
        eval(L_);
        const double total = D_[0] + D_[1];
        const double target = total > 0.0 ? D_[1] / total : 0.5;
        const double share0 = total > 0.0 ? D_[0] / total : 0.5;
        if (share0 == target) return;
        const int dir = share0 < target ? +1 : -1;  // segment 0 must grow: move right
        std::vector<int> trial = L_;
        auto error_at = [&](int k, double* signed_gap) {
            trial[1] = k;
            eval(trial);
            const double gap = D_[0] / (D_[0] + D_[1]) - target;
            *signed_gap = gap * dir;  // < 0 before the crossing
            return std::abs(gap);
        };
        // Invariant: the gap at `before` is below 0 (not crossed), at `after` at least 0.
        int before = L_[1], after = dir > 0 ? N_ - 1 : 1;
        double gap = 0.0, err_before = std::abs(share0 - target);
        if (after == before) return;
        double err_after = error_at(after, &gap);
        if (gap < 0.0) {  // never crosses: the frame next to the key, if it errs less
            if (err_after < err_before - 1e-15) L_[1] = after;
            return;
        }
        while (std::abs(after - before) > 1) {  // at most log2(N) + 1 halvings
            const int mid = before + (after - before) / 2;
            const double e = error_at(mid, &gap);
            if (gap < 0.0) {
                before = mid;
                err_before = e;
            } else {
                after = mid;
                err_after = e;
            }
        }
        L_[1] = err_after < err_before - 1e-15 ? after : before;
    }

    // n >= 2 (Algorithm 2 lines 8–24), on the previous result L_ (which meets C1/C2).
    void add_point() {
        // Candidate at k_h, or the nearest free frame (the one below first: it lies inside
        // the segment containing step k_h).
        int c = -1;
        for (int d = 0; d <= N_ && c < 0; ++d)
            for (int k : {kh_ - d, kh_ + d})
                if (c < 0 && k >= 1 && k <= N_ - 1 && !std::binary_search(L_.begin(), L_.end(), k)) c = k;
        const int l = static_cast<int>(std::upper_bound(L_.begin(), L_.end(), c) - L_.begin());
        L_.insert(L_.begin() + l, c);
        const int p = l - 1, q = l;  // segments before / after the candidate
        eval(L_);

        // Which half becomes the maximum segment: as for n = 1, the inverse ratio makes the
        // shorter half the longer one. It must contain step k_h (C1), so when the candidate
        // sits exactly on the wrong side of k_h it slides by one frame (decision: the paper's
        // "segment containing the fastest frame" is ambiguous at a chosen frame).
        const bool want_q = D_[q] < D_[p];
        int seg = segment_of(L_, kh_);
        if (want_q && seg == p && L_[l] == kh_ && kh_ - 1 > L_[l - 1]) L_[l] = kh_ - 1;
        if (!want_q && seg == q && kh_ < L_[l + 1] && kh_ > L_[l - 1]) L_[l] = kh_;
        eval(L_);
        const int M = segment_of(L_, kh_);

        secure(M);
        if (M == p || M == q) widen(M, M == p ? q : p, l);
        replace_others(M);
    }

    // "If the maximum segment is no longer the largest, move the already chosen points
    // outward to secure it": push M's ends toward the keys (neighbours are pushed along),
    // the end with the smaller curvature first. Each push moves points toward a key, so there
    // are at most N of them.
    void secure(int M) {
        for (int guard = 0; guard < N_; ++guard) {
            eval(L_);
            double other = 0.0;
            for (int s = 0; s < static_cast<int>(D_.size()); ++s)
                if (s != M) other = std::max(other, D_[s]);
            if (D_[M] + kDistanceTolerance >= other) return;
            const int left = M, right = M + 1;  // knot indices of M's ends
            // A key cannot move: rank it last.
            const double inf = std::numeric_limits<double>::infinity();
            const double kl = left > 0 ? m_.curvature(L_, left) : inf;
            const double kr = right < static_cast<int>(L_.size()) - 1 ? m_.curvature(L_, right) : inf;
            bool moved = false;
            for (int pass = 0; pass < 2 && !moved; ++pass) {
                const bool try_left = (pass == 0) == (kl <= kr);
                moved = try_left ? shift_block(L_, left, left, -1) : shift_block(L_, right, right, +1);
            }
            if (!moved) return;
        }
    }

    // Widen M one frame at a time, its end with the smaller curvature first, while the error
    // of its share of p ∪ q to the inverse ratio 1/d_p : 1/d_q falls (the paper's loop stops
    // after the first move that does not reduce it; here that move is undone). An end moves
    // only into a free frame. At most N moves.
    void widen(int M, int other, int l) {
        eval(L_);
        const double dm = D_[M], dother = D_[other];
        if (!(dm + dother > 0.0)) return;
        const double target = dother / (dm + dother);
        auto error = [&](const std::vector<double>& D) { return std::abs(D[M] / (D[M] + D[other]) - target); };
        double err = error(D_);
        const int outer = (M == l - 1) ? l - 1 : l + 1;  // M's end that is not the candidate
        const int dir_in = (M == l - 1) ? +1 : -1;       // the candidate moves into `other`
        const int dir_out = -dir_in;
        const int last = static_cast<int>(L_.size()) - 1;
        for (int guard = 0; guard < N_; ++guard) {
            const double k_in = m_.curvature(L_, l);
            const double k_out = (outer > 0 && outer < last) ? m_.curvature(L_, outer)
                                                              : std::numeric_limits<double>::infinity();
            bool accepted = false;
            for (int pass = 0; pass < 2 && !accepted; ++pass) {
                const bool use_in = (pass == 0) == (k_in <= k_out);
                const int idx = use_in ? l : outer, dir = use_in ? dir_in : dir_out;
                if (idx <= 0 || idx >= last) continue;
                const int to = L_[idx] + dir;
                if (to <= L_[idx - 1] || to >= L_[idx + 1]) continue;  // not free: no push here
                L_[idx] = to;
                eval(L_);
                const double e = error(D_);
                if (e < err - 1e-15) {
                    err = e;
                    accepted = true;
                } else {
                    L_[idx] -= dir;
                }
            }
            if (!accepted) return;
        }
    }

    // Eq. (2): every other point, from the maximum segment outward (alternating sides), goes
    // to the frame strictly between its neighbours that maximizes the weighted sum of linear
    // distances to them, among the frames that keep the spacing "not extreme" (spec decision:
    // keep C2 locally — the segment on the key side is not longer than the one on the
    // maximum's side, which is not longer than its own inner neighbour — and no adjacent
    // ratio above max_adjacent_ratio). Frames are tried in decreasing Eq. (2) score and the
    // point stays where it is when no frame scoring above its current one qualifies.
    void replace_others(int M) {
        const int last = static_cast<int>(L_.size()) - 1;
        // Knots M and M + 1 are the maximum segment's ends and stay; the others are visited
        // from the maximum outward, alternating sides: M − 1, M + 2, M − 2, M + 3, …
        std::vector<int> order;
        for (int d = 1; d <= last; ++d) {
            if (M - d >= 1) order.push_back(M - d);
            if (M + 1 + d <= last - 1) order.push_back(M + 1 + d);
        }
        std::vector<std::pair<double, int>> cand;
        std::vector<double> scores;
        const double rmax = settings_.max_adjacent_ratio;
        for (int i : order) {
            const int a = L_[i - 1], b = L_[i + 1], cur = L_[i];
            if (b - a < 3) continue;  // one free frame at most: nothing to choose
            const bool left_side = i < M;
            const int inner = left_side ? i : i - 1, outer = left_side ? i - 1 : i;
            const int inner_nb = left_side ? i + 1 : i - 2;
            // Only the frames scoring above the point's own are candidates (see below).
            m_.eq2_scores(a, b, scores);
            const double own = scores[cur - a - 1];
            cand.clear();
            for (int k = a + 1; k < b; ++k)
                if (scores[k - a - 1] > own) cand.emplace_back(scores[k - a - 1], k);
            std::sort(cand.begin(), cand.end(), [&](const auto& x, const auto& y) {
                if (x.first != y.first) return x.first > y.first;
                return std::abs(x.second - cur) < std::abs(y.second - cur);
            });
            // The argmax of Eq. (2) among the qualifying frames that score above the point's
            // own frame. When none qualifies, the point stays — if its own frame qualifies —
            // or walks one frame at a time toward the side where the local order breaks less,
            // to the first qualifying frame or while the breach falls (so the final pass has
            // less to do). (An earlier version tried every frame of the gap and, when none
            // qualified — often — took the least breaching one: most of Algorithm 2's time on
            // the paper's case; the final pass restores C1/C2 either way, with a constructive
            // phase in 577 instead of 540 of the 1753 mocap cases.) At most b − a evaluations
            // each way.
            auto qualifies = [&](int k, double* bad) {
                L_[i] = k;
                eval(L_);
                *bad = std::max(0.0, D_[outer] - D_[inner]) + std::max(0.0, D_[inner] - D_[inner_nb]);
                return *bad <= kDistanceTolerance && ratio(D_[inner], D_[outer]) <= rmax &&
                       ratio(D_[inner_nb], D_[inner]) <= rmax;
            };
            bool placed = false;
            double bad = 0.0;
            for (const auto& entry : cand)
                if ((placed = qualifies(entry.second, &bad))) break;
            if (placed || qualifies(cur, &bad)) continue;
            int best = cur;
            double best_bad = bad;
            for (int dir : {-1, +1}) {
                for (int k = cur + dir; k > a && k < b; k += dir) {
                    if ((placed = qualifies(k, &bad))) {
                        best = k;
                        break;
                    }
                    if (!(bad < best_bad - 1e-15)) break;
                    best_bad = bad;
                    best = k;
                }
                if (placed || best != cur) break;  // the first side helped: the other is worse
            }
            L_[i] = best;
        }
    }

    // --- final pass (spec §3.5 "Guarantee (decision)") --------------------------------
    //
    // V(L) = Σ of C2 violations (the amounts by which D increases toward a key; C2 implies
    // C1, so V = 0 ⇔ both hold). All moves shift chosen frames by one frame; keys never move.
    // Phases 1 and 2 compare the estimate of D (Measure::estimate); the verdict (phase 3, and
    // every reported D, c1, c2) is on D itself.
    //
    // Phase 1, descent. For each violated pair, three moves: push their shared
    // boundary toward the key (neighbours pushed along when adjacent), or shift the block of
    // chosen frames between the pair and the maximum segment by one frame — toward the
    // maximum (one frame passes from the maximum segment to the smaller of the pair) or
    // away from it (one frame passes from the larger of the pair to the maximum). These are
    // "moving segment boundaries from farther segments toward the maximum segment" and the
    // moves "shifting several boundaries at once" that the dense cases need. When none of
    // them lowers V, every chosen frame's ±1 push and the block shifts from each frame to
    // the maximum segment or to its key are tried. The move that lowers V most is taken;
    // the descent stops when none lowers it, and after at most N·(n + 1) moves.
    //
    // Phase 2, constructive fallback when phase 1 stops above 0; the placement of least V is
    // kept (`fallback` is set when it is not phase 1's).
    //   2a. A dynamic program places the frames so that an additive surrogate of D (per-step
    //       density, initially the weighted raw path of each frame step) is unimodal at the
    //       segment of k_h, exactly for the surrogate: per side and per (frame, count) it
    //       keeps the smallest possible last segment, the only state a monotone sequence
    //       needs; among the placements it allows, the one with the smallest maximum segment
    //       (the gentlest tsume). Segments of at least 3, then 2 frames and a 5% margin are
    //       tried first (one- and two-frame segments carry the capture's frame-to-frame noise,
    //       which no surrogate predicts). Phase 1 then runs from that placement; if V is still
    //       above 0, the surrogate density of every segment is rescaled to that segment's D
    //       and the program runs again (at most 6 rounds): a fixed-point iteration that makes
    //       the surrogate agree with the curves. Segments of any length when (n + 1)·N² is at
    //       most 4e6, else at most max(16, 4N/(n + 1)) frames (O(n·N·that) per round).
    //   2b. The same program and rounds on a pairwise surrogate: the weighted chord of the
    //       segment, Σ_j (W_j/P_j)·|C_j(v) − C_j(u)| (P_j joint j's raw path; dense curves hug
    //       their chords, so this is within a few per cent of D there, where the raw path of
    //       2a overstates the frame-to-frame noise) times a per-frame correction; margins of
    //       10%, 5%, 2%, 0, segments of at least two frames first.
    //   2c. A program over the best placement's own neighbourhood: every knot within ±2
    //       frames, the D of each segment modelled from measured single-knot moves (see
    //       local_program), the closest placement (Σ|ΔL|) that the model makes unimodal.
    //   2d. An exact program on a four-knot model of D (segment s from knots s − 1 … s + 2,
    //       as Catmull-Rom is; see window_program), every knot within ±2, then ±3 frames,
    //       rebuilt around each placement it finds, from the best placement and from those
    //       2a and 2b built. Added for the dense mocap cases that 2a–2c left (issue 4: 14 of
    //       1753 → 1; see Infeasibility in partition.hpp).
    //   2e. Only where 2d left V above 0: 2d's walk from the same placements with windows of
    //       ±4, ±5, ±6 frames, and for the natural spline a model whose far knots (s − 2,
    //       s + 3) move with their neighbours instead of staying (see window_round), then
    //       again from the best placement while that lowers V (at most kWideRestarts more
    //       walks), within kWideBudget model segments. Added for the last cases of issue 4
    //       (natural cubic 1 → 0, Catmull-Rom 3 → 0 of 1753); the results of every other case
    //       are 2d's to the bit (2e does not run there).
    //
    // Phase 3, verdict on D: when the estimate accepted a placement that D does not (a tie
    // within the estimate's accuracy), phases 1 and 2 run again from the greedy placement on
    // D itself; their result replaces the estimate's when it meets C1/C2.
    //
    // Outcome: C1 and C2 hold, or the result says why not: NoFreedom when n = N − 1 (every
    // frame chosen, nothing can move), NotFound otherwise (no placement found; see
    // Infeasibility in partition.hpp for the shared clips' cases).
    InbetweenResult final_pass() {
        const int n = static_cast<int>(L_.size()) - 2;
        const std::vector<int> greedy = L_;
        int moves = 0;
        bool fallback = false;
        wevals_ = 0;
        const double v = repair(L_, false, &moves, &fallback);
        // Phase 3: the verdict on D. A placement the estimate accepts but D does not (a tie
        // within the estimate's accuracy) is searched again on D itself, from the greedy one.
        exact(L_);
        if (v <= 0.0 && n < N_ - 1 && violation(D_, segment_of(L_, kh_)) > 0.0) {
            std::vector<int> L = greedy;
            int mv = 0;
            bool fb = false;
            if (repair(L, true, &mv, &fb) <= 0.0) {
                L_ = L;
                moves = mv;
                fallback = fb;
            }
        }
        InbetweenResult r = finish(n, L_);
        r.final_moves = moves;
        r.fallback = fallback;
        if (!(r.c1 && r.c2)) r.infeasible = (n >= N_ - 1) ? Infeasibility::NoFreedom : Infeasibility::NotFound;
        return r;
    }

    // Phases 1 and 2 on the estimate (on_d = false) or on D, from `L` (replaced by the best
    // placement found); returns its V.
    double repair(std::vector<int>& L, bool on_d, int* moves_out, bool* fallback_out) {
        const int n = static_cast<int>(L.size()) - 2;
        const long bound = static_cast<long>(N_) * (n + 1);
        int moves = 0;
        double v = descend(L, bound, &moves, on_d);
        bool fallback = false;
        if (v > 0.0 && n < N_ - 1) {
            std::vector<int> best = L;
            double best_v = v;
            int best_moves = moves;
            auto consider = [&](std::vector<int>& built) {  // repair a built placement, keep the best
                int mv = 0;
                const double vv = descend(built, bound, &mv, on_d);
                if (vv < best_v) {
                    best_v = vv;
                    best = built;
                    best_moves = moves + mv;
                    fallback = true;
                }
                return vv;
            };
            std::vector<std::vector<int>> centers;  // phase 2d's starting placements
            // Phase 2a: the raw-path density (additive) surrogate.
            const std::vector<double> F = m_.cumulative_path();
            std::vector<double> density(static_cast<std::size_t>(N_) + 1, 0.0);
            for (int k = 1; k <= N_; ++k) density[k] = std::max(F[k] - F[k - 1], 1e-12);
            const std::pair<int, double> density_options[] = {{3, 1.05}, {3, 1.0}, {2, 1.05},
                                                              {2, 1.0},  {1, 1.05}, {1, 1.0}};
            std::vector<int> built;
            for (int round = 0; round < 6 && best_v > 0.0; ++round) {
                bool ok = false;
                for (const auto& [min_len, rho] : density_options)
                    if (!ok && min_len * (n + 1) <= N_) ok = construct_density(density, rho, min_len, n, built);
                if (!ok || consider(built) <= 0.0) break;
                centers.push_back(built);
                measure(built, on_d);  // rescale the surrogate to this placement's D
                for (int s = 0; s + 1 < static_cast<int>(built.size()); ++s) {
                    double f = 0.0;
                    for (int k = built[s] + 1; k <= built[s + 1]; ++k) f += density[k];
                    const double scale = std::max(D_[s], 1e-12) / f;
                    for (int k = built[s] + 1; k <= built[s + 1]; ++k) density[k] *= scale;
                }
            }
            // Phase 2b: the chord surrogate.
            std::vector<double> correction(static_cast<std::size_t>(N_) + 1, 1.0);
            for (int round = 0; round < 6 && best_v > 0.0; ++round) {
                if (!construct_chord(correction, n, built) || consider(built) <= 0.0) break;
                centers.push_back(built);
                measure(built, on_d);
                for (int s = 0; s + 1 < static_cast<int>(built.size()); ++s) {
                    const double c = surrogate(correction, built[s], built[s + 1]);
                    const double scale = c > 0.0 ? std::max(D_[s], 1e-12) / c : 1.0;
                    for (int k = built[s] + 1; k <= built[s + 1]; ++k) correction[k] *= scale;
                }
            }
            // Phase 2c: the linearized program around the best placement.
            if (best_v > 0.0) {
                int mv = 0;
                const double vv = local_program(best, best_v, &mv, on_d);
                if (vv < best_v) {
                    best_v = vv;
                    best_moves += mv;
                    fallback = true;
                }
            }
            // Phase 2d: the exact program on the four-knot model around the best placement,
            // then around those 2a and 2b built.
            centers.insert(centers.begin(), best);
            for (const std::vector<int>& center : centers) {
                if (!(best_v > 0.0)) break;
                int mv = 0;
                std::vector<int> found = best;
                const double vv = window_program(center, found, best_v, &mv, on_d, {2, 3}, kWindowBudget, false);
                if (vv < best_v) {
                    best = found;
                    best_v = vv;
                    best_moves += mv;
                    fallback = true;
                }
            }
            // Phase 2e: 2d's walk again from the same placements, with windows of ±4 … ±6 and
            // the natural spline's far knots following their neighbours, then from the best
            // placement while the walk before lowered V (at most kWideRestarts walks more):
            // only where 2d left V above 0 (every other result is 2d's, to the bit), on a
            // budget of its own.
            if (best_v > 0.0) {
                const long budget = wevals_ + kWideBudget;
                bool lowered = true;
                for (std::size_t c = 0; best_v > 0.0 && c < centers.size() + kWideRestarts; ++c) {
                    if (c >= centers.size() && !lowered) break;
                    const std::vector<int> from = c < centers.size() ? centers[c] : best;
                    int mv = 0;
                    std::vector<int> found = best;
                    const double vv = window_program(from, found, best_v, &mv, on_d, {4, 5, 6}, budget, true);
                    lowered = vv < best_v;
                    if (lowered) {
                        best = found;
                        best_v = vv;
                        best_moves += mv;
                        fallback = true;
                    }
                }
            }
            L = best;
            moves = best_moves;
            v = best_v;
        }
        *moves_out = moves;
        *fallback_out = fallback;
        return v;
    }

    // Phase 2c (see final_pass): every inner knot may move by up to kReach frames. Segment s's
    // D is modelled as its D now plus the changes measured when each of the four knots around
    // it (s − 1 … s + 2: the spline couples them) moves alone, one measurement per knot and
    // offset; farther knots mostly rescale D, which leaves the comparison of neighbours as it
    // is. A dynamic program over the offsets of four consecutive knots finds the placement
    // closest to the current one (Σ|ΔL|) whose modelled D is unimodal at the segment of k_h
    // with margin ρ. Measured, it replaces the current placement when V falls; repeated from
    // there (at most 8 rounds), with margins 1%, 0.3%, 0.
    static constexpr int kReach = 2;
    double local_program(std::vector<int>& L, double v, int* moves, bool on_d) {
        constexpr int R = kReach, O = 2 * R + 1, S = O * O * O * O;
        const int last = static_cast<int>(L.size()) - 1, m = last;  // m segments
        const double inf = std::numeric_limits<double>::infinity();
        // effect[(j·O + d)·m + s]: the change of D_s when knot j moves by d alone.
        std::vector<double> effect(static_cast<std::size_t>(last + 1) * O * m);
        std::vector<char> can(static_cast<std::size_t>(last + 1) * O);
        std::vector<int> trial;
        std::vector<double> val, next_val;
        std::vector<signed char> par;  // par[layer·S + state]: offset of the knot dropped
        auto enc = [](int a, int b, int c, int d) { return (((a + R) * O + (b + R)) * O + (c + R)) * O + (d + R); };
        auto digit = [](int st, int k) {  // k = 0: oldest knot of the state … 3: newest
            for (int t = 3; t > k; --t) st /= O;
            return st % O - R;
        };
        for (int round = 0; round < 8 && v > 0.0; ++round) {
            measure(L, on_d);
            const std::vector<double> D0 = D_;
            const int sh = segment_of(L, kh_);
            std::fill(can.begin(), can.end(), 0);
            std::fill(effect.begin(), effect.end(), 0.0);
            for (int i = 0; i <= last; ++i) can[static_cast<std::size_t>(i) * O + R] = 1;
            for (int i = 1; i < last; ++i)
                for (int d = -R; d <= R; ++d) {
                    const int to = L[i] + d;
                    if (d == 0 || to <= L[i - 1] || to >= L[i + 1]) continue;
                    if ((i == sh && !(to < kh_)) || (i == sh + 1 && !(to >= kh_))) continue;  // k_h stays
                    trial = L;
                    trial[i] = to;
                    measure(trial, on_d);
                    can[static_cast<std::size_t>(i) * O + (d + R)] = 1;
                    double* e = &effect[(static_cast<std::size_t>(i) * O + (d + R)) * m];
                    for (int t = 0; t < m; ++t) e[t] = D_[t] - D0[t];
                }
            auto eff = [&](int j, int d, int s) {
                return (j < 0 || j > last) ? 0.0 : effect[(static_cast<std::size_t>(j) * O + (d + R)) * m + s];
            };
            // Modelled D of segment s with knots s−1 … s+2 at offsets a … d.
            auto cost = [&](int s, int a, int b, int c, int d) {
                return D0[s] + eff(s - 1, a, s) + eff(s, b, s) + eff(s + 1, c, s) + eff(s + 2, d, s);
            };
            auto allowed = [&](int j, int d) {
                return (j < 0 || j > last) ? d == 0 : can[static_cast<std::size_t>(j) * O + (d + R)] != 0;
            };
            bool improved = false;
            for (double rho : {1.01, 1.003, 1.0}) {
                // Layer j holds the states after placing knot j: offsets of knots j−3 … j
                // (knots outside 0..last are virtual, offset 0). Placing knot j = i + 1 checks
                // the pair of segments i−2, i−1, whose four knots each are then all known.
                val.assign(S, inf);
                par.assign(static_cast<std::size_t>(last + 2) * S, 0);
                val[enc(0, 0, 0, 0)] = 0.0;
                for (int i = 0; i <= last; ++i) {
                    const int j = i + 1;
                    next_val.assign(S, inf);
                    for (int st = 0; st < S; ++st) {
                        if (val[st] == inf) continue;
                        const int a = digit(st, 0), b = digit(st, 1), c = digit(st, 2), e = digit(st, 3);
                        for (int d = -R; d <= R; ++d) {
                            if (!allowed(j, d)) continue;
                            if (j <= last && !(L[j] + d > L[i] + e)) continue;
                            if (i >= 2) {
                                const double prev = cost(i - 2, a, b, c, e), next = cost(i - 1, b, c, e, d);
                                if (!((i - 1) <= sh ? next >= rho * prev : prev >= rho * next)) continue;
                            }
                            const int ns = enc(b, c, e, d);
                            const double nv = val[st] + std::abs(d);
                            if (nv < next_val[ns]) {
                                next_val[ns] = nv;
                                par[static_cast<std::size_t>(j) * S + ns] = static_cast<signed char>(a);
                            }
                        }
                    }
                    val.swap(next_val);
                }
                // Layer last + 1: knots last (the key) and last + 1 (virtual) at offset 0.
                double best_val = inf;
                int best_st = -1;
                for (int x = -R; x <= R; ++x)
                    for (int y = -R; y <= R; ++y) {
                        const int st = enc(x, y, 0, 0);
                        if (val[st] < best_val) {
                            best_val = val[st];
                            best_st = st;
                        }
                    }
                if (best_st < 0 || best_val == 0.0) continue;  // none, or the current placement
                trial = L;
                for (int j = last + 1, st = best_st; j >= 1; --j) {
                    if (j <= last) trial[j] = L[j] + digit(st, 3);
                    st = enc(par[static_cast<std::size_t>(j) * S + st], digit(st, 0), digit(st, 1), digit(st, 2));
                }
                bool increasing = true;
                for (int i = 1; i <= last; ++i) increasing = increasing && trial[i] > trial[i - 1];
                if (!increasing || trial.front() != 0 || trial.back() != N_) continue;
                measure(trial, on_d);
                const double tv = violation(D_, segment_of(trial, kh_));
                if (tv < v * (1.0 - 1e-12)) {
                    L = trial;
                    v = tv;
                    ++*moves;
                    improved = true;
                    break;
                }
            }
            if (!improved) break;
        }
        return v;
    }

    // Phase 2d (see final_pass). Segment s of Catmull-Rom (and linear) curves depends on
    // knots s − 1 … s + 2 only; a natural spline's on every knot, but a knot's influence on
    // the second derivatives decays by about 2 − √3 per knot. The model (Measure::freeze,
    // Measure::local_distance): D_s from knots s − 1 … s + 2 — exact for Catmull-Rom, for the
    // natural spline with knots s − 2 and s + 3 and their second derivatives held where they
    // are — with the per-joint totals T_j held, plus a per-segment correction that makes it
    // equal to the measured D at the placement it is built around. Every inner knot may move
    // by up to `reach` frames. C1/C2 compare neighbouring segments only, and whether the pair
    // (t, t + 1) must rise or fall is fixed by their shared knot (before k_h: rise), so a
    // program over the offsets of three consecutive knots decides feasibility on the model
    // exactly: with knots t … t + 2 placed, what can still follow depends on D_t alone, and
    // monotonically (a smaller D_t leaves more room when the next pair must rise, a larger one
    // when it must fall), so each state keeps only its best D_t; O(m·(2·reach + 1)^4) per
    // program. When the model allows C1/C2 the placement is taken with the largest margin of
    // 0.2%, 0.05%, 0 that works; when it does not, the placement whose worst pair is least
    // reversed (the largest ratio ρ < 1 that the program meets, by bisection from the
    // placement's own). The placement is measured, the model rebuilt around it and solved
    // again — a fixed-point iteration, since holding T_j and the far knots is exact only at
    // the model's own placement — for at most 6 rounds per reach (2, then 3), stopping after
    // two rounds without a lower V, on a placement seen before, or when the final pass has
    // evaluated kWindowBudget model segments. The placement of least V is kept. Runs only
    // where phases 1–2c failed (dense counts), from the best placement and then from every
    // placement programs 2a and 2b built (after their descent): a window of ±3 frames cannot
    // move a knot from one end of the interval to the other, and those placements spread the
    // knots differently. On the shared clips the best placement alone left 7 of the 14 cases
    // phase 2d runs on, with the last placements of 2a and 2b 4, with all of them 1.
    //
    // Phase 2e calls it with `reaches` 4, 5, 6, its own `budget` and `follow` (window_round).
    // The wider windows alone met the three Catmull-Rom cases that 2d left (its model is
    // exact there but for T_j); for the natural spline the far knots, held while their
    // neighbours move up to six frames, made the model err by more than the margins: on
    // 002_08.bvh [1224, 1498] n = 53 the model's feasible placements, measured, reversed one
    // pair by 0.4% again and again and the walk stayed at V ≈ 3e-5, even with four times the
    // budget; with the far knots following, its first walk met C1/C2. Each walk is bounded
    // as in 2d (at most 6 rounds per reach, so 18 rounds).
    double window_program(const std::vector<int>& center, std::vector<int>& L, double v, int* moves, bool on_d,
                          std::initializer_list<int> reaches, long budget, bool follow) {
        std::vector<int> cur = center;
        for (int reach : reaches) {
            std::vector<std::vector<int>> visited{cur};
            int idle = 0;  // rounds in a row without a lower V
            for (int round = 0; round < 6 && v > 0.0 && idle < 2; ++round) {
                std::vector<int> trial;
                if (wevals_ >= budget || !window_round(cur, reach, on_d, follow, trial)) break;
                // A placement seen before: the walk cycles (each round is deterministic).
                if (std::find(visited.begin(), visited.end(), trial) != visited.end()) break;
                visited.push_back(trial);
                measure(trial, on_d);
                const double tv = violation(D_, segment_of(trial, kh_));
                ++idle;
                if (tv < v) {
                    idle = 0;
                    v = tv;
                    L = trial;
                    ++*moves;
                }
                cur = trial;
            }
            if (v <= 0.0) break;
            cur = center;
        }
        return v;
    }

    // One program of phase 2d (phase 2e: `follow`, see raw below) around `L`; false when the
    // model allows no placement other than L itself (or none at all).
    bool window_round(const std::vector<int>& L, int R, bool on_d, bool follow, std::vector<int>& out) {
        const int m = static_cast<int>(L.size()) - 1, O = 2 * R + 1, O2 = O * O, S = O2 * O;
        if (m < 2 || !m_.freeze(L)) return false;
        measure(L, on_d);
        const std::vector<double> D0 = D_;
        const double nan = std::numeric_limits<double>::quiet_NaN();
        // Offsets: knot i at L_i + d, keys fixed; virtual knots −1 and m + 1 at offset 0.
        auto allowed = [&](int i, int d) {
            if (i <= 0 || i >= m) return d == 0;
            const int to = L[i] + d;
            return to >= 1 && to <= N_ - 1;
        };
        auto pos = [&](int i, int d) { return (i < 0 || i > m) ? -1 : L[i] + d; };
        // model(s, a, b, c, e): D_s with knots s − 1 … s + 2 at offsets a … e, memoized.
        wcost_.assign(static_cast<std::size_t>(m) * O2 * O2, nan);
        auto raw = [&](int s, int a, int b, int c, int e) {
            // Knots s − 2 and s + 3 stay where they are in L (moved aside when a neighbour's
            // offset passes them: only the model's far knots, never a placement), or with
            // `follow` (phase 2e) move by the offsets of knots s − 1 and s + 2, within the
            // interval, their second derivatives still L's. Only the natural spline reads them.
            int x[6] = {-1, pos(s - 1, a), pos(s, b), pos(s + 1, c), pos(s + 2, e), -1};
            const int lo = follow ? a : 0, hi = follow ? e : 0;
            if (s - 2 >= 0) x[0] = s - 2 == 0 ? 0 : std::max(0, std::min(L[s - 2] + lo, x[1] - 1));
            if (s + 3 <= m) x[5] = s + 3 == m ? N_ : std::min(N_, std::max(L[s + 3] + hi, x[4] + 1));
            return m_.local_distance(x, s, m);
        };
        wcorr_.assign(static_cast<std::size_t>(m), 0.0);
        for (int s = 0; s < m; ++s) wcorr_[s] = D0[s] - raw(s, 0, 0, 0, 0);
        auto model = [&](int s, int a, int b, int c, int e) {
            double& slot = wcost_[static_cast<std::size_t>(s) * O2 * O2 + (((a + R) * O + (b + R)) * O + (c + R)) * O + (e + R)];
            if (std::isnan(slot)) {
                slot = raw(s, a, b, c, e) + wcorr_[s];
                ++wevals_;
            }
            return slot;
        };
        auto enc = [&](int a, int b, int c) { return ((a + R) * O + (b + R)) * O + (c + R); };
        // The program for margin ρ: true when the model allows a placement (into `out`).
        auto solve = [&](double rho) {
            // Layer t: states (d_t, d_{t+1}, d_{t+2}) holding the best D_t and the offset of
            // knot t − 1 it came from.
            wval_.assign(static_cast<std::size_t>(m) * S, nan);
            wpar_.assign(static_cast<std::size_t>(m) * S, 0);
            for (int b = -R; b <= R; ++b)
                for (int c = -R; c <= R; ++c) {
                    if (!allowed(1, b) || !allowed(2, c)) continue;
                    if (!(pos(1, b) > 0) || (2 <= m && !(pos(2, c) > pos(1, b)))) continue;
                    wval_[enc(0, b, c)] = model(0, 0, 0, b, c);
                }
            bool any = true;
            for (int t = 0; t + 1 < m && any; ++t) {
                any = false;
                const double* val = &wval_[static_cast<std::size_t>(t) * S];
                double* nval = &wval_[static_cast<std::size_t>(t + 1) * S];
                signed char* npar = &wpar_[static_cast<std::size_t>(t + 1) * S];
                for (int st = 0; st < S; ++st) {
                    const double dt = val[st];
                    if (std::isnan(dt)) continue;
                    const int a = st / O2 - R, b = st / O % O - R, c = st % O - R;
                    const bool rising = pos(t + 1, b) < kh_;  // pair (t, t + 1) left of the peak
                    for (int e = -R; e <= R; ++e) {
                        if (!allowed(t + 3, e)) continue;
                        if (t + 3 <= m && !(pos(t + 3, e) > pos(t + 2, c))) continue;
                        const double dn = model(t + 1, a, b, c, e);
                        if (rising ? !(dn >= rho * dt) : !(dt >= rho * dn)) continue;
                        // The next pair (t + 1, t + 2): before k_h a smaller D_{t+1} is better.
                        const int ns = enc(b, c, e);
                        const bool want_small = pos(t + 2, c) < kh_;
                        const double old = nval[ns];
                        if (std::isnan(old) || (want_small ? dn < old : dn > old)) {
                            nval[ns] = dn;
                            npar[ns] = static_cast<signed char>(a);
                            any = true;
                        }
                    }
                }
            }
            if (!any) return false;
            // Any state of the last layer (knots m − 1, m, m + 1): the one nearest to L.
            int best = -1, best_dist = std::numeric_limits<int>::max();
            for (int a = -R; a <= R; ++a) {
                const int st = enc(a, 0, 0);
                if (!std::isnan(wval_[static_cast<std::size_t>(m - 1) * S + st]) && std::abs(a) < best_dist) {
                    best_dist = std::abs(a);
                    best = st;
                }
            }
            if (best < 0) return false;
            out = L;
            for (int t = m - 1, st = best; t >= 0; --t) {
                const int a = st / O2 - R, b = st / O % O - R, c = st % O - R;
                out[t] = L[t] + a;
                if (t + 1 <= m) out[t + 1] = L[t + 1] + b;
                if (t + 2 <= m) out[t + 2] = L[t + 2] + c;
                if (t > 0) st = enc(wpar_[static_cast<std::size_t>(t) * S + st], a, b);
            }
            return true;
        };
        // Feasible at all (ρ = 1)? Then with the largest margin that works. (A failed solve
        // leaves `out` as the last one that succeeded.)
        if (solve(1.0)) {
            for (double rho : {1.002, 1.0005})
                if (solve(rho)) break;
            return out != L;
        }
        // Infeasible on the model within reach: the placement whose worst reversed pair is
        // least (the largest ρ < 1 that works, by bisection from L's own worst ratio, which L
        // meets), from which the next round is built: a walk toward feasibility, not a verdict.
        double lo = 1.0, hi = 1.0;
        for (int t = 0; t + 1 < m; ++t) {
            const double x = L[t + 1] < kh_ ? D0[t + 1] : D0[t], y = L[t + 1] < kh_ ? D0[t] : D0[t + 1];
            if (y > 0.0) lo = std::min(lo, x / y);
        }
        lo *= 1.0 - 1e-9;
        if (!solve(lo)) return false;
        for (int it = 0; it < 8; ++it) {
            const double mid = 0.5 * (lo + hi);
            if (solve(mid))
                lo = mid;
            else
                hi = mid;
        }
        return out != L;  // the solve at lo, the last that succeeded
    }

    void measure(const std::vector<int>& L, bool on_d) {
        if (on_d)
            exact(L);
        else
            estimate(L);
    }

    // Phase 1 on the estimate (exact = false) or on D. Returns V at the end.
    double descend(std::vector<int>& L, long bound, int* moves, bool on_d) {
        measure(L, on_d);
        double v = violation(D_, segment_of(L, kh_));
        const int last = static_cast<int>(L.size()) - 1;
        std::vector<int> trial, best;
        std::vector<double> D;
        for (long it = 0; it < bound && v > 0.0; ++it) {
            double best_v = v;
            best.clear();
            measure(L, on_d);
            D = D_;
            const int sh = segment_of(L, kh_);
            auto consider = [&](int lo, int hi, int dir) {
                trial = L;
                if (!shift_block(trial, lo, hi, dir)) return;
                measure(trial, on_d);
                const double tv = violation(D_, segment_of(trial, kh_));
                if (tv < best_v * (1.0 - 1e-12)) {
                    best_v = tv;
                    best = trial;
                }
            };
            // Targeted moves for each violated pair (knot indices: segment s is [L_s, L_{s+1}]).
            for (int s = 0; s < sh; ++s)
                if (D[s] > D[s + 1] + kDistanceTolerance) {
                    consider(s + 1, s + 1, -1);
                    if (s + 2 <= sh) consider(s + 2, sh, +1);
                    consider(s + 1, sh, -1);
                }
            for (int s = sh + 1; s <= last - 1; ++s)
                if (D[s] > D[s - 1] + kDistanceTolerance) {
                    consider(s, s, +1);
                    if (s - 1 >= sh + 1) consider(sh + 1, s - 1, -1);
                    consider(sh + 1, s, +1);
                }
            if (best.empty()) {
                for (int i = 1; i <= last - 1; ++i)
                    for (int dir : {-1, +1}) {
                        consider(i, i, dir);
                        if (i < sh) consider(i, sh, dir);
                        if (i > sh + 1) consider(sh + 1, i, dir);
                        if (i > 1) consider(1, i, dir);
                        if (i < last - 1) consider(i, last - 1, dir);
                    }
            }
            if (best.empty()) break;
            L = best;
            v = best_v;
            ++*moves;
        }
        return v;
    }


    // The surrogate of segment [u, v] (see phase 2).
    double surrogate(const std::vector<double>& correction, int u, int v) const {
        double c = 0.0;
        for (int k = u + 1; k <= v; ++k) c += correction[k];
        return m_.chord(u, v) * c / (v - u);
    }

    // Phase 2a's program: segments cost the sum of their frames' density (as before).
    bool construct_density(const std::vector<double>& density, double rho, int min_len, int n,
                           std::vector<int>& out) {
        std::vector<double> cum(static_cast<std::size_t>(N_) + 1, 0.0);
        for (int k = 1; k <= N_; ++k) cum[k] = cum[k - 1] + density[k];
        // Segments of any length while the program is small, else at most window() frames.
        const int W = static_cast<double>(n + 1) * N_ * N_ <= 4e6 ? N_ : window(n);
        return program<true>([&](int u, int v) { return cum[v] - cum[u]; }, rho, min_len, W, n, out);
    }

    // The longest segment the programs consider when N·N·n is large.
    int window(int n) const { return std::min(N_, std::max(16, (4 * N_ + n) / (n + 1))); }

    // Phase 2b's program: the largest margin and the longest minimum segment that work.
    bool construct_chord(const std::vector<double>& correction, int n, std::vector<int>& out) {
        const int W = window(n);
        cost_.assign(static_cast<std::size_t>(N_ + 1) * W, 0.0);
        for (int u = 0; u < N_; ++u) {
            double c = 0.0;
            for (int v = u + 1; v <= std::min(N_, u + W); ++v) {
                c += correction[v];
                cost_[static_cast<std::size_t>(u) * W + (v - u - 1)] = m_.chord(u, v) * c / (v - u);
            }
        }
        auto cost = [&](int u, int v) { return cost_[static_cast<std::size_t>(u) * W + (v - u - 1)]; };
        for (int min_len : {2, 1}) {
            if (min_len * (n + 1) > N_) continue;
            for (double rho : {1.10, 1.05, 1.02, 1.0})
                if (program(cost, rho, min_len, W, n, out)) return true;
        }
        return false;
    }

    // The dynamic program of phase 2 on segment costs c(u, v), segments of min_len..W frames:
    // left of the maximum segment [a, b] the costs grow by at least ρ toward it; right of it
    // they shrink by at least ρ toward N. Among the feasible (a, b, count on the left), the
    // one whose maximum segment is smallest (the gentlest tsume that works).
    // kNested: c(u, v) never grows when u rises or v falls (an additive cost of a positive
    // density), so a cell's best predecessor is the feasible one nearest to it: the scans run
    // from there and stop after it (and after the frames of exactly equal cost, to keep the
    // tie-break of the full scan) instead of covering the whole window.
    template <bool kNested = false, class Cost>
    bool program(const Cost& c, double rho, int min_len, int W, int n, std::vector<int>& out) {
        const int F = N_ + 1, K = n + 1;  // at most n segments on one side
        const double inf = std::numeric_limits<double>::infinity();
        left_.assign(static_cast<std::size_t>(F) * K, inf);
        right_.assign(static_cast<std::size_t>(F) * K, inf);
        lpar_.assign(static_cast<std::size_t>(F) * K, -1);
        rpar_.assign(static_cast<std::size_t>(F) * K, -1);
        // Count-major tables (a count's row is contiguous for the inner loops), and each
        // cell's minimum kept in a local until its loop ends.
        auto idx = [&](int f, int i) { return static_cast<std::size_t>(i) * F + f; };
        left_[idx(0, 0)] = 0.0;
        for (int i = 1; i < K; ++i) {
            const double* prev_row = &left_[idx(0, i - 1)];
            for (int v = i * min_len; v < kh_; ++v) {  // a left segment ends before step k_h
                double best = inf;
                int arg = -1;
                const int lo = std::max((i - 1) * min_len, v - W);
                if (kNested) {
                    for (int u = v - min_len; u >= lo; --u) {
                        const double prev = prev_row[u];
                        if (prev == inf) continue;
                        const double cc = c(u, v);
                        if (arg >= 0 && cc != best) break;  // past the run of the least cost
                        if (rho * prev <= cc && (arg < 0 || cc <= best)) {
                            best = cc;
                            arg = u;  // the smallest u of that cost, as the full scan's
                        }
                    }
                } else {
                    for (int u = lo; u <= v - min_len; ++u) {
                        const double prev = prev_row[u];
                        if (prev == inf) continue;
                        const double cc = c(u, v);
                        if (rho * prev <= cc && cc < best) {
                            best = cc;
                            arg = u;
                        }
                    }
                }
                left_[idx(v, i)] = best;
                lpar_[idx(v, i)] = arg;
            }
        }
        right_[idx(N_, 0)] = 0.0;
        for (int i = 1; i < K; ++i) {
            const double* prev_row = &right_[idx(0, i - 1)];
            for (int u = N_ - i * min_len; u >= kh_; --u) {
                double best = inf;
                int arg = -1;
                const int hi = std::min(N_ - (i - 1) * min_len, u + W);
                if (kNested) {
                    for (int v = u + min_len; v <= hi; ++v) {
                        const double prev = prev_row[v];
                        if (prev == inf) continue;
                        const double cc = c(u, v);
                        if (arg >= 0 && cc != best) break;
                        if (rho * prev <= cc && (arg < 0 || cc <= best)) {
                            best = cc;
                            arg = v;  // the largest v of that cost, as the full scan's
                        }
                    }
                } else {
                    for (int v = hi; v >= u + min_len; --v) {
                        const double prev = prev_row[v];
                        if (prev == inf) continue;
                        const double cc = c(u, v);
                        if (rho * prev <= cc && cc < best) {
                            best = cc;
                            arg = v;
                        }
                    }
                }
                right_[idx(u, i)] = best;
                rpar_[idx(u, i)] = arg;
            }
        }
        double best = inf;
        int ba = -1, bb = -1, bi = -1;
        for (int i = 0; i <= n; ++i)
            for (int a = 0; a < kh_; ++a) {
                const double lv = left_[idx(a, i)];
                if (lv == inf) continue;
                for (int b = std::max(kh_, a + min_len); b <= std::min(N_, a + W); ++b) {
                    const double rv = right_[idx(b, n - i)];
                    if (rv == inf) continue;
                    const double cm = c(a, b);
                    if (rho * lv <= cm && rho * rv <= cm && cm < best) {
                        best = cm;
                        ba = a;
                        bb = b;
                        bi = i;
                    }
                }
            }
        if (ba < 0) return false;
        std::vector<int> lhs, rhs;
        for (int v = ba, i = bi; i > 0; v = lpar_[idx(v, i)], --i) lhs.push_back(v);
        for (int u = bb, i = n - bi; i > 0; u = rpar_[idx(u, i)], --i) rhs.push_back(u);
        out.assign(1, 0);
        out.insert(out.end(), lhs.rbegin(), lhs.rend());
        out.insert(out.end(), rhs.begin(), rhs.end());
        out.push_back(N_);
        if (static_cast<int>(out.size()) != n + 2) return false;
        for (std::size_t t = 1; t < out.size(); ++t)
            if (out[t] <= out[t - 1]) return false;
        return true;
    }

    InbetweenResult finish(int n, const std::vector<int>& L) {
        InbetweenResult r;
        r.frames = L;
        exact(L);
        r.distances = D_;
        r.fastest_frame = kh_;
        r.fastest_segment = segment_of(L, kh_);
        r.count = n;
        r.spacing = Spacing::Tsume;
        r.still = m_.still();
        spacing_conditions(r.distances, r.fastest_segment, &r.c1, &r.c2);
        return r;
    }

    Measure& m_;
    int N_, kh_;
    const InbetweenSettings& settings_;
    std::vector<int> L_;
    std::vector<double> D_;
    // Phase 2's work buffers.
    std::vector<double> cost_, left_, right_;
    std::vector<int> lpar_, rpar_;
    // Phase 2d's work: model segments evaluated in this final pass, and the budget (a round
    // starts only below it, so a final pass evaluates at most the budget plus one round's
    // m·(2·reach + 1)^4; each round also runs at most 10 programs on the segments it
    // evaluated). On the shared clips the passes that reach phase 2d evaluate 5e3–8e5.
    static constexpr long kWindowBudget = 1500000;
    // Phase 2e's budget, on top of what 2d evaluated: its rounds (at most m·13^4 model
    // segments each, at ±6) likewise start only below it; and its walks: one per starting
    // placement of 2d (at most 13: the best, 6 of 2a, 6 of 2b) and at most kWideRestarts
    // from the best. On the shared clips the passes that reach 2e evaluate 9e4–2.3e6 model
    // segments (about 0.3 µs each, programs included). With 2d switched off (a test of 2e
    // alone), half this budget left 4 natural-cubic and 3 Catmull-Rom dense cases of
    // 002_08.bvh, this one 1 natural-cubic case (n = 49); with 2d, none.
    static constexpr long kWideBudget = 6000000;
    static constexpr std::size_t kWideRestarts = 4;
    long wevals_ = 0;
    // Phase 2d's work buffers.
    std::vector<double> wcost_, wcorr_, wval_;
    std::vector<signed char> wpar_;
};

// ---------------------------------------------------------------------------------------
// 5. Even spacing (kin-tou-wari)
// ---------------------------------------------------------------------------------------

double spread_of(const std::vector<double>& D) {
    const auto [lo, hi] = std::minmax_element(D.begin(), D.end());
    return *lo > 0.0 ? *hi / *lo - 1.0 : std::numeric_limits<double>::infinity();
}

// How far one boundary may jump in even spacing's last polish (see even_frames).
constexpr int kEvenReach = 12;

// Start from equal quantiles of the raw-path surrogate, then correct it by the true D a few
// times (each segment's surrogate density scaled by D/surrogate, re-quantiled), then polish
// from that placement and from evenly spaced frames: moves of single boundaries by one
// frame, then jumps of 2 … kEvenReach frames and block shifts (see below). Every loop is
// bounded (5 corrections; per start two objectives of at most N·(n + 1) accepted moves
// each). The search compares the estimate of D (Measure::estimate); the D returned is
// distances().

std::vector<int> even_frames(Measure& m, int n, std::vector<double>& D) {
    const int N = m.N();
    std::vector<int> L;
    evenly_spaced(L, N, n);
    if (m.still() || n == 0 || n >= N - 1) {
        m.distances(L, D);
        return L;
    }
    const std::vector<double> F = m.cumulative_path();
    std::vector<double> density(static_cast<std::size_t>(N) + 1, 0.0);  // per step k (k-1 -> k)
    for (int k = 1; k <= N; ++k) density[k] = F[k] - F[k - 1];
    auto place = [&](std::vector<int>& out) {
        std::vector<double> cum(static_cast<std::size_t>(N) + 1, 0.0);
        for (int k = 1; k <= N; ++k) cum[k] = cum[k - 1] + density[k];
        out.assign(static_cast<std::size_t>(n) + 2, 0);
        out[n + 1] = N;
        for (int i = 1; i <= n; ++i) {
            const double target = cum[N] * i / (n + 1);
            const int k = static_cast<int>(std::lower_bound(cum.begin(), cum.end(), target) - cum.begin());
            out[i] = (k > 0 && target - cum[k - 1] < cum[k] - target) ? k - 1 : k;
        }
        for (int i = 1; i <= n + 1; ++i) out[i] = std::max(out[i], out[i - 1] + 1);
        out[n + 1] = N;
        for (int i = n; i >= 1; --i) out[i] = std::min(out[i], out[i + 1] - 1);
    };
    if (F[N] > 0.0) place(L);
    m.estimate(L, D);
    std::vector<int> best = L;
    double best_spread = spread_of(D);
    for (int it = 0; it < 5; ++it) {
        for (int s = 0; s <= n; ++s) {
            double f = 0.0;
            for (int k = L[s] + 1; k <= L[s + 1]; ++k) f += density[k];
            const double scale = f > 0.0 ? D[s] / f : 1.0;
            const double uniform = D[s] / (L[s + 1] - L[s]);
            for (int k = L[s] + 1; k <= L[s + 1]; ++k)
                density[k] = f > 0.0 ? density[k] * scale : uniform;
        }
        place(L);
        m.estimate(L, D);
        const double sp = spread_of(D);
        if (sp < best_spread) {
            best_spread = sp;
            best = L;
        }
    }
    // Polish (below) from the surrogate's best placement and from evenly spaced frames, and
    // keep the one whose D (not its estimate) is the more even: a second start reaches the
    // basins the first misses.
    std::vector<int> even;
    evenly_spaced(even, N, n);
    std::vector<int> polished[2] = {best, even};
    std::vector<double> spreads(2, std::numeric_limits<double>::infinity());
    for (int start = 0; start < 2; ++start) {
        if (start == 1 && even == best) break;  // the same polish again
        L = polished[start];
        m.estimate(L, D);
        // Polish: steepest descent over one-frame moves of single boundaries, first on the
        // spread of log D (smooth: every segment counts), then on max/min itself.
        const long bound = static_cast<long>(N) * (n + 1);
        auto log_spread = [](const std::vector<double>& d) {
            double mean = 0.0;
            for (double x : d) mean += std::log(std::max(x, 1e-300));
            mean /= static_cast<double>(d.size());
            double v = 0.0;
            for (double x : d) v += std::pow(std::log(std::max(x, 1e-300)) - mean, 2);
            return v;
        };
        std::vector<int> trial, cand;
        std::vector<double> TD;
        for (int objective = 0; objective < 2; ++objective) {
            auto score = [&](const std::vector<double>& d) { return objective == 0 ? log_spread(d) : spread_of(d); };
            double cur = score(D);
            for (long it = 0; it < bound; ++it) {
                double best_score = cur;
                cand.clear();
                for (int i = 1; i <= n; ++i)
                    for (int dir : {-1, +1}) {
                        const int to = L[i] + dir;
                        if (to <= L[i - 1] || to >= L[i + 1]) continue;
                        trial = L;
                        trial[i] = to;
                        m.estimate(trial, TD);
                        const double sc = score(TD);
                        if (sc < best_score * (1.0 - 1e-12)) {
                            best_score = sc;
                            cand = trial;
                        }
                    }
                // Singles of one frame are stuck: a boundary jumps 2 … kEvenReach frames (the max
                // and min segments may be apart, with plateaus between them that one-frame moves
                // cannot cross; measured on the shared clips, n = 1, 2 against exhaustive
                // search: 5 of 156 cases had stopped short of the optimum, two above 10% where
                // 2–4% was possible).
                for (int step = 2; step <= kEvenReach && cand.empty() && objective == 1; ++step)
                    for (int i = 1; i <= n; ++i)
                        for (int dir : {-step, +step}) {
                            const int to = L[i] + dir;
                            if (to <= L[i - 1] || to >= L[i + 1]) continue;
                            trial = L;
                            trial[i] = to;
                            m.estimate(trial, TD);
                            const double sc = score(TD);
                            if (sc < best_score * (1.0 - 1e-12)) {
                                best_score = sc;
                                cand = trial;
                            }
                        }
                if (cand.empty() && objective == 1) {
                    // Singles are stuck: shift blocks of consecutive boundaries (one segment moves
                    // as a whole, the two around it trade a frame).
                    for (int lo = 1; lo <= n; ++lo)
                        for (int hi = lo + 1; hi <= n; ++hi)
                            for (int dir : {-1, +1}) {
                                trial = L;
                                if (!shift_block(trial, lo, hi, dir)) continue;
                                m.estimate(trial, TD);
                                const double sc = score(TD);
                                if (sc < best_score * (1.0 - 1e-12)) {
                                    best_score = sc;
                                    cand = trial;
                                }
                            }
                }
                if (cand.empty()) break;
                L = cand;
                cur = best_score;
            }
            m.estimate(L, D);
        }
        m.distances(L, D);
        polished[start] = L;
        spreads[start] = spread_of(D);
    }
    L = polished[spreads[1] < spreads[0] ? 1 : 0];
    m.distances(L, D);  // the reported D
    return L;
}

}  // namespace

// ---------------------------------------------------------------------------------------
// Public functions
// ---------------------------------------------------------------------------------------

bool spacing_conditions(const std::vector<double>& D, int segment, bool* c1, bool* c2) {
    bool ok1 = true, ok2 = true;
    const int m = static_cast<int>(D.size());
    if (m > 0) {
        require_range("segment", segment, 0, m - 1);
        for (int s = 0; s < m; ++s)
            if (D[s] > D[segment] + kDistanceTolerance) ok1 = false;
        for (int s = 0; s < segment; ++s)
            if (D[s] > D[s + 1] + kDistanceTolerance) ok2 = false;
        for (int s = segment + 1; s < m; ++s)
            if (D[s] > D[s - 1] + kDistanceTolerance) ok2 = false;
    }
    if (c1) *c1 = ok1;
    if (c2) *c2 = ok2;
    return ok1 && ok2;
}

std::vector<double> segment_distances(const Positions2D& interval, const std::vector<int>& frames,
                                      CurveType curve, const std::vector<double>& weights) {
    check_interval(interval);
    check_frames(frames, interval.num_frames - 1);
    Measure m(interval, checked_weights(interval, weights), curve, 0.0);
    std::vector<double> D;
    m.distances(frames, D);
    return D;
}

Positions2D rebuild_trajectories(const Positions2D& interval, const std::vector<int>& frames,
                                 CurveType curve) {
    check_interval(interval);
    check_frames(frames, interval.num_frames - 1);
    const int J = interval.num_joints, F = interval.num_frames;
    Positions2D out(F, J);
    std::vector<double> knots(frames.begin(), frames.end());
    std::vector<double> ts(static_cast<std::size_t>(F));
    std::iota(ts.begin(), ts.end(), 0.0);
    std::vector<Vec2> pts(frames.size());
    for (int j = 0; j < J; ++j) {
        for (std::size_t i = 0; i < frames.size(); ++i) pts[i] = interval.at(frames[i], j);
        const Curve2D c(curve, knots, pts);
        for (int k = 0; k < F; ++k) out.at(k, j) = c.evaluate(ts[k]);
    }
    return out;
}

double rebuild_error(const Positions2D& interval, const std::vector<int>& frames, CurveType curve,
                     int dtw_window) {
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
#if defined(__SSE2__) || defined(_M_X64)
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

// The automatic count's DTW error (InbetweenSettings::dtw_threshold) of chosen frames, equal
// to rebuild_error's: exact() always; if_within() exact when the error is at most the
// threshold and +inf otherwise (cheaper: cells above the threshold's cost are pruned). Both
// prune above the diagonal path's cost, which bounds the DTW from above (the diagonal is a
// warping path, and rounding is monotone, so the recurrence never exceeds that running sum).
class CountError {
public:
    CountError(const Positions2D& interval, const InbetweenSettings& s)
        : interval_(interval), s_(s),
          scale_(std::sqrt(static_cast<double>(interval.num_frames) * interval.num_joints)) {}

    double exact(const std::vector<int>& frames) const { return run(frames, false); }
    double if_within(const std::vector<int>& frames) const { return run(frames, true); }

private:
    double run(const std::vector<int>& frames, bool cut) const {
        rebuild(frames);
        const Positions2D& rebuilt = rebuilt_;
        const int n = interval_.num_frames, J = interval_.num_joints;
        double diagonal = 0.0;
        for (int i = 0; i < n; ++i) {
            double sum = 0.0;
            for (int k = 0; k < J; ++k) {
                const double dx = interval_.at(i, k).x - rebuilt.at(i, k).x;
                sum += dx * dx;
                const double dy = interval_.at(i, k).y - rebuilt.at(i, k).y;
                sum += dy * dy;
            }
            diagonal = sum + diagonal;
        }
        double bound = diagonal;
        if (cut) {
            const double t = s_.dtw_threshold * scale_;
            bound = std::min(bound, t * t * (1.0 + 1e-9));
        }
        const double cost = pruned_dtw_cost(interval_, rebuilt, s_.dtw_window, bound);
        return std::sqrt(cost) / scale_;
    }

    // rebuild_trajectories(interval_, frames, curve) into rebuilt_, with the arithmetic of
    // Curve2D's construction and evaluate() (so the values are the same to the last bit) but
    // without its per-call checks and allocations.
    void rebuild(const std::vector<int>& frames) const {
        const int F = interval_.num_frames, J = interval_.num_joints, m = static_cast<int>(frames.size()) - 1;
        if (rebuilt_.num_frames != F || rebuilt_.num_joints != J) rebuilt_ = Positions2D(F, J);
        P_.resize(frames.size());
        seg_.resize(static_cast<std::size_t>(m));
        M_.resize(frames.size());
        cprime_.resize(frames.size());
        rprime_.resize(frames.size());
        du_.resize(static_cast<std::size_t>(m));
        slope_.resize(static_cast<std::size_t>(m));
        tangent_.resize(frames.size());
        auto h = [&](int i) { return static_cast<double>(frames[i + 1]) - static_cast<double>(frames[i]); };
        for (int j = 0; j < J; ++j) {
            for (int i = 0; i <= m; ++i) P_[i] = interval_.at(frames[i], j);
            switch (s_.curve) {
                case CurveType::Linear:
                    for (int i = 0; i < m; ++i) seg_[i] = {P_[i], P_[i + 1] - P_[i], Vec2(0.0), Vec2(0.0)};
                    break;
                case CurveType::NaturalCubic: {
                    std::fill(M_.begin(), M_.end(), Vec2(0.0));
                    if (m >= 2) {
                        cprime_[0] = 0.0;
                        rprime_[0] = Vec2(0.0);
                        for (int i = 1; i < m; ++i) {
                            const double lower = h(i - 1), upper = h(i);
                            const double diag = 2.0 * (lower + upper);
                            const Vec2 rhs = 6.0 * ((P_[i + 1] - P_[i]) / upper - (P_[i] - P_[i - 1]) / lower);
                            const double lower_eff = (i == 1) ? 0.0 : lower;
                            const double denom = diag - lower_eff * cprime_[i - 1];
                            cprime_[i] = upper / denom;
                            rprime_[i] = (rhs - lower_eff * rprime_[i - 1]) / denom;
                        }
                        M_[m - 1] = rprime_[m - 1];
                        for (int i = m - 2; i >= 1; --i) M_[i] = rprime_[i] - cprime_[i] * M_[i + 1];
                    }
                    for (int i = 0; i < m; ++i) {
                        const double hh = h(i) * h(i);
                        seg_[i] = {P_[i], (P_[i + 1] - P_[i]) - hh * (2.0 * M_[i] + M_[i + 1]) / 6.0,
                                   0.5 * hh * M_[i], hh * (M_[i + 1] - M_[i]) / 6.0};
                    }
                    break;
                }
                case CurveType::CatmullRom: {
                    for (int i = 0; i < m; ++i) {
                        const Vec2 chord = P_[i + 1] - P_[i];
                        du_[i] = std::sqrt(glm::length(chord));
                        slope_[i] = du_[i] > 0.0 ? chord / du_[i] : Vec2(0.0);
                    }
                    std::fill(tangent_.begin(), tangent_.end(), Vec2(0.0));
                    if (m == 1) {
                        tangent_[0] = tangent_[1] = slope_[0];
                    } else if (m >= 2) {
                        for (int i = 1; i < m; ++i) {
                            const double sum = du_[i - 1] + du_[i];
                            tangent_[i] = sum > 0.0 ? (du_[i] * slope_[i - 1] + du_[i - 1] * slope_[i]) / sum : Vec2(0.0);
                        }
                        tangent_[0] = 1.5 * slope_[0] - 0.5 * tangent_[1];
                        tangent_[m] = 1.5 * slope_[m - 1] - 0.5 * tangent_[m - 1];
                    }
                    for (int i = 0; i < m; ++i) {
                        const Vec2 p0 = P_[i], p1 = P_[i + 1];
                        const Vec2 t0 = du_[i] * tangent_[i], t1 = du_[i] * tangent_[i + 1];
                        seg_[i] = {p0, t0, 3.0 * (p1 - p0) - 2.0 * t0 - t1, 2.0 * (p0 - p1) + t0 + t1};
                    }
                    break;
                }
            }
            // Curve::evaluate(t): the segment of t (upper_bound, clamped), s = (t − t_i)/h.
            int i = 0;
            for (int k = 0; k < F; ++k) {
                const double t = static_cast<double>(k);
                while (i + 1 < m && !(t < static_cast<double>(frames[i + 1]))) ++i;
                const Cubic& c = seg_[i];
                const double s = (t - static_cast<double>(frames[i])) / h(i);
                rebuilt_.at(k, j) = c.c0 + s * (c.c1 + s * (c.c2 + s * c.c3));
            }
        }
    }

    const Positions2D& interval_;
    const InbetweenSettings& s_;
    double scale_;
    // rebuild()'s work buffers.
    mutable Positions2D rebuilt_;
    mutable std::vector<Vec2> P_, M_, rprime_, slope_, tangent_;
    mutable std::vector<double> cprime_, du_;
    mutable std::vector<Cubic> seg_;
};

void check_count(int count, int N) {
    if (count < 0 || count > N - 1) {
        std::ostringstream os;
        os << "value " << count << " is outside the allowed range [0, " << N - 1
           << "]: an interval of " << N << " frame steps has " << N - 1
           << " frames between its keys";
        throw SettingsError("inbetweens.count", os.str());
    }
}

InbetweenResult even_result(Measure& m, int n, int kh, const InbetweenSettings& s) {
    InbetweenResult r;
    r.frames = even_frames(m, n, r.distances);
    r.fastest_frame = kh;
    r.fastest_segment = segment_of(r.frames, kh);
    r.count = n;
    r.spacing = Spacing::Even;
    r.still = m.still();
    spacing_conditions(r.distances, r.fastest_segment, &r.c1, &r.c2);
    r.even_spread = r.still ? 0.0 : spread_of(r.distances);
    r.even_ok = r.even_spread <= s.even_tolerance;
    // Resolution: the largest D one frame carries at a boundary, relative to the mean D.
    // With additive D every segment can be brought within ±that of the mean, so whole
    // frames allow max/min ≤ (1 + ρ)/(1 − ρ) and no better guarantee exists. (Measured on
    // the estimate: ρ is a bound's parameter, not a reported D.)
    r.even_resolution = 0.0;
    if (!r.still && n >= 1) {
        std::vector<int> trial;
        std::vector<double> TD, base;
        m.estimate(r.frames, base);
        for (int i = 1; i <= n; ++i)
            for (int dir : {-1, +1}) {
                trial = r.frames;
                trial[i] += dir;
                if (trial[i] <= trial[i - 1] || trial[i] >= trial[i + 1]) continue;
                m.estimate(trial, TD);
                r.even_resolution = std::max(r.even_resolution, std::abs(TD[i - 1] - base[i - 1]) * (n + 1));
            }
    }
    return r;
}

}  // namespace

std::vector<InbetweenResult> partition_tsume_sequence(const Positions2D& interval, int max_count,
                                                      const InbetweenSettings& settings,
                                                      const std::vector<double>& weights, int fastest) {
    settings.validate();
    check_interval(interval);
    const int N = interval.num_frames - 1;
    check_count(max_count, N);
    const int kh = checked_fastest(interval, fastest);
    Measure m(interval, checked_weights(interval, weights), settings.curve, settings.still_threshold);
    Tsume t(m, kh, settings);
    t.next();  // n = 0
    std::vector<InbetweenResult> out;
    for (int n = 1; n <= max_count; ++n) out.push_back(t.next());
    return out;
}

InbetweenResult partition_tsume(const Positions2D& interval, int count, const InbetweenSettings& settings,
                                const std::vector<double>& weights, int fastest) {
    settings.validate();
    check_interval(interval);
    const int N = interval.num_frames - 1;
    check_count(count, N);
    const int kh = checked_fastest(interval, fastest);
    Measure m(interval, checked_weights(interval, weights), settings.curve, settings.still_threshold);
    Tsume t(m, kh, settings);
    InbetweenResult r = t.next();
    for (int n = 1; n <= count; ++n) r = t.next();
    return r;
}

InbetweenResult partition_even(const Positions2D& interval, int count, const InbetweenSettings& settings,
                               const std::vector<double>& weights, int fastest) {
    settings.validate();
    check_interval(interval);
    const int N = interval.num_frames - 1;
    check_count(count, N);
    const int kh = checked_fastest(interval, fastest);
    Measure m(interval, checked_weights(interval, weights), settings.curve, settings.still_threshold);
    return even_result(m, count, kh, settings);
}

InbetweenResult choose_inbetweens(const Positions2D& interval, int max_count,
                                  const InbetweenSettings& settings, const std::vector<double>& weights,
                                  int fastest) {
    settings.validate();
    check_interval(interval);
    const int N = interval.num_frames - 1;
    const int kh = checked_fastest(interval, fastest);
    Measure m(interval, checked_weights(interval, weights), settings.curve, settings.still_threshold);
    const int limit = std::min(max_count < 0 ? N - 1 : max_count, N - 1);

    if (settings.count >= 0) {  // fixed count (a per-interval override)
        check_count(settings.count, N);
        const int n = std::min(settings.count, limit);
        InbetweenResult r;
        if (settings.spacing == Spacing::Even) {
            r = even_result(m, n, kh, settings);
        } else {
            Tsume t(m, kh, settings);
            r = t.next();
            for (int i = 1; i <= n; ++i) r = t.next();
        }
        r.cap_hit = n < settings.count;
        r.dtw_error = std::numeric_limits<double>::quiet_NaN();
        return r;
    }

    // The DTW error of each count: exact, pruned (see CountError); for a count that is not the
    // last one to try, only "above the threshold" matters, so cells above it are pruned too.
    CountError err(interval, settings);
    Tsume t(m, kh, settings);
    InbetweenResult r = t.next();  // n = 0
    if (settings.spacing == Spacing::Even) r = even_result(m, 0, kh, settings);
    if (m.still() || limit < 1) {  // a still interval gets none (spec §3.5); no slot for one
        r.dtw_error = err.exact(r.frames);
        if (m.still()) return r;
    }
    for (int n = 1; n <= limit; ++n) {
        r = settings.spacing == Spacing::Even ? even_result(m, n, kh, settings) : t.next();
        r.dtw_error = n < limit ? err.if_within(r.frames) : err.exact(r.frames);
        if (r.dtw_error <= settings.dtw_threshold) return r;
    }
    // Never reached the threshold: the slots or the frames ran out.
    r.cap_hit = r.dtw_error > settings.dtw_threshold;
    return r;
}

}  // namespace monaca
