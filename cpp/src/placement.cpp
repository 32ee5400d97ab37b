// The in-between solver's dynamic programme (partition.hpp states the objective, the
// constraints and the complexity; this file is the how).
//
// State: the last segment (i, j) of a partial placement from frame 0, per layer m (the number
// of segments so far) and phase (the fast rule's before / span / after). A transition adds
// the segment (j, k); the rule bounds the surrogate D̃(i, j) of the previous segment by a
// window [x·lo, x·hi] around x = D̃(j, k) — rising, falling, span or after, each with the
// margin μ on its inequalities. For a fixed j both the candidates i (sorted by D̃(i, j)) and
// the successors k (sorted by D̃(j, k)) are visited in increasing order and the window moves
// monotonically, so the best predecessor of every successor is a sliding-window minimum
// (suffix minima before a pivot, a running minimum after it; extend()): O(B) per j and
// transition instead of O(B²). The segments' D̃ need not be monotone in the frames; only
// their order is used.
#include "placement.hpp"

#include "monaca/baselines.hpp"
#include "monaca/error.hpp"

#include "kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
#include <emmintrin.h>
#endif
#include <limits>
#include <memory>
#include <numeric>

namespace monaca {
namespace detail {
namespace {

// Budgets of one pass (spec §3.5: cost bounded whatever the interval): states are
// layers × phases × candidates × band (kStateBudget, placement.hpp, or the solver's own),
// table entries candidates × band (12 bytes each: 18 MB at most). A pass that does not fit with
// every frame a candidate takes every g-th frame, the smallest g that fits, and then refines
// at every frame around that grid's solution; only where even that does not fit (hundreds of
// in-betweens in one interval) are segments limited to a band of at least kBandFactor × the
// mean segment.
constexpr double kTableBudget = 1.5e6;
constexpr double kBandFactor = 8.0;
constexpr int kMaxBand = (1 << 14) - 1;  // offsets take 14 bits of a backpointer, the phase 2
constexpr float kInf = std::numeric_limits<float>::infinity();
constexpr double kSlack = 1e-12;  // absolute slack on the windows (D̃ sums to about 1)
// A layer of at most this size is read in place by the next one (PlacementSolver::extend).
constexpr double kInPlaceBytes = 256.0 * 1024.0;

// 4-point Gauss–Legendre on [0, 1]: the curve models' segment lengths (a surrogate, exact to
// a few 1e-4 on the smooth segments between two drawings; the verdict is the exact D's).
constexpr int kGaussPoints = 4;
constexpr double kGaussX[kGaussPoints] = {0.06943184420297371, 0.33000947820757187, 0.6699905217924281,
                                          0.9305681557970262};
constexpr double kGaussW[kGaussPoints] = {0.17392742256872692, 0.3260725774312731, 0.3260725774312731,
                                          0.17392742256872692};

// The curve models' coefficients at the Gauss points, as lane_length computes them: the
// Catmull-Rom segment's dP/ds = c·ΔP + du·(a·m_i + b·m_j), the natural cubic's
// ΔP + h²/6·(a·M_i + b·M_j) (c unused).
struct ModelPoint {
    double c, a, b;
};
constexpr ModelPoint catmull_rom_point(double s) {
    return {6.0 * s * (1.0 - s), 3.0 * s * s - 4.0 * s + 1.0, 3.0 * s * s - 2.0 * s};
}
constexpr ModelPoint natural_point(double s) {
    return {0.0, 1.0 - 3.0 * (1.0 - s) * (1.0 - s), 3.0 * s * s - 1.0};
}
constexpr ModelPoint kCatmullRomPoints[kGaussPoints] = {catmull_rom_point(kGaussX[0]), catmull_rom_point(kGaussX[1]),
                                                        catmull_rom_point(kGaussX[2]), catmull_rom_point(kGaussX[3])};
constexpr ModelPoint kNaturalPoints[kGaussPoints] = {natural_point(kGaussX[0]), natural_point(kGaussX[1]),
                                                     natural_point(kGaussX[2]), natural_point(kGaussX[3])};
// The same in single precision for the tables (PlacementSolver::surrogate), with the weight.
struct ModelPointF {
    float c, a, b, w;
};
constexpr ModelPointF to_single(const ModelPoint& p, double w) {
    return {static_cast<float>(p.c), static_cast<float>(p.a), static_cast<float>(p.b), static_cast<float>(w)};
}
constexpr ModelPointF kCatmullRomPointsF[kGaussPoints] = {
    to_single(kCatmullRomPoints[0], kGaussW[0]), to_single(kCatmullRomPoints[1], kGaussW[1]),
    to_single(kCatmullRomPoints[2], kGaussW[2]), to_single(kCatmullRomPoints[3], kGaussW[3])};
constexpr ModelPointF kNaturalPointsF[kGaussPoints] = {
    to_single(kNaturalPoints[0], kGaussW[0]), to_single(kNaturalPoints[1], kGaussW[1]),
    to_single(kNaturalPoints[2], kGaussW[2]), to_single(kNaturalPoints[3], kGaussW[3])};

enum Phase { kBefore = 0, kSpan = 1, kAfter = 2 };

// offsets[0..n) = 0..n − 1 ordered by value[offset], ties by offset (a stable sort). D̃ ≥ 0,
// and the bits of a non-negative float order as the float does, so one sort of the packed
// (value, offset) keys does it. `seed` (may be null): the order of the neighbouring row,
// whose offset o' is this row's o' + 1 (the same segment with one frame more at the shared
// end), this row's offset 0 first: segments that share a start (or an end) keep their order
// of D̃ from one row to the next but for a few swaps, so insertion sorts the seeded keys in
// about linear time; one that moves more than a few keys per key is sorted.
void sort_offsets(const float* value, std::uint16_t* offsets, int n, const std::uint16_t* seed, int seed_n,
                  std::vector<std::uint64_t>& keys) {
    keys.clear();
    const auto push = [&](int o) {
        std::uint32_t bits;
        std::memcpy(&bits, &value[o], sizeof bits);
        keys.push_back((static_cast<std::uint64_t>(bits) << 16) | static_cast<std::uint64_t>(o));
    };
    if (seed == nullptr) {
        for (int o = 0; o < n; ++o) push(o);
    } else {
        if (n > 0) push(0);
        for (int r = 0; r < seed_n; ++r)
            if (seed[r] + 1 < n) push(seed[r] + 1);
    }
    std::size_t moves = 0;
    const std::size_t budget = 4 * keys.size();
    for (std::size_t a = 1; a < keys.size() && moves <= budget; ++a) {
        const std::uint64_t key = keys[a];
        std::size_t b = a;
        for (; b > 0 && keys[b - 1] > key; --b) keys[b] = keys[b - 1];
        keys[b] = key;
        moves += a - b;
    }
    if (moves > budget) std::sort(keys.begin(), keys.end());
    for (int o = 0; o < n; ++o) offsets[o] = static_cast<std::uint16_t>(keys[static_cast<std::size_t>(o)] & 0xffffu);
}

}  // namespace

PlacementSolver::PlacementSolver(const Positions2D& p, const std::vector<double>& W, CurveType curve)
    : N_(p.num_frames - 1), curve_(curve) {
    const int J = p.num_joints, F = p.num_frames;
    // Lanes: D is linear in W and the objective in the joint count, so joints whose whole
    // trajectory is the same to the bit (BVH zero-offset joints; CMU's 31 joints are 21
    // distinct) are one lane with their weights and multiplicity added.
    identical_ = first_identical_joint(p);
    const std::vector<int>& first = identical_;
    std::vector<int> lane_of(static_cast<std::size_t>(J), -1), representative;
    for (int j = 0; j < J; ++j) {
        const int r = first[static_cast<std::size_t>(j)];
        if (r == j) {
            lane_of[static_cast<std::size_t>(j)] = static_cast<int>(representative.size());
            representative.push_back(j);
        } else {
            lane_of[static_cast<std::size_t>(j)] = lane_of[static_cast<std::size_t>(r)];
        }
    }
    lanes_ = static_cast<int>(representative.size());
    lane_len_.resize(static_cast<std::size_t>(lanes_));
    weight_.assign(static_cast<std::size_t>(lanes_), 0.0);
    multiplicity_.assign(static_cast<std::size_t>(lanes_), 0.0);
    for (int j = 0; j < J; ++j) {
        const std::size_t lane = static_cast<std::size_t>(lane_of[static_cast<std::size_t>(j)]);
        weight_[lane] += W.empty() ? 1.0 : W[static_cast<std::size_t>(j)];
        multiplicity_[lane] += 1.0;
    }
    const std::size_t L = static_cast<std::size_t>(lanes_);
    x_.resize(static_cast<std::size_t>(F) * L);
    y_.resize(static_cast<std::size_t>(F) * L);
    s1x_.assign(static_cast<std::size_t>(F + 1) * L, 0.0);
    s1y_.assign(static_cast<std::size_t>(F + 1) * L, 0.0);
    s2_.assign(static_cast<std::size_t>(F) + 1, 0.0);
    c2_.assign(static_cast<std::size_t>(F), 0.0);
    for (int f = 0; f < F; ++f) {
        double sq = 0.0;
        for (std::size_t q = 0; q < L; ++q) {
            const Vec2& v = p.at(f, representative[q]);
            x_[f * L + q] = v.x;
            y_[f * L + q] = v.y;
            s1x_[(f + 1) * L + q] = s1x_[f * L + q] + v.x;
            s1y_[(f + 1) * L + q] = s1y_[f * L + q] + v.y;
            sq += multiplicity_[q] * (v.x * v.x + v.y * v.y);
        }
        c2_[static_cast<std::size_t>(f)] = sq;
        s2_[static_cast<std::size_t>(f) + 1] = s2_[static_cast<std::size_t>(f)] + sq;
    }
    xf_.resize(x_.size());
    yf_.resize(y_.size());
    for (std::size_t at = 0; at < x_.size(); at += L)
        for (std::size_t q = 0; q < L; ++q) {
            xf_[at + q] = static_cast<float>(x_[at + q] - x_[q]);
            yf_[at + q] = static_cast<float>(y_[at + q] - y_[q]);
        }
    wx_.resize(x_.size());
    wy_.resize(y_.size());
    at_self_.assign(static_cast<std::size_t>(F), 0.0);
    at_next_.assign(static_cast<std::size_t>(F), 0.0);
    for (int f = 0; f < F; ++f) {
        double self = 0.0, next = 0.0;
        for (std::size_t q = 0; q < L; ++q) {
            const std::size_t at = static_cast<std::size_t>(f) * L + q;
            wx_[at] = multiplicity_[q] * x_[at];
            wy_[at] = multiplicity_[q] * y_[at];
            self += wx_[at] * s1x_[at] + wy_[at] * s1y_[at];
            next += wx_[at] * s1x_[at + L] + wy_[at] * s1y_[at + L];
        }
        at_self_[static_cast<std::size_t>(f)] = self;
        at_next_[static_cast<std::size_t>(f)] = next;
    }
}

// The objective of a segment (spec §3.5 "the most faithful"): its frames are shown by the
// nearer of its two drawings in source time; the squared distance to it, summed. Summed over
// segments it bounds the stepped DTW error that quality.py reports (which may also choose
// the split), and it is additive, which the programme needs. From the prefix sums, a block
// [a, b] shown by c costs S2(a..b) − 2 C(c)·S1(a..b) + (b − a + 1)|C(c)|²; the cross terms at
// the segment's ends are per frame (at_next_, at_self_), so a segment costs two dot products
// over the lanes, C(fi)·S1 and C(fj)·S1 at its middle (cross_at), which neighbouring segments
// share: build_tables computes each once.
double PlacementSolver::cross_at(int f, int mid) const {
    const std::size_t L = static_cast<std::size_t>(lanes_);
    const double* sx = &s1x_[static_cast<std::size_t>(mid + 1) * L];
    const double* sy = &s1y_[static_cast<std::size_t>(mid + 1) * L];
    const double* wx = &wx_[static_cast<std::size_t>(f) * L];
    const double* wy = &wy_[static_cast<std::size_t>(f) * L];
    // Two partial sums, of the even and the odd lanes: one SSE2 register (the compiler keeps a
    // sum's order, so it cannot vectorize the plain loop); the scalar fallback adds in the
    // same order, to the same bits.
    double u0 = 0.0, u1 = 0.0;
    std::size_t q = 0;
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
    __m128d u2 = _mm_setzero_pd();
    for (; q + 1 < L; q += 2)
        u2 = _mm_add_pd(u2, _mm_add_pd(_mm_mul_pd(_mm_loadu_pd(wx + q), _mm_loadu_pd(sx + q)),
                                       _mm_mul_pd(_mm_loadu_pd(wy + q), _mm_loadu_pd(sy + q))));
    u0 = _mm_cvtsd_f64(u2);
    u1 = _mm_cvtsd_f64(_mm_unpackhi_pd(u2, u2));
#else
    for (; q + 1 < L; q += 2) {
        u0 += wx[q] * sx[q] + wy[q] * sy[q];
        u1 += wx[q + 1] * sx[q + 1] + wy[q + 1] * sy[q + 1];
    }
#endif
    if (q < L) u0 += wx[q] * sx[q] + wy[q] * sy[q];
    return u0 + u1;
}

double PlacementSolver::objective(int fi, int fj, double u, double v) const {
    const int mid = (fi + fj) / 2;
    const std::size_t i = static_cast<std::size_t>(fi), j = static_cast<std::size_t>(fj), h = static_cast<std::size_t>(mid);
    // Frames fi + 1 .. mid shown by fi, mid + 1 .. fj − 1 by fj.
    const double left = (s2_[h + 1] - s2_[i + 1]) - 2.0 * (u - at_next_[i]) + static_cast<double>(mid - fi) * c2_[i];
    const double right = (s2_[j] - s2_[h + 1]) - 2.0 * (at_self_[j] - v) + static_cast<double>(fj - 1 - mid) * c2_[j];
    return std::max(0.0, left) + std::max(0.0, right);
}

double PlacementSolver::objective(int fi, int fj) const {
    const int mid = (fi + fj) / 2;
    return objective(fi, fj, cross_at(fi, mid), cross_at(fj, mid));
}

double PlacementSolver::stepped_cost(const std::vector<int>& frames) const {
    double sum = 0.0;
    for (std::size_t s = 0; s + 1 < frames.size(); ++s) sum += objective(frames[s], frames[s + 1]);
    return sum;
}

// D̃ of the segment (fi, fj): Σ over lanes of norm · the segment's length in the model.
double PlacementSolver::surrogate(int fi, int fj) const {
    const std::size_t L = static_cast<std::size_t>(lanes_);
    double sum = 0.0;
    if (model_ == Model::Chord) {
        // The hot loop of the tables, in single precision (the tables hold D̃ as floats; the
        // coordinates are relative to the interval's first frame, so a chord of one frame step
        // keeps about five digits): contiguous lanes, four partial sums (lanes q mod 4), one
        // SSE register; the scalar fallback adds in the same order, to the same bits.
        const float* xi = &xf_[static_cast<std::size_t>(fi) * L];
        const float* xj = &xf_[static_cast<std::size_t>(fj) * L];
        const float* yi = &yf_[static_cast<std::size_t>(fi) * L];
        const float* yj = &yf_[static_cast<std::size_t>(fj) * L];
        const float* w = normf_.data();
        float part[4] = {0.0f, 0.0f, 0.0f, 0.0f};
        std::size_t q = 0;
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
        __m128 acc = _mm_setzero_ps();
        for (; q + 3 < L; q += 4) {
            const __m128 dx = _mm_sub_ps(_mm_loadu_ps(xj + q), _mm_loadu_ps(xi + q));
            const __m128 dy = _mm_sub_ps(_mm_loadu_ps(yj + q), _mm_loadu_ps(yi + q));
            const __m128 chord = _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy)));
            acc = _mm_add_ps(acc, _mm_mul_ps(_mm_loadu_ps(w + q), chord));
        }
        _mm_storeu_ps(part, acc);
#else
        for (; q + 3 < L; q += 4)
            for (std::size_t u = 0; u < 4; ++u) {
                const float dx = xj[q + u] - xi[q + u], dy = yj[q + u] - yi[q + u];
                part[u] += w[q + u] * std::sqrt(dx * dx + dy * dy);
            }
#endif
        for (; q < L; ++q) {
            const float dx = xj[q] - xi[q], dy = yj[q] - yi[q];
            part[0] += w[q] * std::sqrt(dx * dx + dy * dy);
        }
        return static_cast<double>((part[0] + part[1]) + (part[2] + part[3]));
    }
    // The curve models, in single precision as the chord: every lane's length first (four
    // lanes at a time where SSE2 is, the rest lane by lane with the same operations, to the
    // same bits), then the sum in lane order.
    float* len = lane_len_.data();
    const bool natural = model_ == Model::NaturalSpline;
    const float h2 = static_cast<float>(static_cast<double>(fj - fi) * static_cast<double>(fj - fi) / 6.0);
    const std::size_t i = static_cast<std::size_t>(fi) * L, j = static_cast<std::size_t>(fj) * L;
    std::size_t q = 0;
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
    for (; q + 3 < L; q += 4) {
        const __m128 dx = _mm_sub_ps(_mm_loadu_ps(&xf_[j + q]), _mm_loadu_ps(&xf_[i + q]));
        const __m128 dy = _mm_sub_ps(_mm_loadu_ps(&yf_[j + q]), _mm_loadu_ps(&yf_[i + q]));
        const __m128 fxi = _mm_loadu_ps(&fxf_[i + q]), fxj = _mm_loadu_ps(&fxf_[j + q]);
        const __m128 fyi = _mm_loadu_ps(&fyf_[i + q]), fyj = _mm_loadu_ps(&fyf_[j + q]);
        // a and b scale with the segment's du (Catmull-Rom) or h²/6 (natural cubic).
        const __m128 scale =
            natural ? _mm_set1_ps(h2) : _mm_sqrt_ps(_mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(dx, dx), _mm_mul_ps(dy, dy))));
        __m128 acc = _mm_setzero_ps();
        for (int g = 0; g < kGaussPoints; ++g) {
            const ModelPointF& k = natural ? kNaturalPointsF[g] : kCatmullRomPointsF[g];
            const __m128 a = _mm_mul_ps(scale, _mm_set1_ps(k.a)), b = _mm_mul_ps(scale, _mm_set1_ps(k.b));
            // The sums in the lane loop's order: (c·Δ + a·f_i) + b·f_j, natural (Δ + a·f_i) + b·f_j.
            const __m128 cx = natural ? dx : _mm_mul_ps(_mm_set1_ps(k.c), dx);
            const __m128 cy = natural ? dy : _mm_mul_ps(_mm_set1_ps(k.c), dy);
            const __m128 vx = _mm_add_ps(_mm_add_ps(cx, _mm_mul_ps(a, fxi)), _mm_mul_ps(b, fxj));
            const __m128 vy = _mm_add_ps(_mm_add_ps(cy, _mm_mul_ps(a, fyi)), _mm_mul_ps(b, fyj));
            acc = _mm_add_ps(acc, _mm_mul_ps(_mm_set1_ps(k.w), _mm_sqrt_ps(_mm_add_ps(_mm_mul_ps(vx, vx), _mm_mul_ps(vy, vy)))));
        }
        _mm_storeu_ps(len + q, acc);
    }
#endif
    for (; q < L; ++q) {
        const float dx = xf_[j + q] - xf_[i + q], dy = yf_[j + q] - yf_[i + q];
        const float scale = natural ? h2 : std::sqrt(std::sqrt(dx * dx + dy * dy));
        float acc = 0.0f;
        for (int g = 0; g < kGaussPoints; ++g) {
            const ModelPointF& k = natural ? kNaturalPointsF[g] : kCatmullRomPointsF[g];
            const float a = scale * k.a, b = scale * k.b;
            const float cx = natural ? dx : k.c * dx, cy = natural ? dy : k.c * dy;
            const float vx = (cx + a * fxf_[i + q]) + b * fxf_[j + q];
            const float vy = (cy + a * fyf_[i + q]) + b * fyf_[j + q];
            acc += k.w * std::sqrt(vx * vx + vy * vy);
        }
        len[q] = acc;
    }
    for (q = 0; q < L; ++q)
        if (norm_[q] > 0.0) sum += norm_[q] * static_cast<double>(len[q]);
    return sum;
}

// One lane's segment (fi, fj) in the model.
double PlacementSolver::lane_length(int fi, int fj, std::size_t q) const {
    const std::size_t L = static_cast<std::size_t>(lanes_);
    const std::size_t i = static_cast<std::size_t>(fi) * L + q, j = static_cast<std::size_t>(fj) * L + q;
    const double dx = x_[j] - x_[i], dy = y_[j] - y_[i];
    if (model_ == Model::Chord) return std::sqrt(dx * dx + dy * dy);
    double len = 0.0;
    if (model_ == Model::NaturalSpline) {
        // The natural cubic between the two frames with the calibrating spline's second
        // derivatives there: dP/ds = ΔP + h²/6 ((1 − 3(1−s)²) M_i + (3s² − 1) M_j).
        const double h2 = static_cast<double>(fj - fi) * static_cast<double>(fj - fi) / 6.0;
        for (int g = 0; g < kGaussPoints; ++g) {
            const double a = h2 * kNaturalPoints[g].a, b = h2 * kNaturalPoints[g].b;
            const double vx = dx + a * fx_[i] + b * fx_[j], vy = dy + a * fy_[i] + b * fy_[j];
            len += kGaussW[g] * std::sqrt(vx * vx + vy * vy);
        }
        return len;
    }
    // Catmull-Rom: the centripetal Hermite segment (curves.hpp) whose tangents per grid unit
    // are the calibrating curve's there, scaled by this segment's own step du = |ΔP|^0.5:
    // dP/ds = 6s(1 − s) ΔP + (3s² − 4s + 1) du m_i + (3s² − 2s) du m_j.
    const double du = std::sqrt(std::sqrt(dx * dx + dy * dy));
    for (int g = 0; g < kGaussPoints; ++g) {
        const ModelPoint& k = kCatmullRomPoints[g];
        const double c = k.c, a = du * k.a, b = du * k.b;
        const double vx = c * dx + a * fx_[i] + b * fx_[j], vy = c * dy + a * fy_[i] + b * fy_[j];
        len += kGaussW[g] * std::sqrt(vx * vx + vy * vy);
    }
    return len;
}

// Surrogate (spec §3.5 decision): D̃ of a segment is the weighted sum over joints of its
// length in a model of the curve, normalized per joint by that model's total over a
// calibrating placement. The chord (Catmull-Rom and linear: a centripetal Catmull-Rom
// segment is close to its chord; measured on the shared clips, within 5e-4 of the exact D
// at the solution in the median, 4.5e-3 at most) is the cheap model of a first pass; a
// recalibration models the curve itself: the cubic through the segment's two frames with the
// calibrating curve's field there, interpolated linearly between its knots (natural cubic:
// the second derivatives, which a natural spline interpolates linearly; Catmull-Rom: the
// tangents). At the calibrating placement that is the curve's own segment, so the surrogate
// is exact there and accurate near it: the natural spline, whose segments overshoot where the
// knot spacing changes, and long Catmull-Rom segments (few in-betweens, even spacing) need it.
// The tables evaluate either model in single precision (they hold floats, a relative 1e-7
// beside the model's own few 1e-4; the verdict is the exact D's, in double); the totals that
// normalize it are summed in double.
void PlacementSolver::calibrate(const std::vector<int>& frames, bool curve_model) {
    const std::size_t L = static_cast<std::size_t>(lanes_), F = static_cast<std::size_t>(N_) + 1;
    const int m = static_cast<int>(frames.size()) - 1;
    model_ = Model::Chord;
    if (curve_model && m >= 2 && curve_ != CurveType::Linear)
        model_ = curve_ == CurveType::NaturalCubic ? Model::NaturalSpline : Model::CatmullRom;
    if (model_ != Model::Chord) {
        fx_.assign(F * L, 0.0);
        fy_.assign(F * L, 0.0);
        std::vector<double> knots(frames.begin(), frames.end());
        std::vector<Vec2> pts(frames.size()), field;
        std::vector<Cubic<Vec2>> cubics;
        CubicScratch<Vec2> scratch;
        for (std::size_t q = 0; q < L; ++q) {
            for (std::size_t k = 0; k < frames.size(); ++k)
                pts[k] = Vec2(x_[static_cast<std::size_t>(frames[k]) * L + q], y_[static_cast<std::size_t>(frames[k]) * L + q]);
            if (model_ == Model::NaturalSpline) {
                natural_second_derivatives(knots.data(), pts.data(), m, field, scratch.cprime, scratch.rprime);
            } else {
                build_cubics(CurveType::CatmullRom, knots.data(), pts.data(), m + 1, cubics, scratch);
                field = scratch.tangent;  // per grid unit u, as build_cubics leaves them
            }
            for (int seg = 0; seg < m; ++seg)
                for (int f = frames[seg]; f <= frames[seg + 1]; ++f) {
                    const double u = static_cast<double>(f - frames[seg]) / (frames[seg + 1] - frames[seg]);
                    const Vec2 v = (1.0 - u) * field[seg] + u * field[seg + 1];
                    fx_[static_cast<std::size_t>(f) * L + q] = v.x;
                    fy_[static_cast<std::size_t>(f) * L + q] = v.y;
                }
        }
        fxf_.assign(fx_.begin(), fx_.end());
        fyf_.assign(fy_.begin(), fy_.end());
    }
    // The model's total per lane over the placement.
    norm_.assign(L, 0.0);
    normf_.assign(L, 0.0f);
    std::vector<double> total(L, 0.0);
    for (std::size_t q = 0; q < L; ++q)
        for (int seg = 0; seg < m; ++seg) total[q] += lane_length(frames[seg], frames[seg + 1], q);
    double weight_sum = 0.0;
    for (std::size_t q = 0; q < L; ++q)
        if (weight_[q] > 0.0 && total[q] > 1e-12) weight_sum += weight_[q];
    for (std::size_t q = 0; q < L; ++q)
        if (weight_[q] > 0.0 && total[q] > 1e-12 && weight_sum > 0.0) {
            norm_[q] = weight_[q] / (total[q] * weight_sum);
            normf_[q] = static_cast<float>(norm_[q]);
        }
    ++calibration_;
}

std::vector<double> PlacementSolver::lane_paths() const {
    const std::size_t L = static_cast<std::size_t>(lanes_);
    std::vector<double> path((static_cast<std::size_t>(N_) + 1) * L, 0.0);
    for (int f = 1; f <= N_; ++f)
        for (std::size_t q = 0; q < L; ++q) {
            const std::size_t i = static_cast<std::size_t>(f) * L + q, h = i - L;
            const double dx = x_[i] - x_[h], dy = y_[i] - y_[h];
            path[i] = path[h] + std::sqrt(dx * dx + dy * dy);
        }
    return path;
}

std::vector<int> PlacementSolver::path_quantiles(int n) const {
    const std::size_t L = static_cast<std::size_t>(lanes_);
    const std::vector<double> path = lane_paths();
    const double* total = &path[static_cast<std::size_t>(N_) * L];
    std::vector<double> Q(static_cast<std::size_t>(N_) + 1, 0.0);
    double wsum = 0.0;
    for (std::size_t q = 0; q < L; ++q)
        if (weight_[q] > 0.0 && total[q] > 1e-12) wsum += weight_[q];
    for (int f = 1; f <= N_; ++f) {
        double v = 0.0;
        for (std::size_t q = 0; q < L; ++q) {
            const double at = path[static_cast<std::size_t>(f) * L + q];
            if (weight_[q] > 0.0 && total[q] > 1e-12) v += weight_[q] * at / total[q];
        }
        Q[static_cast<std::size_t>(f)] = wsum > 0.0 ? v / wsum : static_cast<double>(f) / N_;
    }
    std::vector<int> frames{0};
    for (int s = 1; s <= n; ++s) {
        const double target = static_cast<double>(s) / (n + 1);
        int f = static_cast<int>(std::lower_bound(Q.begin(), Q.end(), target) - Q.begin());
        f = std::clamp(f, frames.back() + 1, N_ - (n - s) - 1);
        frames.push_back(f);
    }
    frames.push_back(N_);
    return frames;
}

// The chord model's calibration is its total per lane (calibrate), so a start is as good as
// its totals (fast_motion.hpp says why even frames are not). Spans are scanned on a grid of
// at most 65 frames each side of k_h: O(N·L + 65²·L).
std::vector<int> PlacementSolver::fast_start(const SpacingRule& rule, int n, double margin) const {
    const std::size_t L = static_cast<std::size_t>(lanes_);
    const int kh = std::clamp(rule.fastest, 1, N_);
    const std::vector<double> path = lane_paths();
    const double* total = &path[static_cast<std::size_t>(N_) * L];
    double weight_sum = 0.0;
    for (std::size_t q = 0; q < L; ++q)
        if (weight_[q] > 0.0 && total[q] > 1e-12) weight_sum += weight_[q];
    if (!(weight_sum > 0.0)) return {};
    const int stride = std::max(1, N_ / 64);
    std::vector<int> starts, ends;
    for (int a = kh - 1; a >= 0; a -= stride) starts.push_back(a);
    if (starts.back() != 0) starts.push_back(0);
    for (int b = kh; b <= N_; b += stride) ends.push_back(b);
    if (ends.back() != N_) ends.push_back(N_);
    const double share = rule.omission * (1.0 + margin);
    int best_a = -1, best_b = -1;
    double best = std::numeric_limits<double>::infinity();
    for (int a : starts)
        for (int b : ends) {
            const std::size_t ia = static_cast<std::size_t>(a) * L, ib = static_cast<std::size_t>(b) * L;
            double d = 0.0;
            for (std::size_t q = 0; q < L; ++q) {
                if (!(weight_[q] > 0.0 && total[q] > 1e-12)) continue;
                const double dx = x_[ib + q] - x_[ia + q], dy = y_[ib + q] - y_[ia + q];
                const double chord = std::sqrt(dx * dx + dy * dy);
                const double rest = path[ia + q] + (total[q] - path[ib + q]);
                if (chord + rest > 0.0) d += weight_[q] * chord / (chord + rest);
            }
            if (!(d > share * weight_sum)) continue;
            const double cost = objective(a, b);
            if (cost < best) {
                best = cost;
                best_a = a;
                best_b = b;
            }
        }
    if (best_a < 0) return {};
    // The allocation (allocation_ok): the in-betweens not bounding the span, split by duration.
    const int inner = n - (best_a > 0 ? 1 : 0) - (best_b < N_ ? 1 : 0);
    const int outside = best_a + (N_ - best_b);
    if (inner < 0 || outside <= 0) return {};
    const int before = static_cast<int>(std::lround(static_cast<double>(inner) * best_a / outside));
    const int after = inner - before;
    if (before > std::max(0, best_a - 1) || after > std::max(0, N_ - best_b - 1)) return {};
    std::vector<int> frames{0};
    if (best_a > 0) {
        for (int f : downsample_frames(0, best_a, before)) frames.push_back(f);
        frames.push_back(best_a);
    }
    if (best_b < N_) {
        frames.push_back(best_b);
        for (int f : downsample_frames(best_b, N_, after)) frames.push_back(f);
    }
    frames.push_back(N_);
    return frames;
}

bool PlacementSolver::resolution(int max_layers, int phases, int& g, int& B) const {
    return resolution(state_budget_, max_layers, phases, g, B);
}

bool PlacementSolver::resolution(double state_budget, int max_layers, int phases, int& g, int& B) const {
    const double per_layer = state_budget / (static_cast<double>(max_layers) * phases);
    for (int pass = 0; pass < 2; ++pass)
        for (g = 1;; ++g) {
            const int M = (N_ + g - 1) / g + 1;
            if (M - 1 < max_layers) break;  // fewer grid steps than segments
            const double Bmax = std::min({per_layer / M, kTableBudget / M, static_cast<double>(kMaxBand)});
            if (pass == 0 && M - 1 <= Bmax) {  // every segment of the grid
                B = M - 1;
                return true;
            }
            if (pass == 1 && Bmax >= 1.0 && Bmax >= std::ceil(kBandFactor * (M - 1) / max_layers)) {
                B = static_cast<int>(Bmax);
                return true;
            }
        }
    return false;
}

bool PlacementSolver::fits(int max_layers, int phases) const {
    int g = 1, B = 1;
    return max_layers >= 1 && resolution(max_layers, phases, g, B);
}

bool PlacementSolver::coarser(double state_budget, int max_layers, int phases) const {
    int g = 1, B = 1, g_full = 1, B_full = 1;
    return resolution(state_budget, max_layers, phases, g, B) &&
           resolution(state_budget_, max_layers, phases, g_full, B_full) && (g != g_full || B != B_full);
}

bool PlacementSolver::exact_at(int max_layers, int phases) const {
    int g = 1, B = 1;
    return resolution(max_layers, phases, g, B) && g == 1 && B >= N_;
}

bool PlacementSolver::same_resolution(int max_layers) const {
    int g = 1, B = 1;
    return !refined_ && max_layers <= max_layers_ && resolution(max_layers, phases_, g, B) && g == g_ && B == B_;
}

void PlacementSolver::build_tables() {
    const bool even = rule_.kind == SpacingRule::Kind::Even;
    // The even objective depends on its target share (one table per count asked).
    const int kind = even ? 1 + rule_.count : 0;
    const double target = even && rule_.count >= 0 ? 1.0 / (rule_.count + 1) : 0.0;
    const auto even_cost = [target](double d) {
        if (!(target > 0.0)) return d * d;  // Σ D², least when equal for any count (Σ D ≈ 1)
        const double x = d / target - 1.0, x2 = x * x;
        return x2 * x2 * x2 * x2;  // (D/target − 1)^8: the largest deviation dominates
    };
    // A pass of one or two segments reads only the segments from frame 0 and those into N
    // (its last layer is terminal-only, extend()): O(M) of the table, not O(M·B). Such
    // tables serve no longer pass.
    const bool ends_only = max_layers_ <= 2;
    const bool same_grid = t_.built_grid == t_.grid_id && t_.built_B == B_ && (ends_only || !t_.built_ends_only);
    const bool d_valid = same_grid && t_.built_calibration == calibration_;
    const bool obj_valid = same_grid && t_.built_kind == kind && (!even || d_valid);
    if (d_valid && obj_valid) return;
    const std::size_t MB = static_cast<std::size_t>(M_) * B_;
    if (!same_grid) {
        t_.d.assign(MB, 0.0f);
        t_.ds.assign(MB, 0.0f);
        t_.obj.assign(MB, 0.0f);
        t_.in.assign(MB, 0);
        t_.out.assign(MB, 0);
    }
    // Segments by their start i (t_.ds, t_.obj: what a transition from i reads, in one row) and
    // by their end j (t_.d: what the candidates of j are sorted by). The objective's cross
    // terms at a segment's middle: in a row the middle rises with the end, so (fi, middle)
    // repeats from one end to the next; (fj, middle) repeats from one row to the next, kept
    // per end.
    std::vector<int> end_mid;
    std::vector<double> end_cross;
    if (!obj_valid && !even) {
        end_mid.assign(static_cast<std::size_t>(M_), -1);
        end_cross.resize(static_cast<std::size_t>(M_));
    }
    for (int i = 0; i + 1 < M_; ++i) {
        const int fi = t_.frame[static_cast<std::size_t>(i)];
        const int count = std::min(B_, M_ - 1 - i);
        int start_mid = -1;
        double start_cross = 0.0;
        for (int t = ends_only && i > 0 ? M_ - 2 - i : 0; t < count; ++t) {
            const int j = i + t + 1, fj = t_.frame[static_cast<std::size_t>(j)];
            const std::size_t at = static_cast<std::size_t>(i) * B_ + t;
            if (!d_valid) {
                t_.ds[at] = static_cast<float>(surrogate(fi, fj));
                t_.d[static_cast<std::size_t>(j) * B_ + t] = t_.ds[at];
            }
            if (obj_valid) continue;
            if (even) {
                t_.obj[at] = static_cast<float>(even_cost(t_.ds[at]));
                continue;
            }
            const int mid = (fi + fj) / 2;
            if (mid != start_mid) {
                start_mid = mid;
                start_cross = cross_at(fi, mid);
            }
            const std::size_t e = static_cast<std::size_t>(j);
            if (mid != end_mid[e]) {
                end_mid[e] = mid;
                end_cross[e] = cross_at(fj, mid);
            }
            t_.obj[at] = static_cast<float>(objective(fi, fj, start_cross, end_cross[e]));
        }
    }
    std::vector<std::uint64_t> keys;
    // Per end j the segments into it (seeded by j − 1's), per start j those from it (seeded by
    // j + 1's); a pass of one or two segments reads one state per end and one successor per
    // start, unsorted.
    if (!d_valid)
        for (int j = 0; j < M_; ++j) {
            std::uint16_t* in = &t_.in[static_cast<std::size_t>(j) * B_];
            const int n_in = std::min(B_, j);
            const int e = M_ - 1 - j;
            std::uint16_t* out = &t_.out[static_cast<std::size_t>(e) * B_];
            const int n_out = std::min(B_, M_ - 1 - e);
            if (ends_only) {
                std::iota(in, in + n_in, std::uint16_t{0});
                std::iota(out, out + n_out, std::uint16_t{0});
                continue;
            }
            sort_offsets(&t_.d[static_cast<std::size_t>(j) * B_], in, n_in, j > 0 ? in - B_ : nullptr,
                         std::min(B_, j - 1), keys);
            sort_offsets(&t_.ds[static_cast<std::size_t>(e) * B_], out, n_out, e + 1 < M_ ? out + B_ : nullptr,
                         std::min(B_, M_ - 2 - e), keys);
        }
    t_.built_grid = t_.grid_id;
    t_.built_B = B_;
    t_.built_calibration = calibration_;
    t_.built_kind = kind;
    t_.built_ends_only = ends_only;
}

bool PlacementSolver::begin(const SpacingRule& rule, int max_layers, double margin) {
    const int phases = rule.kind == SpacingRule::Kind::Fast ? 3 : 1;
    int g = 1, B = 1;
    if (max_layers < 1 || !resolution(max_layers, phases, g, B)) return false;
    const int M = (N_ + g - 1) / g + 1;
    if (banded_) B = std::min(B, static_cast<int>(std::ceil(kBandFactor * (M - 1) / max_layers)));
    std::vector<int> frames(static_cast<std::size_t>(M));
    for (int u = 0; u < M; ++u) frames[static_cast<std::size_t>(u)] = std::min(u * g, N_);
    frames.back() = N_;
    start(rule, max_layers, margin, std::move(frames), B, g, false);
    return true;
}

bool PlacementSolver::refine(const SpacingRule& rule, const Placement& coarse, double margin, int window) {
    const int layers = static_cast<int>(coarse.frames.size()) - 1;
    const int phases = rule.kind == SpacingRule::Kind::Fast ? 3 : 1;
    // Every frame within ±w of an inner knot of the grid's solution, w < g; the widest window
    // that fits the budgets. A segment joins the windows of two neighbouring knots.
    for (int w = window; w >= 1; --w) {
        std::vector<int> frames{0, N_};
        for (int s = 1; s < layers; ++s)
            for (int f = coarse.frames[static_cast<std::size_t>(s)] - w; f <= coarse.frames[static_cast<std::size_t>(s)] + w; ++f)
                if (f > 0 && f < N_) frames.push_back(f);
        std::sort(frames.begin(), frames.end());
        frames.erase(std::unique(frames.begin(), frames.end()), frames.end());
        const int M = static_cast<int>(frames.size());
        const int B = std::min(M - 1, 2 * (2 * w + 1));
        if (static_cast<double>(layers) * phases * M * B > state_budget_ || static_cast<double>(M) * B > kTableBudget)
            continue;
        start(rule, layers, margin, std::move(frames), B, 1, true);
        extend(layers);
        refined_ = true;
        return true;
    }
    return false;
}

void PlacementSolver::start(const SpacingRule& rule, int max_layers, double margin, std::vector<int> frames, int B,
                            int g, bool refining) {
    rule_ = rule;
    margin_ = margin;
    phases_ = rule.kind == SpacingRule::Kind::Fast ? 3 : 1;
    // Grid passes and window passes keep tables of their own, so that the grid's objective,
    // which no calibration changes, survives the window passes between two attempts.
    const bool window = refining;
    if (window != window_tables_) {
        std::swap(t_, other_);
        window_tables_ = window;
    }
    if (frames != t_.frame) {
        t_.frame = std::move(frames);
        t_.grid_id = ++grid_ids_;
    }
    g_ = g;
    B_ = B;
    M_ = static_cast<int>(t_.frame.size());
    refined_ = false;
    max_layers_ = max_layers;
    build_tables();
    const std::size_t MB = static_cast<std::size_t>(M_) * B_;
    cur_.assign(static_cast<std::size_t>(phases_) * MB, kInf);
    // The backpointer layers of earlier passes are kept for their storage (a long interval's
    // attempts and window passes: one allocation, and its page faults, per layer, not per pass).
    if (back_.size() < static_cast<std::size_t>(max_layers) + 1) {
        back_.resize(static_cast<std::size_t>(max_layers) + 1);
        back_size_.resize(back_.size(), 0);
    }
    terminal_.assign(static_cast<std::size_t>(max_layers) + 1, Terminal{kInf, -1, -1});
    // Layer 1: the first segment (0, k).
    const bool fast = rule_.kind == SpacingRule::Kind::Fast;
    const double share = rule_.omission * (1.0 + margin_);
    for (int k = 1; k <= std::min(B_, M_ - 1); ++k) {
        const std::size_t at = static_cast<std::size_t>(k) - 1;  // the segment (0, k)
        if (!fast) {
            cur_[at] = t_.obj[at];
        } else if (t_.frame[static_cast<std::size_t>(k)] < rule_.fastest) {
            cur_[kBefore * MB + at] = t_.obj[at];
        } else if (t_.ds[at] > share && (rule_.allocation < 0 || rule_.allocation >= (k < M_ - 1 ? 1 : 0))) {
            cur_[kSpan * MB + at] = t_.obj[at];
        }
    }
    layers_ = 1;
    record_terminal();
}

void PlacementSolver::record_terminal() {
    const std::size_t MB = static_cast<std::size_t>(M_) * B_;
    const bool fast = rule_.kind == SpacingRule::Kind::Fast;
    Terminal best{kInf, -1, -1};
    const int j = M_ - 1;
    for (int p = 0; p < phases_; ++p) {
        if (fast && p == kBefore) continue;  // the span must come
        for (int o = 0; o < std::min(B_, j); ++o) {
            const float v = cur_[p * MB + static_cast<std::size_t>(j - o - 1) * B_ + o];
            if (v < best.value) best = {v, p, o};
        }
    }
    terminal_[static_cast<std::size_t>(layers_)] = best;
}

// by_end_[p][j·B + o] = cur_[p][(j − o − 1)·B + o]: the layer's states grouped by the frame
// they end at, which is how the next layer reads them, for a layer larger than the caches
// (extend). Copied in tiles, so that both sides stay in the cache (read one state at a time
// from such a cur_, the candidates of one j lie a row apart each: a cache line and a page per
// state).
void PlacementSolver::index_by_end() {
    const std::size_t MB = static_cast<std::size_t>(M_) * B_;
    by_end_.resize(cur_.size());
    constexpr int kTile = 32;
    for (int p = 0; p < phases_; ++p) {
        const float* from = &cur_[static_cast<std::size_t>(p) * MB];
        float* to = &by_end_[static_cast<std::size_t>(p) * MB];
        for (int i0 = 0; i0 < M_; i0 += kTile)
            for (int t0 = 0; t0 < B_; t0 += kTile)
                for (int i = i0; i < std::min(i0 + kTile, M_); ++i) {
                    const int t1 = std::min({t0 + kTile, B_, M_ - 1 - i});
                    const float* row = from + static_cast<std::size_t>(i) * B_;
                    for (int t = t0; t < t1; ++t) to[static_cast<std::size_t>(i + t + 1) * B_ + t] = row[t];
                }
    }
}

void PlacementSolver::extend(int layers) {
    layers = std::min(layers, max_layers_);
    const std::size_t MB = static_cast<std::size_t>(M_) * B_;
    const bool fast = rule_.kind == SpacingRule::Kind::Fast;
    const double mu = 1.0 + margin_;
    const double ratio = rule_.max_ratio / mu;
    const double share = rule_.omission * mu;
    const double inf = std::numeric_limits<double>::infinity();
    // The candidates of one (phase, end): at most B.
    for (auto* buffer : {&cand_d_, &cand_f_, &suffix_f_}) buffer->resize(static_cast<std::size_t>(B_));
    cand_o_.resize(static_cast<std::size_t>(B_));
    suffix_at_.resize(static_cast<std::size_t>(B_));
    std::size_t candidates = 0;
    for (int m = layers_; m < layers; ++m) {
        next_.assign(static_cast<std::size_t>(phases_) * MB, kInf);
        const bool last = m + 1 == max_layers_;
        // Left uninitialized: a backpointer is read only where its state was reached.
        std::unique_ptr<std::uint16_t[]>& back_layer = back_[static_cast<std::size_t>(m) + 1];
        std::size_t& back_size = back_size_[static_cast<std::size_t>(m) + 1];
        if (back_size < static_cast<std::size_t>(phases_) * MB) {
            back_size = static_cast<std::size_t>(phases_) * MB;
            back_layer.reset(new std::uint16_t[back_size]);
        }
        std::uint16_t* back = back_layer.get();
        // One transition from the reachable candidates of (phase `from`, end j), in increasing
        // D̃: window [x·lo, x·hi] on D̃(i, j) for x = D̃(j, k); `allowed(k, x)` filters the
        // successors. Both ends of the window only move forward, so its minimum is a sliding-
        // window minimum, kept without a deque's unpredictable pops: the window is split at a
        // pivot into the part before it, whose suffix minima are computed when the window's
        // start passes the previous pivot (each candidate is in one such part), and the part
        // from the pivot on, a running minimum. Ties go to the later candidate (larger D̃).
        auto transition = [&](int j, int from, int to, double lo_mul, double hi_mul, auto allowed) {
            const std::size_t n = candidates;
            const float* cand_d = cand_d_.data();
            const float* cand_f = cand_f_.data();
            std::size_t lo_at = 0, hi_at = 0, pivot = 0, run_at = 0;
            float run = kInf;
            // The pass's last layer is read only by its terminal: the one successor (j, N).
            const std::uint16_t into_end = static_cast<std::uint16_t>(M_ - 2 - j);
            const std::uint16_t* out = last ? &into_end : &t_.out[static_cast<std::size_t>(j) * B_];
            const int n_out = last ? (M_ - 2 - j < B_ ? 1 : 0) : std::min(B_, M_ - 1 - j);
            const float* ds = &t_.ds[static_cast<std::size_t>(j) * B_];
            // The successors whose window reaches the first candidate, found by bisection (x
            // rises with r); the loop ends where the window starts past the last candidate.
            int r = 0;
            if (hi_mul != inf) {
                int above = n_out;
                while (r < above) {
                    const int mid = (r + above) / 2;
                    if (ds[out[mid]] * hi_mul + kSlack < cand_d[0]) r = mid + 1;
                    else above = mid;
                }
            }
            const float last_d = cand_d[n - 1];
            for (; r < n_out; ++r) {
                const int t = out[r], k = j + t + 1;
                const std::size_t at = static_cast<std::size_t>(j) * B_ + t;
                const double x = ds[t];
                const double lo = x * lo_mul - kSlack, hi = hi_mul == inf ? inf : x * hi_mul + kSlack;
                if (lo > last_d) break;
                if (!allowed(k, x)) continue;
                for (; hi_at < n && cand_d[hi_at] <= hi; ++hi_at) {
                    const bool take = cand_f[hi_at] <= run;
                    run = take ? cand_f[hi_at] : run;
                    run_at = take ? hi_at : run_at;
                }
                while (lo_at < hi_at && cand_d[lo_at] < lo) ++lo_at;
                if (lo_at == hi_at) continue;
                if (lo_at >= pivot) {
                    // The part before the pivot is empty: the whole window becomes that part.
                    pivot = hi_at;
                    float best = kInf;
                    std::size_t best_at = pivot;
                    for (std::size_t c = pivot; c-- > lo_at;) {
                        const bool take = cand_f[c] < best;
                        best = take ? cand_f[c] : best;
                        best_at = take ? c : best_at;
                        suffix_f_[c] = best;
                        suffix_at_[c] = static_cast<std::uint32_t>(best_at);
                    }
                    run = kInf;
                }
                const bool later = run <= suffix_f_[lo_at];
                const std::size_t c = later ? run_at : suffix_at_[lo_at];
                const float v = t_.obj[at] + (later ? run : suffix_f_[lo_at]);
                float& slot = next_[static_cast<std::size_t>(to) * MB + at];
                if (v < slot) {
                    slot = v;
                    back[static_cast<std::size_t>(to) * MB + at] = static_cast<std::uint16_t>(cand_o_[c] | (from << 14));
                }
            }
        };
        // The next layer reads the states ending at each j. A layer of at most kInPlaceBytes is
        // read where it is: sweeping j, each row's state moves one column, so the rows read stay
        // in the L1 cache and their pages in the TLB. A larger one is first copied by end.
        const bool in_place = static_cast<double>(cur_.size()) * sizeof(float) <= kInPlaceBytes;
        if (!in_place) index_by_end();
        // The layer's states end at most m·B candidates in (every segment spans at most B);
        // those ending more than (max_layers − m)·B before the last candidate reach it in no
        // pass's layer, nor in any terminal of fewer layers.
        const long long reach_back = static_cast<long long>(max_layers_ - m) * B_;
        const int j_first = static_cast<int>(std::max<long long>(m, M_ - 1 - reach_back));
        const int j_last = static_cast<int>(std::min<long long>(M_ - 2, static_cast<long long>(m) * B_));
        for (int j = j_first; j <= j_last; ++j) {
            const int fj = t_.frame[static_cast<std::size_t>(j)];
            for (int from = 0; from < phases_; ++from) {
                // The fast rule's segments before the span end before k_h; the span and those
                // after it end at k_h or later.
                if (fast && (from == kBefore) != (fj < rule_.fastest)) continue;
                // The reachable segments ending at j, in increasing D̃.
                // Branch-free: whether a state is reachable is unpredictable.
                const int n_in = std::min(B_, j);
                const std::uint16_t* in = &t_.in[static_cast<std::size_t>(j) * B_];
                const float* d = &t_.d[static_cast<std::size_t>(j) * B_];
                std::size_t count = 0;
                const auto gather = [&](auto state) {
                    for (int r = 0; r < n_in; ++r) {
                        const int o = in[r];
                        const float v = state(o);  // the state (j − o − 1, j)
                        cand_d_[count] = d[o];
                        cand_f_[count] = v;
                        cand_o_[count] = o;
                        count += v < kInf;
                    }
                };
                if (m == 1) {
                    // The first layer holds only the segments (0, j).
                    const int o = j - 1;
                    if (o < n_in) {
                        const float v = cur_[static_cast<std::size_t>(from) * MB + static_cast<std::size_t>(o)];
                        cand_d_[0] = d[o];
                        cand_f_[0] = v;
                        cand_o_[0] = o;
                        count = v < kInf ? 1 : 0;
                    }
                } else if (in_place) {
                    const float* layer = &cur_[static_cast<std::size_t>(from) * MB];
                    gather([&](int o) { return layer[static_cast<std::size_t>(j - o - 1) * B_ + static_cast<std::size_t>(o)]; });
                } else {
                    const float* f = &by_end_[static_cast<std::size_t>(from) * MB + static_cast<std::size_t>(j) * B_];
                    gather([&](int o) { return f[o]; });
                }
                if (count == 0) continue;
                candidates = count;
                const auto any = [](int, double) { return true; };
                switch (rule_.kind) {
                    case SpacingRule::Kind::Tsume:
                        // Rising into the segment containing k_h (C1, C2 with L_s < k_h ≤ L_{s+1}:
                        // a segment ending before k_h precedes it), falling after it; adjacent
                        // D̃ within the ratio bound.
                        if (fj < rule_.fastest) transition(j, 0, 0, 1.0 / ratio, 1.0 / mu, any);
                        else transition(j, 0, 0, mu, ratio, any);
                        break;
                    case SpacingRule::Kind::Even: transition(j, 0, 0, 0.0, inf, any); break;
                    case SpacingRule::Kind::Fast:
                        if (from == kBefore) {
                            // Tame: D̃ shrinks toward the span; the span contains k_h, exceeds the
                            // Eq. (3) share, is at least its neighbour, and splits the other
                            // in-betweens by duration (when asked).
                            transition(j, kBefore, kBefore, mu, ratio,
                                       [&](int k, double) { return t_.frame[static_cast<std::size_t>(k)] < rule_.fastest; });
                            transition(j, kBefore, kSpan, 0.0, 1.0 / mu, [&](int k, double x) {
                                const int fk = t_.frame[static_cast<std::size_t>(k)];
                                return fk >= rule_.fastest && x > share && allocation_ok(m, fj, fk);
                            });
                        } else if (from == kSpan) {
                            transition(j, kSpan, kAfter, mu, inf, any);
                        } else {
                            transition(j, kAfter, kAfter, mu, ratio, any);  // tsume into the end key
                        }
                        break;
                }
            }
        }
        std::swap(cur_, next_);
        layers_ = m + 1;
        record_terminal();
    }
}

// The fast rule's split of the in-betweens that do not bound the span (paper §5.3 (c):
// "前後のポーズ数は、対応するフレーム長がなるべく均等に分割されるように"): the part before the
// span gets its duration's share of them, within one. `m` segments precede the span
// [fj, fk], so m − 1 in-betweens lie strictly before it.
bool PlacementSolver::allocation_ok(int m, int fj, int fk) const {
    if (rule_.allocation < 0) return true;
    const int bounding = (fj > 0 ? 1 : 0) + (fk < N_ ? 1 : 0);
    const int inner = rule_.allocation - bounding, before = m - 1;
    if (inner < 0 || before > inner) return false;
    const int outside = fj + (N_ - fk);
    const double target = outside > 0 ? static_cast<double>(inner) * fj / outside : 0.0;
    return std::abs(before - target) <= 1.0 + 1e-9;
}

bool PlacementSolver::placement(int n, Placement& out) const {
    const int layer = n + 1;
    if (layer < 1 || layer > layers_) return false;
    const Terminal& t = terminal_[static_cast<std::size_t>(layer)];
    if (!(t.value < kInf)) return false;
    const std::size_t MB = static_cast<std::size_t>(M_) * B_;
    out.frames.assign(static_cast<std::size_t>(layer) + 1, 0);
    out.span = -1;
    int k = M_ - 1, o = t.offset, phase = t.phase;
    for (int m = layer; m >= 1; --m) {
        out.frames[static_cast<std::size_t>(m)] = t_.frame[static_cast<std::size_t>(k)];
        if (rule_.kind == SpacingRule::Kind::Fast && phase == kSpan) out.span = m - 1;
        const int j = k - o - 1;
        if (m > 1) {
            const std::uint16_t b = back_[static_cast<std::size_t>(m)][static_cast<std::size_t>(phase) * MB +
                                                                      static_cast<std::size_t>(j) * B_ + o];
            phase = b >> 14;
            o = b & kMaxBand;
        }
        k = j;
    }
    out.frames[0] = 0;
    return true;
}

}  // namespace detail
}  // namespace monaca
