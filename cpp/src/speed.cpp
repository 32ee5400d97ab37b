// Speed distribution, Gaussian low-pass and T-pose guard (spec §3.1, paper §4.1).
#include "monaca/speed.hpp"

#include "monaca/error.hpp"

#include <algorithm>
#include <cmath>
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

// S(k) of one frame from its displacements d_j(k) (spec §3.1): the sigmoid of the
// standardized d_j within the frame weights the mean. One function for both paths below,
// so that they agree to the bit.
double frame_speed(const double* row, int J, double fps) {
    double mean = 0.0;
    for (int j = 0; j < J; ++j) mean += row[j];
    mean /= J;
    double var = 0.0;
    for (int j = 0; j < J; ++j) var += (row[j] - mean) * (row[j] - mean);
    const double sd = std::sqrt(var / J);
    const double eps = 1e-12 * mean;  // relative, so the weighting is unit-free
    double num = 0.0, den = 0.0;
    for (int j = 0; j < J; ++j) {
        // sd + eps == 0 only when every d_j is 0; then the frame's speed is 0 anyway.
        const double z = (sd + eps > 0.0) ? (row[j] - mean) / (sd + eps) : 0.0;
        const double w = 1.0 / (1.0 + std::exp(-z));
        num += w * row[j];
        den += w;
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

void TposeGuardSettings::validate() const {
    require_range("keyposes.tpose_ratio", ratio, 2.0, 1e6);
}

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
    c.ratio = c.reference > 0.0 ? c.spike / c.reference
                                : (c.spike > 0.0 ? std::numeric_limits<double>::infinity() : 0.0);
    if (settings.enabled && c.spike > 0.0 && c.spike > settings.ratio * c.reference &&
        c.spike > 2.0 * c.rest_max)
        c.first_usable_frame = 1;
    return c;
}

}  // namespace monaca
