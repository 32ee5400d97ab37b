// Speed distribution, Gaussian low-pass and T-pose guard (spec §3.1).
#include "monaca/error.hpp"
#include "monaca/speed.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

using namespace monaca;

namespace {

const double kPi = 3.14159265358979323846;

double sigmoid(double z) { return 1.0 / (1.0 + std::exp(-z)); }

// A rigid body of J joints translated along x by x(f); joint j sits at (0, j, 0) + x.
Positions translated(int F, int J, double (*x)(int)) {
    Positions p(F, J);
    for (int f = 0; f < F; ++f)
        for (int j = 0; j < J; ++j) p.at(f, j) = Vec3(x(f), 0.1 * j, 0.05 * j);
    return p;
}

// A small standing figure: every joint sways a little (a breathing-like motion) and the
// arms swing; frame 0 can be replaced by a T-pose (arms straight out, body upright).
Positions figure(int F, bool tpose_first) {
    const int J = 8;
    Positions p(F, J);
    for (int f = 0; f < F; ++f) {
        const double t = f / 120.0;
        const double sway = 0.01 * std::sin(2 * kPi * 0.5 * t);
        const double swing = 0.3 * std::sin(2 * kPi * 1.0 * t);
        p.at(f, 0) = Vec3(sway, 1.0, 0.0);                              // hips
        p.at(f, 1) = Vec3(sway, 1.5, 0.0);                              // chest
        p.at(f, 2) = Vec3(sway, 1.7, 0.0);                              // head
        p.at(f, 3) = Vec3(sway + 0.2, 1.2, 0.15 * std::sin(swing));     // left hand, arm down
        p.at(f, 4) = Vec3(sway - 0.2, 1.2, -0.15 * std::sin(swing));    // right hand
        p.at(f, 5) = Vec3(0.1, 0.0, 0.0);                               // left foot
        p.at(f, 6) = Vec3(-0.1, 0.0, 0.0);                              // right foot
        p.at(f, 7) = Vec3(sway, 1.25, 0.0);                             // belly
    }
    if (tpose_first && F > 0) {
        p.at(0, 3) = Vec3(0.8, 1.5, 0.0);   // arms horizontal
        p.at(0, 4) = Vec3(-0.8, 1.5, 0.0);
        p.at(0, 0) = Vec3(0.0, 1.05, 0.0);  // and the body a little higher
        p.at(0, 1) = Vec3(0.0, 1.55, 0.0);
        p.at(0, 2) = Vec3(0.0, 1.75, 0.0);
    }
    return p;
}

}  // namespace

TEST_CASE("joint_displacements: |x(k) - x(k-1)|, frame 0 copies frame 1") {
    Positions p(4, 2);
    p.at(0, 0) = Vec3(0, 0, 0); p.at(1, 0) = Vec3(3, 4, 0);
    p.at(2, 0) = Vec3(3, 4, 2); p.at(3, 0) = Vec3(3, 4, 2);
    for (int f = 0; f < 4; ++f) p.at(f, 1) = Vec3(1, 1, 1);
    const JointScalars d = joint_displacements(p);
    REQUIRE(d.num_frames == 4);
    REQUIRE(d.num_joints == 2);
    CHECK(d.at(1, 0) == doctest::Approx(5.0));
    CHECK(d.at(2, 0) == doctest::Approx(2.0));
    CHECK(d.at(3, 0) == doctest::Approx(0.0));
    CHECK(d.at(0, 0) == doctest::Approx(5.0));  // d_j(0) := d_j(1)
    for (int f = 0; f < 4; ++f) CHECK(d.at(f, 1) == 0.0);

    Positions2D q(3, 1);
    q.at(0, 0) = Vec2(0, 0); q.at(1, 0) = Vec2(0.6, 0.8); q.at(2, 0) = Vec2(0.6, 1.8);
    const JointScalars d2 = joint_displacements(q);
    CHECK(d2.at(0, 0) == doctest::Approx(1.0));
    CHECK(d2.at(1, 0) == doctest::Approx(1.0));
    CHECK(d2.at(2, 0) == doctest::Approx(1.0));

    Positions one(1, 3);
    CHECK(joint_displacements(one).at(0, 2) == 0.0);
}

TEST_CASE("joint_displacements rejects non-finite positions, naming frame and joint") {
    Positions p(3, 2);
    p.at(2, 1).y = std::numeric_limits<double>::quiet_NaN();
    try {
        joint_displacements(p);
        FAIL("expected InputError");
    } catch (const InputError& e) {
        const std::string m = e.what();
        CHECK(m.find("frame 2") != std::string::npos);
        CHECK(m.find("joint 1") != std::string::npos);
    }
}

TEST_CASE("weighted_speed: a rigid translation gives the plain speed") {
    // x(f) = f^2 / 100: the per-frame displacement is (2f - 1)/100, known in closed form.
    const Positions p = translated(50, 6, [](int f) { return f * f / 100.0; });
    const std::vector<double> s = speed_distribution(p, 120.0);
    REQUIRE(s.size() == 50);
    for (int f = 1; f < 50; ++f) CHECK(s[f] == doctest::Approx(120.0 * (2 * f - 1) / 100.0));
    CHECK(s[0] == doctest::Approx(s[1]));
}

TEST_CASE("weighted_speed: sigmoid of the per-frame standardized displacement") {
    // One of five joints moves by 0.5 per frame, the others are still. Over the joints of a
    // frame: mean = 0.1, population sd = 0.2, z = 2 for the mover and -0.5 for the others.
    const int J = 5;
    Positions p(3, J);
    for (int f = 0; f < 3; ++f) {
        for (int j = 0; j < J; ++j) p.at(f, j) = Vec3(j, 0, 0);
        p.at(f, 2) = Vec3(2, 0.5 * f, 0);
    }
    const std::vector<double> s = speed_distribution(p, 30.0);
    const double w_move = sigmoid(2.0), w_still = sigmoid(-0.5);
    const double expected = 30.0 * (w_move * 0.5) / (w_move + 4 * w_still);
    CHECK(s[1] == doctest::Approx(expected).epsilon(1e-10));
    CHECK(s[2] == doctest::Approx(expected).epsilon(1e-10));
    // The weighting lets one limb register: well above the unweighted mean joint speed.
    CHECK(s[1] > 1.5 * 30.0 * 0.5 / J);
}

TEST_CASE("weighted_speed: the sigmoid weights equal std::exp's on many joints") {
    // 41 joints (more than one block of the vectorized weights, and an odd tail) whose
    // displacements span 1e-9 … 1e9 per frame, so z reaches its bound √(J − 1) = 6.3 in
    // frames with one spike; the reference is the formula with std::exp, summed in order.
    const int J = 41, F = 30;
    JointScalars d(F, J, 0.0);
    for (int f = 0; f < F; ++f)
        for (int j = 0; j < J; ++j)
            d.at(f, j) = std::pow(10.0, -9.0 + 12.0 * std::fmod(0.37 * j + 0.61 * f, 1.0)) * (1 + (j % 3 == 0 && f % 5 == 0 ? 1e6 : 0));
    const std::vector<double> s = weighted_speed(d, 120.0);
    double worst = 0.0;
    for (int f = 0; f < F; ++f) {
        double mean = 0.0, var = 0.0;
        for (int j = 0; j < J; ++j) mean += d.at(f, j);
        mean /= J;
        for (int j = 0; j < J; ++j) var += (d.at(f, j) - mean) * (d.at(f, j) - mean);
        const double sd = std::sqrt(var / J) + 1e-12 * mean;
        double num = 0.0, den = 0.0;
        for (int j = 0; j < J; ++j) {
            const double w = sigmoid((d.at(f, j) - mean) / sd);
            num += w * d.at(f, j);
            den += w;
        }
        worst = std::max(worst, std::abs(s[f] / (120.0 * num / den) - 1.0));
    }
    CHECK(worst < 1e-14);
}

TEST_CASE("weighted_speed: displacements that overflowed give NaN or inf, without undefined behaviour") {
    // A BVH with values near 1e308 overflows in FK (found by fuzz_bvh: the exponential's
    // shift of a NaN's bits was undefined); the speed stays a non-finite number, as with
    // std::exp, and the sanitizer build runs this.
    JointScalars d(3, 5, 1.0);
    d.at(1, 2) = std::numeric_limits<double>::infinity();
    d.at(2, 0) = std::numeric_limits<double>::quiet_NaN();
    const std::vector<double> s = weighted_speed(d, 30.0);
    CHECK(!std::isfinite(s[1]));
    CHECK(std::isnan(s[2]));
    CHECK(s[0] == doctest::Approx(30.0));
}

TEST_CASE("weighted_speed: the weighting does not depend on the unit") {
    Positions p = figure(60, false);
    const std::vector<double> s1 = speed_distribution(p, 120.0);
    for (auto& v : p.data) v *= 100.0;  // metres -> centimetres
    const std::vector<double> s100 = speed_distribution(p, 120.0);
    for (int f = 0; f < 60; ++f) CHECK(s100[f] == doctest::Approx(100.0 * s1[f]).epsilon(1e-9));
}

TEST_CASE("weighted_speed: a still clip has zero speed; bad fps is an InputError") {
    const Positions p = translated(10, 4, [](int) { return 2.0; });
    for (double v : speed_distribution(p, 60.0)) CHECK(v == 0.0);
    CHECK_THROWS_AS(speed_distribution(p, 0.0), InputError);
    CHECK_THROWS_AS(speed_distribution(p, std::numeric_limits<double>::infinity()), InputError);
    CHECK_THROWS_AS(weighted_speed(joint_displacements(p), -1.0), InputError);
}

TEST_CASE("weighted_speed on 2D positions follows the same rule") {
    Positions2D q(4, 2);
    for (int f = 0; f < 4; ++f) {
        q.at(f, 0) = Vec2(0.1 * f, 0);
        q.at(f, 1) = Vec2(0, 0.1 * f);
    }
    // Both joints move 0.1 per frame: sd = 0, all weights 1/2, S = fps · 0.1.
    for (double v : speed_distribution(q, 24.0)) CHECK(v == doctest::Approx(2.4));
}

TEST_CASE("gaussian_lowpass: sigma 0 is the identity, constants are preserved") {
    const std::vector<double> x = {1, 5, 2, 8, 3, 3, 0};
    CHECK(gaussian_lowpass(x, 0.0, 120.0) == x);
    const std::vector<double> c(40, 2.5);
    for (EdgeMode e : {EdgeMode::Reflect, EdgeMode::Nearest}) {
        for (double v : gaussian_lowpass(c, 0.05, 120.0, e)) CHECK(v == doctest::Approx(2.5));
        // A kernel much longer than the signal still preserves a constant.
        for (double v : gaussian_lowpass(c, 5.0, 120.0, e)) CHECK(v == doctest::Approx(2.5));
    }
    // Reflecting a kernel far longer than the signal averages it: the result tends to the
    // mean, and is symmetric for a symmetric signal.
    std::vector<double> tri(21);
    for (int i = 0; i < 21; ++i) tri[i] = 10 - std::abs(i - 10);
    const std::vector<double> wide = gaussian_lowpass(tri, 100.0, 1.0, EdgeMode::Reflect);
    const double mean = 100.0 / 21.0;
    for (int i = 0; i < 21; ++i) {
        CHECK(wide[i] == doctest::Approx(mean).epsilon(1e-3));
        CHECK(wide[i] == doctest::Approx(wide[20 - i]).epsilon(1e-12));
    }
}

TEST_CASE("gaussian_lowpass: the kernel is a normalized Gaussian truncated at 4 sigma") {
    // sigma = 1 frame: radius floor(4 + 0.5) = 4, weights exp(-i^2/2) / sum.
    std::vector<double> impulse(21, 0.0);
    impulse[10] = 1.0;
    const std::vector<double> y = gaussian_lowpass(impulse, 1.0 / 30.0, 30.0);
    double sum = 0.0;
    for (int i = -4; i <= 4; ++i) sum += std::exp(-0.5 * i * i);
    for (int i = -10; i <= 10; ++i) {
        const double expected = std::abs(i) <= 4 ? std::exp(-0.5 * i * i) / sum : 0.0;
        CHECK(y[10 + i] == doctest::Approx(expected).epsilon(1e-12));
    }
    // Zero phase: the response is symmetric about the impulse.
    for (int i = 1; i <= 10; ++i) CHECK(y[10 + i] == doctest::Approx(y[10 - i]));
}

TEST_CASE("gaussian_lowpass: reflect and nearest edges") {
    const double sum = [] {
        double s = 0.0;
        for (int i = -4; i <= 4; ++i) s += std::exp(-0.5 * i * i);
        return s;
    }();
    auto k = [&](int i) { return std::exp(-0.5 * i * i) / sum; };
    std::vector<double> x(12, 0.0);
    x[0] = 1.0;
    // reflect (d c b a | a b c d): index -1 reads x[0], -2 reads x[1], …
    const std::vector<double> r = gaussian_lowpass(x, 1.0, 1.0, EdgeMode::Reflect);
    CHECK(r[0] == doctest::Approx(k(0) + k(1)));
    CHECK(r[1] == doctest::Approx(k(1) + k(2)));
    // nearest (a a a | a b c): every index < 0 reads x[0].
    const std::vector<double> n = gaussian_lowpass(x, 1.0, 1.0, EdgeMode::Nearest);
    CHECK(n[0] == doctest::Approx(k(0) + k(1) + k(2) + k(3) + k(4)));
    CHECK(n[1] == doctest::Approx(k(1) + k(2) + k(3) + k(4)));
    // A ramp is kept by reflect only in the interior, bent at the ends; nearest keeps its
    // interior too.
    std::vector<double> ramp(30);
    for (int i = 0; i < 30; ++i) ramp[i] = i;
    const std::vector<double> rr = gaussian_lowpass(ramp, 2.0, 1.0, EdgeMode::Reflect);
    for (int i = 8; i < 22; ++i) CHECK(rr[i] == doctest::Approx(i));
    CHECK(rr[0] > 0.0);
}

TEST_CASE("gaussian_lowpass: invalid sigma is a SettingsError naming sigma") {
    const std::vector<double> x(5, 1.0);
    try {
        gaussian_lowpass(x, -0.1, 30.0);
        FAIL("expected SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "sigma");
    }
    CHECK_THROWS_AS(gaussian_lowpass(x, std::nan(""), 30.0), SettingsError);
    CHECK_THROWS_AS(gaussian_lowpass(x, 1e6, 120.0), SettingsError);  // radius > 1e7 frames
    CHECK_THROWS_AS(gaussian_lowpass(x, 0.1, 0.0), InputError);
    CHECK(gaussian_lowpass(std::vector<double>{}, 0.1, 30.0).empty());
}

TEST_CASE("percentile matches numpy's linear method") {
    // numpy.percentile([5, 1, 4, 2, 3], [0, 25, 50, 95, 100]) = 1, 2, 3, 4.8, 5
    const std::vector<double> v = {5, 1, 4, 2, 3};
    CHECK(percentile(v, 0) == doctest::Approx(1.0));
    CHECK(percentile(v, 25) == doctest::Approx(2.0));
    CHECK(percentile(v, 50) == doctest::Approx(3.0));
    CHECK(percentile(v, 95) == doctest::Approx(4.8));
    CHECK(percentile(v, 100) == doctest::Approx(5.0));
    CHECK(percentile({}, 50) == 0.0);
    CHECK_THROWS_AS(percentile(v, 101), SettingsError);
}

TEST_CASE("T-pose guard fires on a synthetic first frame") {
    const Positions p = figure(240, true);
    const std::vector<double> s = speed_distribution(p, 120.0);
    const TposeCheck c = detect_tpose_frame(s);
    CHECK(c.first_usable_frame == 1);
    CHECK(c.spike == doctest::Approx(s[1]));
    CHECK(c.ratio > 10.0);
    CHECK(c.spike > 2.0 * c.rest_max);

    TposeGuardSettings off;
    off.enabled = false;
    CHECK(detect_tpose_frame(s, off).first_usable_frame == 0);
    // The measurement is still reported when disabled, so a host can warn.
    CHECK(detect_tpose_frame(s, off).ratio == doctest::Approx(c.ratio));
}

TEST_CASE("T-pose guard does not fire on captured motion") {
    // The same figure without the synthetic frame.
    const std::vector<double> s = speed_distribution(figure(240, false), 120.0);
    CHECK(detect_tpose_frame(s).first_usable_frame == 0);

    // A clip that starts at its fastest (mid-throw) and slows down: S(1) is the clip's
    // maximum, far above the 95th percentile of a clip that is mostly still afterwards, but
    // not twice the maximum of the rest.
    std::vector<double> fast_start(200, 0.01);
    for (int k = 0; k < 8; ++k) fast_start[k] = 5.0 * (1.0 - k / 8.0) + 0.01;
    fast_start[0] = fast_start[1];
    CHECK(fast_start[1] > 10.0 * percentile(std::vector<double>(fast_start.begin() + 2,
                                                                fast_start.end()), 95.0));
    CHECK(detect_tpose_frame(fast_start).first_usable_frame == 0);

    // A still clip (all zero) and a too-short clip.
    CHECK(detect_tpose_frame(std::vector<double>(50, 0.0)).first_usable_frame == 0);
    CHECK(detect_tpose_frame({100.0, 100.0, 1.0}).first_usable_frame == 0);
}

TEST_CASE("T-pose guard: a spike before a perfectly still clip fires, the ratio is checked") {
    std::vector<double> s(50, 0.0);
    s[0] = s[1] = 3.0;
    CHECK(detect_tpose_frame(s).first_usable_frame == 1);
    // A spike of 5x the rest is not enough at the default ratio 10, enough at ratio 4.
    std::vector<double> t(100, 1.0);
    t[0] = t[1] = 5.0;
    CHECK(detect_tpose_frame(t).first_usable_frame == 0);
    TposeGuardSettings loose;
    loose.ratio = 4.0;
    CHECK(detect_tpose_frame(t, loose).first_usable_frame == 1);
    TposeGuardSettings bad;
    bad.ratio = 1.0;
    try {
        detect_tpose_frame(t, bad);
        FAIL("expected SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "keyposes.tpose_ratio");
        CHECK(std::string(e.what()).find("[2, 1e+06]") != std::string::npos);
    }
}
