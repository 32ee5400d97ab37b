// Fast motion (spec §3.5, paper §5.3): the detection rule per interval, and the fast rule's
// placement (F1–F4 of fast_motion.hpp) with its obake.
#include "monaca/fast_motion.hpp"

#include "kernel.hpp"     // private: segment_of
#include "placement.hpp"  // private: PlacementSolver::fast_start

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace monaca;

namespace {

// A slow wind-up, a burst (a hand whipping through 0.8 H in a few frames) and a slow
// follow-through: the shape of a punch or a throw. `burst` is where the burst peaks (0..1).
Positions2D whip(int N, double burst, int joints = 3) {
    Positions2D p(N + 1, joints);
    std::vector<double> speed(static_cast<std::size_t>(N) + 1);
    double total = 0.0;
    for (int k = 1; k <= N; ++k) {
        const double u = static_cast<double>(k) / N;
        speed[static_cast<std::size_t>(k)] = 0.05 + 3.0 * std::exp(-std::pow((u - burst) / 0.05, 2));
        total += speed[static_cast<std::size_t>(k)];
    }
    double x = 0.0;
    for (int k = 0; k <= N; ++k) {
        if (k > 0) x += speed[static_cast<std::size_t>(k)] / total;
        p.at(k, 0) = Vec2(0.8 * x, 0.3 * std::sin(3.0 * x));
        if (joints > 1) p.at(k, 1) = Vec2(0.4 * x, 0.1 * x * x + 0.5);
        for (int j = 2; j < joints; ++j) p.at(k, j) = Vec2(0.05 * x, -0.4);
    }
    return p;
}

}  // namespace

TEST_CASE("fast rule: the span holds k_h, exceeds the omission share, the parts decelerate") {
    for (double burst : {0.3, 0.5, 0.7}) {
        const int N = 120;
        const Positions2D p = whip(N, burst);
        const int kh = fastest_frame(p);
        for (int n : {2, 4, 6, 9}) {
            FastMotionSettings fs;
            InbetweenSettings is;
            const FastMotionResult r = apply_fast_motion(p, n, fs, is);
            CAPTURE(burst);
            CAPTURE(n);
            REQUIRE(r.applied);
            CHECK(r.count == n);
            CHECK(r.relaxation == Relaxation::None);
            CHECK(r.conditions);
            CHECK(static_cast<int>(r.frames.size()) == n + 2);
            CHECK(r.distances == segment_distances(p, r.frames, is.curve));
            const int h = r.omitted_segment;
            CHECK(r.omitted.first == r.frames[h]);
            CHECK(r.omitted.last == r.frames[h + 1]);
            // F1: the span holds the fastest step and Eq. (3)'s share, and no neighbour is larger.
            CHECK(r.omitted.first < kh);
            CHECK(kh <= r.omitted.last);
            CHECK(r.omitted_share == r.distances[h]);
            CHECK(r.omitted_share > fs.omission);
            // F2, F3: D does not grow in time inside either part, adjacent ratios within 3.
            for (int s = 0; s + 1 < static_cast<int>(r.distances.size()); ++s) {
                if (s == h - 1 || s == h) continue;
                CHECK(r.distances[s + 1] <= r.distances[s] + 1e-12);
                const double lo = std::min(r.distances[s], r.distances[s + 1]);
                CHECK(std::max(r.distances[s], r.distances[s + 1]) <= 3.0 * lo * (1.0 + 1e-9));
            }
            // F4: the in-betweens not bounding the span split by the parts' durations, within one.
            const int a = r.omitted.first, b = r.omitted.last;
            const int inner = n - (a > 0) - (b < N);
            const int before = h > 0 ? h - 1 : 0;
            const double share = static_cast<double>(a) / (a + N - b);
            CHECK(std::abs(before - inner * share) <= 1.0 + 1e-9);
            // Obake: one, strictly inside the span.
            REQUIRE(r.obake.size() == 1u);
            CHECK(r.obake[0] > a);
            CHECK(r.obake[0] < b);
        }
    }
}

TEST_CASE("fast rule: a larger omission widens the span; an unreachable share is reported") {
    const Positions2D p = whip(120, 0.5);
    InbetweenSettings is;
    FastMotionSettings lo, hi;
    lo.omission = 0.3;
    hi.omission = 0.7;
    const FastMotionResult a = apply_fast_motion(p, 5, lo, is), b = apply_fast_motion(p, 5, hi, is);
    CHECK(a.omitted_share > 0.3);
    CHECK(b.omitted_share > 0.7);
    CHECK(b.omitted.length() >= a.omitted.length());
    // On a line at constant speed a span carries its share of the frames: no span short of
    // both keys carries 99.9% of D, so the rule is not applicable with in-betweens, and says
    // so (the pipeline then draws the interval as an ordinary one).
    Positions2D even(121, 1);
    for (int k = 0; k <= 120; ++k) even.at(k, 0) = Vec2(0.01 * k, 0.0);
    FastMotionSettings most;
    most.omission = 0.999;
    const FastMotionResult c = apply_fast_motion(even, 6, most, is);
    CHECK_FALSE(c.applied);
    CHECK(c.count < 6);
    // No in-between asked: the whole interval is the span, with its obake.
    const FastMotionResult d = apply_fast_motion(p, 0, lo, is);
    CHECK(d.applied);
    CHECK(d.frames == std::vector<int>{0, 120});
    CHECK(d.obake.size() == 1u);
}

TEST_CASE("is_fast_interval: peak over threshold × the clip's reference speed and over min_speed × H") {
    // Speed rises to 10 at frame 50 of 100; H = 2, so 10 units/s is 5 H/s.
    std::vector<double> speed(101);
    for (int f = 0; f <= 100; ++f) speed[f] = 10.0 * std::exp(-0.01 * (f - 50) * (f - 50));
    FastMotionSettings s;
    s.threshold = 0.75;
    s.min_speed = 1.5;
    CHECK(is_fast_interval(speed, FrameRange{40, 60}, 2.0, s));
    CHECK_FALSE(is_fast_interval(speed, FrameRange{0, 35}, 2.0, s));   // peak 1.05: below 0.75 × 10
    CHECK_FALSE(is_fast_interval(speed, FrameRange{40, 60}, 8.0, s));  // 1.25 H/s: below min_speed
    CHECK_FALSE(is_fast_interval(speed, FrameRange{60, 40}, 2.0, s));  // empty
    CHECK_FALSE(is_fast_interval(speed, FrameRange{90, 101}, 2.0, s)); // outside the clip
}

TEST_CASE("is_fast_interval with the clip's reference given agrees with the one that finds it") {
    std::vector<double> speed(500);
    for (int f = 0; f < 500; ++f) speed[f] = 1.0 + std::sin(0.05 * f) * std::sin(0.0031 * f * f);
    const double peak = fast_reference_speed(speed, FrameRange{0, 499});
    FastMotionSettings s;
    s.min_speed = 0.1;
    int fast = 0;
    for (int a = 0; a + 10 < 500; a += 7) {
        const FrameRange iv{a, a + 10};
        CHECK(is_fast_interval(speed, iv, 1.0, s, peak) == is_fast_interval(speed, iv, 1.0, s));
        fast += is_fast_interval(speed, iv, 1.0, s);
    }
    CHECK(fast > 0);
    CHECK(fast < 70);
}

TEST_CASE("fast_reference_speed: the 99th percentile, so that a glitch frame does not set it") {
    // A burst to 10 over 41 frames in 1000; then one glitch frame of 500.
    std::vector<double> speed(1000);
    for (int f = 0; f < 1000; ++f) speed[f] = 1.0 + 9.0 * std::exp(-0.01 * (f - 500) * (f - 500));
    const double clean = fast_reference_speed(speed, FrameRange{0, 999});
    CHECK(clean > 8.0);
    CHECK(clean <= 10.0);
    FastMotionSettings s;
    s.min_speed = 0.0;
    CHECK(is_fast_interval(speed, FrameRange{480, 520}, 1.0, s));
    speed[100] = 500.0;
    CHECK(fast_reference_speed(speed, FrameRange{0, 999}) == doctest::Approx(clean).epsilon(0.05));
    CHECK(is_fast_interval(speed, FrameRange{480, 520}, 1.0, s));  // with the maximum as reference: not fast
    CHECK(fast_reference_speed(speed, FrameRange{600, 700}) < 1.5);
    CHECK(fast_reference_speed(speed, FrameRange{5, 4}) == 0.0);
}

TEST_CASE("fast_start: a start of the fast rule's own shape, or none") {
    // placement.hpp (private): the span around k_h of least stepped cost whose chord share,
    // with every frame outside it drawn, exceeds the omission share; the other in-betweens
    // evenly spaced before and after it by duration (F4).
    const int N = 120;
    const Positions2D p = whip(N, 0.5);
    detail::PlacementSolver solver(p, {}, CurveType::CatmullRom);
    detail::SpacingRule rule;
    rule.kind = detail::SpacingRule::Kind::Fast;
    rule.fastest = fastest_frame(p);
    for (int n : {2, 5, 9}) {
        CAPTURE(n);
        const std::vector<int> L = solver.fast_start(rule, n, 0.02);
        REQUIRE(static_cast<int>(L.size()) == n + 2);
        CHECK(L.front() == 0);
        CHECK(L.back() == N);
        CHECK(std::is_sorted(L.begin(), L.end()));
        CHECK(std::adjacent_find(L.begin(), L.end()) == L.end());
        // The span is the segment holding k_h; its chord share, with the path outside it
        // drawn frame by frame, exceeds the omission share with the margin.
        const int h = detail::segment_of(L, rule.fastest);
        const int a = L[static_cast<std::size_t>(h)], b = L[static_cast<std::size_t>(h) + 1];
        CHECK(a < rule.fastest);
        CHECK(rule.fastest <= b);
        double share = 0.0;
        for (int j = 0; j < p.num_joints; ++j) {
            double outside = 0.0;
            for (int k = 1; k <= N; ++k)
                if (k <= a || k > b) outside += glm::length(p.at(k, j) - p.at(k - 1, j));
            const double chord = glm::length(p.at(b, j) - p.at(a, j));
            share += chord / (chord + outside) / p.num_joints;
        }
        CHECK(share > 0.5 * 1.02);
        // F4: the in-betweens that do not bound the span split by duration, within one.
        const int inner = n - (a > 0 ? 1 : 0) - (b < N ? 1 : 0);
        const int before = a > 0 ? h - 1 : 0;  // in-betweens strictly before the span
        CHECK(std::abs(before - static_cast<double>(inner) * a / (a + N - b)) <= 1.0);
    }
    // An omission share no span can reach: no start (the caller falls back to even frames).
    rule.omission = 0.999;
    CHECK(solver.fast_start(rule, 5, 0.02).empty());
}
