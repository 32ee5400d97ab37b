// Speed distribution, Gaussian low-pass and T-pose guard (spec §3.1, paper §4.1).
#include "monaca/speed.hpp"

#include "monaca/error.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
#include <emmintrin.h>
#endif
#include <limits>
#include <sstream>
#include <string>

namespace monaca {

namespace {

void require_fps(double fps) {
    if (!(std::isfinite(fps) && fps > 0.0)) {
        std::ostringstream os;
        os << "fps: value " << fps << " must be positive and finite";
        throw InputError(os.str());
    }
}

template <class V>
bool finite_vec(const V& v) {
    for (int i = 0; i < V::length(); ++i)
        if (!std::isfinite(v[i])) return false;
    return true;
}

template <class V>
JointScalars displacements_impl(const FrameJointArray<V>& positions) {
    const int F = positions.num_frames, J = positions.num_joints;
    if (F < 0 || J < 0 ||
        positions.data.size() != static_cast<std::size_t>(F) * static_cast<std::size_t>(J))
        throw InputError("positions: storage does not hold frames × joints entries");
    JointScalars d(F, J, 0.0);
    for (int f = 0; f < F; ++f)
        for (int j = 0; j < J; ++j)
            if (!finite_vec(positions.at(f, j))) {
                std::ostringstream os;
                os << "positions: non-finite value at frame " << f << ", joint " << j;
                throw InputError(os.str());
            }
    for (int f = 1; f < F; ++f)
        for (int j = 0; j < J; ++j)
            d.at(f, j) = glm::length(positions.at(f, j) - positions.at(f - 1, j));
    if (F >= 2)
        for (int j = 0; j < J; ++j) d.at(0, j) = d.at(1, j);  // d_j(0) := d_j(1), spec §3.1
    return d;
}

}  // namespace

JointScalars joint_displacements(const Positions& positions) {
    return displacements_impl(positions);
}

JointScalars joint_displacements(const Positions2D& positions) {
    return displacements_impl(positions);
}

namespace {

// e^x within 2 ulp (measured against long double: at most 4.0e-16 relative on [−708, 708]),
// branch-free, and lane by lane in sigmoid2 below (two joints per SSE2 operation): the
// sigmoids were most of the speed's cost (a std::exp per joint and frame; 13 million of them
// at the hour-long capture of issue 7, and one per joint and frame of every key interval in
// the in-between search). Cody–Waite reduction x = n·ln 2 + r, |r| ≤ ln 2 / 2, with fdlibm's
// split of ln 2 (n·ln2_hi is exact), e^r by its Taylor series to r¹² (the next term is below
// 2e-16 relative), and 2^n from the exponent bits. x is clamped to ±708 (the range of 2^n
// here; a z-score among J joints is at most √(J − 1) anyway).
// 1/12!, 1/11!, …, 1/1!, 1/0!: e^r's Taylor coefficients, highest first (Horner).
constexpr double kExpTaylor[13] = {1.0 / 479001600.0, 1.0 / 39916800.0, 1.0 / 3628800.0, 1.0 / 362880.0,
                                   1.0 / 40320.0,     1.0 / 5040.0,      1.0 / 720.0,     1.0 / 120.0,
                                   1.0 / 24.0,        1.0 / 6.0,         0.5,             1.0,
                                   1.0};
constexpr double kExpShift = 6755399441055744.0;  // 1.5·2^52: adding it rounds to an integer
constexpr std::uint64_t kExpShiftBits = 0x4338000000000000ULL;
constexpr double kLog2e = 1.4426950408889634, kLn2Hi = 6.93147180369123816490e-01,
                 kLn2Lo = 1.90821492927058770002e-10;

inline double exp_bounded(double x) {
    x = std::min(std::max(x, -708.0), 708.0);
    const double t = x * kLog2e + kExpShift;
    const double n = t - kExpShift;
    const double r = (x - n * kLn2Hi) - n * kLn2Lo;
    double p = kExpTaylor[0];
    for (int k = 1; k < 13; ++k) p = p * r + kExpTaylor[k];
    std::uint64_t bits;
    std::memcpy(&bits, &t, sizeof bits);
    // 2^n: n + 1023 is a valid exponent. Unsigned arithmetic, so that a NaN x (whose t holds
    // no integer) computes without undefined behaviour; p is NaN then, and so is the result.
    const std::uint64_t e = (bits - kExpShiftBits + 1023u) << 52;
    double scale;
    std::memcpy(&scale, &e, sizeof scale);
    return p * scale;
}

#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
// 1 / (1 + e^((mean − d)·scale)) for two d at once: exp_bounded's operations lane by lane
// (SSE2 has every one of them), so the values are the scalar loop's (to the bit where the
// compiler does not fuse multiply-adds, as in the default x86-64 build).
inline __m128d sigmoid2(__m128d d, double mean, double scale) {
    __m128d x = _mm_mul_pd(_mm_sub_pd(_mm_set1_pd(mean), d), _mm_set1_pd(scale));
    x = _mm_min_pd(_mm_max_pd(x, _mm_set1_pd(-708.0)), _mm_set1_pd(708.0));
    const __m128d shift = _mm_set1_pd(kExpShift);
    const __m128d t = _mm_add_pd(_mm_mul_pd(x, _mm_set1_pd(kLog2e)), shift);
    const __m128d n = _mm_sub_pd(t, shift);
    const __m128d r = _mm_sub_pd(_mm_sub_pd(x, _mm_mul_pd(n, _mm_set1_pd(kLn2Hi))), _mm_mul_pd(n, _mm_set1_pd(kLn2Lo)));
    __m128d p = _mm_set1_pd(kExpTaylor[0]);
    for (int k = 1; k < 13; ++k) p = _mm_add_pd(_mm_mul_pd(p, r), _mm_set1_pd(kExpTaylor[k]));
    const __m128i e = _mm_slli_epi64(
        _mm_add_epi64(_mm_sub_epi64(_mm_castpd_si128(t), _mm_set1_epi64x(static_cast<long long>(kExpShiftBits))), _mm_set1_epi64x(1023)), 52);
    const __m128d ex = _mm_mul_pd(p, _mm_castsi128_pd(e));
    return _mm_div_pd(_mm_set1_pd(1.0), _mm_add_pd(_mm_set1_pd(1.0), ex));
}
#endif

// S(k) of one frame from its displacements d_j(k) (spec §3.1): the sigmoid of the
// standardized d_j within the frame weights the mean. One function for every path (the 3D
// and 2D speed distributions, weighted_speed, and the in-between search's interval speed),
// so that they agree to the bit.
double frame_speed(const double* row, int J, double fps) {
    double mean = 0.0;
    for (int j = 0; j < J; ++j) mean += row[j];
    mean /= J;
    double var = 0.0;
    for (int j = 0; j < J; ++j) var += (row[j] - mean) * (row[j] - mean);
    const double sd = std::sqrt(var / J);
    const double eps = 1e-12 * mean;  // relative, so the weighting is unit-free
    // sd + eps == 0 only when every d_j is 0; then the frame's speed is 0 anyway.
    const double scale = sd + eps > 0.0 ? 1.0 / (sd + eps) : 0.0;
    // The weights a block at a time (two lanes at once where SSE2 is), then the sums in
    // joint order.
    constexpr int kBlock = 32;
    double w[kBlock];
    double num = 0.0, den = 0.0;
    for (int j0 = 0; j0 < J; j0 += kBlock) {
        const int len = std::min(kBlock, J - j0);
        int i = 0;
#if (defined(__SSE2__) || defined(_M_X64)) && !defined(MONACA_NO_SIMD)
        for (; i + 2 <= len; i += 2) _mm_storeu_pd(w + i, sigmoid2(_mm_loadu_pd(row + j0 + i), mean, scale));
#endif
        for (; i < len; ++i) w[i] = 1.0 / (1.0 + exp_bounded((mean - row[j0 + i]) * scale));
        for (int i = 0; i < len; ++i) {
            num += w[i] * row[j0 + i];
            den += w[i];
        }
    }
    return fps * num / den;  // den ≥ J·sigmoid(−√J) > 0
}

// S without the F × J table of displacements: each frame needs only its own d_j, so one
// row is computed at a time. The table is 17.6 MB at 100,000 frames of 22 joints, written
// once and read once; this reads the positions once and nothing else (issue 3: memory
// traffic, not arithmetic, made the stage grow faster than the clip). The same values as
// weighted_speed(joint_displacements(p)), and the same first non-finite position reported.
template <class V>
std::vector<double> streamed_speed(const FrameJointArray<V>& positions, double fps) {
    require_fps(fps);
    const int F = positions.num_frames, J = positions.num_joints;
    if (F < 0 || J < 0 ||
        positions.data.size() != static_cast<std::size_t>(F) * static_cast<std::size_t>(J))
        throw InputError("positions: storage does not hold frames × joints entries");
    std::vector<double> s(static_cast<std::size_t>(std::max(F, 0)), 0.0);
    if (J <= 0) return s;
    // Frames are checked in order before their first use, so the error names the first
    // non-finite position in (frame, joint) order, as a check of all frames up front would.
    const auto check_frame = [&](int f) {
        for (int j = 0; j < J; ++j)
            if (!finite_vec(positions.at(f, j))) {
                std::ostringstream os;
                os << "positions: non-finite value at frame " << f << ", joint " << j;
                throw InputError(os.str());
            }
    };
    std::vector<double> row(static_cast<std::size_t>(J), 0.0);
    if (F >= 1) check_frame(0);
    if (F == 1) s[0] = frame_speed(row.data(), J, fps);  // no displacement: every d_j is 0
    for (int f = 1; f < F; ++f) {
        check_frame(f);
        for (int j = 0; j < J; ++j)
            row[static_cast<std::size_t>(j)] = glm::length(positions.at(f, j) - positions.at(f - 1, j));
        s[static_cast<std::size_t>(f)] = frame_speed(row.data(), J, fps);
    }
    if (F >= 2) s[0] = s[1];  // d_j(0) := d_j(1), spec §3.1, so S(0) = S(1)
    return s;
}

}  // namespace

std::vector<double> weighted_speed(const JointScalars& d, double fps) {
    require_fps(fps);
    const int F = d.num_frames, J = d.num_joints;
    std::vector<double> s(static_cast<std::size_t>(std::max(F, 0)), 0.0);
    if (J <= 0) return s;
    for (int f = 0; f < F; ++f) s[static_cast<std::size_t>(f)] = frame_speed(d.frame(f), J, fps);
    return s;
}

std::vector<double> speed_distribution(const Positions& positions, double fps) {
    return streamed_speed(positions, fps);
}

std::vector<double> speed_distribution(const Positions2D& positions, double fps) {
    return streamed_speed(positions, fps);
}

const char* to_string(EdgeMode mode) {
    switch (mode) {
        case EdgeMode::Reflect: return "reflect";
        case EdgeMode::Nearest: return "nearest";
    }
    return "?";
}

std::vector<double> gaussian_lowpass(const std::vector<double>& signal, double sigma,
                                     double fps, EdgeMode edge) {
    if (!(std::isfinite(sigma) && sigma >= 0.0))
        throw SettingsError("sigma", "value " + std::to_string(sigma) +
                                         " must be a non-negative number of seconds");
    require_fps(fps);
    const double sf = sigma * fps;  // in frames
    // Radius as scipy.ndimage.gaussian_filter1d(truncate=4.0): int(4σ + 0.5).
    const double rr = std::floor(4.0 * sf + 0.5);
    const long n = static_cast<long>(signal.size());
    if (sigma == 0.0 || rr < 1.0 || n == 0) return signal;
    // The kernel is stored, so its length is bounded: 1e7 frames of radius is a σ of
    // 7 hours at 120 fps, far beyond any setting's range, and 160 MB at most.
    if (rr > 1e7)
        throw SettingsError("sigma", "value " + std::to_string(sigma) + " s at " +
                                         std::to_string(fps) +
                                         " fps needs a kernel radius above 1e7 frames");
    const long r = static_cast<long>(rr);
    std::vector<double> k(static_cast<std::size_t>(2 * r + 1));
    double sum = 0.0;
    for (long i = -r; i <= r; ++i) {
        const double w = std::exp(-0.5 * static_cast<double>(i * i) / (sf * sf));
        k[static_cast<std::size_t>(i + r)] = w;
        sum += w;
    }
    for (double& w : k) w /= sum;
    auto kw = [&](long i) { return k[static_cast<std::size_t>(i + r)]; };
    auto x = [&](long i) { return signal[static_cast<std::size_t>(i)]; };
    const long period = 2 * n;
    auto reflect = [&](long i) -> long {
        // Half-sample symmetric reflection, periodic with 2n (scipy "reflect").
        long m = i % period;
        if (m < 0) m += period;
        return m < n ? m : period - 1 - m;
    };
    std::vector<double> out(signal.size(), 0.0);
    if (edge == EdgeMode::Reflect && 2 * r + 1 > period) {
        // A kernel longer than the reflection period: fold it onto one period first, so
        // the work is O(r + n·2n) instead of O(n·r) and the result is still exact.
        std::vector<double> folded(static_cast<std::size_t>(period), 0.0);
        for (long i = -r; i <= r; ++i) {
            long m = i % period;
            if (m < 0) m += period;
            folded[static_cast<std::size_t>(m)] += kw(i);
        }
        for (long f = 0; f < n; ++f) {
            double acc = 0.0;
            for (long m = 0; m < period; ++m)
                acc += folded[static_cast<std::size_t>(m)] * x(reflect(f + m));
            out[static_cast<std::size_t>(f)] = acc;
        }
        return out;
    }
    if (edge == EdgeMode::Nearest && r >= n) {
        // Every tap beyond an end reads that end: sum those taps with prefix sums of the
        // kernel (O(r + n²), exact).
        std::vector<double> cum(static_cast<std::size_t>(2 * r + 2), 0.0);  // cum[j] = Σ k[<j]
        for (long j = 0; j < 2 * r + 1; ++j)
            cum[static_cast<std::size_t>(j + 1)] = cum[static_cast<std::size_t>(j)] +
                                                   k[static_cast<std::size_t>(j)];
        auto tap_sum = [&](long a, long b) {  // Σ k_i for i in [a, b] ∩ [−r, r]
            a = std::max(a, -r);
            b = std::min(b, r);
            return b < a ? 0.0
                         : cum[static_cast<std::size_t>(b + r + 1)] -
                               cum[static_cast<std::size_t>(a + r)];
        };
        for (long f = 0; f < n; ++f) {
            // Offsets i with f + i <= 0 read x[0], with f + i >= n − 1 read x[n − 1].
            double acc = tap_sum(-r, -f) * x(0);
            if (n > 1) acc += tap_sum(n - 1 - f, r) * x(n - 1);
            for (long m = 1; m < n - 1; ++m) acc += kw(m - f) * x(m);
            out[static_cast<std::size_t>(f)] = n > 1 ? acc : x(0);
        }
        return out;
    }
    for (long f = 0; f < n; ++f) {
        double acc = 0.0;
        if (f - r >= 0 && f + r < n) {
            for (long i = -r; i <= r; ++i) acc += kw(i) * x(f + i);
        } else {
            for (long i = -r; i <= r; ++i) {
                const long j = f + i;
                const long idx = (j >= 0 && j < n) ? j
                                 : edge == EdgeMode::Nearest ? (j < 0 ? 0 : n - 1)
                                                              : reflect(j);
                acc += kw(i) * x(idx);
            }
        }
        out[static_cast<std::size_t>(f)] = acc;
    }
    return out;
}

void TposeGuardSettings::validate() const { detail::check_rows(*this); }

double percentile(std::vector<double> values, double p) {
    require_range("percentile", p, 0.0, 100.0);
    if (values.empty()) return 0.0;
    // numpy "linear": position p/100 · (n − 1) between the sorted values.
    const double pos = p / 100.0 * static_cast<double>(values.size() - 1);
    const std::size_t lo = static_cast<std::size_t>(std::floor(pos));
    const std::size_t hi = std::min(lo + 1, values.size() - 1);
    const double t = pos - static_cast<double>(lo);
    // Only the sorted values at lo and lo + 1 are needed: a selection, O(n), instead of a
    // sort, O(n log n) (issue 3: foot contacts take two percentiles of the whole clip).
    const auto at_lo = values.begin() + static_cast<std::ptrdiff_t>(lo);
    std::nth_element(values.begin(), at_lo, values.end());
    const double v_lo = *at_lo;
    const double v_hi = hi == lo ? v_lo : *std::min_element(at_lo + 1, values.end());
    return v_lo + t * (v_hi - v_lo);
}

TposeCheck detect_tpose_frame(const std::vector<double>& speed,
                              const TposeGuardSettings& settings) {
    settings.validate();
    TposeCheck c;
    if (speed.size() < 4) return c;
    for (double v : speed)
        if (!std::isfinite(v)) throw InputError("speed: non-finite value");
    const std::vector<double> rest(speed.begin() + 2, speed.end());
    c.spike = speed[1];
    c.reference = percentile(rest, 95.0);
    c.rest_max = *std::max_element(rest.begin(), rest.end());
    c.rest_p99 = percentile(rest, 99.0);
    c.ratio = c.reference > 0.0 ? c.spike / c.reference
                                : (c.spike > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
    if (settings.enabled && c.spike > 0.0 && c.spike > settings.ratio * c.reference &&
        c.spike > 2.0 * c.rest_p99)
        c.first_usable_frame = 1;
    return c;
}

}  // namespace monaca
