// Baselines (spec §4): DS spacing, and the two dynamic programmes against brute force over
// every subset of in-between frames (n ≤ 3, intervals of up to 25 frames, random motions),
// plus hand-computed cases that pin down the definitions (line, not segment; no frame
// normalization; keys fixed; tie rule).
#include "monaca/baselines.hpp"
#include "monaca/error.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <vector>

using namespace monaca;

namespace {

/// A frames × joints × dim array backed by a vector, with a PoseView over it.
struct Array {
    int frames, joints, dim;
    std::vector<double> v;
    Array(int f, int j, int d) : frames(f), joints(j), dim(d), v(static_cast<std::size_t>(f * j * d), 0.0) {}
    double& at(int f, int j, int c) { return v[static_cast<std::size_t>((f * joints + j) * dim + c)]; }
    PoseView view() const { return {v.data(), frames, joints, dim}; }
};

/// A random walk per joint coordinate (steps in [−1, 1]) around `offset`: motion-like data
/// on which ties between different selections have probability zero.
Array random_motion(std::mt19937& rng, int frames, int joints, int dim, double offset = 0.0) {
    std::uniform_real_distribution<double> step(-1.0, 1.0);
    Array a(frames, joints, dim);
    for (int j = 0; j < joints; ++j)
        for (int c = 0; c < dim; ++c) {
            double x = offset + 5.0 * step(rng);
            for (int f = 0; f < frames; ++f) {
                x += step(rng);
                a.at(f, j, c) = x;
            }
        }
    return a;
}

/// Calls visit(frames) for every selection first < i_1 < … < i_n < last (ends included).
void for_each_selection(int first, int last, int n, const std::function<void(const std::vector<int>&)>& visit) {
    std::vector<int> sel(static_cast<std::size_t>(n) + 2);
    sel.front() = first;
    sel.back() = last;
    std::function<void(int, int)> rec = [&](int slot, int lo) {
        if (slot > n) {
            visit(sel);
            return;
        }
        // Leave room for the remaining n − slot frames before `last`.
        for (int f = lo; f <= last - 1 - (n - slot); ++f) {
            sel[static_cast<std::size_t>(slot)] = f;
            rec(slot + 1, f + 1);
        }
    };
    rec(1, first + 1);
}

struct Brute {
    double best;
    double runner_up;  // the best value of any other selection
    std::vector<int> frames;
};

/// Exhaustive optimum of `objective` (maximize or minimize) and the runner-up's value.
Brute brute_force(int first, int last, int n, bool maximize,
                  const std::function<double(const std::vector<int>&)>& objective) {
    const double worst = maximize ? -INFINITY : INFINITY;
    Brute b{worst, worst, {}};
    const auto better = [&](double x, double y) { return maximize ? x > y : x < y; };
    for_each_selection(first, last, n, [&](const std::vector<int>& sel) {
        const double v = objective(sel);
        if (better(v, b.best)) {
            b.runner_up = b.best;
            b.best = v;
            b.frames = sel;
        } else if (better(v, b.runner_up)) {
            b.runner_up = v;
        }
    });
    return b;
}

}  // namespace

TEST_CASE("downsample_frames: distinct, strictly inside, nearest to the even times") {
    CHECK(downsample_frames(0, 10, 4) == std::vector<int>{2, 4, 6, 8});
    CHECK(downsample_frames(0, 9, 2) == std::vector<int>{3, 6});
    // 12.5, 15, 17.5: halves round up.
    CHECK(downsample_frames(10, 20, 3) == std::vector<int>{13, 15, 18});
    CHECK(downsample_frames(5, 6, 0).empty());
    CHECK(downsample_frames(5, 9, 3) == std::vector<int>{6, 7, 8});  // every inner frame
    // Exact integer arithmetic far from small numbers (i·N would overflow 32 bits).
    CHECK(downsample_frames(0, 2000000000, 3) ==
          std::vector<int>{500000000, 1000000000, 1500000000});
    CHECK(downsample_frames(1, 2000000000, 1) == std::vector<int>{1000000001});  // 1000000000.5 up

    for (int first : {0, 7, 1000}) {
        for (int N = 1; N <= 60; ++N) {
            for (int n = 0; n <= N - 1; ++n) {
                const std::vector<int> f = downsample_frames(first, first + N, n);
                REQUIRE(static_cast<int>(f.size()) == n);
                const double step = static_cast<double>(N) / (n + 1);
                int prev = first;
                for (int i = 0; i < n; ++i) {
                    // |f − first − (i + 1)·N/(n + 1)| ≤ 1/2, in integers (exact at the halves).
                    const long dev = 2L * (n + 1) * (f[static_cast<std::size_t>(i)] - first) -
                                     2L * (i + 1) * N;
                    CHECK(std::abs(dev) <= n + 1);
                    CHECK(f[static_cast<std::size_t>(i)] > prev);  // distinct, increasing
                    prev = f[static_cast<std::size_t>(i)];
                }
                CHECK(prev < first + N);  // strictly inside
                // Evenly spread: every gap (ends included) is floor or ceil of N / (n + 1).
                std::vector<int> all{first};
                all.insert(all.end(), f.begin(), f.end());
                all.push_back(first + N);
                for (std::size_t s = 1; s < all.size(); ++s) {
                    const int gap = all[s] - all[s - 1];
                    CHECK(gap >= static_cast<int>(std::floor(step)));
                    CHECK(gap <= static_cast<int>(std::ceil(step)));
                }
            }
        }
    }
    CHECK_THROWS_AS(downsample_frames(0, 10, 10), SettingsError);
    CHECK_THROWS_AS(downsample_frames(0, 10, -1), SettingsError);
    CHECK_THROWS_AS(downsample_frames(4, 4, 0), SettingsError);
    CHECK_THROWS_AS(downsample_frames(-1, 4, 0), SettingsError);
}

TEST_CASE("Morishima pose distance is the sum of per-joint Euclidean distances") {
    Array a(2, 2, 3);
    a.at(1, 0, 0) = 3.0;
    a.at(1, 0, 1) = 4.0;  // joint 0 moves 5
    a.at(1, 1, 2) = -2.0;  // joint 1 moves 2
    CHECK(morishima_pose_distance(a.view(), 0, 1) == doctest::Approx(7.0).epsilon(1e-15));
    CHECK(morishima_objective(a.view(), {0, 1, 0}) == doctest::Approx(14.0).epsilon(1e-15));
    CHECK(morishima_objective(a.view(), {1}) == 0.0);
    CHECK_THROWS_AS(morishima_pose_distance(a.view(), 0, 2), SettingsError);
}

TEST_CASE("Morishima picks the turning points of a back-and-forth motion") {
    // One joint in 1D: 0 → 10 over frames 0..10, back to 2 over 10..18, forward to 9 at 25.
    Array a(26, 1, 1);
    for (int f = 0; f <= 25; ++f)
        a.at(f, 0, 0) = f <= 10 ? f : f <= 18 ? 10.0 - (f - 10) : 2.0 + (f - 18);
    const BaselineSelection one = morishima_inbetweens(a.view(), 0, 25, 1);
    CHECK(one.frames == std::vector<int>{0, 10, 25});
    CHECK(one.objective == doctest::Approx(10.0 + 1.0));
    const BaselineSelection two = morishima_inbetweens(a.view(), 0, 25, 2);
    CHECK(two.frames == std::vector<int>{0, 10, 18, 25});
    CHECK(two.objective == doctest::Approx(10.0 + 8.0 + 7.0));
}

TEST_CASE("Morishima's dynamic programme finds the brute-force maximum") {
    std::mt19937 rng(20240607);
    int checked = 0, unique = 0;
    for (int trial = 0; trial < 60; ++trial) {
        const int L = 3 + trial % 23;  // 3..25 frames
        const int pad = trial % 3;     // the interval sits inside a longer clip
        const Array a = random_motion(rng, L + 2 * pad, 3, trial % 2 ? 3 : 2, 100.0 * (trial % 4));
        const int first = pad, last = pad + L - 1;
        for (int n = 0; n <= std::min(3, L - 2); ++n) {
            const BaselineSelection dp = morishima_inbetweens(a.view(), first, last, n);
            const Brute b = brute_force(first, last, n, true, [&](const std::vector<int>& s) {
                return morishima_objective(a.view(), s);
            });
            REQUIRE(dp.frames.size() == static_cast<std::size_t>(n) + 2);
            CHECK(dp.frames.front() == first);
            CHECK(dp.frames.back() == last);
            CHECK(std::is_sorted(dp.frames.begin(), dp.frames.end()));
            CHECK(morishima_objective(a.view(), dp.frames) == doctest::Approx(b.best).epsilon(1e-12));
            CHECK(dp.objective == doctest::Approx(b.best).epsilon(1e-12));
            if (b.best - b.runner_up > 1e-9 * b.best) {
                CHECK(dp.frames == b.frames);
                ++unique;
            }
            ++checked;
        }
    }
    CHECK(checked > 150);
    CHECK(unique > checked / 2);  // the frame comparison above was not vacuous
}

TEST_CASE("Roberts' segment error is the distance to the LINE through the ends, frame number included") {
    // Points (frame, x): a = (0, 0), b = (2, 10), p = (1, −20). p projects before a
    // (ratio −198/104 < 0): the line distance is |cross| / |b − a| = 50 / sqrt(104), while
    // the distance to the segment would be |p − a| = sqrt(401).
    Array a(3, 1, 1);
    a.at(1, 0, 0) = -20.0;
    a.at(2, 0, 0) = 10.0;
    CHECK(roberts_segment_error(a.view(), 0, 2) == doctest::Approx(50.0 / std::sqrt(104.0)).epsilon(1e-14));
    RobertsOptions sse;
    sse.error = RobertsError::SumSquaredLineDistance;
    CHECK(roberts_segment_error(a.view(), 0, 2, sse) == doctest::Approx(2500.0 / 104.0).epsilon(1e-14));
    CHECK(roberts_segment_error(a.view(), 0, 1) == 0.0);  // no in-between point

    // The frame number enters unnormalized: for a still pose every point lies on the line
    // (time axis), and a pose that moves and comes back is measured against the time axis.
    Array still(5, 2, 3);
    CHECK(roberts_segment_error(still.view(), 0, 4) == 0.0);
    Array bump(3, 1, 1);
    bump.at(1, 0, 0) = 3.0;  // (0, 0), (1, 3), (2, 0): distance 3 from the time axis
    CHECK(roberts_segment_error(bump.view(), 0, 2) == doctest::Approx(3.0).epsilon(1e-15));
    // time_scale multiplies the frame coordinate: points (0, 0), (s, 1), (2s, 4).
    Array slope(3, 1, 1);
    slope.at(1, 0, 0) = 1.0;
    slope.at(2, 0, 0) = 4.0;
    for (double s : {1.0, 0.25, 10.0}) {
        RobertsOptions o;
        o.time_scale = s;
        // |cross((s, 1), (2s, 4))| / |(2s, 4)| = |4s − 2s| / sqrt(4s² + 16).
        CHECK(roberts_segment_error(slope.view(), 0, 2, o) ==
              doctest::Approx(2.0 * s / std::sqrt(4.0 * s * s + 16.0)).epsilon(1e-14));
    }
}

TEST_CASE("Roberts' error table (Gram products) equals the direct point-by-point error") {
    std::mt19937 rng(7);
    // Far from the origin (offset 1000) with a small spread: the case where products of raw
    // coordinates would lose digits; the table centres the window first.
    const Array a = random_motion(rng, 70, 20, 3, 1000.0);
    for (RobertsError kind : {RobertsError::MaxLineDistance, RobertsError::SumSquaredLineDistance}) {
        for (double s : {1.0, 0.01, 50.0}) {
            RobertsOptions o;
            o.error = kind;
            o.time_scale = s;
            const int first = 3, last = 66, L = last - first + 1;
            const std::vector<double> t = roberts_error_table(a.view(), first, last, o);
            REQUIRE(t.size() == static_cast<std::size_t>(L * L));
            double worst = 0.0;
            for (int i = 0; i < L; ++i)
                for (int j = 0; j < L; ++j) {
                    const double got = t[static_cast<std::size_t>(i * L + j)];
                    if (j <= i) {
                        CHECK(got == 0.0);
                        continue;
                    }
                    const double want = roberts_segment_error(a.view(), first + i, first + j, o);
                    worst = std::max(worst, std::abs(got - want) / (1.0 + want));
                }
            CAPTURE(s);
            CHECK(worst < 1e-9);
        }
    }
}

TEST_CASE("Roberts' minimax and SSE programmes find the brute-force minimum") {
    std::mt19937 rng(99);
    int checked = 0, unique = 0;
    for (RobertsError kind : {RobertsError::MaxLineDistance, RobertsError::SumSquaredLineDistance}) {
        RobertsOptions o;
        o.error = kind;
        for (int trial = 0; trial < 60; ++trial) {
            const int L = 3 + trial % 23;
            const int pad = trial % 3;
            const Array a = random_motion(rng, L + 2 * pad, 4, 3, 50.0 * (trial % 3));
            const int first = pad, last = pad + L - 1;
            for (int n = 0; n <= std::min(3, L - 2); ++n) {
                const BaselineSelection dp = roberts_inbetweens(a.view(), first, last, n, o);
                const Brute b = brute_force(first, last, n, false, [&](const std::vector<int>& s) {
                    return roberts_selection_error(a.view(), s, o);
                });
                REQUIRE(dp.frames.size() == static_cast<std::size_t>(n) + 2);
                CHECK(dp.frames.front() == first);
                CHECK(dp.frames.back() == last);
                const double tol = 1e-9 * (1.0 + b.best);
                CHECK(std::abs(roberts_selection_error(a.view(), dp.frames, o) - b.best) <= tol);
                CHECK(std::abs(dp.objective - b.best) <= tol);
                // Minimax has plateaus (many selections share the worst segment); compare
                // frames only where the optimum is unique by a margin.
                if (b.runner_up - b.best > 1e-7 * (1.0 + b.best)) {
                    CHECK(dp.frames == b.frames);
                    ++unique;
                }
                ++checked;
            }
        }
    }
    CHECK(checked > 300);
    CHECK(unique > checked / 4);
}

TEST_CASE("Roberts with the released code's direct table selects what the Gram table selects") {
    // The two tables differ by rounding only (about 1e-16 of Σ|x − mean|² in the squared
    // distances), so the selections agree wherever the optimum is unique by a margin, and
    // the objectives (evaluated directly) agree always.
    std::mt19937 rng(7);
    int compared = 0;
    for (RobertsError kind : {RobertsError::MaxLineDistance, RobertsError::SumSquaredLineDistance}) {
        RobertsOptions gram, direct;
        gram.error = direct.error = kind;
        direct.table = RobertsTable::Direct;
        for (int trial = 0; trial < 30; ++trial) {
            const int L = 6 + 7 * trial % 60;
            const Array a = random_motion(rng, L + 4, 5, 3, 100.0 * (trial % 4));
            for (int n : {0, 1, 3, L / 4}) {
                if (n > L - 2) continue;
                const BaselineSelection g = roberts_inbetweens(a.view(), 2, L + 1, n, gram);
                const BaselineSelection d = roberts_inbetweens(a.view(), 2, L + 1, n, direct);
                CAPTURE(trial);
                CAPTURE(n);
                CHECK(std::abs(g.objective - d.objective) <= 1e-9 * (1.0 + g.objective));
                if (g.frames == d.frames) ++compared;
            }
        }
    }
    CHECK(compared > 200);  // of 240: ties aside, the same frames
    RobertsOptions bad;
    bad.table = static_cast<RobertsTable>(7);
    CHECK_THROWS_AS(bad.validate(), SettingsError);
    CHECK(roberts_table_from_string("direct") == RobertsTable::Direct);
    CHECK_THROWS_AS(roberts_table_from_string("fast"), SettingsError);
}

TEST_CASE("Roberts on a whole clip: corners of a piecewise-linear motion, zero error") {
    // Every joint moves linearly with corners at frames 10 and 25 of a 40-frame clip: with 4
    // keyframes the chords through {0, 10, 25, 39} reproduce every point exactly.
    Array a(40, 3, 3);
    for (int f = 0; f < 40; ++f)
        for (int j = 0; j < 3; ++j)
            for (int c = 0; c < 3; ++c) {
                const double v1 = 1.0 + j + c, v2 = -2.0 + 0.5 * j, v3 = 0.7 * c;
                const double x = f <= 10 ? v1 * f
                               : f <= 25 ? v1 * 10 + v2 * (f - 10)
                                         : v1 * 10 + v2 * 15 + v3 * (f - 25);
                a.at(f, j, c) = x;
            }
    const BaselineSelection r = roberts_keyframes(a.view(), 4);
    CHECK(r.frames == std::vector<int>{0, 10, 25, 39});
    CHECK(r.objective < 1e-9);
    CHECK(r.inbetweens() == std::vector<int>{10, 25});
    RobertsOptions sse;
    sse.error = RobertsError::SumSquaredLineDistance;
    CHECK(roberts_keyframes(a.view(), 4, sse).frames == std::vector<int>{0, 10, 25, 39});
    // 2 keyframes: the ends, with the error of their chord; F keyframes: every frame.
    const BaselineSelection two = roberts_keyframes(a.view(), 2);
    CHECK(two.frames == std::vector<int>{0, 39});
    CHECK(two.objective == doctest::Approx(roberts_segment_error(a.view(), 0, 39)));
    const BaselineSelection all = roberts_keyframes(a.view(), 40);
    CHECK(all.frames.size() == 40u);
    CHECK(all.objective == 0.0);
}

TEST_CASE("Roberts' whole-clip call is the interval call with the clip's ends") {
    std::mt19937 rng(3);
    const Array a = random_motion(rng, 90, 5, 3);
    for (int k : {2, 3, 6, 11}) {
        const BaselineSelection whole = roberts_keyframes(a.view(), k);
        const BaselineSelection interval = roberts_inbetweens(a.view(), 0, 89, k - 2);
        CHECK(whole.frames == interval.frames);
        CHECK(whole.objective == interval.objective);
        // More keyframes never increase the optimal minimax error.
        if (k > 2) CHECK(whole.objective <= roberts_keyframes(a.view(), k - 1).objective);
    }
}

TEST_CASE("Baselines reject bad arguments with the parameter named") {
    Array a(30, 2, 3);
    const PoseView v = a.view();
    const auto param = [](const std::function<void()>& f) {
        try {
            f();
        } catch (const SettingsError& e) {
            return e.parameter();
        }
        return std::string("<no error>");
    };
    CHECK(param([&] { morishima_inbetweens(v, 0, 10, 10); }) == "count");
    CHECK(param([&] { morishima_inbetweens(v, 0, 10, -1); }) == "count");
    CHECK(param([&] { morishima_inbetweens(v, 5, 5, 0); }) == "last");
    CHECK(param([&] { morishima_inbetweens(v, 0, 30, 1); }) == "last");
    CHECK(param([&] { morishima_inbetweens(v, -1, 10, 1); }) == "first");
    CHECK(param([&] { roberts_inbetweens(v, 0, 10, 10); }) == "count");
    CHECK(param([&] { roberts_inbetweens(v, 3, 2, 0); }) == "last");
    CHECK(param([&] { roberts_keyframes(v, 1); }) == "num_keyframes");
    CHECK(param([&] { roberts_keyframes(v, 31); }) == "num_keyframes");
    RobertsOptions bad;
    bad.time_scale = 0.0;
    CHECK(param([&] { roberts_inbetweens(v, 0, 10, 1, bad); }) == "roberts.time_scale");
    CHECK(param([&] { roberts_selection_error(v, {0, 5, 5}); }) == "frames");
    CHECK(param([&] { roberts_segment_error(v, 4, 4); }) == "j");
    CHECK(param([&] { roberts_error_from_string("mean"); }) == "roberts.error");
    CHECK(roberts_error_from_string(to_string(RobertsError::SumSquaredLineDistance)) ==
          RobertsError::SumSquaredLineDistance);
    CHECK(param([&] { morishima_inbetweens(PoseView{}, 0, 1, 0); }) == "poses");

    // Windows beyond the per-call limits are refused before any allocation.
    std::vector<double> big(static_cast<std::size_t>(kMorishimaMaxFrames + 1) * 3, 0.0);
    const PoseView long_clip{big.data(), kMorishimaMaxFrames + 1, 1, 3};
    CHECK(param([&] { morishima_inbetweens(long_clip, 0, kMorishimaMaxFrames, 3); }) == "last");
    CHECK(param([&] { roberts_inbetweens(long_clip, 0, kRobertsMaxFrames, 3); }) == "last");

    // A NaN inside the interval is an InputError naming frame and joint; outside it is ignored.
    a.at(7, 1, 2) = NAN;
    try {
        roberts_inbetweens(a.view(), 0, 10, 2);
        FAIL("expected InputError");
    } catch (const InputError& e) {
        CHECK(std::string(e.what()).find("joint 1 at frame 7") != std::string::npos);
    }
    CHECK_THROWS_AS(morishima_inbetweens(a.view(), 5, 12, 2), InputError);
    CHECK_NOTHROW(morishima_inbetweens(a.view(), 8, 20, 2));
}
