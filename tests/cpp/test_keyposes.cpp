// Key pose selection (spec §3.1, paper §4.1).
#include "monaca/error.hpp"
#include "monaca/keyposes.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <string>
#include <vector>

using namespace monaca;

namespace {

const double kPi = 3.14159265358979323846;

// A speed profile of F frames at 1.0 with cosine valleys: each valley (centre, half width,
// depth) dips smoothly to 1 - depth at its centre.
struct Valley { int centre; int half; double depth; };
std::vector<double> valleys(int F, const std::vector<Valley>& vs) {
    std::vector<double> s(F, 1.0);
    for (const Valley& v : vs)
        for (int k = v.centre - v.half; k <= v.centre + v.half; ++k)
            if (k >= 0 && k < F)
                s[k] -= v.depth * 0.5 * (1.0 + std::cos(kPi * (k - v.centre) / v.half));
    return s;
}

KeyposeSettings unfiltered() {
    KeyposeSettings s;
    s.filter_sigma = 0.0;
    s.tpose.enabled = false;
    return s;
}

bool is_subset(const std::vector<int>& a, const std::vector<int>& b) {
    return std::includes(b.begin(), b.end(), a.begin(), a.end());
}

// A deterministic, bumpy speed signal (sum of incommensurate sines, positive).
std::vector<double> bumpy(int F) {
    std::vector<double> s(F);
    for (int k = 0; k < F; ++k)
        s[k] = 3.0 + std::sin(0.071 * k) + 0.6 * std::sin(0.193 * k + 1.0) +
               0.3 * std::sin(0.517 * k + 2.0) + 0.1 * std::sin(1.37 * k);
    return s;
}

}  // namespace

TEST_CASE("local_minima: strict minima and plateau centres, ends excluded") {
    const std::vector<double> s = {5, 3, 4, 2, 2, 2, 6, 1, 1, 7, 0, 0, 0};
    // frame 1 (3); plateau 3..5 -> 4; even plateau 7..8 -> 7 (lower middle); plateau 10..12
    // touches the end -> not a candidate.
    CHECK(local_minima(s, 0, 12, 0.0) == std::vector<int>{1, 4, 7});
    // Restricting the range excludes minima at or beyond its ends.
    CHECK(local_minima(s, 1, 8, 0.0) == std::vector<int>{4});
    // Within a tolerance, a nearly flat run is one plateau.
    const std::vector<double> t = {2, 1.0, 1.0 + 1e-12, 1.0 - 1e-12, 1.0, 3};
    CHECK(local_minima(t, 0, 5, 1e-9).size() == 1);
    CHECK(local_minima(t, 0, 5, 1e-9)[0] == 2);
    CHECK(local_minima(t, 0, 5, 0.0) == std::vector<int>{1, 3});  // without it, two
    CHECK(local_minima({1, 2}, 0, 1, 0.0).empty());
}

TEST_CASE("valley_depth: the prominence of the valley within the window") {
    //                      0  1  2  3  4  5  6  7  8  9 10
    const std::vector<double> s = {9, 5, 1, 5, 3, 4, 0, 6, 8, 2, 9};
    // frame 6 (value 0): left rises to 5 (frame 3) before... no lower value on the left up
    // to frame 0 (9), right rises to 8 before 2 (>= 0) ... up to 9. min(9, 9) - 0 = 9.
    CHECK(valley_depth(s, 6, 0, 10, 10) == doctest::Approx(9.0));
    // frame 4 (value 3): left stops at frame 2 (1 < 3) having seen 5; right stops at frame
    // 6 having seen 4: min(5, 4) - 3 = 1 — the bump separating it from the deeper valley.
    CHECK(valley_depth(s, 4, 0, 10, 10) == doctest::Approx(1.0));
    // frame 2 (value 1): left sees 5 and 9, right sees 5, 3, 4 and stops at 0: min(9, 5) - 1.
    CHECK(valley_depth(s, 2, 0, 10, 10) == doctest::Approx(4.0));
    // A window of 1 frame only looks at the neighbours.
    CHECK(valley_depth(s, 6, 0, 10, 1) == doctest::Approx(4.0));
    // Bounds (as for a fixed key next door) limit the search too.
    CHECK(valley_depth(s, 6, 5, 7, 10) == doctest::Approx(4.0));
    CHECK(valley_depth(s, 6, 6, 10, 10) == doctest::Approx(0.0));
}

TEST_CASE("select_keyposes_from_speed: first, last and the N strongest valleys") {
    const int F = 400;
    const std::vector<double> s =
        valleys(F, {{100, 30, 0.9}, {200, 30, 0.5}, {300, 30, 0.2}});
    KeyposeSettings set = unfiltered();
    set.count = 0;
    KeyposeResult r = select_keyposes_from_speed(s, 120.0, set);
    CHECK(r.keyposes == std::vector<int>{0, 399});
    REQUIRE(r.candidates.size() == 3);
    CHECK(r.candidates[0].frame == 100);
    CHECK(r.candidates[0].strength == doctest::Approx(0.9));
    CHECK(r.candidates[1].strength == doctest::Approx(0.5));
    CHECK(r.candidates[2].strength == doctest::Approx(0.2));
    CHECK(r.speed_range == doctest::Approx(0.9));
    CHECK(r.candidates[1].relative_strength == doctest::Approx(0.5 / 0.9));
    CHECK(r.candidates[0].rank == 0);
    CHECK(r.candidates[1].rank == 1);
    CHECK(r.candidates[2].rank == 2);

    set.count = 1;
    CHECK(select_keyposes_from_speed(s, 120.0, set).keyposes == std::vector<int>{0, 100, 399});
    set.count = 2;
    CHECK(select_keyposes_from_speed(s, 120.0, set).keyposes ==
          std::vector<int>{0, 100, 200, 399});
    set.count = 3;
    r = select_keyposes_from_speed(s, 120.0, set);
    CHECK(r.keyposes == std::vector<int>{0, 100, 200, 300, 399});
    CHECK(r.automatic == std::vector<int>{100, 200, 300});  // acceptance order
    CHECK(r.automatic_count == 3);
    set.count = 50;  // more than there are: all of them
    CHECK(select_keyposes_from_speed(s, 120.0, set).automatic_count == 3);

    // Threshold mode: relative strengths are 1, 0.56, 0.22.
    set.count = -1;
    set.depth_threshold = 0.5;
    CHECK(select_keyposes_from_speed(s, 120.0, set).keyposes ==
          std::vector<int>{0, 100, 200, 399});
    set.depth_threshold = 0.6;
    CHECK(select_keyposes_from_speed(s, 120.0, set).keyposes == std::vector<int>{0, 100, 399});
}

TEST_CASE("select_keyposes_from_speed: minimum separation") {
    // Two valleys 20 frames apart (1/6 s at 120 fps) and one far away.
    const std::vector<double> s =
        valleys(600, {{200, 10, 0.8}, {220, 10, 0.6}, {400, 30, 0.4}});
    KeyposeSettings set = unfiltered();
    set.count = 3;
    KeyposeResult r = select_keyposes_from_speed(s, 120.0, set);
    CHECK(r.min_separation_frames == 30);  // 0.25 s
    CHECK(r.keyposes == std::vector<int>{0, 200, 400, 599});
    // The weaker neighbour is never accepted: rank -1.
    for (const auto& c : r.candidates)
        if (c.frame == 220) CHECK(c.rank == -1);
    set.min_separation = 0.1;  // 12 frames: both fit
    CHECK(select_keyposes_from_speed(s, 120.0, set).keyposes ==
          std::vector<int>{0, 200, 220, 400, 599});
    // A candidate too close to the first or last frame is dropped.
    const std::vector<double> e = valleys(300, {{10, 8, 0.9}, {150, 30, 0.5}});
    set.min_separation = 0.25;
    CHECK(select_keyposes_from_speed(e, 120.0, set).keyposes == std::vector<int>{0, 150, 299});
}

TEST_CASE("select_keyposes_from_speed: fixed keys shrink the windows near them") {
    // Valley A at 100 is deeper (0.8) than B at 300 (0.5); with the default 1 s window both
    // are measured against the level 1.0 on both sides.
    const std::vector<double> s = valleys(400, {{100, 40, 0.8}, {300, 40, 0.5}});
    KeyposeSettings set = unfiltered();
    set.count = 1;
    set.min_separation = 0.0;
    CHECK(select_keyposes_from_speed(s, 120.0, set).keyposes == std::vector<int>{0, 100, 399});
    // A user key at 110 cuts A's right window to frames 101..109, where the speed is still
    // low: A's strength drops below B's, and B becomes the one automatic key.
    const KeyposeResult r = select_keyposes_from_speed(s, 120.0, set, {110});
    CHECK(r.keyposes == std::vector<int>{0, 110, 300, 399});
    CHECK(r.fixed == std::vector<int>{110});
    double a_strength = -1.0;
    for (const auto& c : r.candidates)
        if (c.frame == 100) a_strength = c.strength;
    CHECK(a_strength == doctest::Approx(valley_depth(s, 100, 0, 109, 120)));
    CHECK(a_strength < 0.5);
    // A candidate exactly at a fixed key is not a candidate; duplicates are merged.
    const KeyposeResult r2 = select_keyposes_from_speed(s, 120.0, set, {100, 100});
    CHECK(r2.fixed == std::vector<int>{100});
    for (const auto& c : r2.candidates) CHECK(c.frame != 100);
    CHECK(r2.keyposes == std::vector<int>{0, 100, 300, 399});
    // Fixed keys are kept even closer than the separation to each other or the ends.
    set.min_separation = 0.25;
    CHECK(select_keyposes_from_speed(s, 120.0, set, {3, 6}).keyposes ==
          std::vector<int>{0, 3, 6, 100, 399});
}

TEST_CASE("select_keyposes_from_speed: fixed keys outside the clip are SettingsErrors") {
    const std::vector<double> s = valleys(100, {{50, 20, 0.5}});
    try {
        select_keyposes_from_speed(s, 120.0, unfiltered(), {100});
        FAIL("expected SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "keyposes.fixed");
        CHECK(std::string(e.what()).find("[0, 99]") != std::string::npos);
    }
    CHECK_THROWS_AS(select_keyposes_from_speed(s, 120.0, unfiltered(), {-1}), SettingsError);
    // Frame 0 of a clip whose frame 0 is a synthetic T-pose.
    std::vector<double> t = s;
    t[0] = t[1] = 500.0;
    KeyposeSettings guarded = unfiltered();
    guarded.tpose.enabled = true;
    CHECK_THROWS_AS(select_keyposes_from_speed(t, 120.0, guarded, {0}), SettingsError);
}

TEST_CASE("select_keyposes_from_speed: more N is a superset, one key at a time") {
    const std::vector<double> s = bumpy(2000);
    KeyposeSettings set;
    set.tpose.enabled = false;
    set.count = 0;
    std::vector<int> previous = select_keyposes_from_speed(s, 120.0, set).keyposes;
    const KeyposeResult all = [&] {
        KeyposeSettings a = set;
        a.count = 1000;
        return select_keyposes_from_speed(s, 120.0, a);
    }();
    REQUIRE(all.automatic_count >= 8);
    for (int n = 1; n <= all.automatic_count + 2; ++n) {
        set.count = n;
        const KeyposeResult r = select_keyposes_from_speed(s, 120.0, set);
        CHECK(is_subset(previous, r.keyposes));
        CHECK(r.keyposes.size() == previous.size() + (n <= all.automatic_count ? 1 : 0));
        // The selection for N is the candidates ranked below N.
        for (const auto& c : r.candidates) CHECK(c.selected == (c.rank >= 0 && c.rank < n));
        previous = r.keyposes;
    }
    // Strictly increasing, separated, and every automatic key a local minimum.
    const std::vector<int>& k = all.keyposes;
    for (std::size_t i = 1; i < k.size(); ++i) CHECK(k[i] - k[i - 1] >= all.min_separation_frames);
    const std::vector<double>& fs = all.filtered_speed;
    for (int a : all.automatic) {
        CHECK(fs[a] <= fs[a - 1]);
        CHECK(fs[a] <= fs[a + 1]);
    }
    // Ranks are a permutation of 0..accepted-1, in non-increasing strength.
    std::vector<const KeyposeCandidate*> ranked;
    for (const auto& c : all.candidates)
        if (c.rank >= 0) ranked.push_back(&c);
    std::sort(ranked.begin(), ranked.end(),
              [](auto* x, auto* y) { return x->rank < y->rank; });
    for (std::size_t i = 0; i < ranked.size(); ++i) {
        CHECK(ranked[i]->rank == static_cast<int>(i));
        if (i > 0) CHECK(ranked[i]->strength <= ranked[i - 1]->strength);
    }
}

TEST_CASE("select_keyposes_from_speed: adding a fixed key keeps the other automatic keys") {
    // Well separated valleys of distinct depths; fixing a key far from all of them (outside
    // every window) leaves the automatic ones exactly as they were.
    const std::vector<double> s = valleys(
        2400, {{200, 30, 0.9}, {500, 30, 0.7}, {800, 30, 0.5}, {2100, 30, 0.3}});
    KeyposeSettings set = unfiltered();
    set.count = 4;
    const KeyposeResult base = select_keyposes_from_speed(s, 120.0, set);
    const KeyposeResult fixed = select_keyposes_from_speed(s, 120.0, set, {1450});
    CHECK(base.automatic == fixed.automatic);
    std::vector<int> expected = base.keyposes;
    expected.push_back(1450);
    std::sort(expected.begin(), expected.end());
    CHECK(fixed.keyposes == expected);
}

TEST_CASE("select_keyposes_from_speed: the low-pass and the T-pose frame") {
    // A jittery valley: without the filter the jitter makes many minima, with it one.
    std::vector<double> s = valleys(480, {{240, 60, 0.8}});
    for (int k = 0; k < 480; ++k) s[k] += 0.02 * ((k % 2) ? 1.0 : -1.0);
    KeyposeSettings set;
    set.tpose.enabled = false;
    set.filter_sigma = 0.0;
    CHECK(select_keyposes_from_speed(s, 120.0, set).candidates.size() > 50);
    set.filter_sigma = 0.05;
    const KeyposeResult f = select_keyposes_from_speed(s, 120.0, set);
    // What is left of the jitter after the filter (the truncated kernel passes ~1e-5 of it)
    // still makes minima on the flat parts, but of negligible depth: one real valley.
    std::vector<int> real;
    for (const auto& c : f.candidates)
        if (c.relative_strength > 1e-3) real.push_back(c.frame);
    REQUIRE(real.size() == 1);
    CHECK(std::abs(real[0] - 240) <= 1);
    CHECK(f.filtered_speed == gaussian_lowpass(s, 0.05, 120.0));

    // Now with a synthetic spike at frames 0 and 1: excluded, and not bled into the filter.
    std::vector<double> t = valleys(480, {{240, 60, 0.8}});
    t[0] = t[1] = 80.0;
    KeyposeSettings g;
    const KeyposeResult r = select_keyposes_from_speed(t, 120.0, g);
    CHECK(r.first_usable_frame == 1);
    CHECK(r.tpose.first_usable_frame == 1);
    CHECK(r.keyposes.front() == 1);
    CHECK(r.keyposes.back() == 479);
    CHECK(r.speed[0] == t[2]);
    CHECK(r.speed[1] == t[2]);
    for (int k = 0; k < 480; ++k) CHECK(r.filtered_speed[k] < 1.0 + 1e-9);
    CHECK(r.speed_range == doctest::Approx(0.8).epsilon(0.05));
}

TEST_CASE("select_keyposes: a motion that stops at known times") {
    // Every joint translates by x(t) = t - T/(2π) sin(2πt/T): speed 1 - cos(2πt/T), which
    // is zero at t = T, 2T, 3T (frames 120, 240, 360 at 120 fps with T = 1 s).
    const int F = 481, J = 5;
    Positions p(F, J);
    for (int f = 0; f < F; ++f) {
        const double t = f / 120.0;
        const double x = t - std::sin(2 * kPi * t) / (2 * kPi);
        for (int j = 0; j < J; ++j) p.at(f, j) = Vec3(x, 0.2 * j, 0.0);
    }
    KeyposeSettings set;
    set.count = 3;
    const KeyposeResult r = select_keyposes(p, 120.0, set);
    CHECK(r.first_usable_frame == 0);
    REQUIRE(r.keyposes.size() == 5);
    CHECK(r.keyposes[0] == 0);
    // Displacement d(k) is the motion over (k-1, k], centred half a frame early.
    CHECK(std::abs(r.keyposes[1] - 120) <= 1);
    CHECK(std::abs(r.keyposes[2] - 240) <= 1);
    CHECK(std::abs(r.keyposes[3] - 360) <= 1);
    CHECK(r.keyposes[4] == 480);
    // The default (automatic) count takes exactly these three deep stops.
    CHECK(select_keyposes(p, 120.0).automatic_count == 3);
}

TEST_CASE("select_keyposes: a still clip and tiny clips") {
    Positions still(100, 3, Vec3(1, 2, 3));
    const KeyposeResult r = select_keyposes(still, 120.0);
    CHECK(r.keyposes == std::vector<int>{0, 99});
    CHECK(r.candidates.empty());
    CHECK(r.speed_range == 0.0);
    CHECK(select_keyposes(Positions(1, 3), 120.0).keyposes == std::vector<int>{0});
    CHECK(select_keyposes(Positions(2, 3), 120.0).keyposes == std::vector<int>{0, 1});
    CHECK(select_keyposes(Positions(0, 3), 120.0).keyposes.empty());
    CHECK_THROWS_AS(select_keyposes(Positions(0, 3), 120.0, {}, {0}), SettingsError);
    CHECK_THROWS_AS(select_keyposes(still, -5.0), InputError);
}

TEST_CASE("KeyposeSettings::validate names the parameter and its range") {
    auto param_of = [](KeyposeSettings s) -> std::string {
        try {
            s.validate();
        } catch (const SettingsError& e) {
            return e.parameter();
        }
        return "";
    };
    CHECK(param_of(KeyposeSettings{}).empty());
    KeyposeSettings s;
    s.filter_sigma = -0.1;
    CHECK(param_of(s) == "keyposes.filter_sigma");
    s = {};
    s.window = 0.0;
    CHECK(param_of(s) == "keyposes.window");
    s = {};
    s.min_separation = 11.0;
    CHECK(param_of(s) == "keyposes.min_separation");
    s = {};
    s.count = -2;
    CHECK(param_of(s) == "keyposes.count");
    s = {};
    s.depth_threshold = std::nan("");
    CHECK(param_of(s) == "keyposes.depth_threshold");
    s = {};
    s.tpose.ratio = 0.5;
    CHECK(param_of(s) == "keyposes.tpose_ratio");
    s = {};
    s.filter_sigma = 3.0;
    try {
        s.validate();
        FAIL("expected SettingsError");
    } catch (const SettingsError& e) {
        CHECK(std::string(e.what()) ==
              "keyposes.filter_sigma: value 3 is outside the allowed range [0, 2]");
    }
}

TEST_CASE("select_keyposes_from_speed: a glitch frame does not set the depth reference") {
    // Issue 16: one spike of S (a glitch frame) used to set the speed's range, so that every
    // valley fell below the relative depth threshold.
    const int F = 1200;
    std::vector<double> s = valleys(F, {{200, 30, 0.9}, {500, 30, 0.5}, {800, 30, 0.1}, {1000, 30, 0.02}});
    KeyposeSettings set;
    set.tpose.enabled = false;
    const KeyposeResult clean = select_keyposes_from_speed(s, 120.0, set);
    CHECK(clean.keyposes == std::vector<int>{0, 200, 500, 800, 1199});
    s[650] = s[651] = 200.0;  // two frames of a 2 H root glitch at 120 fps, H = 1
    const KeyposeResult glitch = select_keyposes_from_speed(s, 120.0, set);
    CHECK(glitch.speed_range == doctest::Approx(clean.speed_range).epsilon(0.01));
    for (int k : clean.keyposes) CHECK(std::count(glitch.keyposes.begin(), glitch.keyposes.end(), k) == 1);
}
