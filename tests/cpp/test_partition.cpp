// In-between selection (spec §3.4–3.5): Algorithm 1's D, Algorithm 2 with its final pass,
// even spacing and the automatic count, on trajectories constructed here. The properties on
// every interval of the shared captures are in tests/python/test_partition_mocap.py.
#include "monaca/partition.hpp"

#include "monaca/curves.hpp"
#include "monaca/error.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>
#include <string>
#include <vector>

using namespace monaca;

namespace {

const double kPi = std::acos(-1.0);

// A joint accelerating then decelerating along a bent path (ease-in/ease-out, speed peak at
// `peak` · N), a second joint swinging with it, a third that stays still.
Positions2D ease_motion(int N, double peak = 0.5, int joints = 3) {
    Positions2D p(N + 1, joints);
    for (int k = 0; k <= N; ++k) {
        const double u = static_cast<double>(k) / N;
        // Piecewise warp so that the speed peaks at u = peak: progress goes through ½ there.
        const double w = u < peak ? 0.5 * u / peak : 0.5 + 0.5 * (u - peak) / (1.0 - peak);
        const double x = 0.5 * (1.0 - std::cos(kPi * w));  // 0 → 1, fastest at w = ½
        p.at(k, 0) = Vec2(x, 0.2 * std::sin(kPi * x));
        if (joints > 1) p.at(k, 1) = Vec2(0.3 * std::cos(2.0 * x), 0.3 * std::sin(2.0 * x) + 0.5);
        for (int j = 2; j < joints; ++j) p.at(k, j) = Vec2(0.1 * j, -0.3);
    }
    return p;
}

bool strictly_increasing_inside(const std::vector<int>& L, int N) {
    if (L.front() != 0 || L.back() != N) return false;
    for (std::size_t i = 1; i < L.size(); ++i)
        if (L[i] <= L[i - 1]) return false;
    return true;
}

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

TEST_CASE("tsume: C1 and C2 for every count, widest around the speed peak") {
    for (double peak : {0.5, 0.3, 0.75}) {
        const int N = 72;
        const Positions2D p = ease_motion(N, peak);
        for (CurveType type : {CurveType::NaturalCubic, CurveType::CatmullRom, CurveType::Linear}) {
            InbetweenSettings s;
            s.curve = type;
            const std::vector<InbetweenResult> rs = partition_tsume_sequence(p, 20, s);
            REQUIRE(rs.size() == 20u);
            for (const InbetweenResult& r : rs) {
                CAPTURE(peak);
                CAPTURE(to_string(type));
                CAPTURE(r.count);
                CHECK(strictly_increasing_inside(r.frames, N));
                CHECK(static_cast<int>(r.frames.size()) == r.count + 2);
                CHECK(sum(r.distances) == doctest::Approx(1.0));
                CHECK(r.c1);
                CHECK(r.c2);
                CHECK(r.infeasible == Infeasibility::None);
                // k_h's segment contains the step k_h and holds the largest D; the keys'
                // segments are smaller (the spacing shrinks toward the keys).
                const int sh = r.fastest_segment;
                CHECK(r.frames[sh] < r.fastest_frame);
                CHECK(r.fastest_frame <= r.frames[sh + 1]);
                CHECK(r.distances[sh] == *std::max_element(r.distances.begin(), r.distances.end()));
                if (sh != 0) CHECK(r.distances.front() < r.distances[sh]);
                if (sh != r.count) CHECK(r.distances.back() < r.distances[sh]);
            }
            // The fastest step is near the warp's peak.
            CHECK(std::abs(rs[0].fastest_frame - peak * N) <= 2.0);
        }
    }
}

TEST_CASE("tsume n = 1 puts the longer segment on k_h's side") {
    for (double peak : {0.25, 0.4, 0.6, 0.8}) {
        const int N = 60;
        const Positions2D p = ease_motion(N, peak, 2);
        const InbetweenResult r = partition_tsume(p, 1);
        CAPTURE(peak);
        REQUIRE(r.frames.size() == 3u);
        const int other = 1 - r.fastest_segment;
        CHECK(r.distances[r.fastest_segment] > r.distances[other]);
        CHECK(r.frames[r.fastest_segment] < r.fastest_frame);
        CHECK(r.fastest_frame <= r.frames[r.fastest_segment + 1]);
        // The inverse ratio: with the candidate at k_h the halves were d_p, d_q; the chosen
        // frame's shares are close to d_q : d_p.
        const std::vector<double> at_kh = segment_distances(p, {0, r.fastest_frame, N}, CurveType::NaturalCubic);
        CHECK(r.distances[0] == doctest::Approx(at_kh[1]).epsilon(0.1));
    }
}

TEST_CASE("even spacing gives equal D") {
    const int N = 120;
    const Positions2D p = ease_motion(N, 0.4);
    for (int n = 1; n <= 6; ++n) {
        InbetweenSettings s;
        s.spacing = Spacing::Even;
        const InbetweenResult r = partition_even(p, n, s);
        CAPTURE(n);
        CHECK(strictly_increasing_inside(r.frames, N));
        const auto [lo, hi] = std::minmax_element(r.distances.begin(), r.distances.end());
        CHECK(r.even_spread == doctest::Approx(*hi / *lo - 1.0));
        CHECK(r.even_ok == (*hi <= 1.1 * *lo));
        // Within 10% where whole frames allow it (see InbetweenResult::even_resolution).
        const double rho = r.even_resolution;
        CHECK(r.even_spread <= std::max(0.1, (1.0 + rho) / (1.0 - rho) - 1.0));
        if (rho < 0.045) CHECK(r.even_ok);
        MESSAGE("n=" << n << " spread " << r.even_spread << " resolution " << rho);
    }
}

TEST_CASE("termination and results on still, tiny and degenerate intervals") {
    // Still: evenly spaced frames, uniform D, conditions hold, automatic count 0.
    const Positions2D still(31, 3, Vec2(0.2, 0.1));
    const InbetweenResult rs = partition_tsume(still, 4);
    CHECK(rs.still);
    CHECK(rs.frames == std::vector<int>{0, 6, 12, 18, 24, 30});
    CHECK(rs.c1);
    CHECK(rs.c2);
    const InbetweenResult ra = choose_inbetweens(still, 10);
    CHECK(ra.count == 0);
    CHECK(ra.frames == std::vector<int>{0, 30});
    CHECK_FALSE(ra.cap_hit);

    // Tiny intervals: every count up to N − 1.
    for (int N : {1, 2, 3, 4}) {
        const Positions2D p = ease_motion(N, 0.5);
        for (int n = 0; n <= N - 1; ++n) {
            CAPTURE(N);
            CAPTURE(n);
            const InbetweenResult r = partition_tsume(p, n);
            CHECK(strictly_increasing_inside(r.frames, N));
            CHECK(r.count == n);
            if (!(r.c1 && r.c2)) CHECK(r.infeasible == Infeasibility::NoFreedom);
            const InbetweenResult e = partition_even(p, n);
            CHECK(strictly_increasing_inside(e.frames, N));
        }
        const InbetweenResult a = choose_inbetweens(p, -1);
        CHECK(a.count <= std::max(0, N - 1));
    }

    // n = N − 1 fixes every frame: C2 is violated here by the motion itself and reported.
    Positions2D fixed(4, 1);
    fixed.at(0, 0) = Vec2(0.0, 0.0);
    fixed.at(1, 0) = Vec2(1.0, 0.0);   // step 1: the fastest
    fixed.at(2, 0) = Vec2(1.1, 0.0);
    fixed.at(3, 0) = Vec2(2.0, 0.0);   // step 3 is longer than step 2
    InbetweenSettings lin;
    lin.curve = CurveType::Linear;
    const InbetweenResult rf = partition_tsume(fixed, 2, lin);
    CHECK(rf.frames == std::vector<int>{0, 1, 2, 3});
    CHECK_FALSE(rf.c2);
    CHECK(rf.infeasible == Infeasibility::NoFreedom);

    // Degenerate: every joint at the same point, one joint in pure noise.
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.05);
    Positions2D jitter(50, 2, Vec2(0.0));
    for (int k = 0; k < 50; ++k) jitter.at(k, 1) = Vec2(noise(rng), noise(rng));
    for (int n : {1, 5, 20, 48}) {
        const InbetweenResult r = partition_tsume(jitter, n);
        CAPTURE(n);
        CHECK(strictly_increasing_inside(r.frames, 49));
        CHECK(((r.c1 && r.c2) || r.infeasible != Infeasibility::None));
    }
}

TEST_CASE("the final pass restores C2 when the greedy steps leave it broken") {
    // A fast start, then slow drift, then a second, slower burst: the greedy placement
    // breaks C2 for several counts; the final pass must fix it or say why not.
    const int N = 90;
    Positions2D p(N + 1, 2);
    double x = 0.0;
    for (int k = 0; k <= N; ++k) {
        const double v = 0.02 * std::exp(-0.5 * std::pow((k - 20) / 4.0, 2)) +
                         0.012 * std::exp(-0.5 * std::pow((k - 65) / 10.0, 2)) + 0.0005;
        x += k > 0 ? v : 0.0;
        p.at(k, 0) = Vec2(x, 0.1 * std::sin(3.0 * x));
        p.at(k, 1) = Vec2(0.5 * x, 0.2);
    }
    int fixed_by_pass = 0;
    for (const InbetweenResult& r : partition_tsume_sequence(p, 20)) {
        CAPTURE(r.count);
        CHECK(strictly_increasing_inside(r.frames, N));
        CHECK(r.c1);
        CHECK(r.c2);
        if (r.final_moves > 0) ++fixed_by_pass;
        CHECK(r.final_moves <= N * (r.count + 1) * 7);  // bounded: phase 1 plus 6 fallback descents
    }
    MESSAGE("counts the final pass had to fix: " << fixed_by_pass);
}

TEST_CASE("dense counts on capture-like motion: C1/C2 always, deterministic") {
    // The shape of the shared clips' hard cases (issue 4): a 60 fps capture resampled to
    // 120 fps (frame steps in equal pairs), small jitter, a speed that rises and falls, and
    // ends that slow almost to rest; counts up to koma 1 at 24 fps (about N/5), where the final
    // pass needs its constructive phases (2a–2c here; the cases that need 2d are the shared
    // clips' in tests/python/test_partition_mocap.py: no synthetic motion tried needed it).
    const int N = 150, J = 4;
    Positions2D p(N + 1, J);
    for (int j = 0; j < J; ++j) {
        Vec2 at(0.1 * j, 0.0), prev = at;
        for (int k = 0; k <= N; k += 2) {
            const double u = static_cast<double>(k) / N;
            const double speed = 0.004 + 0.02 * std::exp(-std::pow((u - 0.35) / 0.2, 2)) * (1.0 + 0.3 * j);
            const double jitter = 0.25 * std::sin(12.9898 * k + 78.233 * j);  // deterministic noise
            const double angle = 2.0 * u + 0.5 * j + 0.3 * jitter;
            const double rest = std::min(1.0, std::min(k, N - k) / 6.0);  // nearly still ends
            at += rest * speed * (1.0 + jitter) * Vec2(std::cos(angle), std::sin(angle));
            p.at(k, j) = at;
            if (k > 0) p.at(k - 1, j) = 0.5 * (prev + at);  // the resampled in-between frame
            prev = at;
        }
    }
    for (CurveType type : {CurveType::NaturalCubic, CurveType::CatmullRom, CurveType::Linear}) {
        InbetweenSettings s;
        s.curve = type;
        const int top = N / 5 - 1;
        const std::vector<InbetweenResult> rs = partition_tsume_sequence(p, top, s);
        const std::vector<InbetweenResult> again = partition_tsume_sequence(p, top, s);
        int not_found = 0, fallback = 0;
        for (const InbetweenResult& r : rs) {
            CAPTURE(to_string(type));
            CAPTURE(r.count);
            CHECK(strictly_increasing_inside(r.frames, N));
            CHECK(r.frames == again[static_cast<std::size_t>(r.count - 1)].frames);
            CHECK(r.distances == segment_distances(p, r.frames, type));
            bool c1 = false, c2 = false;
            CHECK(spacing_conditions(r.distances, r.fastest_segment, &c1, &c2) == (r.c1 && r.c2));
            CHECK((r.c1 && r.c2) == (r.infeasible == Infeasibility::None));
            // The guarantee, as the mocap test asserts it: never NotFound (n < N − 1 here).
            if (r.infeasible == Infeasibility::NotFound) ++not_found;
            if (r.fallback) ++fallback;
        }
        CAPTURE(to_string(type));
        CHECK(not_found == 0);
        // The motion does exercise the constructive phases (measured: 10, 11 and 17 of the 29
        // counts for natural cubic, Catmull-Rom and linear).
        CHECK(fallback > 0);
    }
}

TEST_CASE("automatic count: DTW threshold, cap and monotonicity") {
    const int N = 96;
    const Positions2D p = ease_motion(N, 0.35);
    InbetweenSettings loose, tight;
    loose.dtw_threshold = 0.02;
    tight.dtw_threshold = 0.001;
    const InbetweenResult a = choose_inbetweens(p, -1, loose);
    const InbetweenResult b = choose_inbetweens(p, -1, tight);
    CHECK(a.count >= 1);
    CHECK(a.count <= b.count);
    CHECK(a.dtw_error <= loose.dtw_threshold);
    CHECK_FALSE(a.cap_hit);
    // Each count below the chosen one was above the threshold.
    for (int n = 1; n < b.count; ++n)
        CHECK(rebuild_error(p, partition_tsume(p, n, tight).frames, tight.curve) > tight.dtw_threshold);
    // The cap: fewer slots than the threshold needs.
    const InbetweenResult c = choose_inbetweens(p, 1, tight);
    CHECK(c.count == 1);
    CHECK(c.cap_hit);
    CHECK(c.dtw_error > tight.dtw_threshold);
    // A fixed count above the slots is clipped and reported.
    InbetweenSettings fixed;
    fixed.count = 5;
    const InbetweenResult d = choose_inbetweens(p, 3, fixed);
    CHECK(d.count == 3);
    CHECK(d.cap_hit);
    // rebuild_error is 0 when every frame is chosen.
    std::vector<int> all(N + 1);
    std::iota(all.begin(), all.end(), 0);
    CHECK(rebuild_error(p, all, CurveType::NaturalCubic) == doctest::Approx(0.0).epsilon(1e-12));
}

TEST_CASE("settings and arguments are validated") {
    const Positions2D p = ease_motion(10);
    CHECK_THROWS_AS(partition_tsume(p, 10), SettingsError);  // n > N − 1
    try {
        partition_tsume(p, 10);
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "inbetweens.count");
        CHECK(std::string(e.what()).find("[0, 9]") != std::string::npos);
    }
    CHECK_THROWS_AS(partition_even(p, -1), SettingsError);
    InbetweenSettings fixed;
    fixed.count = 12;
    CHECK_THROWS_AS(choose_inbetweens(p, -1, fixed), SettingsError);
    InbetweenSettings bad;
    bad.dtw_threshold = 0.0;
    CHECK_THROWS_AS(bad.validate(), SettingsError);
    bad = {};
    bad.max_adjacent_ratio = 0.5;
    CHECK_THROWS_AS(bad.validate(), SettingsError);
    bad = {};
    bad.even_tolerance = 2.0;
    CHECK_THROWS_AS(bad.validate(), SettingsError);
    CHECK_THROWS_AS(partition_tsume(p, 2, {}, {1.0}), SettingsError);          // weights size
    CHECK_THROWS_AS(partition_tsume(p, 2, {}, {}, 11), SettingsError);         // fastest frame
    CHECK_THROWS_AS(segment_distances(p, {0, 5, 5, 10}, CurveType::Linear), SettingsError);
    CHECK_THROWS_AS(segment_distances(p, {1, 10}, CurveType::Linear), SettingsError);
    CHECK_THROWS_AS(partition_tsume(Positions2D(1, 2), 0), SettingsError);     // one frame
    Positions2D nan = ease_motion(10);
    nan.at(3, 1).x = std::nan("");
    CHECK_THROWS_AS(partition_tsume(nan, 2), InputError);
    CHECK(spacing_from_string("even") == Spacing::Even);
    CHECK_THROWS_AS(spacing_from_string("fast"), SettingsError);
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

TEST_CASE("automatic count: its DTW error is rebuild_error's to the last bit") {
    // choose_inbetweens prunes its DTW (cells that cannot be on the optimal path); the error
    // it reports and compares must be exactly the public one, with and without a band.
    for (double peak : {0.3, 0.6}) {
        const Positions2D p = ease_motion(84, peak);
        for (CurveType type : {CurveType::NaturalCubic, CurveType::CatmullRom}) {
            for (int window : {0, 5}) {
                for (double thr : {0.02, 0.004, 0.0008}) {
                    InbetweenSettings s;
                    s.curve = type;
                    s.dtw_window = window;
                    s.dtw_threshold = thr;
                    const InbetweenResult r = choose_inbetweens(p, 12, s);
                    CAPTURE(peak);
                    CAPTURE(window);
                    CAPTURE(thr);
                    CHECK(r.dtw_error == rebuild_error(p, r.frames, type, window));
                    CHECK(r.cap_hit == (r.dtw_error > thr));
                    // The count is the first that reaches the threshold.
                    if (r.count >= 2) {
                        const InbetweenResult prev = partition_tsume(p, r.count - 1, s);
                        CHECK(rebuild_error(p, prev.frames, type, window) > thr);
                    }
                }
            }
        }
    }
}
