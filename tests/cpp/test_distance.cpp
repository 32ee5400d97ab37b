// Algorithm 1 (distance.hpp, spec §3.4): D against Curve2D's segment lengths, the joint
// weighting, the fastest frame, the adjacent ratio. The solver's tests are test_partition.cpp.
#include "monaca/distance.hpp"

#include "monaca/curves.hpp"
#include "monaca/error.hpp"

#include "kernel.hpp"  // private: first_identical_joint, JointCurves

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <vector>

#include "test_helpers.hpp"

using namespace monaca;
using monaca_test::ease_motion;

namespace {

const double kPi = std::acos(-1.0);

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

}  // namespace

// Joint j's segment lengths through frames L by curves.hpp (checked against scipy / splines
// elsewhere): the reference the core's D is compared with.
static std::vector<double> curve_lengths(const Positions2D& p, const std::vector<int>& L, int j, CurveType type) {
    std::vector<double> knots;
    std::vector<Vec2> pts;
    for (int f : L) {
        knots.push_back(f);
        pts.push_back(p.at(f, j));
    }
    return Curve2D(type, knots, pts).segment_lengths();
}

TEST_CASE("D matches Curve2D's segment lengths (Algorithm 1)") {
    std::mt19937 rng(7);
    std::normal_distribution<double> noise(0.0, 0.01);
    const int N = 40;
    Positions2D p = ease_motion(N, 0.4, 4);
    for (int k = 0; k <= N; ++k) p.at(k, 3) = Vec2(noise(rng), 0.5 * k / N + noise(rng));
    const std::vector<int> L = {0, 5, 13, 20, 31, 40};
    const std::vector<double> W = {1.0, 0.5, 2.0, 0.7};
    for (CurveType type : {CurveType::NaturalCubic, CurveType::CatmullRom, CurveType::Linear}) {
        CAPTURE(to_string(type));
        // Reference: the curves of curves.hpp (checked against scipy / splines elsewhere),
        // joint 2 left out because it does not move.
        std::vector<double> ref(L.size() - 1, 0.0);
        double wsum = 0.0;
        for (int j : {0, 1, 3}) {
            const std::vector<double> len = curve_lengths(p, L, j, type);
            for (std::size_t s = 0; s < len.size(); ++s) ref[s] += W[j] * len[s] / sum(len);
            wsum += W[j];
        }
        const std::vector<double> D = segment_distances(p, L, type, W);
        REQUIRE(D.size() == ref.size());
        CHECK(sum(D) == doctest::Approx(1.0).epsilon(1e-12));
        for (std::size_t s = 0; s < D.size(); ++s) CHECK(D[s] == doctest::Approx(ref[s] / wsum).epsilon(1e-9));
    }
}

TEST_CASE("D: still joints are left out, a still interval is uniform") {
    Positions2D still(11, 2, Vec2(0.3, 0.4));
    const std::vector<double> D = segment_distances(still, {0, 2, 10}, CurveType::NaturalCubic);
    CHECK(D[0] == doctest::Approx(0.5));
    CHECK(D[1] == doctest::Approx(0.5));
    // A joint that moves out and back so that its points at the chosen frames coincide has
    // no defined R_j and is left out: D comes from the other joint alone.
    Positions2D p(11, 2);
    for (int k = 0; k <= 10; ++k) {
        p.at(k, 0) = Vec2(std::sin(kPi * k / 5.0), 0.0);  // 0 at frames 0, 5, 10
        p.at(k, 1) = Vec2(0.1 * k * k, 0.0);
    }
    const std::vector<double> both = segment_distances(p, {0, 5, 10}, CurveType::Linear);
    const std::vector<double> alone = segment_distances(p, {0, 5, 10}, CurveType::Linear, {0.0, 1.0});
    CHECK(both[0] == doctest::Approx(alone[0]));
    CHECK(both[0] == doctest::Approx(0.25));  // 2.5 of 10 for x = 0.1 k²
}

TEST_CASE("joint entropy and weights (spec §3.4 decision)") {
    const int F = 101;
    Positions2D clip(F, 3);
    for (int k = 0; k < F; ++k) {
        clip.at(k, 0) = Vec2(0.01 * k, 0.0);                        // constant speed
        clip.at(k, 1) = Vec2(k >= 40 && k < 50 ? 0.1 * (k - 40) : (k >= 50 ? 1.0 : 0.0), 0.0);  // one burst
        clip.at(k, 2) = Vec2(1.0, 1.0);                             // never moves
    }
    const std::vector<double> H = joint_entropy(clip);
    CHECK(H[0] == doctest::Approx(1.0));
    CHECK(H[1] == doctest::Approx(std::log(10.0) / std::log(100.0)));  // 10 equal steps of 100
    CHECK(H[2] == 1.0);
    const JointWeighting w = joint_weighting(clip, {0, 50, 100});
    CHECK(w.mean_interval_path[0] == doctest::Approx(0.5));
    CHECK(w.mean_interval_path[1] == doctest::Approx(0.5));
    // Interval [0, 50]: joint 1 has all its path there (A = 2), joint 0 its mean (A = 1).
    Positions2D first(51, 3);
    for (int k = 0; k <= 50; ++k)
        for (int j = 0; j < 3; ++j) first.at(k, j) = clip.at(k, j);
    const std::vector<double> W = joint_weights(first, w);
    CHECK(W[0] == doctest::Approx(1.0));
    CHECK(W[1] == doctest::Approx(std::pow(2.0, 1.0 - H[1])));
    CHECK(W[2] == 0.0);
    CHECK_THROWS_AS(joint_weighting(clip, {0}), SettingsError);
    CHECK_THROWS_AS(joint_weighting(clip, {0, 200}), SettingsError);
    CHECK_THROWS_AS(joint_weights(first, JointWeighting{{1.0}, {1.0}}), SettingsError);
}

TEST_CASE("fastest frame is the step of maximum weighted speed") {
    Positions2D p(21, 2, Vec2(0.0));
    for (int k = 0; k <= 20; ++k) p.at(k, 0) = Vec2(k <= 7 ? 0.01 * k : 0.07 + 0.05 * (k - 7) * (k <= 8) + 0.05 * (k > 8) + 0.01 * std::max(0, k - 8), 0.0);
    CHECK(fastest_frame(p) == 8);  // the step 7 → 8 is the long one
    const std::vector<double> s = interval_speed(p);
    CHECK(s[0] == s[1]);
    CHECK(fastest_frame(Positions2D(5, 2, Vec2(1.0))) == 1);  // still: step 1
}

TEST_CASE("segment lengths stay accurate where a joint turns back (error-bounded quadrature)") {
    // Joint 0 moves out and back inside one segment (its speed touches zero there), joint 1
    // nearly stops inside another, joint 2 runs a smooth arc: D equals Curve2D's lengths.
    const int N = 60;
    Positions2D p(N + 1, 3);
    for (int k = 0; k <= N; ++k) {
        const double t = static_cast<double>(k) / N;
        p.at(k, 0) = Vec2(std::sin(2.0 * kPi * t), 0.1 * t);
        p.at(k, 1) = Vec2(std::pow(t - 0.5, 3) * 8.0, 0.2 * std::cos(kPi * t));
        p.at(k, 2) = Vec2(std::cos(0.5 * kPi * t), std::sin(0.5 * kPi * t));
    }
    for (CurveType type : {CurveType::NaturalCubic, CurveType::CatmullRom}) {
        for (const std::vector<int>& L : {std::vector<int>{0, 30, 60}, std::vector<int>{0, 7, 22, 38, 51, 60},
                                          std::vector<int>{0, 1, 2, 58, 59, 60}}) {
            CAPTURE(to_string(type));
            std::vector<double> ref(L.size() - 1, 0.0);
            for (int j = 0; j < 3; ++j) {
                const std::vector<double> len = curve_lengths(p, L, j, type);
                for (std::size_t s = 0; s < len.size(); ++s) ref[s] += len[s] / sum(len) / 3.0;
            }
            const std::vector<double> D = segment_distances(p, L, type);
            for (std::size_t s = 0; s < D.size(); ++s) CHECK(D[s] == doctest::Approx(ref[s]).epsilon(1e-10));
        }
    }
}

TEST_CASE("cubic_speeds: the batched integrand is the scalar |c1 + 2 c2 s + 3 c3 s²| to the bit") {
    // cubic.hpp (private) evaluates 2D speeds two at a time where SSE2 is; the exact D, the
    // public Curve's lengths and the scalar build (MONACA_NO_SIMD) must agree to the bit.
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> coef(-3.0, 3.0), param(0.0, 1.0);
    for (int trial = 0; trial < 200; ++trial) {
        detail::Cubic<Vec2> c{{coef(rng), coef(rng)}, {coef(rng), coef(rng)}, {coef(rng), coef(rng)},
                              {coef(rng), coef(rng)}};
        if (trial % 10 == 0) c.c1 = Vec2(0.0);  // a speed that touches zero at s = 0
        double s[15], out[15];
        for (double& x : s) x = param(rng);
        s[0] = 0.0;
        s[14] = 1.0;
        const int n = 1 + trial % 15;  // odd and even counts
        detail::cubic_speeds(c, s, out, n);
        for (int i = 0; i < n; ++i) {
            const double t = s[i];
            const Vec2 v = c.c1 + t * (2.0 * c.c2 + 3.0 * t * c.c3);
            CHECK(out[i] == std::sqrt(v.x * v.x + v.y * v.y));
        }
    }
}

TEST_CASE("adjacent_ratio: the not-extreme measure of Eq. (2)") {
    CHECK(adjacent_ratio({}) == 1.0);
    CHECK(adjacent_ratio({1.0}) == 1.0);
    CHECK(adjacent_ratio({0.2, 0.6, 0.2}) == doctest::Approx(3.0));
    CHECK(adjacent_ratio({0.1, 0.15, 0.75}) == doctest::Approx(5.0));
    CHECK(adjacent_ratio({0.0, 0.0, 1.0}) == std::numeric_limits<double>::infinity());
    CHECK(adjacent_ratio({0.0, 0.0}) == 1.0);  // two still segments count as equal
}

// kernel.hpp (private): joints whose trajectories are the same to the bit share one curve; the
// exact D then integrates each trajectory once and copies it. A copy must give the lengths its
// own curve gives, also when the first joint of its class is left out (W = 0), and one bit of
// difference keeps two joints apart.
TEST_CASE("identical trajectories: found to the bit, their lengths computed once and equal") {
    const int N = 40;
    Positions2D p(N + 1, 5);
    for (int k = 0; k <= N; ++k) {
        const double t = static_cast<double>(k) / N;
        p.at(k, 0) = Vec2(std::sin(3.0 * t), t * t);
        p.at(k, 1) = Vec2(t, std::cos(2.0 * t));
        p.at(k, 2) = p.at(k, 0);
        p.at(k, 3) = p.at(k, 1);
        p.at(k, 4) = p.at(k, 0);
    }
    p.at(N, 4).x = std::nextafter(p.at(N, 4).x, 2.0);  // one bit from joint 0
    CHECK(detail::first_identical_joint(p) == std::vector<int>{0, 1, 0, 1, 4});

    const std::vector<int> frames{0, 7, 19, 26, 40};
    for (CurveType curve : {CurveType::CatmullRom, CurveType::NaturalCubic, CurveType::Linear}) {
        const std::vector<double> W{0.0, 1.0, 2.0, 0.5, 1.0};  // joint 0, its class's first, left out
        std::vector<double> all;
        detail::JointCurves(p, curve).lengths(frames, W, all);
        const std::size_t m = frames.size() - 1;
        for (int j = 1; j < 5; ++j) {
            Positions2D alone(N + 1, 1);
            for (int k = 0; k <= N; ++k) alone.at(k, 0) = p.at(k, j);
            std::vector<double> own;
            detail::JointCurves(alone, curve).lengths(frames, {}, own);
            for (std::size_t s = 0; s < m; ++s) CHECK(all[static_cast<std::size_t>(j) * m + s] == own[s]);
        }
        for (std::size_t s = 0; s < m; ++s) CHECK(all[s] == 0.0);  // W_0 = 0: not computed
    }
}

// JointCurves::lengths takes the segments its last call's placement shares with this one
// (same knots around them) from that call: the lengths must be a fresh object's, to the bit,
// whichever knots moved, for every curve (the natural cubic's are global: never shared).
TEST_CASE("lengths of a placement sharing segments with the previous one: a fresh computation's, to the bit") {
    const int N = 60, J = 3;
    Positions2D p(N + 1, J);
    for (int k = 0; k <= N; ++k)
        for (int j = 0; j < J; ++j) {
            const double t = static_cast<double>(k) / N;
            p.at(k, j) = Vec2(std::sin((2.0 + j) * t) + 0.1 * j, std::cos(3.0 * t * t) * (1.0 + 0.3 * j));
        }
    const std::vector<std::vector<int>> placements{
        {0, 10, 20, 30, 40, 50, 60}, {0, 10, 20, 31, 40, 50, 60}, {0, 11, 20, 31, 40, 50, 60},
        {0, 11, 20, 31, 40, 50, 59, 60}, {0, 11, 20, 31, 40, 50, 59, 60}, {0, 60}, {0, 30, 60}, {0, 30, 45, 60}};
    const std::vector<double> W{1.0, 0.0, 2.0};
    for (CurveType curve : {CurveType::CatmullRom, CurveType::NaturalCubic, CurveType::Linear}) {
        detail::JointCurves reused(p, curve);
        for (const std::vector<int>& frames : placements) {
            std::vector<double> a, b;
            reused.lengths(frames, W, a);
            detail::JointCurves(p, curve).lengths(frames, W, b);
            CHECK(a == b);
        }
        std::vector<double> a, b;  // other weights: nothing taken from the call before
        reused.lengths(placements[0], {}, a);
        detail::JointCurves(p, curve).lengths(placements[0], {}, b);
        CHECK(a == b);
    }
}
