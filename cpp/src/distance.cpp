#include "monaca/distance.hpp"

#include "monaca/error.hpp"
#include "monaca/speed.hpp"

#include "kernel.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <numeric>
#include <string>
#include <unordered_map>

namespace monaca {
namespace detail {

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

void check_frames(const std::vector<int>& L, int N) {
    if (L.size() < 2 || L.front() != 0 || L.back() != N)
        throw SettingsError("frames", "chosen frames must start at 0 and end at N = " + std::to_string(N));
    for (std::size_t i = 1; i < L.size(); ++i)
        if (L[i] <= L[i - 1]) throw SettingsError("frames", "chosen frames must be strictly increasing");
}

std::vector<double> checked_weights(const Positions2D& interval, const std::vector<double>& weights) {
    if (weights.empty()) return weights;
    if (static_cast<int>(weights.size()) != interval.num_joints)
        throw SettingsError("weights", "expected one weight per joint (" + std::to_string(interval.num_joints) +
                                           "), got " + std::to_string(weights.size()));
    for (std::size_t j = 0; j < weights.size(); ++j)
        if (!(weights[j] >= 0.0) || !std::isfinite(weights[j]))
            throw SettingsError("weights", "weight of joint " + std::to_string(j) + " must be finite and >= 0");
    return weights;
}

namespace {
int fastest_of(const std::vector<double>& s) {
    int best = 1;
    for (int k = 2; k < static_cast<int>(s.size()); ++k)
        if (s[k] > s[best]) best = k;
    return best;
}
}  // namespace

int checked_fastest(const Positions2D& interval, int fastest) {
    const int N = interval.num_frames - 1;
    if (fastest < 0) return fastest_of(speed_distribution(interval, 1.0));
    require_range("fastest", fastest, 0, N);
    return std::max(fastest, 1);  // frame 0's speed is frame 1's (d(0) := d(1))
}

int segment_of(const std::vector<int>& L, int kh) {
    const auto it = std::lower_bound(L.begin(), L.end(), kh);  // first L_i >= kh
    return std::clamp(static_cast<int>(it - L.begin()) - 1, 0, std::max(0, static_cast<int>(L.size()) - 2));
}

std::vector<double> distances_from_lengths(const std::vector<double>& lengths, const std::vector<double>& W,
                                           int joints, int segments) {
    std::vector<double> D(static_cast<std::size_t>(segments), 0.0);
    double weight_sum = 0.0;
    for (int j = 0; j < joints; ++j) {
        const double w = W.empty() ? 1.0 : W[static_cast<std::size_t>(j)];
        if (!(w > 0.0)) continue;
        const double* l = &lengths[static_cast<std::size_t>(j) * segments];
        double total = 0.0;
        for (int s = 0; s < segments; ++s) total += l[s];
        if (!(total > 1e-12)) continue;  // its points coincide: R_j undefined (documented)
        for (int s = 0; s < segments; ++s) D[s] += w * l[s] / total;
        weight_sum += w;
    }
    if (weight_sum > 0.0)
        for (double& d : D) d /= weight_sum;
    else
        std::fill(D.begin(), D.end(), 1.0 / std::max(1, segments));
    return D;
}

namespace {
std::uint64_t trajectory_hash(const Positions2D& p, int joint) {
    // FNV-1a over the coordinates' 64-bit words (a byte at a time, its chain of multiplies was
    // a tenth of a small interval's solve); same_trajectory decides, the hash only sorts.
    static_assert(sizeof(Vec2) == 2 * sizeof(std::uint64_t), "a position is two doubles");
    std::uint64_t h = 1469598103934665603ull;
    for (int f = 0; f < p.num_frames; ++f) {
        const Vec2& v = p.at(f, joint);
        std::uint64_t words[2];
        std::memcpy(words, &v, sizeof words);
        for (std::uint64_t w : words) h = (h ^ w) * 1099511628211ull;
    }
    return h;
}

bool same_trajectory(const Positions2D& p, int a, int b) {
    for (int f = 0; f < p.num_frames; ++f)
        if (std::memcmp(&p.at(f, a), &p.at(f, b), sizeof(Vec2)) != 0) return false;
    return true;
}

}  // namespace

std::vector<int> first_identical_joint(const Positions2D& p) {
    const int J = p.num_joints;
    std::vector<int> first(static_cast<std::size_t>(J));
    std::unordered_map<std::uint64_t, std::vector<int>> by_hash;  // hash -> first joints
    for (int j = 0; j < J; ++j) {
        std::vector<int>& same = by_hash[trajectory_hash(p, j)];
        first[static_cast<std::size_t>(j)] = j;
        for (int r : same)
            if (same_trajectory(p, r, j)) {
                first[static_cast<std::size_t>(j)] = r;
                break;
            }
        if (first[static_cast<std::size_t>(j)] == j) same.push_back(j);
    }
    return first;
}

void JointCurves::build(const std::vector<int>& frames, int joint) {
    const std::size_t n = frames.size();
    knots_.resize(n);
    points_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        knots_[i] = static_cast<double>(frames[i]);
        points_[i] = p_.at(frames[i], joint);
    }
    build_cubics(curve_, knots_.data(), points_.data(), static_cast<int>(n), cubics_, scratch_);
}

// Segment s of `frames` has the same cubic as segment p of `prev` when the knots it depends
// on are the same: a Catmull-Rom segment's tangents come from its two knots and one
// neighbour each side (the natural end conditions from the three knots at that end), so
// the knots s − 1 .. s + 2 that exist, with the same ends; a linear segment from its two.
// The natural cubic is global: none.
namespace {
bool same_segment(CurveType curve, const std::vector<int>& frames, std::size_t s, const std::vector<int>& prev,
                  std::size_t p) {
    if (curve == CurveType::NaturalCubic) return false;
    const std::size_t m = frames.size() - 1, mp = prev.size() - 1;
    if (frames[s] != prev[p] || frames[s + 1] != prev[p + 1]) return false;
    if (curve == CurveType::Linear) return true;
    if ((s == 0) != (p == 0) || (s + 1 == m) != (p + 1 == mp)) return false;
    if (s > 0 && frames[s - 1] != prev[p - 1]) return false;
    return s + 1 == m || frames[s + 2] == prev[p + 2];
}
}  // namespace

void JointCurves::lengths(const std::vector<int>& frames, const std::vector<double>& W, std::vector<double>& out) {
    const int m = static_cast<int>(frames.size()) - 1, J = p_.num_joints;
    out.assign(static_cast<std::size_t>(J) * m, 0.0);
    if (first_.empty()) first_ = first_identical_joint(p_);
    // The segments of the last call's placement that this one repeats (the verdicts of a
    // solve differ by a few knots: window refinement, recalibration), taken from it.
    const bool reuse = !last_frames_.empty() && last_weights_ == W;
    std::vector<int> from(static_cast<std::size_t>(m), -1);
    if (reuse)
        for (int s = 0; s < m; ++s) {
            const auto it = std::lower_bound(last_frames_.begin(), last_frames_.end() - 1, frames[static_cast<std::size_t>(s)]);
            const std::size_t p = static_cast<std::size_t>(it - last_frames_.begin());
            if (p + 1 < last_frames_.size() && same_segment(curve_, frames, static_cast<std::size_t>(s), last_frames_, p))
                from[static_cast<std::size_t>(s)] = static_cast<int>(p);
        }
    const bool all_reused = reuse && std::none_of(from.begin(), from.end(), [](int p) { return p < 0; });
    const std::size_t mp = last_frames_.empty() ? 0 : last_frames_.size() - 1;
    // A joint whose trajectory repeats an earlier one's to the bit has its curve and lengths
    // too: copied, not integrated again (the verdict of every pass reads these).
    computed_.assign(static_cast<std::size_t>(J), -1);
    for (int j = 0; j < J; ++j) {
        if (!W.empty() && !(W[static_cast<std::size_t>(j)] > 0.0)) continue;
        double* l = &out[static_cast<std::size_t>(j) * m];
        int& source = computed_[static_cast<std::size_t>(first_[static_cast<std::size_t>(j)])];
        if (source >= 0) {
            std::copy_n(&out[static_cast<std::size_t>(source) * m], m, l);
            continue;
        }
        if (!all_reused) build(frames, j);
        for (int s = 0; s < m; ++s) {
            const int p = from[static_cast<std::size_t>(s)];
            l[s] = p >= 0 ? last_lengths_[static_cast<std::size_t>(j) * mp + static_cast<std::size_t>(p)]
                          : cubic_length(cubics_[static_cast<std::size_t>(s)]);
        }
        source = j;
    }
    last_frames_ = frames;
    last_weights_ = W;
    last_lengths_ = out;
}

std::vector<double> JointCurves::distances(const std::vector<int>& frames, const std::vector<double>& W) {
    std::vector<double> l;
    lengths(frames, W, l);
    return distances_from_lengths(l, W, p_.num_joints, static_cast<int>(frames.size()) - 1);
}

void JointCurves::rebuild(const std::vector<int>& frames, Positions2D& out) {
    const int F = p_.num_frames, J = p_.num_joints, m = static_cast<int>(frames.size()) - 1;
    if (out.num_frames != F || out.num_joints != J) out = Positions2D(F, J);
    for (int j = 0; j < J; ++j) {
        build(frames, j);
        // Curve::evaluate(t): the segment of t (upper_bound, clamped), s = (t − t_i)/h.
        int i = 0;
        for (int k = 0; k < F; ++k) {
            const double t = static_cast<double>(k);
            while (i + 1 < m && !(t < knots_[i + 1])) ++i;
            const double s = (t - knots_[i]) / (knots_[i + 1] - knots_[i]);
            out.at(k, j) = cubics_[i].at(s);
        }
    }
}

void JointCurves::second_derivatives(const std::vector<int>& frames, int joint, std::vector<Vec2>& M) {
    const std::size_t n = frames.size();
    knots_.resize(n);
    points_.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
        knots_[i] = static_cast<double>(frames[i]);
        points_[i] = p_.at(frames[i], joint);
    }
    natural_second_derivatives(knots_.data(), points_.data(), static_cast<int>(n) - 1, M, scratch_.cprime,
                               scratch_.rprime);
}

}  // namespace detail

using namespace detail;

namespace {
// Raw 2D path of every joint over frames [first, last]: Σ |C(k) − C(k−1)|.
std::vector<double> joint_paths(const Positions2D& p, int first, int last) {
    std::vector<double> path(static_cast<std::size_t>(p.num_joints), 0.0);
    for (int k = first + 1; k <= last; ++k)
        for (int j = 0; j < p.num_joints; ++j) path[j] += glm::length(p.at(k, j) - p.at(k - 1, j));
    return path;
}

}  // namespace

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

std::vector<double> interval_speed(const Positions2D& interval) {
    check_interval(interval);
    return speed_distribution(interval, 1.0);
}

int fastest_frame(const Positions2D& interval) {
    check_interval(interval);
    return checked_fastest(interval, -1);
}

std::vector<double> segment_distances(const Positions2D& interval, const std::vector<int>& frames, CurveType curve,
                                      const std::vector<double>& weights) {
    check_interval(interval);
    check_frames(frames, interval.num_frames - 1);
    JointCurves c(interval, curve);
    return c.distances(frames, checked_weights(interval, weights));
}

Positions2D rebuild_trajectories(const Positions2D& interval, const std::vector<int>& frames, CurveType curve) {
    check_interval(interval);
    check_frames(frames, interval.num_frames - 1);
    Positions2D out;
    JointCurves c(interval, curve);
    c.rebuild(frames, out);
    return out;
}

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

double adjacent_ratio(const std::vector<double>& D) {
    double worst = 1.0;
    for (std::size_t s = 0; s + 1 < D.size(); ++s) {
        const double lo = std::min(D[s], D[s + 1]), hi = std::max(D[s], D[s + 1]);
        if (hi <= kDistanceTolerance) continue;  // two still segments: equal
        if (!(lo > 0.0)) return std::numeric_limits<double>::infinity();
        worst = std::max(worst, hi / lo);
    }
    return worst;
}

}  // namespace monaca
