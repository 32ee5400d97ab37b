#include "monaca/fast_motion.hpp"

#include "monaca/error.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <numeric>

namespace monaca {

void FastMotionSettings::validate() const {
    require_range("fast.threshold", threshold, 0.0, 1.0);
    require_range("fast.min_speed", min_speed, 0.0, 1000.0);
    require_range("fast.omission", omission, 0.0, 0.999);
    require_range("fast.obake", obake, 0, 4);
}

bool is_fast_interval(const std::vector<double>& speed, FrameRange iv, double height,
                      const FastMotionSettings& s) {
    if (speed.empty()) return false;
    return is_fast_interval(speed, iv, height, s, *std::max_element(speed.begin(), speed.end()));
}

bool is_fast_interval(const std::vector<double>& speed, FrameRange iv, double height,
                      const FastMotionSettings& s, double clip_peak) {
    if (speed.empty() || iv.first < 0 || iv.last >= static_cast<int>(speed.size()) || iv.last <= iv.first) return false;
    const double peak = *std::max_element(speed.begin() + iv.first, speed.begin() + iv.last + 1);
    if (!(clip_peak > 0.0) || !(height > 0.0)) return false;
    return peak >= s.threshold * clip_peak && peak / height >= s.min_speed;
}

namespace {

// Weighted distance of two frames' poses in 2D, the measure of Eq. (2).
double pose_distance(const Positions2D& c, int a, int b, const std::vector<double>& w) {
    double d = 0.0;
    for (int j = 0; j < c.num_joints; ++j)
        d += (w.empty() ? 1.0 : w[static_cast<std::size_t>(j)]) * glm::length(c.at(a, j) - c.at(b, j));
    return d;
}

// The frames of a sub-range [lo, hi] of the interval as its own Positions2D.
Positions2D slice(const Positions2D& c, int lo, int hi) {
    Positions2D out(hi - lo + 1, c.num_joints);
    std::copy(c.frame(lo), c.frame(hi) + c.num_joints, out.data.begin());
    return out;
}

// Places `n` in-betweens on [lo, hi] so that D shrinks toward `toward_hi ? hi : lo`
// (Algorithm 2 with its fastest frame forced next to the other end, so the maximum segment
// sits there and C2 makes D decrease from it). The parts before and after an omitted span
// both decelerate in time (toward_hi = true): into the span ("tame") and out of it ("tsume").
std::vector<int> decelerating(const Positions2D& c, int lo, int hi, int n, bool toward_hi,
                              const InbetweenSettings& is, const std::vector<double>& w) {
    if (n <= 0 || hi - lo < 2) return {};
    n = std::min(n, hi - lo - 1);
    const Positions2D sub = slice(c, lo, hi);
    const int N = hi - lo;
    InbetweenSettings s = is;
    s.count = n;
    const int fastest = toward_hi ? 1 : N - 1;
    InbetweenResult r = s.spacing == Spacing::Even ? partition_even(sub, n, s, w, fastest)
                                                   : partition_tsume(sub, n, s, w, fastest);
    std::vector<int> out;
    for (int f : r.inbetweens()) out.push_back(lo + f);
    return out;
}

}  // namespace

FastMotionResult apply_fast_motion(const Positions2D& c, int count, const FastMotionSettings& fs,
                                   const InbetweenSettings& is, const std::vector<double>& w,
                                   const InbetweenResult* tsume) {
    fs.validate();
    const int N = c.num_frames - 1;
    if (N < 1) throw InputError("fast motion: the interval has fewer than two frames");
    count = std::clamp(count, 0, std::max(0, N - 1));
    FastMotionResult res;

    // Start from the tsume-wari maximum segment around the fastest frame.
    int a = 0, b = N;
    if (count > 0) {
        InbetweenSettings s = is;
        s.count = count;
        const bool reuse = tsume && tsume->count == count && tsume->spacing == Spacing::Tsume &&
                           static_cast<int>(tsume->frames.size()) == count + 2;
        const InbetweenResult base = reuse ? *tsume : partition_tsume(c, count, s, w);
        a = base.frames[static_cast<std::size_t>(base.fastest_segment)];
        b = base.frames[static_cast<std::size_t>(base.fastest_segment) + 1];
    }
    const std::vector<double> speed = interval_speed(c);
    // decelerating() per part, remembered: widening moves one end of the span at a time, so
    // successive layouts usually share one part (its Algorithm 2 run is the costly step).
    std::map<std::array<int, 3>, std::vector<int>> parts;
    auto part = [&](int lo, int hi, int n) -> const std::vector<int>& {
        auto it = parts.find({lo, hi, n});
        if (it == parts.end()) it = parts.emplace(std::array<int, 3>{lo, hi, n}, decelerating(c, lo, hi, n, true, is, w)).first;
        return it->second;
    };
    auto layout = [&](int lo, int hi) {
        // In-betweens bounding the span count toward `count`; the rest are shared by duration.
        int inner = count - (lo > 0 ? 1 : 0) - (hi < N ? 1 : 0);
        inner = std::max(0, inner);
        const int before_len = lo, after_len = N - hi;
        int n_before = before_len + after_len > 0
                           ? static_cast<int>(std::lround(inner * static_cast<double>(before_len) / (before_len + after_len)))
                           : 0;
        n_before = std::clamp(n_before, 0, std::max(0, before_len - 1));
        int n_after = std::clamp(inner - n_before, 0, std::max(0, after_len - 1));
        n_before = std::clamp(inner - n_after, 0, std::max(0, before_len - 1));
        std::vector<int> frames{0};
        for (int f : part(0, lo, n_before)) frames.push_back(f);
        if (lo > 0) frames.push_back(lo);
        if (hi < N) frames.push_back(hi);
        for (int f : part(hi, N, n_after)) frames.push_back(f);
        frames.push_back(N);
        return frames;
    };
    auto widen = [&](int& lo, int& hi) {
        const bool can_left = lo > 0, can_right = hi < N;
        const double left = can_left ? speed[static_cast<std::size_t>(lo)] : -1.0;
        const double right = can_right ? speed[static_cast<std::size_t>(hi)] : -1.0;
        if (left >= right) --lo;
        else ++hi;
    };
    // (a) Widen toward the faster neighbour frame until Eq. (3) holds. Each full evaluation
    // re-lays the interval out (Algorithm 2 on both sides), so the span is first widened on
    // an estimate of the share: Algorithm 1's D with the raw joint paths in place of the
    // rebuilt curves (per-joint prefix sums, O(J) a step). When the evaluated share falls
    // short, the estimate's target is raised by the shortfall and widening goes on; the
    // target only grows and the span only widens, so this ends within N steps.
    const int J = c.num_joints;
    std::vector<double> prefix(static_cast<std::size_t>(N + 1) * static_cast<std::size_t>(J), 0.0);
    std::vector<double> total(static_cast<std::size_t>(J), 0.0);
    for (int k = 1; k <= N; ++k)
        for (int j = 0; j < J; ++j) {
            const std::size_t at = static_cast<std::size_t>(k) * J + j;
            prefix[at] = prefix[at - J] + glm::length(c.at(k, j) - c.at(k - 1, j));
            total[static_cast<std::size_t>(j)] = prefix[at];
        }
    auto estimate = [&](int lo, int hi) {
        double num = 0.0, den = 0.0;
        for (int j = 0; j < J; ++j) {
            const double wj = w.empty() ? 1.0 : w[static_cast<std::size_t>(j)];
            if (!(total[static_cast<std::size_t>(j)] > 0.0) || !(wj > 0.0)) continue;
            num += wj * (prefix[static_cast<std::size_t>(hi) * J + j] - prefix[static_cast<std::size_t>(lo) * J + j]) /
                   total[static_cast<std::size_t>(j)];
            den += wj;
        }
        return den > 0.0 ? num / den : 1.0;
    };
    double target = fs.omission;
    for (int step = 0; step <= N; ++step) {
        while (!(a == 0 && b == N) && estimate(a, b) <= target) widen(a, b);
        ++res.layouts;
        res.frames = layout(a, b);
        res.distances = segment_distances(c, res.frames, is.curve, w);
        res.omitted_segment = static_cast<int>(std::find(res.frames.begin(), res.frames.end(), a) - res.frames.begin());
        res.omitted_share = res.distances.empty() ? 1.0 : res.distances[static_cast<std::size_t>(res.omitted_segment)];
        if (res.omitted_share > fs.omission || (a == 0 && b == N)) break;
        target = std::max(target, estimate(a, b)) + (fs.omission - res.omitted_share) + 1e-9;
    }
    // (c) The parts were spaced on their own curves; on the whole interval's curve the
    // segment next to the span can come out a little longer than the one before it (the
    // fast segment bends the tangents at a and b). Restore "decelerating in time" on the
    // true D: where a segment is longer than the one before it in the same part, the
    // boundary between them moves one frame later. Boundaries only move later, so this
    // ends within n·N moves.
    for (int moves = 0; moves < static_cast<int>(res.frames.size()) * (N + 1); ++moves) {
        const int h = res.omitted_segment;
        const int m = static_cast<int>(res.distances.size());
        int boundary = -1;
        for (int i = 0; i + 1 < m && boundary < 0; ++i) {
            if (i == h - 1 || i == h) continue;  // pairs that touch the omitted segment
            const bool same_part = (i + 1 < h) || (i > h);
            if (same_part && res.distances[static_cast<std::size_t>(i) + 1] > res.distances[static_cast<std::size_t>(i)] * (1.0 + 1e-9) &&
                res.frames[static_cast<std::size_t>(i) + 2] - res.frames[static_cast<std::size_t>(i) + 1] > 1)
                boundary = i + 1;
        }
        if (boundary < 0) break;
        ++res.frames[static_cast<std::size_t>(boundary)];
        res.distances = segment_distances(c, res.frames, is.curve, w);
    }
    if (!res.distances.empty()) res.omitted_share = res.distances[static_cast<std::size_t>(res.omitted_segment)];
    res.omitted = FrameRange{a, b};
    res.share_reached = res.omitted_share > fs.omission || fs.omission == 0.0;

    // (b) Obake: like Eq. (2), the frame farthest from both ends of the widest remaining gap.
    std::vector<int> marks{a, b};
    for (int o = 0; o < fs.obake; ++o) {
        int best = -1;
        double best_score = -1.0;
        for (std::size_t g = 0; g + 1 < marks.size(); ++g)
            for (int k = marks[g] + 1; k < marks[g + 1]; ++k) {
                const double score = pose_distance(c, k, marks[g], w) + pose_distance(c, k, marks[g + 1], w);
                if (score > best_score) {
                    best_score = score;
                    best = k;
                }
            }
        if (best < 0) break;  // the span has no free frame left
        marks.insert(std::upper_bound(marks.begin(), marks.end(), best), best);
    }
    for (std::size_t i = 1; i + 1 < marks.size(); ++i) res.obake.push_back(marks[i]);
    return res;
}

}  // namespace monaca
