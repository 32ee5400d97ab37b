// The automatic in-between count (inbetween_count.hpp, spec §3.5): the DTW threshold, the
// slots' cap, fixed counts, and the error to the last bit of rebuild_error.
#include "monaca/inbetween_count.hpp"

#include "monaca/error.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <numeric>
#include <vector>

#include "test_helpers.hpp"

using namespace monaca;
using monaca_test::ease_motion;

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
    CHECK(b.dtw_error <= tight.dtw_threshold);
    CHECK_FALSE(a.cap_hit);
    CHECK(a.c1);
    CHECK(a.c2);
    CHECK(a.ratio_ok);
    // The count below the chosen one, placed by the solver, is above the threshold.
    CHECK(rebuild_error(p, partition_tsume(p, b.count - 1, tight).frames, tight.curve) > tight.dtw_threshold);
    // count_inbetweens decides the same count without placing it.
    const InbetweenCount cb = count_inbetweens(p, -1, tight);
    CHECK(cb.count == b.count);
    CHECK_FALSE(cb.cap_hit);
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
    CHECK(std::isnan(d.dtw_error));
    // rebuild_error is 0 when every frame is chosen.
    std::vector<int> all(N + 1);
    std::iota(all.begin(), all.end(), 0);
    CHECK(rebuild_error(p, all, CurveType::NaturalCubic) == doctest::Approx(0.0).epsilon(1e-12));
}

TEST_CASE("automatic count: a still interval gets none, a fixed count above N − 1 is an error") {
    const Positions2D still(31, 3, Vec2(0.2, 0.1));
    const InbetweenResult r = choose_inbetweens(still, 10);
    CHECK(r.count == 0);
    CHECK(r.still);
    CHECK(r.frames == std::vector<int>{0, 30});
    CHECK_FALSE(r.cap_hit);
    InbetweenSettings fixed;
    fixed.count = 12;
    CHECK_THROWS_AS(choose_inbetweens(ease_motion(10), -1, fixed), SettingsError);
}

TEST_CASE("automatic count: its DTW error is rebuild_error's to the last bit") {
    // The count prunes its DTW (cells that cannot be on the optimal path); the error it
    // reports and compares must be exactly the public one, with and without a band.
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
                }
            }
        }
    }
}
