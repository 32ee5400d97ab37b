// The baselines of spec §4: DS, Morishima et al. 2007 and Roberts et al. 2018. The readings
// of the papers and of Roberts' released code are documented in monaca/baselines.hpp.
#include "monaca/baselines.hpp"

#include "monaca/error.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

namespace monaca {

static_assert(sizeof(Vec3) == 3 * sizeof(double) && sizeof(Vec2) == 2 * sizeof(double),
              "glm vectors must be plain doubles for PoseView (no GLM_FORCE_* alignment)");

PoseView pose_view(const Positions& positions) {
    return {reinterpret_cast<const double*>(positions.data.data()), positions.num_frames,
            positions.num_joints, 3};
}

PoseView pose_view(const Positions2D& positions) {
    return {reinterpret_cast<const double*>(positions.data.data()), positions.num_frames,
            positions.num_joints, 2};
}

namespace {

std::string str(int v) { return std::to_string(v); }

void check_view(const PoseView& p, const char* what) {
    if (p.data == nullptr || p.num_frames < 1 || p.num_joints < 1 || p.dim < 1)
        throw SettingsError(what, "expected a non-empty (frames, joints, dim) array, got (" +
                                      str(p.num_frames) + ", " + str(p.num_joints) + ", " +
                                      str(p.dim) + ")");
}

void check_frame(const PoseView& p, int f, const char* what) {
    if (f < 0 || f >= p.num_frames)
        throw SettingsError(what, "frame " + str(f) + " is outside the array's frames [0, " +
                                      str(p.num_frames - 1) + "]");
}

/// first/last of an interval of `p`, and its length against the method's limit.
void check_interval(const PoseView& p, int first, int last, int max_frames, const char* method) {
    check_frame(p, first, "first");
    check_frame(p, last, "last");
    if (last <= first)
        throw SettingsError("last", "must be greater than first (" + str(first) + "), got " +
                                        str(last));
    const int length = last - first + 1;
    if (length > max_frames)
        throw SettingsError("last", std::string(method) + " takes at most " + str(max_frames) +
                                        " frames per call (its cost grows with the window's "
                                        "length), got [" + str(first) + ", " + str(last) +
                                        "] = " + str(length) + " frames");
}

void check_count(int first, int last, int count) {
    // An interval of N frame steps has N − 1 frames strictly inside.
    require_range("count", count, 0, last - first - 1);
}

/// Every value in frames [first, last] is finite (a NaN would silently win or lose every
/// comparison of the dynamic programmes).
void check_finite(const PoseView& p, int first, int last, const char* what) {
    for (int f = first; f <= last; ++f) {
        const double* x = p.frame(f);
        for (int j = 0; j < p.num_joints; ++j)
            for (int c = 0; c < p.dim; ++c)
                if (!std::isfinite(x[j * p.dim + c]))
                    throw InputError(std::string(what) + ": coordinate " + str(c) + " of joint " +
                                     str(j) + " at frame " + str(f) + " is not finite");
    }
}

// --- Morishima -------------------------------------------------------------------------

template <int D>
double joint_sum_distance_fixed(const double* a, const double* b, int joints) {
    double sum = 0.0;
    for (int j = 0; j < joints; ++j) {
        double q = 0.0;
        for (int c = 0; c < D; ++c) {
            const double d = a[j * D + c] - b[j * D + c];
            q += d * d;
        }
        sum += std::sqrt(q);
    }
    return sum;
}

/// Σ_j |a_j − b_j| over joints of `dim` coordinates (fixed-size loops for 2D and 3D, the
/// cases that matter, so the compiler unrolls them).
double joint_sum_distance(const double* a, const double* b, int joints, int dim) {
    if (dim == 3) return joint_sum_distance_fixed<3>(a, b, joints);
    if (dim == 2) return joint_sum_distance_fixed<2>(a, b, joints);
    double sum = 0.0;
    for (int j = 0; j < joints; ++j) {
        double q = 0.0;
        for (int c = 0; c < dim; ++c) {
            const double d = a[j * dim + c] - b[j * dim + c];
            q += d * d;
        }
        sum += std::sqrt(q);
    }
    return sum;
}

/// Cells of the banded tables of both dynamic programmes. Level m (m segments from the
/// interval's start, m = 1..S) can end at local frame e only if e ≥ m (each segment spans
/// at least one frame) and e ≤ N − (S − m) (room for the remaining segments), so every
/// level has exactly W = N − S + 1 reachable end frames; level m, end e is cell
/// (m − 1)·W + (e − m).
struct Band {
    int N;  // frame steps in the interval
    int S;  // segments = count + 1
    int W;  // reachable end frames per level
    std::size_t cell(int m, int e) const {
        return static_cast<std::size_t>(m - 1) * static_cast<std::size_t>(W) +
               static_cast<std::size_t>(e - m);
    }
    // Levels for which end frame e is reachable.
    int level_lo(int e) const { return std::max(1, e - W + 1); }
    int level_hi(int e) const { return std::min(S, e); }
};

/// Local frames 0..N of the optimum from the back pointers (cell of (S, N) backwards).
std::vector<int> backtrack(const Band& band, const std::vector<int>& back, int first) {
    std::vector<int> frames(static_cast<std::size_t>(band.S) + 1);
    frames[static_cast<std::size_t>(band.S)] = band.N;
    int e = band.N;
    for (int m = band.S; m >= 1; --m) {
        e = back[band.cell(m, e)];
        frames[static_cast<std::size_t>(m - 1)] = e;
    }
    for (int& f : frames) f += first;
    return frames;
}

// --- Roberts ---------------------------------------------------------------------------

/// The O(L³) part of error_table_mixed: err(i, j) into the lower triangle from the Gram
/// products in the upper one (see there). A template on the error kind keeps the inner
/// loop free of the branch.
template <bool SSE>
void fill_line_errors(std::vector<double>& table, const std::vector<double>& diag, int L,
                      int max_span, double t2) {
    const std::size_t Ls = static_cast<std::size_t>(L);
    std::vector<double> column(Ls, 0.0);
    for (int j = 2; j < L; ++j) {
        const int i_lo = std::max(0, j - max_span);
        for (int k = i_lo; k < j; ++k)
            column[static_cast<std::size_t>(k)] =
                table[static_cast<std::size_t>(k) * Ls + static_cast<std::size_t>(j)];
        const double sjj = diag[static_cast<std::size_t>(j)];
        for (int i = i_lo; i + 1 < j; ++i) {
            const double* Si = table.data() + static_cast<std::size_t>(i) * Ls;
            const double sii = diag[static_cast<std::size_t>(i)];
            const double sij = column[static_cast<std::size_t>(i)];
            const double dj = static_cast<double>(j - i);
            // u_j = point_j − point_i; the spatial part is clamped at 0 against rounding, the
            // frame part keeps |u_j|² ≥ t2 > 0.
            const double inv_uj2 = 1.0 / (t2 * dj * dj + std::max(0.0, sjj - 2.0 * sij + sii));
            const double base = sii - sij;  // the k-independent part of u_k·u_j
            double acc = 0.0;               // max or sum of squared distances
            for (int k = i + 1; k < j; ++k) {
                const double sik = Si[k];
                const double dk = static_cast<double>(k - i);
                const double uk2 =
                    t2 * dk * dk + std::max(0.0, diag[static_cast<std::size_t>(k)] - 2.0 * sik + sii);
                const double dot = t2 * dk * dj + (column[static_cast<std::size_t>(k)] - sik + base);
                const double d2 = std::max(0.0, uk2 - dot * dot * inv_uj2);
                if (SSE)
                    acc += d2;
                else
                    acc = std::max(acc, d2);
            }
            table[static_cast<std::size_t>(j) * Ls + static_cast<std::size_t>(i)] =
                SSE ? acc : std::sqrt(acc);
        }
    }
}

/// The point-to-line error table of [first, last] for pairs (i, j) with j − i ≤ max_span,
/// in one L×L buffer: the upper triangle (row < column) holds the Gram matrix of the
/// mean-centred joint coordinates, S_pq = x̃_p·x̃_q, and the lower triangle row j, column i
/// receives err(first + i, first + j). Keeping both in one buffer halves the memory, and
/// each triangle is read along rows in the inner loops (the Gram column of j is copied
/// once per j). Centring removes the clip's offset from the products, so their rounding
/// error is relative to the spread of the window, not to where the character stands.
/// The frame coordinate (time_scale · frame) is kept out of S: its share of every product
/// is an exact small integer times time_scale², which also keeps |u_j|² ≥ (ts·(j − i))² > 0.
std::vector<double> error_table_mixed(const PoseView& points, int first, int last,
                                      const RobertsOptions& options, int max_span) {
    const int L = last - first + 1;
    const int D = points.frame_size();
    const std::size_t Ls = static_cast<std::size_t>(L);
    const std::size_t Ds = static_cast<std::size_t>(D);

    std::vector<double> mean(Ds, 0.0);
    for (int f = first; f <= last; ++f) {
        const double* x = points.frame(f);
        for (int c = 0; c < D; ++c) mean[static_cast<std::size_t>(c)] += x[c];
    }
    for (double& v : mean) v /= static_cast<double>(L);
    std::vector<double> centred(Ls * Ds);
    for (int p = 0; p < L; ++p) {
        const double* x = points.frame(first + p);
        double* y = centred.data() + static_cast<std::size_t>(p) * Ds;
        for (int c = 0; c < D; ++c) y[c] = x[c] - mean[static_cast<std::size_t>(c)];
    }

    std::vector<double> table(Ls * Ls, 0.0);
    std::vector<double> diag(Ls, 0.0);
    for (int p = 0; p < L; ++p) {
        const double* a = centred.data() + static_cast<std::size_t>(p) * Ds;
        double s = 0.0;
        for (int c = 0; c < D; ++c) s += a[c] * a[c];
        diag[static_cast<std::size_t>(p)] = s;
        const int q_hi = std::min(L - 1, p + max_span);
        for (int q = p + 1; q <= q_hi; ++q) {
            const double* b = centred.data() + static_cast<std::size_t>(q) * Ds;
            double dot = 0.0;
            for (int c = 0; c < D; ++c) dot += a[c] * b[c];
            table[static_cast<std::size_t>(p) * Ls + static_cast<std::size_t>(q)] = dot;
        }
    }

    const double t2 = options.time_scale * options.time_scale;
    if (options.error == RobertsError::SumSquaredLineDistance)
        fill_line_errors<true>(table, diag, L, max_span, t2);
    else
        fill_line_errors<false>(table, diag, L, max_span, t2);
    return table;
}

}  // namespace

// --- DS --------------------------------------------------------------------------------

std::vector<int> downsample_frames(int first, int last, int count) {
    if (first < 0) throw SettingsError("first", "must be >= 0, got " + str(first));
    if (last <= first)
        throw SettingsError("last", "must be greater than first (" + str(first) + "), got " +
                                        str(last));
    check_count(first, last, count);
    // Frame nearest first + i·N/(n + 1), halves up, in exact integers (i·N < 2^62): the
    // quotient, plus one when the remainder is at least half of n + 1.
    // The ideal frames are ≥ 1 apart (n ≤ N − 1), so the rounded ones are distinct, and
    // they lie in [N/(n+1), N − N/(n+1)] ⊂ [1, N − 1] before rounding, so strictly inside.
    const std::int64_t N = static_cast<std::int64_t>(last) - first;
    const std::int64_t parts = static_cast<std::int64_t>(count) + 1;
    std::vector<int> frames;
    frames.reserve(static_cast<std::size_t>(count));
    for (std::int64_t i = 1; i <= count; ++i) {
        const std::int64_t q = i * N / parts, r = i * N % parts;
        frames.push_back(first + static_cast<int>(q + (2 * r >= parts ? 1 : 0)));
    }
    return frames;
}

// --- Morishima -------------------------------------------------------------------------

double morishima_pose_distance(const PoseView& poses, int a, int b) {
    check_view(poses, "poses");
    check_frame(poses, a, "a");
    check_frame(poses, b, "b");
    return joint_sum_distance(poses.frame(a), poses.frame(b), poses.num_joints, poses.dim);
}

double morishima_objective(const PoseView& poses, const std::vector<int>& frames) {
    check_view(poses, "poses");
    if (frames.empty()) throw SettingsError("frames", "no frame");
    for (int f : frames) check_frame(poses, f, "frames");
    double sum = 0.0;
    for (std::size_t s = 1; s < frames.size(); ++s)
        sum += joint_sum_distance(poses.frame(frames[s - 1]), poses.frame(frames[s]),
                                  poses.num_joints, poses.dim);
    return sum;
}

BaselineSelection morishima_inbetweens(const PoseView& poses, int first, int last, int count) {
    check_view(poses, "poses");
    check_interval(poses, first, last, kMorishimaMaxFrames, "Morishima et al.'s dynamic programme");
    check_count(first, last, count);
    check_finite(poses, first, last, "poses");

    const Band band{last - first, count + 1, last - first - count};
    const std::size_t cells = static_cast<std::size_t>(band.S) * static_cast<std::size_t>(band.W);
    std::vector<double> value(cells, 0.0);
    std::vector<int> back(cells, 0);
    std::vector<double> column(static_cast<std::size_t>(band.N), 0.0);  // d(k, e), k < e
    const int J = poses.num_joints, dim = poses.dim;

    for (int e = 1; e <= band.N; ++e) {
        const int m_lo = band.level_lo(e), m_hi = band.level_hi(e);
        // Only the k that some reachable level at e can come from: k ≥ m_lo − 1.
        const double* xe = poses.frame(first + e);
        for (int k = m_lo - 1; k < e; ++k)
            column[static_cast<std::size_t>(k)] = joint_sum_distance(poses.frame(first + k), xe, J, dim);
        for (int m = m_lo; m <= m_hi; ++m) {
            if (m == 1) {
                value[band.cell(1, e)] = column[0];
                back[band.cell(1, e)] = 0;
                continue;
            }
            double best = -std::numeric_limits<double>::infinity();
            int best_k = m - 1;
            for (int k = m - 1; k < e; ++k) {
                const double v = value[band.cell(m - 1, k)] + column[static_cast<std::size_t>(k)];
                if (v > best) {  // strict: the smallest k wins ties
                    best = v;
                    best_k = k;
                }
            }
            value[band.cell(m, e)] = best;
            back[band.cell(m, e)] = best_k;
        }
    }

    BaselineSelection out;
    out.frames = backtrack(band, back, first);
    out.objective = morishima_objective(poses, out.frames);
    return out;
}

// --- Roberts ---------------------------------------------------------------------------

const char* to_string(RobertsError error) {
    switch (error) {
        case RobertsError::MaxLineDistance: return "max";
        case RobertsError::SumSquaredLineDistance: return "sse";
    }
    return "?";
}

RobertsError roberts_error_from_string(const std::string& name, const char* parameter) {
    if (name == "max") return RobertsError::MaxLineDistance;
    if (name == "sse") return RobertsError::SumSquaredLineDistance;
    throw SettingsError(parameter, "unknown error '" + name + "' (expected 'max' or 'sse')");
}

const char* to_string(RobertsTable table) {
    switch (table) {
        case RobertsTable::Gram: return "gram";
        case RobertsTable::Direct: return "direct";
    }
    return "?";
}

RobertsTable roberts_table_from_string(const std::string& name, const char* parameter) {
    if (name == "gram") return RobertsTable::Gram;
    if (name == "direct") return RobertsTable::Direct;
    throw SettingsError(parameter, "unknown table '" + name + "' (expected 'gram' or 'direct')");
}

void RobertsOptions::validate() const {
    switch (error) {
        case RobertsError::MaxLineDistance:
        case RobertsError::SumSquaredLineDistance: break;
        default: throw SettingsError("roberts.error", "unknown error");
    }
    switch (table) {
        case RobertsTable::Gram:
        case RobertsTable::Direct: break;
        default: throw SettingsError("roberts.table", "unknown table");
    }
    require_range("roberts.time_scale", time_scale, 1e-6, 1e6);
}

namespace {

// err(i, j) point by point, as the released code's error table computes each entry
// (kernel.cl / error_table_library.py); the caller has checked i < j and the options.
double direct_error(const PoseView& points, int i, int j, const RobertsOptions& options) {
    const int D = points.frame_size();
    const double* a = points.frame(i);
    const double* b = points.frame(j);
    // As kernel.cl / error_table_library.py: es = end − start, ratio = (p − a)·es / es·es,
    // distance = |(p − a) − ratio·es|, with the frame coordinate as component 0.
    const double et = options.time_scale * static_cast<double>(j - i);
    double den = et * et;
    for (int c = 0; c < D; ++c) den += (b[c] - a[c]) * (b[c] - a[c]);
    const bool sse = options.error == RobertsError::SumSquaredLineDistance;
    double acc = 0.0;
    for (int k = i + 1; k < j; ++k) {
        const double* p = points.frame(k);
        const double pt = options.time_scale * static_cast<double>(k - i);
        double num = pt * et;
        for (int c = 0; c < D; ++c) num += (p[c] - a[c]) * (b[c] - a[c]);
        const double ratio = num / den;
        double d2 = (pt - ratio * et) * (pt - ratio * et);
        for (int c = 0; c < D; ++c) {
            const double r = (p[c] - a[c]) - ratio * (b[c] - a[c]);
            d2 += r * r;
        }
        if (sse)
            acc += d2;
        else
            acc = std::max(acc, d2);
    }
    return sse ? acc : std::sqrt(acc);
}

// The L×L table with err(first + k, first + e) at row e, column k < e, as options.table
// builds it: the Gram table for spans of at most W frame steps (error_table_mixed), or the
// released code's, every pair point by point.
std::vector<double> lower_error_table(const PoseView& points, int first, int last, const RobertsOptions& options,
                                      int W) {
    if (options.table != RobertsTable::Direct) return error_table_mixed(points, first, last, options, W);
    const int N = last - first;
    const std::size_t Ls = static_cast<std::size_t>(N) + 1;
    std::vector<double> table(Ls * Ls, 0.0);
    for (int e = 1; e <= N; ++e)
        for (int k = 0; k < e; ++k) table[e * Ls + k] = direct_error(points, first + k, first + e, options);
    return table;
}

}  // namespace

double roberts_segment_error(const PoseView& points, int i, int j, const RobertsOptions& options) {
    options.validate();
    check_view(points, "points");
    check_frame(points, i, "i");
    check_frame(points, j, "j");
    if (j <= i)
        throw SettingsError("j", "must be greater than i (" + str(i) + "), got " + str(j));
    return direct_error(points, i, j, options);
}

double roberts_selection_error(const PoseView& points, const std::vector<int>& frames,
                               const RobertsOptions& options) {
    options.validate();
    check_view(points, "points");
    if (frames.size() < 2) throw SettingsError("frames", "need at least 2 frames");
    for (std::size_t s = 0; s < frames.size(); ++s) {
        check_frame(points, frames[s], "frames");
        if (s > 0 && frames[s] <= frames[s - 1])
            throw SettingsError("frames", "must be strictly increasing, got " +
                                              str(frames[s - 1]) + " then " + str(frames[s]));
    }
    const bool sse = options.error == RobertsError::SumSquaredLineDistance;
    double total = 0.0;
    for (std::size_t s = 1; s < frames.size(); ++s) {
        const double e = roberts_segment_error(points, frames[s - 1], frames[s], options);
        total = sse ? total + e : std::max(total, e);
    }
    return total;
}

std::vector<double> roberts_error_table(const PoseView& points, int first, int last,
                                        const RobertsOptions& options) {
    options.validate();
    check_view(points, "points");
    check_interval(points, first, last, kRobertsMaxFrames, "Roberts et al.'s error table");
    check_finite(points, first, last, "points");
    const int L = last - first + 1;
    const std::size_t Ls = static_cast<std::size_t>(L);
    std::vector<double> table = lower_error_table(points, first, last, options, L - 1);
    // Move err from the lower triangle to the upper (over the Gram products) and clear the
    // lower one, so that element (i, j), i < j, is err(i, j).
    for (std::size_t i = 0; i < Ls; ++i) {
        table[i * Ls + i] = 0.0;
        for (std::size_t j = i + 1; j < Ls; ++j) {
            table[i * Ls + j] = table[j * Ls + i];
            table[j * Ls + i] = 0.0;
        }
    }
    return table;
}

BaselineSelection roberts_inbetweens(const PoseView& points, int first, int last, int count,
                                     const RobertsOptions& options) {
    options.validate();
    check_view(points, "points");
    check_interval(points, first, last, kRobertsMaxFrames, "Roberts et al.'s dynamic programme");
    check_count(first, last, count);
    check_finite(points, first, last, "points");

    const Band band{last - first, count + 1, last - first - count};
    const std::size_t Ls = static_cast<std::size_t>(band.N) + 1;
    // A segment (k, e) of the programme spans at most W frame steps (the others need one
    // step each), so the Gram table computes only those pairs.
    const std::vector<double> table = lower_error_table(points, first, last, options, band.W);
    const auto err_row = [&](int e) { return table.data() + static_cast<std::size_t>(e) * Ls; };
    const bool sse = options.error == RobertsError::SumSquaredLineDistance;

    const std::size_t cells = static_cast<std::size_t>(band.S) * static_cast<std::size_t>(band.W);
    std::vector<double> value(cells, 0.0);
    std::vector<int> back(cells, 0);
    for (int e = 1; e <= band.N; ++e) {
        const double* err = err_row(e);  // err[k] = err(first + k, first + e), k < e
        for (int m = band.level_lo(e); m <= band.level_hi(e); ++m) {
            if (m == 1) {
                value[band.cell(1, e)] = err[0];
                back[band.cell(1, e)] = 0;
                continue;
            }
            double best = std::numeric_limits<double>::infinity();
            int best_k = m - 1;
            for (int k = m - 1; k < e; ++k) {
                const double a = value[band.cell(m - 1, k)];
                const double v = sse ? a + err[k] : std::max(a, err[k]);
                if (v < best) {  // strict, k ascending: the smallest k wins ties, as theirs
                    best = v;
                    best_k = k;
                }
            }
            value[band.cell(m, e)] = best;
            back[band.cell(m, e)] = best_k;
        }
    }

    BaselineSelection out;
    out.frames = backtrack(band, back, first);
    out.objective = roberts_selection_error(points, out.frames, options);
    return out;
}

BaselineSelection roberts_keyframes(const PoseView& points, int num_keyframes,
                                    const RobertsOptions& options) {
    check_view(points, "points");
    if (points.num_frames < 2)
        throw SettingsError("points", "need at least 2 frames, got " + str(points.num_frames));
    require_range("num_keyframes", num_keyframes, 2, points.num_frames);
    return roberts_inbetweens(points, 0, points.num_frames - 1, num_keyframes - 2, options);
}

}  // namespace monaca
