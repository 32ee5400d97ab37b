// The in-between solver (partition.hpp, spec §3.5): its conditions on every count, its
// optimality against exhaustive search, its relaxation and its budgets, on trajectories
// constructed here. The shared captures' intervals are tests/python/test_partition_mocap.py's;
// the hard intervals exported from them are tests/python/test_partition_fixtures.py's.
#include "monaca/partition.hpp"

#include "monaca/curves.hpp"
#include "monaca/error.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <random>
#include <string>
#include <vector>

#include "test_helpers.hpp"

using namespace monaca;
using monaca_test::ease_motion;

namespace {

// A smooth random path for `joints` joints: speed a sum of bumps, heading drifting.
Positions2D random_motion(int N, int joints, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    Positions2D p(N + 1, joints);
    for (int j = 0; j < joints; ++j) {
        const double c1 = u(rng), c2 = u(rng), h0 = 6.0 * u(rng), turn = 2.0 * u(rng) - 1.0;
        Vec2 at(u(rng), u(rng));
        for (int k = 0; k <= N; ++k) {
            const double t = static_cast<double>(k) / N;
            const double speed = 0.002 + 0.03 * std::exp(-std::pow((t - c1) / 0.15, 2)) +
                                 0.015 * std::exp(-std::pow((t - c2) / 0.1, 2));
            const double heading = h0 + turn * 3.0 * t;
            if (k > 0) at += speed * Vec2(std::cos(heading), std::sin(heading));
            p.at(k, j) = at;
        }
    }
    return p;
}

bool valid_frames(const std::vector<int>& L, int N) {
    if (L.size() < 2 || L.front() != 0 || L.back() != N) return false;
    for (std::size_t i = 1; i < L.size(); ++i)
        if (L[i] <= L[i - 1]) return false;
    return true;
}

double sum(const std::vector<double>& v) { return std::accumulate(v.begin(), v.end(), 0.0); }

// The tsume conditions on D, written out here independently of the core: unimodal at the
// segment containing k_h, adjacent ratios within r.
bool tsume_ok(const std::vector<double>& D, const std::vector<int>& L, int kh, double r) {
    int h = 0;
    while (h + 1 < static_cast<int>(D.size()) && L[static_cast<std::size_t>(h) + 1] < kh) ++h;
    for (int s = 0; s < h; ++s)
        if (D[s] > D[s + 1] + 1e-12) return false;
    for (int s = h + 1; s < static_cast<int>(D.size()); ++s)
        if (D[s] > D[s - 1] + 1e-12) return false;
    for (std::size_t s = 0; s + 1 < D.size(); ++s) {
        const double lo = std::min(D[s], D[s + 1]), hi = std::max(D[s], D[s + 1]);
        if (hi > r * lo * (1.0 + 1e-9) && hi > 1e-12) return false;
    }
    return true;
}

// The objective, written out: every frame's squared distance (all joints) to the drawing at
// the nearer end of its segment in source time (the earlier one at a tie, as mid = ⌊(i+j)/2⌋).
double stepped_cost(const Positions2D& p, const std::vector<int>& L) {
    double cost = 0.0;
    for (std::size_t s = 0; s + 1 < L.size(); ++s) {
        const int a = L[s], b = L[s + 1], mid = (a + b) / 2;
        for (int k = a + 1; k < b; ++k) {
            const int c = k <= mid ? a : b;
            for (int j = 0; j < p.num_joints; ++j) {
                const Vec2 d = p.at(k, j) - p.at(c, j);
                cost += glm::dot(d, d);
            }
        }
    }
    return cost;
}

double cost_of(const InbetweenResult& r, const Positions2D& p) {
    return r.stepped_error * r.stepped_error * p.num_frames * p.num_joints;
}

// Every placement of n in-betweens in 1..N−1 (lexicographic), calling f(frames).
template <class F>
void each_placement(int N, int n, F f) {
    std::vector<int> L(static_cast<std::size_t>(n) + 2);
    L.front() = 0;
    L.back() = N;
    std::vector<int> idx(static_cast<std::size_t>(n));
    std::iota(idx.begin(), idx.end(), 1);
    while (true) {
        for (int i = 0; i < n; ++i) L[static_cast<std::size_t>(i) + 1] = idx[static_cast<std::size_t>(i)];
        f(L);
        int i = n - 1;
        while (i >= 0 && idx[static_cast<std::size_t>(i)] == N - n + i) --i;
        if (i < 0) return;
        ++idx[static_cast<std::size_t>(i)];
        for (int k = i + 1; k < n; ++k) idx[static_cast<std::size_t>(k)] = idx[static_cast<std::size_t>(k) - 1] + 1;
    }
}

// The least stepped cost over every placement of n whose exact D meets the tsume
// conditions; +inf when none does.
double exhaustive_optimum(const Positions2D& p, int n, CurveType curve, int kh, double r) {
    double best = std::numeric_limits<double>::infinity();
    each_placement(p.num_frames - 1, n, [&](const std::vector<int>& L) {
        const double c = stepped_cost(p, L);
        if (c >= best) return;
        if (tsume_ok(segment_distances(p, L, curve), L, kh, r)) best = c;
    });
    return best;
}

}  // namespace

TEST_CASE("tsume: C1, C2 and the not-extreme bound for every count, widest around the speed peak") {
    for (double peak : {0.5, 0.3, 0.75}) {
        const int N = 72;
        const Positions2D p = ease_motion(N, peak);
        for (CurveType type : {CurveType::NaturalCubic, CurveType::CatmullRom, CurveType::Linear}) {
            InbetweenSettings s;
            s.curve = type;
            for (int n = 1; n <= 20; ++n) {
                const InbetweenResult r = partition_tsume(p, n, s);
                CAPTURE(peak);
                CAPTURE(to_string(type));
                CAPTURE(n);
                REQUIRE(valid_frames(r.frames, N));
                CHECK(r.count == n);
                CHECK(r.requested == n);
                CHECK(r.relaxation == Relaxation::None);
                CHECK(sum(r.distances) == doctest::Approx(1.0));
                CHECK(r.distances == segment_distances(p, r.frames, type));
                CHECK(r.c1);
                CHECK(r.c2);
                CHECK(r.ratio_ok);
                CHECK(r.adjacent_ratio <= 3.0 * (1.0 + 1e-9));
                CHECK(tsume_ok(r.distances, r.frames, r.fastest_frame, 3.0));
                CHECK(cost_of(r, p) == doctest::Approx(stepped_cost(p, r.frames)).epsilon(1e-9));
                // The segment containing the step k_h is the largest; the keys' are smaller.
                const int sh = r.fastest_segment;
                CHECK(r.frames[sh] < r.fastest_frame);
                CHECK(r.fastest_frame <= r.frames[sh + 1]);
                CHECK(r.distances[sh] + 1e-12 >= *std::max_element(r.distances.begin(), r.distances.end()));
                if (n >= 2 && sh != 0) CHECK(r.distances.front() < r.distances[sh]);
                if (n >= 2 && sh != n) CHECK(r.distances.back() < r.distances[sh]);
            }
        }
    }
}

TEST_CASE("tsume is the exact optimum: one joint, linear curves, against exhaustive search") {
    // With one joint and straight segments, D of a segment is its chord over the sum of the
    // chords: the solver's surrogate has the same order and the same ratios, so the programme
    // is exact, and the exhaustive search's optimum must be met to rounding. Infeasible
    // counts must be relaxed, never returned.
    InbetweenSettings s;
    s.curve = CurveType::Linear;
    int compared = 0, infeasible = 0;
    for (unsigned seed = 1; seed <= 12; ++seed) {
        const int N = 12 + static_cast<int>(seed % 5);
        const Positions2D p = random_motion(N, 1, seed);
        const int kh = fastest_frame(p);
        for (int n = 1; n <= 4; ++n) {
            CAPTURE(seed);
            CAPTURE(n);
            const double best = exhaustive_optimum(p, n, CurveType::Linear, kh, s.max_adjacent_ratio);
            const InbetweenResult r = partition_tsume(p, n, s);
            CHECK(tsume_ok(r.distances, r.frames, kh, s.max_adjacent_ratio));
            if (best == std::numeric_limits<double>::infinity()) {
                ++infeasible;
                CHECK(r.count < n);
                CHECK(r.relaxation == Relaxation::Fewer);
                continue;
            }
            ++compared;
            CHECK(r.relaxation == Relaxation::None);
            CHECK(r.count == n);
            // Float tables: the optimum to 1e-5 relative.
            CHECK(cost_of(r, p) <= best * (1.0 + 1e-5) + 1e-12);
        }
    }
    CHECK(compared >= 40);
    MESSAGE("exhaustive comparisons: " << compared << ", infeasible counts: " << infeasible);
}

TEST_CASE("tsume on several joints and Catmull-Rom: the verdict holds, the cost near the exhaustive optimum") {
    // Here the surrogate (chords) only approximates the exact D, so the programme is exact on
    // the surrogate; its result must meet the exact conditions, and its cost is compared
    // with the exhaustive optimum over the exact D.
    InbetweenSettings s;
    double worst = 1.0;
    int compared = 0;
    for (unsigned seed = 20; seed < 30; ++seed) {
        const int N = 14;
        const Positions2D p = random_motion(N, 3, seed);
        const int kh = fastest_frame(p);
        for (int n = 1; n <= 3; ++n) {
            CAPTURE(seed);
            CAPTURE(n);
            const InbetweenResult r = partition_tsume(p, n, s);
            CHECK(tsume_ok(r.distances, r.frames, kh, s.max_adjacent_ratio));
            const double best = exhaustive_optimum(p, n, CurveType::CatmullRom, kh, s.max_adjacent_ratio);
            if (best == std::numeric_limits<double>::infinity() || r.count != n) continue;
            ++compared;
            worst = std::max(worst, cost_of(r, p) / best);
        }
    }
    MESSAGE("Catmull-Rom, 3 joints: worst cost / exhaustive optimum " << worst << " over " << compared);
    CHECK(compared >= 20);
    CHECK(worst <= 1.25);
}

TEST_CASE("even spacing: equal D as far as whole frames allow, against exhaustive search") {
    const int N = 120;
    const Positions2D p = ease_motion(N, 0.4);
    for (int n = 1; n <= 10; ++n) {
        const InbetweenResult r = partition_even(p, n);
        CAPTURE(n);
        CHECK(valid_frames(r.frames, N));
        CHECK(r.spacing == Spacing::Even);
        CHECK(r.count == n);
        const auto [lo, hi] = std::minmax_element(r.distances.begin(), r.distances.end());
        CHECK(r.even_spread == doctest::Approx(*hi / *lo - 1.0));
        CHECK(r.even_ok == (*hi <= 1.1 * *lo));
        if (n > 3) continue;
        // The least spread over every placement (exact D), and ours within 1% of it.
        double best = std::numeric_limits<double>::infinity();
        each_placement(N, n, [&](const std::vector<int>& L) {
            const std::vector<double> D = segment_distances(p, L, CurveType::CatmullRom);
            const auto [a, b] = std::minmax_element(D.begin(), D.end());
            best = std::min(best, *b / *a - 1.0);
        });
        MESSAGE("n = " << n << ": spread " << r.even_spread << ", exhaustive optimum " << best);
        CHECK(r.even_spread <= best + 0.01);
    }
}

TEST_CASE("relaxation: fewer in-betweens when no placement of the count meets the conditions") {
    // n = N − 1 fixes every frame, and this motion breaks C2 there (step 3 outgrows step 2
    // after the fastest step 1): the solver places fewer and says so.
    Positions2D fixed(4, 1);
    fixed.at(0, 0) = Vec2(0.0, 0.0);
    fixed.at(1, 0) = Vec2(1.0, 0.0);
    fixed.at(2, 0) = Vec2(1.1, 0.0);
    fixed.at(3, 0) = Vec2(2.0, 0.0);
    InbetweenSettings lin;
    lin.curve = CurveType::Linear;
    const InbetweenResult r = partition_tsume(fixed, 2, lin);
    CHECK(r.requested == 2);
    CHECK(r.count < 2);
    CHECK(r.relaxation == Relaxation::Fewer);
    CHECK(r.c1);
    CHECK(r.c2);
    CHECK(r.ratio_ok);
    CHECK(std::string(to_string(r.relaxation)) == "fewer");
}

TEST_CASE("long intervals and many in-betweens stay within the budgets") {
    // 4,000 frames (33 s at 120 fps) with 200 in-betweens: far beyond the exact programme's
    // budget, so the candidates are a grid and a refinement; the conditions still hold (or the
    // count is relaxed with a reason), and the run is bounded (no timing: the budgets bound
    // the states, this checks that the grid was used).
    const int N = 4000;
    const Positions2D p = ease_motion(N, 0.4);
    const InbetweenResult r = partition_tsume(p, 200);
    CHECK(valid_frames(r.frames, N));
    CHECK(r.grid > 1);
    CHECK(r.c1);
    CHECK(r.c2);
    CHECK(r.ratio_ok);
    CHECK((r.count == 200) == (r.relaxation == Relaxation::None));
    MESSAGE("N = 4000, n = 200: grid " << r.grid << ", band " << r.band << ", passes " << r.passes << ", count "
                                        << r.count << " (" << to_string(r.relaxation) << ")");
}

TEST_CASE("deterministic, and still, tiny and degenerate intervals") {
    const Positions2D e = ease_motion(90, 0.35);
    for (int n : {3, 11}) CHECK(partition_tsume(e, n).frames == partition_tsume(e, n).frames);

    // Still: evenly spaced frames, uniform D, conditions hold.
    const Positions2D still(31, 3, Vec2(0.2, 0.1));
    const InbetweenResult rs = partition_tsume(still, 4);
    CHECK(rs.still);
    CHECK(rs.frames == std::vector<int>{0, 6, 12, 18, 24, 30});
    CHECK(rs.c1);
    CHECK(rs.c2);

    // Tiny intervals: every count up to N − 1, valid frames, conditions or a relaxation.
    for (int N : {1, 2, 3, 4}) {
        const Positions2D p = ease_motion(N, 0.5);
        for (int n = 0; n <= N - 1; ++n) {
            CAPTURE(N);
            CAPTURE(n);
            const InbetweenResult r = partition_tsume(p, n);
            CHECK(valid_frames(r.frames, N));
            CHECK((r.count == n || r.relaxation != Relaxation::None));
            CHECK(r.c1);
            CHECK(r.c2);
            const InbetweenResult ev = partition_even(p, n);
            CHECK(valid_frames(ev.frames, N));
            CHECK(ev.count == n);
        }
    }

    // Degenerate: one joint fixed, one in pure noise.
    std::mt19937 rng(3);
    std::normal_distribution<double> noise(0.0, 0.05);
    Positions2D jitter(50, 2, Vec2(0.0));
    for (int k = 0; k < 50; ++k) jitter.at(k, 1) = Vec2(noise(rng), noise(rng));
    for (int n : {1, 5, 20, 48}) {
        const InbetweenResult r = partition_tsume(jitter, n);
        CAPTURE(n);
        CHECK(valid_frames(r.frames, 49));
        CHECK(r.c1);
        CHECK(r.c2);
        CHECK(r.ratio_ok);
    }
}

TEST_CASE("measure_inbetweens reports a given placement") {
    const Positions2D p = ease_motion(60, 0.4);
    const std::vector<int> L{0, 10, 25, 33, 48, 60};
    const InbetweenResult r = measure_inbetweens(p, L);
    CHECK(r.frames == L);
    CHECK(r.count == 4);
    CHECK(r.distances == segment_distances(p, L, CurveType::CatmullRom));
    CHECK(r.adjacent_ratio == adjacent_ratio(r.distances));
    CHECK(cost_of(r, p) == doctest::Approx(stepped_cost(p, L)).epsilon(1e-9));
    bool c1 = false, c2 = false;
    spacing_conditions(r.distances, r.fastest_segment, &c1, &c2);
    CHECK(r.c1 == c1);
    CHECK(r.c2 == c2);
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
    InbetweenSettings bad;
    bad.dtw_threshold = 0.0;
    CHECK_THROWS_AS(bad.validate(), SettingsError);
    bad = {};
    bad.max_adjacent_ratio = 0.5;
    CHECK_THROWS_AS(bad.validate(), SettingsError);
    bad = {};
    bad.even_tolerance = 2.0;
    CHECK_THROWS_AS(bad.validate(), SettingsError);
    CHECK_THROWS_AS(partition_tsume(p, 2, {}, {1.0}), SettingsError);   // weights size
    CHECK_THROWS_AS(partition_tsume(p, 2, {}, {}, 11), SettingsError);  // fastest frame
    CHECK_THROWS_AS(measure_inbetweens(p, {0, 5, 5, 10}), SettingsError);
    CHECK_THROWS_AS(partition_tsume(Positions2D(1, 2), 0), SettingsError);  // one frame
    Positions2D nan = ease_motion(10);
    nan.at(3, 1).x = std::nan("");
    CHECK_THROWS_AS(partition_tsume(nan, 2), InputError);
    CHECK(spacing_from_string("even") == Spacing::Even);
    CHECK_THROWS_AS(spacing_from_string("fast"), SettingsError);
}
