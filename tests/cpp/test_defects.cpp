// Capture defects (spec §3.1, issue 16): each detector on constructed motions with a known
// defect, and none on smooth motion.
#include "monaca/bvh.hpp"
#include "monaca/defects.hpp"
#include "monaca/error.hpp"
#include "monaca/motion.hpp"

#include "test_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <string>
#include <vector>

using namespace monaca;

namespace {

// The small 15-joint skeleton of test_helpers.hpp at 120 fps, moving smoothly: the root walks
// forward at 0.5 units per frame (60 units/s, about 1.3 H/s for its 45-unit height) and bobs,
// every joint swings on its own sine.
Motion smooth(int frames) {
    Motion m = parse_bvh(monaca_test::small_bvh(frames));
    for (int f = 0; f < frames; ++f) {
        const double t = f / 120.0;
        m.translations().at(f, 0) = Vec3(0.5 * f, 20.0 + std::sin(2.0 * t), 0.0);
        for (int j = 0; j < m.num_joints(); ++j) {
            const double deg[3] = {20.0 * std::sin(1.3 * t + j), 15.0 * std::sin(0.7 * t + 0.5 * j), 10.0 * std::cos(t + j)};
            m.rotations().at(f, j) = euler_to_quat(m.skeleton().joint(j).rotation_order, deg);
        }
    }
    return m;
}

double height_of(const Positions& w) { return character_height(w); }

std::vector<std::string> kinds(const DefectReport& r) {
    std::vector<std::string> out;
    for (const Defect& d : r.defects) out.push_back(std::string(to_string(d.kind)) + "/" + to_string(d.action));
    return out;
}

}  // namespace

TEST_CASE("detect_defects: smooth motion has none and is one take") {
    const Motion m = smooth(600);
    const Positions w = world_positions(m);
    const DefectReport r = detect_defects(m, w, height_of(w));
    CHECK(r.defects.empty());
    REQUIRE(r.takes.size() == 1);
    CHECK(r.takes[0] == FrameRange{0, 599});
    CHECK(r.spikes.empty());
    CHECK(r.holds.empty());
    REQUIRE(r.jump_thresholds.size() == static_cast<std::size_t>(m.num_joints()));
    // The threshold is at least the speed floor: 20 H/s at 120 fps.
    for (double t : r.jump_thresholds) CHECK(t >= 20.0 * height_of(w) / 120.0 - 1e-12);
}

TEST_CASE("detect_defects: a one-frame glitch of the root is a spike, repaired by interpolation") {
    Motion m = smooth(600);
    Positions w0 = world_positions(m);
    const double H = height_of(w0);
    m.translations().at(300, 0).x += 2.0 * H;
    Positions w = world_positions(m);
    const DefectReport r = detect_defects(m, w, H);
    REQUIRE(r.defects.size() == 1);
    CHECK(r.defects[0].kind == DefectKind::Spike);
    CHECK(r.defects[0].action == DefectAction::Repaired);
    CHECK(r.defects[0].frames == FrameRange{300, 300});
    CHECK(r.defects[0].size == doctest::Approx(2.0).epsilon(0.05));
    REQUIRE(r.spikes.size() == 1);
    CHECK(r.takes.size() == 1);
    repair_spikes(m, w, r.spikes);
    // The repaired frame lies between its neighbours (the motion is smooth, so close to the
    // clean pose), and the frames around it are untouched.
    for (int j = 0; j < m.num_joints(); ++j) {
        CHECK_VEC3_NEAR(w.at(300, j), w0.at(300, j), 0.01 * H);
        CHECK_VEC3_NEAR(w.at(299, j), w0.at(299, j), 1e-9);
        CHECK_VEC3_NEAR(w.at(301, j), w0.at(301, j), 1e-9);
    }
    // The positions were recomputed from the repaired motion.
    const Positions again = world_positions(m);
    for (int j = 0; j < m.num_joints(); ++j) CHECK_VEC3_NEAR(w.at(300, j), again.at(300, j), 1e-9);
}

TEST_CASE("detect_defects: a glitch of one hand spread over seven frames (a 30 fps file at 120 fps)") {
    Motion m = smooth(800);
    const double H = height_of(world_positions(m));
    // Resampling a 30 fps glitch at file frame g gives a ramp 4g-3 .. 4g+3: the hand's
    // rotation swings it far out and back. A hand moves 2 H only with its translation.
    const int hand = m.skeleton().find("LeftHand");
    REQUIRE(hand > 0);
    // The hand gets a translation channel for the test.
    std::vector<Joint> joints = m.skeleton().joints();
    joints[static_cast<std::size_t>(hand)].channels.insert(joints[static_cast<std::size_t>(hand)].channels.begin(),
                                                           {Channel::Xposition, Channel::Yposition, Channel::Zposition});
    Positions tr(800, 2);
    for (int f = 0; f < 800; ++f) {
        tr.at(f, 0) = m.translations().at(f, 0);
        tr.at(f, 1) = joints[static_cast<std::size_t>(hand)].offset;
    }
    for (int k = -3; k <= 3; ++k) tr.at(400 + k, 1).y += 2.0 * H * (1.0 - std::abs(k) / 4.0);
    Motion g(Skeleton(joints), 120.0, m.rotations(), {0, hand}, tr);
    Positions w = world_positions(g);
    const DefectReport r = detect_defects(g, w, H);
    REQUIRE(r.defects.size() == 1);
    CHECK(r.defects[0].kind == DefectKind::Spike);
    CHECK(r.defects[0].frames == FrameRange{397, 403});
    CHECK(r.defects[0].joint == hand);
    repair_spikes(g, w, r.spikes);
    const Positions w0 = world_positions(m);
    for (int f = 396; f <= 404; ++f) CHECK_VEC3_NEAR(w.at(f, hand), w0.at(f, hand), 0.01 * H);
}

TEST_CASE("detect_defects: a root jump that does not come back is a seam; the takes split there") {
    Motion m = smooth(600);
    const double H = height_of(world_positions(m));
    for (int f = 250; f < 600; ++f) m.translations().at(f, 0).x -= 3.0 * H;  // the next take starts elsewhere
    const Positions w = world_positions(m);
    const DefectReport r = detect_defects(m, w, H);
    REQUIRE(r.defects.size() == 1);
    CHECK(r.defects[0].kind == DefectKind::Seam);
    CHECK(r.defects[0].action == DefectAction::Split);
    CHECK(r.defects[0].frames == FrameRange{249, 250});
    REQUIRE(r.takes.size() == 2);
    CHECK(r.takes[0] == FrameRange{0, 249});
    CHECK(r.takes[1] == FrameRange{250, 599});
    CHECK(r.spikes.empty());
}

TEST_CASE("detect_defects: a synthetic T-pose frame inside the clip is a seam, and excluded") {
    Motion m = smooth(600);
    const double H = height_of(world_positions(m));
    SUBCASE("the next take starts elsewhere") {
        for (int f = 301; f < 600; ++f) m.translations().at(f, 0).z += 1.5 * H;
    }
    SUBCASE("even when the pose after it continues the pose before it") {}
    for (int j = 0; j < m.num_joints(); ++j) m.rotations().at(300, j) = Quat(1.0, 0.0, 0.0, 0.0);
    const Positions w = world_positions(m);
    const DefectReport r = detect_defects(m, w, H);
    REQUIRE(r.defects.size() == 2);
    CHECK(r.defects[0].kind == DefectKind::Seam);
    CHECK(r.defects[0].frames == FrameRange{299, 301});
    CHECK(r.defects[1].kind == DefectKind::Tpose);
    CHECK(r.defects[1].action == DefectAction::Excluded);
    CHECK(r.defects[1].frames == FrameRange{300, 300});
    REQUIRE(r.takes.size() == 2);
    CHECK(r.takes[0] == FrameRange{0, 299});
    CHECK(r.takes[1] == FrameRange{301, 599});
}

TEST_CASE("detect_defects: a frozen span is held, its catch-up jump belongs to it") {
    Motion m = smooth(600);
    const double H = height_of(world_positions(m));
    for (int f = 201; f < 231; ++f) {  // frames 200..230 show frame 200's pose
        m.translations().at(f, 0) = m.translations().at(200, 0);
        for (int j = 0; j < m.num_joints(); ++j) m.rotations().at(f, j) = m.rotations().at(200, j);
    }
    const Positions w = world_positions(m);
    const DefectReport r = detect_defects(m, w, H);
    REQUIRE(r.defects.size() == 1);
    CHECK(r.defects[0].kind == DefectKind::Frozen);
    CHECK(r.defects[0].action == DefectAction::Held);
    CHECK(r.defects[0].frames == FrameRange{200, 230});
    CHECK(r.defects[0].size == doctest::Approx(30.0 / 120.0));
    REQUIRE(r.holds.size() == 1);
    CHECK(r.holds[0].first == 200);
    CHECK(r.holds[0].last >= 231);
    CHECK(r.takes.size() == 1);
    SUBCASE("shorter than frozen_min_duration: no frozen span; the catch-up is then a seam") {
        DefectSettings s;
        s.frozen_min_duration = 0.5;
        const DefectReport r2 = detect_defects(m, w, H, s);
        REQUIRE(r2.defects.size() == 1);
        CHECK(r2.defects[0].kind == DefectKind::Seam);
        CHECK(r2.defects[0].frames == FrameRange{230, 231});
        s.seams = false;
        CHECK(detect_defects(m, w, H, s).defects.empty());
    }
}

TEST_CASE("detect_defects: a clip still from its frame 0 is frozen from frame 0") {
    Motion m = smooth(240);
    for (int f = 1; f < 240; ++f) {
        m.translations().at(f, 0) = m.translations().at(0, 0);
        for (int j = 0; j < m.num_joints(); ++j) m.rotations().at(f, j) = m.rotations().at(0, j);
    }
    const Positions w = world_positions(m);
    const DefectReport r = detect_defects(m, w, height_of(w));
    REQUIRE(r.defects.size() == 1);
    CHECK(r.defects[0].kind == DefectKind::Frozen);
    CHECK(r.defects[0].frames == FrameRange{0, 239});
    REQUIRE(r.holds.size() == 1);
    CHECK(r.holds[0] == FrameRange{0, 239});
}

TEST_CASE("detect_defects: fast motion that does not come back is no defect") {
    // The left forearm swings 180° in two frames and stays there: the hand moves at about
    // 40 H/s, faster than the speed floor, but it is one limb (not a pose discontinuity) and
    // it does not come back (not a spike).
    Motion m = smooth(600);
    const double H = height_of(world_positions(m));
    const int hand = m.skeleton().find("LeftForeArm");
    for (int f = 300; f < 600; ++f) {
        const double a = std::min(1.0, (f - 300) / 2.0) * 180.0;
        const double deg[3] = {a, 0.0, 0.0};
        m.rotations().at(f, hand) = m.rotations().at(f, hand) * euler_to_quat(RotationOrder::ZXY, deg);
    }
    const Positions w = world_positions(m);
    CHECK(detect_defects(m, w, H).defects.empty());
}

TEST_CASE("detect_defects: each detector has its switch; a fragment too short for a take is excluded") {
    Motion m = smooth(600);
    const double H = height_of(world_positions(m));
    m.translations().at(100, 0).x += 2.0 * H;                               // a spike
    for (int f = 400; f < 600; ++f) m.translations().at(f, 0).x += 3.0 * H;  // a seam
    m.translations().at(599, 0).x += 3.0 * H;                               // a last frame on its own
    const Positions w = world_positions(m);
    const DefectReport all = detect_defects(m, w, H);
    CHECK(all.spikes.size() == 1);
    REQUIRE(all.takes.size() == 2);
    CHECK(all.takes[1] == FrameRange{400, 598});
    bool excluded = false;
    for (const Defect& d : all.defects)
        if (d.kind == DefectKind::Seam && d.action == DefectAction::Excluded) excluded = d.frames == FrameRange{599, 599};
    CHECK(excluded);
    DefectSettings off;
    off.spikes = false;
    off.seams = false;
    off.frozen = false;
    const DefectReport none = detect_defects(m, w, H, off);
    CHECK(none.defects.empty());
    CHECK(none.takes.size() == 1);
    off.seams = true;
    const DefectReport seams = detect_defects(m, w, H, off);
    CHECK(seams.spikes.empty());
    CHECK(seams.takes.size() == 2);
}

TEST_CASE("detect_defects: bad settings and inputs name the parameter") {
    const Motion m = smooth(50);
    const Positions w = world_positions(m);
    DefectSettings s;
    s.jump_speed = 0.0;
    CHECK_THROWS_WITH_AS(detect_defects(m, w, 40.0, s), doctest::Contains("defects.jump_speed"), SettingsError);
    s = DefectSettings{};
    s.spike_max_duration = 5.0;
    CHECK_THROWS_WITH_AS(detect_defects(m, w, 40.0, s), doctest::Contains("defects.spike_max_duration"), SettingsError);
    s = DefectSettings{};
    s.frozen_tolerance = -1.0;
    CHECK_THROWS_WITH_AS(detect_defects(m, w, 40.0, s), doctest::Contains("defects.frozen_tolerance"), SettingsError);
    CHECK_THROWS_AS(detect_defects(m, w, 40.0, {}, 50), SettingsError);
    CHECK_THROWS_AS(detect_defects(m, Positions(49, m.num_joints()), 40.0), InputError);
    Motion r = m;
    Positions rw = w;
    CHECK_THROWS_WITH_AS(repair_spikes(r, rw, {FrameRange{0, 3}}), doctest::Contains("defects.spikes"), SettingsError);
    CHECK_THROWS_AS(repair_spikes(r, rw, {FrameRange{45, 49}}), SettingsError);
}
