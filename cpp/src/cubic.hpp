// The piecewise cubics behind every trajectory curve (spec §3.4, paper §5.1): built once here
// for Curve<D> (curves.cpp) and for the in-between kernel (distance.cpp), so that Algorithm
// 1's D, the rebuilt trajectories of the automatic count and the public Curve class are the
// same curves to the last bit.
#pragma once

#include "monaca/curves.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <queue>
#include <vector>

#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
#include <emmintrin.h>
#define MONACA_CUBIC_SSE2 1
#endif

namespace monaca {
namespace detail {

/// One segment in its local parameter s ∈ [0, 1]: P(s) = c0 + c1 s + c2 s² + c3 s³.
template <class Point>
struct Cubic {
    Point c0, c1, c2, c3;
    Point at(double s) const { return c0 + s * (c1 + s * (c2 + s * c3)); }
};

/// Second derivatives (with respect to frame time) at the knots of the natural cubic spline
/// through points[0..m] at knots[0..m], M_0 = M_m = 0, from the usual tridiagonal system
/// h_{i−1} M_{i−1} + 2(h_{i−1} + h_i) M_i + h_i M_{i+1} = 6(δ_i − δ_{i−1}); it is strictly
/// diagonally dominant, so the Thomas algorithm needs no pivoting. `scratch` is work space.
template <class Point>
void natural_second_derivatives(const double* knots, const Point* points, int m, std::vector<Point>& M,
                                std::vector<double>& scratch, std::vector<Point>& scratch_points) {
    M.assign(static_cast<std::size_t>(m) + 1, Point(0.0));
    if (m < 2) return;
    scratch.assign(static_cast<std::size_t>(m) + 1, 0.0);
    scratch_points.assign(static_cast<std::size_t>(m) + 1, Point(0.0));
    auto h = [&](int i) { return knots[i + 1] - knots[i]; };
    for (int i = 1; i < m; ++i) {
        const double lower = h(i - 1), upper = h(i);
        const double diag = 2.0 * (lower + upper);
        const Point rhs = 6.0 * ((points[i + 1] - points[i]) / upper - (points[i] - points[i - 1]) / lower);
        const double lower_eff = (i == 1) ? 0.0 : lower;
        const double denom = diag - lower_eff * scratch[i - 1];
        scratch[i] = upper / denom;
        scratch_points[i] = (rhs - lower_eff * scratch_points[i - 1]) / denom;
    }
    M[static_cast<std::size_t>(m) - 1] = scratch_points[m - 1];
    for (int i = m - 2; i >= 1; --i) M[i] = scratch_points[i] - scratch[i] * M[i + 1];
}

/// Work space of build_cubics, reusable across calls (the automatic count rebuilds the
/// curves of every joint for every count it tries).
template <class Point>
struct CubicScratch {
    std::vector<Point> M, rprime, slope, tangent;
    std::vector<double> cprime, du;
};

/// The m = count − 1 segments of the curve of `type` through points[0..m] at knots[0..m]
/// (strictly increasing, count ≥ 2), as Curve documents them: natural cubic (C2, M = 0 at
/// the ends), centripetal Catmull-Rom with "natural" end tangents (the `splines` package's
/// path, frame time mapped linearly onto its grid per segment) or straight segments.
template <class Point>
void build_cubics(CurveType type, const double* knots, const Point* P, int count, std::vector<Cubic<Point>>& out,
                  CubicScratch<Point>& w) {
    const int m = count - 1;
    out.resize(static_cast<std::size_t>(std::max(0, m)));
    if (m < 1) return;
    auto h = [&](int i) { return knots[i + 1] - knots[i]; };
    switch (type) {
        case CurveType::Linear:
            for (int i = 0; i < m; ++i) out[i] = {P[i], P[i + 1] - P[i], Point(0.0), Point(0.0)};
            return;
        case CurveType::NaturalCubic: {
            natural_second_derivatives(knots, P, m, w.M, w.cprime, w.rprime);
            for (int i = 0; i < m; ++i) {
                const double hh = h(i) * h(i);
                out[i] = {P[i], (P[i + 1] - P[i]) - hh * (2.0 * w.M[i] + w.M[i + 1]) / 6.0, 0.5 * hh * w.M[i],
                          hh * (w.M[i + 1] - w.M[i]) / 6.0};
            }
            return;
        }
        case CurveType::CatmullRom: {
            // Centripetal grid steps du_i = |chord_i|^0.5 and chord_i / du_i (0 for a zero
            // chord: that is its limit, |chord/du| = du → 0), see Curve's class comment.
            w.du.resize(static_cast<std::size_t>(m));
            w.slope.resize(static_cast<std::size_t>(m));
            for (int i = 0; i < m; ++i) {
                const Point chord = P[i + 1] - P[i];
                w.du[i] = std::sqrt(glm::length(chord));
                w.slope[i] = w.du[i] > 0.0 ? chord / w.du[i] : Point(0.0);
            }
            // Tangents with respect to u, as splines.CatmullRom._calculate_tangent.
            w.tangent.assign(static_cast<std::size_t>(m) + 1, Point(0.0));
            if (m == 1) {
                w.tangent[0] = w.tangent[1] = w.slope[0];
            } else {
                for (int i = 1; i < m; ++i) {
                    const double sum = w.du[i - 1] + w.du[i];
                    w.tangent[i] = sum > 0.0 ? (w.du[i] * w.slope[i - 1] + w.du[i - 1] * w.slope[i]) / sum : Point(0.0);
                }
                // "natural" end conditions (splines._natural_tangent): P'' = 0 at the ends.
                w.tangent[0] = 1.5 * w.slope[0] - 0.5 * w.tangent[1];
                w.tangent[m] = 1.5 * w.slope[m - 1] - 0.5 * w.tangent[m - 1];
            }
            for (int i = 0; i < m; ++i) {
                const Point t0 = w.du[i] * w.tangent[i], t1 = w.du[i] * w.tangent[i + 1];
                out[i] = {P[i], t0, 3.0 * (P[i + 1] - P[i]) - 2.0 * t0 - t1, 2.0 * (P[i] - P[i + 1]) + t0 + t1};
            }
            return;
        }
    }
}

// Arc length by globally adaptive Gauss–Kronrod (7–15) quadrature of the speed (QUADPACK
// qag): spec §3.4 asks for lengths accurate to 1e-9 relative; the Kronrod–Gauss difference
// over-estimates the error of a smooth integrand by orders of magnitude, so asking it for
// 1e-12 leaves a wide margin. The piece limit bounds the work when the speed touches zero
// (|P'| has a kink there and each bisection only gains a factor of about 4).
constexpr double kLengthRelTol = 1e-12;
constexpr int kMaxPieces = 1000;

// 15-point Kronrod nodes on [-1, 1] (non-negative half, descending) and weights; the 7-point
// Gauss rule uses the odd-indexed nodes. Values from QUADPACK (qk15).
constexpr double kXgk[8] = {
    0.991455371120812639206854697526329, 0.949107912342758524526189684047851,
    0.864864423359769072789712788640926, 0.741531185599394439863864773280788,
    0.586087235467691130294144845693013, 0.405845151377397166906606412076961,
    0.207784955007898467600689403773245, 0.000000000000000000000000000000000};
constexpr double kWgk[8] = {
    0.022935322010529224963732008058970, 0.063092092629978553290700663189204,
    0.104790010322250183839876322541518, 0.140653259715525918745189590510238,
    0.169004726639267902826583426598550, 0.190350578064785409913256402421014,
    0.204432940075298892414161999234649, 0.209482141084727828012999174891714};
constexpr double kWg[4] = {
    0.129484966168869693270611432679082, 0.279705391489276667901467771423780,
    0.381830050505118944950369775488975, 0.417959183673469387755102040816327};

struct QuadPiece {
    double a = 0.0, b = 0.0, value = 0.0, error = 0.0;
    bool operator<(const QuadPiece& o) const { return error < o.error; }
};

// `f(s, out, n)` evaluates the integrand at the n parameters s[0..n) at once (cubic_speeds).
template <class F>
QuadPiece gauss_kronrod15(const F& f, double a, double b) {
    const double center = 0.5 * (a + b), half = 0.5 * (b - a);
    // The nodes in pairs center ∓ half·x_k, then the center.
    double s[15], v[15];
    for (int k = 0; k < 7; ++k) {
        const double dx = half * kXgk[k];
        s[2 * k] = center - dx;
        s[2 * k + 1] = center + dx;
    }
    s[14] = center;
    f(s, v, 15);
    double kronrod = kWgk[7] * v[14], gauss = kWg[3] * v[14];
    for (int k = 0; k < 7; ++k) {
        const double sum = v[2 * k] + v[2 * k + 1];
        kronrod += kWgk[k] * sum;
        if (k % 2 == 1) gauss += kWg[k / 2] * sum;
    }
    return {a, b, kronrod * half, std::abs((kronrod - gauss) * half)};
}

template <class F>
double integrate_adaptive(const F& f, double a, double b) {
    if (!(b > a)) return 0.0;
    const QuadPiece whole = gauss_kronrod15(f, a, b);
    // Most segments are smooth enough for one rule: no heap for them.
    if (!(whole.error > kLengthRelTol * std::abs(whole.value))) return whole.value;
    // Room for the pieces most integrals end with (a speed that touches zero takes 16–32).
    std::vector<QuadPiece> storage;
    storage.reserve(64);
    std::priority_queue<QuadPiece> pieces(std::less<QuadPiece>(), std::move(storage));
    pieces.push(whole);
    double total = whole.value, error = whole.error;
    for (int n = 1; n < kMaxPieces && error > kLengthRelTol * std::abs(total); ++n) {
        const QuadPiece worst = pieces.top();
        const double mid = 0.5 * (worst.a + worst.b);
        if (!(mid > worst.a && mid < worst.b)) break;  // cannot split below rounding
        pieces.pop();
        const QuadPiece left = gauss_kronrod15(f, worst.a, mid);
        const QuadPiece right = gauss_kronrod15(f, mid, worst.b);
        pieces.push(left);
        pieces.push(right);
        total += left.value + right.value - worst.value;
        error += left.error + right.error - worst.error;
    }
    // Re-sum to drop the rounding the running updates accumulated.
    double sum = 0.0;
    for (; !pieces.empty(); pieces.pop()) sum += pieces.top().value;
    return sum;
}

/// |dP/ds| = |c1 + 2 c2 s + 3 c3 s²| of a cubic (any type with points c1, c2, c3: Cubic here,
/// Curve's segments) at the n parameters s[0..n): the integrand of every arc length, so that
/// Algorithm 1's D and Curve's lengths are the same numbers. A 2D cubic's speeds go two at a
/// time through SSE2 with the scalar expression's operations in its order (to the bit where
/// the compiler does not fuse multiply-adds, as in the default x86-64 build); the arc lengths
/// of the verdicts were a fifth of a long interval's solve.
template <class C>
void cubic_speeds(const C& c, const double* s, double* out, int n) {
    int i = 0;
#ifdef MONACA_CUBIC_SSE2
    if constexpr (decltype(c.c1)::length() == 2) {
        const __m128d c1x = _mm_set1_pd(c.c1.x), c1y = _mm_set1_pd(c.c1.y);
        const __m128d c2x = _mm_set1_pd(2.0 * c.c2.x), c2y = _mm_set1_pd(2.0 * c.c2.y);
        const __m128d c3x = _mm_set1_pd(c.c3.x), c3y = _mm_set1_pd(c.c3.y), three = _mm_set1_pd(3.0);
        for (; i + 2 <= n; i += 2) {
            const __m128d t = _mm_loadu_pd(s + i), u = _mm_mul_pd(three, t);
            const __m128d vx = _mm_add_pd(c1x, _mm_mul_pd(t, _mm_add_pd(c2x, _mm_mul_pd(u, c3x))));
            const __m128d vy = _mm_add_pd(c1y, _mm_mul_pd(t, _mm_add_pd(c2y, _mm_mul_pd(u, c3y))));
            _mm_storeu_pd(out + i, _mm_sqrt_pd(_mm_add_pd(_mm_mul_pd(vx, vx), _mm_mul_pd(vy, vy))));
        }
    }
#endif
    for (; i < n; ++i) out[i] = glm::length(c.c1 + s[i] * (2.0 * c.c2 + 3.0 * s[i] * c.c3));
}

/// Arc length of a segment between local parameters s0 ≤ s1 (|dP/ds| integrated over s is
/// the arc length itself).
template <class C>
double cubic_length(const C& c, double s0 = 0.0, double s1 = 1.0) {
    return integrate_adaptive([&c](const double* s, double* out, int n) { cubic_speeds(c, s, out, n); }, s0, s1);
}

}  // namespace detail
}  // namespace monaca
