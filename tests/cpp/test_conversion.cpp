// The stage jobs (conversion.hpp): run in full, as prefixes resumed, with a stage's input
// changed in between — always the same bits as convert() given the same settings (issue 19).
#include "monaca/conversion.hpp"

#include "monaca/bvh.hpp"
#include "monaca/error.hpp"
#include "monaca/schedule.hpp"
#include "test_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstring>
#include <memory>
#include <string>

using namespace monaca;

namespace {

// A 2.5 s, 30 fps capture of the test skeleton (monaca_test::small_bvh) walking forward
// with swinging arms and legs; its progress u(t) = t − sin(2πt)/2π stops once a second, so
// the speed has valleys for key poses and peaks fast enough for the fast-motion test.
Motion walking(int frames = 76) {
    const std::string head = monaca_test::small_bvh(1);
    std::string text = head.substr(0, head.find("MOTION"));
    text += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0333333\n";
    const double pi = std::acos(-1.0);
    for (int f = 0; f < frames; ++f) {
        const double t = f / 30.0;
        const double u = t - std::sin(2.0 * pi * t) / (2.0 * pi);
        const double swing = std::sin(2.0 * pi * 0.8 * u);
        // Hips (position + rotation), Spine, Head, LeftArm, LeftForeArm, LeftHand, RightArm,
        // RightForeArm, RightHand, LeftUpLeg, LeftLeg, LeftFoot, RightUpLeg, RightLeg, RightFoot;
        // each rotation Z X Y.
        const double rot[15][3] = {
            {0, 0, 10 * swing},  {0, 5 * swing, 15 * swing},   {0, -5 * swing, 0},
            {-60 + 40 * swing, 0, 20 * swing}, {0, 0, 30 + 25 * swing}, {10 * swing, 0, 0},
            {60 + 40 * swing, 0, -20 * swing}, {0, 0, -30 + 25 * swing}, {-10 * swing, 0, 0},
            {0, 35 * swing, 0}, {0, -20 - 20 * swing, 0}, {0, 10 * swing, 0},
            {0, -35 * swing, 0}, {0, -20 + 20 * swing, 0}, {0, -10 * swing, 0},
        };
        text += std::to_string(12.0 * u) + " " + std::to_string(20.0 + std::abs(swing)) + " 0";
        for (const auto& r : rot)
            for (double v : r) text += " " + std::to_string(v);
        text += "\n";
    }
    return parse_bvh(text, "walking");
}

bool same_bits(const Motion& a, const Motion& b) {
    const auto bytes_equal = [](const auto& x, const auto& y) {
        return x.size() == y.size() && (x.empty() || std::memcmp(x.data(), y.data(), x.size() * sizeof(x[0])) == 0);
    };
    return a.fps() == b.fps() && a.num_frames() == b.num_frames() && a.num_joints() == b.num_joints() &&
           a.translated_joints() == b.translated_joints() && bytes_equal(a.rotations().data, b.rotations().data) &&
           bytes_equal(a.translations().data, b.translations().data);
}

void check_same(const ConversionResult& expected, const Conversion& c) {
    CHECK(c.next_stage().empty());
    CHECK(format_schedule(c.schedule()) == format_schedule(expected.schedule));
    CHECK(same_bits(c.motion(), expected.motion));
    CHECK(same_bits(c.drawings(), expected.drawings));
    CHECK(c.analysis().keyposes.keyposes == expected.analysis.keyposes.keyposes);
    CHECK(c.analysis().stages.size() == expected.analysis.stages.size());
}

Settings with_method(Method m) {
    Settings s;
    s.method = m;
    return s;
}

}  // namespace

TEST_CASE("stage jobs: the stages in order, each run once, give convert()'s bits for every method") {
    const Motion motion = walking();
    CHECK(Conversion::stage_names() ==
          std::vector<std::string>{"analysis", "contacts", "keyposes", "cuts", "inbetweens", "timing", "pose_edit", "output"});
    for (Method m : {Method::Monaca, Method::Ds, Method::Morishima, Method::Roberts}) {
        CAPTURE(to_string(m));
        const ConversionResult expected = convert(motion, with_method(m), "walk.bvh", 1);
        REQUIRE(expected.schedule.keyposes.size() >= 3);
        Conversion c(motion, with_method(m), "walk.bvh", 2);  // threads: not an input
        for (const std::string& stage : Conversion::stage_names()) {
            CHECK(c.next_stage() == stage);
            c.run_until(stage);
            CHECK(c.has_run(stage));
        }
        check_same(expected, c);
        for (const std::string& stage : Conversion::stage_names()) CHECK(c.run_count(stage) == 1);
        const ConversionResult taken = c.take_result();
        CHECK(format_schedule(taken.schedule) == format_schedule(expected.schedule));
        CHECK(same_bits(taken.motion, expected.motion));
    }
}

TEST_CASE("stage jobs: a prefix, then the rest, equals convert(); a shared motion is not copied") {
    const auto motion = std::make_shared<const Motion>(walking());
    const ConversionResult expected = convert(*motion);
    for (const std::string& stage : Conversion::stage_names()) {
        CAPTURE(stage);
        Conversion c(motion);
        c.run_until(stage);
        CHECK(&c.input() == motion.get());
        CHECK(c.motion().num_frames() == (stage == "output" ? expected.motion.num_frames() : 0));
        c.run();
        check_same(expected, c);
    }
}

TEST_CASE("stage jobs: the user's key poses after the analysis equal convert() with keyposes.frames") {
    const Motion motion = walking();
    Conversion c(motion);
    c.run_until("keyposes");
    const std::vector<int> automatic = c.analysis().keyposes.keyposes;
    const FrameRange take = c.analysis().defects.takes.front();
    // The user's own set: the automatic one with its second key dropped and one key added.
    std::vector<int> mine{take.first, (take.first + take.last) / 3, automatic[2] + 5, take.last};
    std::sort(mine.begin(), mine.end());
    mine.erase(std::unique(mine.begin(), mine.end()), mine.end());
    c.set_keyposes(mine);
    CHECK(c.next_stage() == "keyposes");
    CHECK_FALSE(c.has_run("keyposes"));
    CHECK(c.has_run("contacts"));
    c.run();
    Settings s;
    s.keyposes_frames = mine;
    const ConversionResult expected = convert(motion, s);
    check_same(expected, c);
    CHECK(c.schedule().keyposes == mine);
    CHECK(c.run_count("analysis") == 1);
    CHECK(c.run_count("contacts") == 1);
    CHECK(c.run_count("keyposes") == 2);
    CHECK(c.run_count("output") == 1);

    // Back to the automatic key poses: convert()'s default result again.
    c.set_keyposes({});
    c.run();
    check_same(convert(motion), c);
    CHECK(c.run_count("analysis") == 1);
    CHECK(c.run_count("keyposes") == 3);
}

TEST_CASE("stage jobs: the user's camera after the key poses equals convert() with settings.camera") {
    const Motion motion = walking();
    Conversion c(motion);
    c.run_until("cuts");
    Camera cam;
    cam.position = Vec3(30.0, 25.0, 120.0);
    cam.target = Vec3(10.0, 15.0, 0.0);
    c.set_camera(cam);
    c.run();
    Settings s;
    s.camera = cam;
    check_same(convert(motion, s), c);
    CHECK(c.schedule().cuts.size() == 1);
    CHECK(c.run_count("keyposes") == 1);
    CHECK(c.run_count("cuts") == 2);
    CHECK(c.run_count("inbetweens") == 1);  // it had not run before the camera changed
}

TEST_CASE("stage jobs: the host's cut plan after the key poses equals convert() with cuts.plan") {
    const Motion motion = walking();
    Conversion c(motion);
    c.run_until("keyposes");
    const std::vector<int> keys = c.analysis().keyposes.keyposes;
    REQUIRE(keys.size() >= 4);
    Camera front, side;
    front.position = Vec3(10.0, 20.0, 150.0);
    front.target = Vec3(10.0, 15.0, 0.0);
    side.position = Vec3(160.0, 25.0, 10.0);
    side.target = Vec3(10.0, 15.0, 0.0);
    // The second cut a frame after key 2: it starts at key 2, the nearest.
    c.set_cut_plan({HostCut{5, front}, HostCut{keys[2] + 1, side}});
    c.run();
    Settings s;
    s.cut_plan = c.settings().cut_plan;
    check_same(convert(motion, s), c);
    const Schedule& sch = c.schedule();
    REQUIRE(sch.cuts.size() == 2);
    CHECK(sch.cuts[0].camera.position == front.position);
    CHECK(sch.cuts[1].camera.position == side.position);
    CHECK(sch.cuts[0].out_start == 0);
    int key2_out = -1;
    for (const Drawing& d : sch.drawings)
        if (d.role == DrawingRole::Key && d.interval == 2 && d.source_frame == keys[2]) key2_out = d.out_frame;
    CHECK(sch.cuts[1].out_start == key2_out);
    for (const Drawing& d : sch.drawings) CHECK(d.cut == (d.interval >= 2 ? 1 : 0));
    // The plan survives the settings JSON.
    CHECK(format_settings(parse_settings(format_settings(s))) == format_settings(s));
    CHECK(parse_settings(format_settings(s)).cut_plan.size() == 2);
    CHECK(c.run_count("keyposes") == 1);
    c.set_cut_plan({});
    c.run();
    check_same(convert(motion), c);
}

TEST_CASE("host cuts start at the nearest key pose, the earlier of two equally near; two at one key are an error") {
    Camera cam;
    const std::vector<int> keys{0, 10, 20, 40};
    const auto starts = [&](std::vector<int> frames) {
        std::vector<HostCut> plan;
        for (int f : frames) plan.push_back(HostCut{f, cam});
        return host_cut_starts(plan, keys);
    };
    CHECK(starts({7}) == std::vector<int>{0});
    CHECK(starts({0, 14, 29}) == std::vector<int>{0, 1, 2});
    CHECK(starts({0, 15}) == std::vector<int>{0, 1});  // a tie: the earlier key
    CHECK(starts({0, 16}) == std::vector<int>{0, 2});
    CHECK_THROWS_WITH_AS(starts({0, 12, 14}), doctest::Contains("cuts.plan[2]: starts at frame 14, whose nearest key pose (10)"),
                         SettingsError);
    CHECK_THROWS_WITH_AS(starts({0, 35}), doctest::Contains("cuts.plan[1]: starts at frame 35, nearest the clip's last key pose"),
                         SettingsError);
    const CutPlan plan = fixed_camera_plan({cam, cam}, {0, 1, 1}, 41, keys, 120.0);
    REQUIRE(plan.cuts.size() == 2);
    CHECK(plan.cuts[0].frames == FrameRange{0, 9});
    CHECK(plan.cuts[1].frames == FrameRange{10, 40});
    CHECK(plan.cuts[1].intervals == FrameRange{1, 2});
    CHECK_THROWS_AS(fixed_camera_plan({cam}, {0, 1, 0}, 41, keys, 120.0), SettingsError);
    CHECK_THROWS_AS(fixed_camera_plan({cam}, {0, 0}, 41, keys, 120.0), SettingsError);
}

TEST_CASE("stage jobs: an unchanged stage is not run again; a changed setting re-runs its stage and the later ones") {
    const Motion motion = walking();
    Conversion c(motion);
    c.run();
    const std::size_t entries = c.analysis().stages.size();
    c.run();
    c.run_until("cuts");
    for (const std::string& stage : Conversion::stage_names()) CHECK(c.run_count(stage) == 1);
    CHECK(c.analysis().stages.size() == entries);

    // A pose-editing setting: only "pose_edit" and "output" run again.
    Settings s = c.settings();
    s.pose_edit.hand_pinning = false;
    c.set_settings(s);
    CHECK(c.next_stage() == "pose_edit");
    CHECK(c.has_run("timing"));
    c.run();
    CHECK(c.run_count("timing") == 1);
    CHECK(c.run_count("pose_edit") == 2);
    CHECK(c.run_count("output") == 2);
    CHECK(c.analysis().stages.size() == entries);  // the latest run of each stage, once
    check_same(convert(motion, s), c);

    // The koma: from "inbetweens" on (it decides the slots).
    s.timing.koma = 2;
    c.set_settings(s);
    CHECK(c.next_stage() == "inbetweens");
    c.run();
    CHECK(c.run_count("cuts") == 1);
    CHECK(c.run_count("inbetweens") == 2);
    check_same(convert(motion, s), c);

    // The working rate: everything.
    s.working_fps = 60.0;
    c.set_settings(s);
    CHECK(c.next_stage() == "analysis");
    c.run();
    CHECK(c.run_count("analysis") == 2);
    check_same(convert(motion, s), c);

    // Discarding a stage re-runs it and the later ones, and gives the same bits.
    c.discard("timing");
    CHECK(c.has_run("inbetweens"));
    CHECK(c.next_stage() == "timing");
    CHECK(c.schedule().drawings.empty());
    c.run();
    CHECK(c.run_count("inbetweens") == 3);
    CHECK(c.run_count("timing") == 4);
    check_same(convert(motion, s), c);

    // A result taken leaves nothing behind: the next run starts over.
    (void)c.take_result();
    CHECK(c.next_stage() == "analysis");
    CHECK(c.analysis().stages.empty());
}

TEST_CASE("stage jobs: bad changes throw SettingsError naming the setting and change nothing") {
    const Motion motion = walking();
    Conversion c(motion);
    const auto throws_naming = [&](auto&& change, const char* parameter) {
        CAPTURE(parameter);
        try {
            change();
            FAIL("no error");
        } catch (const SettingsError& e) {
            CHECK(e.parameter() == parameter);
        }
    };
    // Before the analysis: the order and sign are known.
    throws_naming([&] { c.set_keyposes({0, 40, 20}); }, "keyposes.frames");
    throws_naming([&] { c.set_keyposes({0, 20, 20}); }, "keyposes.frames");
    throws_naming([&] { c.set_keyposes({-1, 20}); }, "keyposes.frames");
    c.run_until("keyposes");
    const int F = c.analysis().world.num_frames;
    // After it: the clip's frames too.
    throws_naming([&] { c.set_keyposes({0, F}); }, "keyposes.frames");
    throws_naming([&] { c.set_contact_spans(std::array<std::vector<FrameRange>, 2>{{{FrameRange{10, F + 3}}, {}}}); },
                  "contacts.spans");
    throws_naming([&] { c.set_contact_spans(std::array<std::vector<FrameRange>, 2>{{{}, {FrameRange{9, 4}}}}); },
                  "contacts.spans");
    Camera bad;
    bad.target = bad.position;
    throws_naming([&] { c.set_camera(bad); }, "camera.target");
    Camera good;
    throws_naming([&] { c.set_cut_plan({HostCut{0, good}, HostCut{30, bad}}); }, "cuts.plan[1].camera.target");
    throws_naming([&] { c.set_cut_plan({HostCut{20, good}, HostCut{20, good}}); }, "cuts.plan[1].first_frame");
    throws_naming([&] { c.set_cut_plan({HostCut{-1, good}}); }, "cuts.plan[0].first_frame");
    c.set_camera(good);
    throws_naming([&] { c.set_cut_plan({HostCut{0, good}}); }, "cuts.plan");
    c.set_camera(std::nullopt);
    c.set_cut_plan({HostCut{0, good}});
    throws_naming([&] { c.set_camera(good); }, "cuts.plan");  // either order
    c.set_cut_plan({});
    throws_naming([&] { c.set_threads(kMaxThreads + 1); }, "threads");
    throws_naming([&] { c.run_until("in-betweens"); }, "stage");
    throws_naming([&] { (void)c.take_result(); }, "stage");
    Settings s;
    s.timing.koma = 9;
    throws_naming([&] { c.set_settings(s); }, "timing.koma");
    CHECK(c.settings().keyposes_frames.empty());
    CHECK_FALSE(c.settings().camera);
    CHECK(c.settings().cut_plan.empty());
    CHECK(c.settings().timing.koma == 3);
    CHECK(c.next_stage() == "cuts");

    // A set of key poses made valid for one working rate and then read at another fails in
    // its stage, as convert() does, and leaves the earlier stages' results.
    c.set_keyposes({0, F - 1});
    s = c.settings();
    s.working_fps = 30.0;
    c.set_settings(s);
    throws_naming([&] { c.run(); }, "keyposes.frames");
    CHECK(c.has_run("contacts"));
    CHECK(c.next_stage() == "keyposes");
    CHECK(c.analysis().keyposes.keyposes.empty());
    CHECK_THROWS_AS(convert(motion, s), SettingsError);

    // A motion of one frame is refused as convert() refuses it.
    CHECK_THROWS_AS(Conversion(Motion(motion.select_frames({0}, motion.fps()))), InputError);
}
