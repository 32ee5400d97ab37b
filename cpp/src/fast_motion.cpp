#include "monaca/fast_motion.hpp"

#include "monaca/error.hpp"
#include "monaca/speed.hpp"

#include "kernel.hpp"
#include "placement.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>

namespace monaca {

void FastMotionSettings::validate() const { detail::check_rows(*this); }

double fast_reference_speed(const std::vector<double>& speed, FrameRange frames) {
    const int lo = std::max(0, frames.first), hi = std::min(static_cast<int>(speed.size()) - 1, frames.last);
    if (hi < lo) return 0.0;
    return percentile(std::vector<double>(speed.begin() + lo, speed.begin() + hi + 1), kFastReferencePercentile);
}

bool is_fast_interval(const std::vector<double>& speed, FrameRange iv, double height, const FastMotionSettings& s) {
    if (speed.empty()) return false;
    return is_fast_interval(speed, iv, height, s,
                            fast_reference_speed(speed, FrameRange{0, static_cast<int>(speed.size()) - 1}));
}

bool is_fast_interval(const std::vector<double>& speed, FrameRange iv, double height, const FastMotionSettings& s,
                      double clip_peak) {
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

}  // namespace

FastMotionResult apply_fast_motion(const Positions2D& c, int count, const FastMotionSettings& fs,
                                   const InbetweenSettings& is, const std::vector<double>& weights, int fastest) {
    return detail::fast_motion(c, count, fs, is, weights, fastest, nullptr);
}

FastMotionResult detail::fast_motion(const Positions2D& c, int count, const FastMotionSettings& fs,
                                     const InbetweenSettings& is, const std::vector<double>& weights, int fastest,
                                     InbetweenResult* measured) {
    fs.validate();
    is.validate();
    const int N = c.num_frames - 1;
    if (N < 1) throw InputError("fast motion: the interval has fewer than two frames");
    detail::check_interval(c);
    const std::vector<double> W = detail::checked_weights(c, weights);
    count = std::clamp(count, 0, std::max(0, N - 1));

    detail::SpacingRule rule;
    rule.kind = detail::SpacingRule::Kind::Fast;
    rule.fastest = detail::checked_fastest(c, fastest);
    rule.max_ratio = is.max_adjacent_ratio;
    rule.omission = fs.omission;
    rule.allocation = count;
    detail::PlacementSolver solver(c, W, is.curve);
    detail::JointCurves curves(c, is.curve, solver.identical());
    // No relaxation to fewer in-betweens: the count is the interval's; if the rule cannot place
    // it, the techniques give way (`applied`), not the count.
    detail::Solved s = detail::solve_count(solver, curves, W, rule, count, is.even_tolerance, false, false);
    FastMotionResult res;
    res.requested = count;
    res.passes = s.passes;
    if (!s.meets) {
        res.applied = false;
        res.conditions = false;
        res.frames = {0, N};
        res.distances = {1.0};
        res.omitted = FrameRange{0, N};
        res.omitted_share = 1.0;
        return res;
    }
    res.frames = s.placement.frames;
    res.distances = s.distances;
    res.omitted_segment = s.placement.span;
    res.omitted = FrameRange{res.frames[static_cast<std::size_t>(res.omitted_segment)],
                             res.frames[static_cast<std::size_t>(res.omitted_segment) + 1]};
    res.omitted_share = res.distances[static_cast<std::size_t>(res.omitted_segment)];
    res.count = s.count;
    res.relaxation = s.relaxation;
    res.conditions = detail::meets_rule(rule, s.placement, s.distances, is.even_tolerance);
    res.margin = s.margin;
    if (measured != nullptr && !detail::is_still(c, is.still_threshold))
        *measured = detail::measured_result(c, res.frames, res.distances, s.stepped_cost, is, rule.fastest, false);

    // (b) Obake: like Eq. (2), the frame farthest from both ends of the widest remaining gap.
    std::vector<int> marks{res.omitted.first, res.omitted.last};
    for (int o = 0; o < fs.obake; ++o) {
        int best = -1;
        double best_score = -1.0;
        for (std::size_t g = 0; g + 1 < marks.size(); ++g)
            for (int k = marks[g] + 1; k < marks[g + 1]; ++k) {
                const double score = pose_distance(c, k, marks[g], W) + pose_distance(c, k, marks[g + 1], W);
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
