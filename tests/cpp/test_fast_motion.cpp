// Fast-motion detection (spec §3.5, paper §5.3): the rule per interval.
#include "monaca/fast_motion.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <vector>

using namespace monaca;

TEST_CASE("is_fast_interval: peak over threshold × the clip's peak and over min_speed × H") {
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

TEST_CASE("is_fast_interval with the clip's peak given agrees with the one that finds it") {
    std::vector<double> speed(500);
    for (int f = 0; f < 500; ++f) speed[f] = 1.0 + std::sin(0.05 * f) * std::sin(0.0031 * f * f);
    const double peak = *std::max_element(speed.begin(), speed.end());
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
