// Limb extremes and root apexes (spec §3.1, issue 20) on constructed motions with known
// extremes; the merge of key-pose sources (keyposes.hpp).
#include "monaca/error.hpp"
#include "monaca/extremes.hpp"
#include "monaca/keyposes.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace monaca;

namespace {

const double kPi = 3.14159265358979323846;

// Three joints: hips (0), a hand (1), a foot (2); the height H = 1 is passed explicitly. The
// hand's distance from the hips is `reach(f)`, the hips' height `hips_y(f)`.
template <class R, class Y>
Positions limbs(int F, R reach, Y hips_y) {
    Positions p(F, 3);
    for (int f = 0; f < F; ++f) {
        const Vec3 hips(0.01 * f, hips_y(f), 0.0);
        p.at(f, 0) = hips;
        p.at(f, 1) = hips + Vec3(reach(f), 0.0, 0.0);
        p.at(f, 2) = hips + Vec3(0.0, -0.5, 0.0);
    }
    return p;
}

double bump(int f, int centre, int half, double height) {
    const int d = std::abs(f - centre);
    return d >= half ? 0.0 : height * 0.5 * (1.0 + std::cos(kPi * d / half));
}

}  // namespace

TEST_CASE("local_maxima: strict maxima and plateau centres inside the range") {
    const std::vector<double> x{0, 1, 0, 2, 2, 2, 0, 3, 3, 0, 1, 1};
    CHECK(local_maxima(x, 0, 11) == std::vector<int>{1, 4, 7});  // 4: plateau 3..5; 7: lower middle of 7..8
    CHECK(local_maxima(x, 2, 8) == std::vector<int>{4});         // 7..8 runs into the range's end
    CHECK(local_maxima(x, 0, 1).empty());
}

TEST_CASE("peak_prominences: the drop to the higher of the two bases, as scipy") {
    //                              0  1  2  3  4  5  6  7  8
    const std::vector<double> x{0, 3, 1, 2, 0.5, 4, 1, 2, 0};
    const std::vector<double> p = peak_prominences(x, {1, 3, 5, 7}, 0, 8);
    // scipy.signal.peak_prominences(x, [1, 3, 5, 7]) -> [2.5, 1, 4, 1]
    CHECK(p[0] == doctest::Approx(2.5));
    CHECK(p[1] == doctest::Approx(1.0));
    CHECK(p[2] == doctest::Approx(4.0));
    CHECK(p[3] == doctest::Approx(1.0));
    // Within a range the search stops at its ends.
    CHECK(peak_prominences(x, {3}, 2, 4)[0] == doctest::Approx(1.0));
}

TEST_CASE("limb_extremes: a punch's full extension, small wobbles and the separation") {
    // Rest reach 0.3; a punch to 0.8 at frame 200, a second one to 0.5 at 232 (32 frames,
    // 0.27 s later, prominence 0.18), a wobble of 0.05 at 350, a weaker punch to 0.55 at 500.
    auto reach = [](int f) {
        return 0.3 + bump(f, 200, 30, 0.5) + bump(f, 232, 6, 0.2) + bump(f, 350, 20, 0.05) + bump(f, 500, 40, 0.25);
    };
    const Positions p = limbs(700, reach, [](int) { return 1.0; });
    ExtremeSettings s;  // 0.15 H, 0.3 s
    const std::vector<Extreme> e = limb_extremes(p, 120.0, 1.0, {1}, 0, FrameRange{0, 699}, s);
    REQUIRE(e.size() == 2);
    CHECK(e[0].frame == 200);
    CHECK(e[0].joint == 1);
    CHECK_FALSE(e[0].apex);
    CHECK(e[0].prominence == doctest::Approx(0.5).epsilon(0.02));
    CHECK(e[0].value == doctest::Approx(0.8));
    CHECK(e[1].frame == 500);
    CHECK(e[1].prominence == doctest::Approx(0.25).epsilon(0.05));
    // A lower prominence finds the wobble, a shorter separation the second punch.
    s.prominence = 0.04;
    s.separation = 0.05;
    std::vector<int> frames;
    for (const Extreme& x : limb_extremes(p, 120.0, 1.0, {1}, 0, FrameRange{0, 699}, s)) frames.push_back(x.frame);
    CHECK(frames == std::vector<int>{200, 232, 350, 500});
    // A range cuts the search (the peak at 500 alone).
    s = ExtremeSettings{};
    const std::vector<Extreme> late = limb_extremes(p, 120.0, 1.0, {1}, 0, FrameRange{300, 699}, s);
    REQUIRE(late.size() == 1);
    CHECK(late[0].frame == 500);
    // The foot never moves relative to the hips: no extreme.
    CHECK(limb_extremes(p, 120.0, 1.0, {2}, 0, FrameRange{0, 699}, s).empty());
    CHECK_THROWS_AS(limb_extremes(p, 120.0, 1.0, {5}, 0, FrameRange{0, 699}, s), SettingsError);
    CHECK_THROWS_AS(limb_extremes(p, 120.0, 1.0, {1}, 0, FrameRange{0, 700}, s), SettingsError);
    s.prominence = 0.0;
    CHECK_THROWS_WITH_AS(limb_extremes(p, 120.0, 1.0, {1}, 0, FrameRange{0, 699}, s),
                         doctest::Contains("keyposes.extreme_prominence"), SettingsError);
}

TEST_CASE("root_apexes: the top of a jump in flight, not a bob with a foot down") {
    // Hips at 1.0; a jump to 1.3 peaking at frame 300, a bob of 0.05 at 100.
    auto y = [](int f) { return 1.0 + bump(f, 300, 40, 0.3) + bump(f, 100, 30, 0.05); };
    const Positions p = limbs(500, [](int) { return 0.3; }, y);
    FootContacts left, right;
    left.spans = {{0, 270}, {330, 499}};  // both feet leave the ground 271..329
    right.spans = {{0, 275}, {325, 499}};
    const std::vector<Extreme> a = root_apexes(p, 120.0, 1.0, 0, FrameRange{0, 499}, {left, right});
    REQUIRE(a.size() == 1);
    CHECK(a[0].frame == 300);
    CHECK(a[0].apex);
    CHECK(a[0].joint == 0);
    CHECK(a[0].prominence == doctest::Approx(0.3).epsilon(0.02));
    // Without contacts every prominent top is an apex; a higher prominence leaves the bob out.
    CHECK(root_apexes(p, 120.0, 1.0, 0, FrameRange{0, 499}, {}).size() == 2);
    ExtremeSettings s;
    s.apex_prominence = 0.1;
    CHECK(root_apexes(p, 120.0, 1.0, 0, FrameRange{0, 499}, {}, s).size() == 1);
}

TEST_CASE("group_extremes: two hands at full extension 8 frames apart are one key between them") {
    // Joint 1 peaks at 212, joint 2 at 220 (a two-handed slash); another peak far away.
    Positions p(400, 3);
    for (int f = 0; f < 400; ++f) {
        p.at(f, 0) = Vec3(0.0, 1.0, 0.0);
        p.at(f, 1) = p.at(f, 0) + Vec3(0.3 + bump(f, 212, 30, 0.4) + bump(f, 350, 30, 0.4), 0.0, 0.0);
        p.at(f, 2) = p.at(f, 0) + Vec3(0.0, 0.0, 0.3 + bump(f, 220, 30, 0.4));
    }
    const ExtremeSettings s;
    const std::vector<Extreme> e = limb_extremes(p, 120.0, 1.0, {1, 2}, 0, FrameRange{0, 399}, s);
    REQUIRE(e.size() == 3);
    const std::vector<Extreme> g = group_extremes(p, 0, e, 30, 1.0, s);
    REQUIRE(g.size() == 2);
    CHECK(g[0].frame == 216);  // symmetric bumps: the most extended frame for both is the middle
    CHECK(g[1].frame == 350);
    CHECK(g[1].joint == 1);
    // With a shorter separation they stay apart.
    CHECK(group_extremes(p, 0, e, 5, 1.0, s).size() == 3);
}

TEST_CASE("merge_keyposes: fixed keys always, then by priority under the separation") {
    const std::vector<KeySource> sources{
        {0, KeyKind::Fixed},   {500, KeyKind::Fixed},  {260, KeyKind::Fixed},  // ends and a user key (close to 250)
        {100, KeyKind::Extreme}, {120, KeyKind::Extreme},                      // 120: too close to 100
        {380, KeyKind::Contact},
        {90, KeyKind::Valley},  {200, KeyKind::Valley}, {400, KeyKind::Valley},  // 90: too close to the extreme
        {470, KeyKind::Valley},
    };
    const MergedKeyposes m = merge_keyposes(sources, 30);
    CHECK(m.keyposes == std::vector<int>{0, 100, 200, 260, 380, 470, 500});
    CHECK(m.kinds == std::vector<KeyKind>{KeyKind::Fixed, KeyKind::Extreme, KeyKind::Valley, KeyKind::Fixed,
                                          KeyKind::Contact, KeyKind::Valley, KeyKind::Fixed});
    // A hold takes nothing strictly inside it; a take leaves out what is outside it.
    const MergedKeyposes held = merge_keyposes(sources, 30, {{0, 500}}, {{150, 300}});
    CHECK(held.keyposes == std::vector<int>{0, 100, 260, 380, 470, 500});
    const MergedKeyposes take = merge_keyposes(sources, 30, {{0, 250}, {300, 500}});
    CHECK(take.keyposes == std::vector<int>{0, 100, 200, 260, 380, 470, 500});  // fixed keys are never dropped
    const MergedKeyposes outside = merge_keyposes({{0, KeyKind::Fixed}, {10, KeyKind::Valley}, {50, KeyKind::Fixed}}, 1,
                                                  {{0, 5}, {20, 50}});
    CHECK(outside.keyposes == std::vector<int>{0, 50});
    CHECK(std::string(to_string(KeyKind::Extreme)) == "extreme");
    CHECK(key_kind_from_string("contact") == KeyKind::Contact);
    CHECK_THROWS_AS(key_kind_from_string("apex"), SettingsError);
}
