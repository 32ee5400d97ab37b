// Cuts across viewpoints (paper §5.5, Algorithm 3; spec §3.3) on constructed clips whose
// per-interval views are known: every key interval holds one planar pose whose pose
// triangle has a chosen normal, so Eq. (1) over the interval returns that normal.
#include "monaca/cuts.hpp"
#include "monaca/error.hpp"

#include "test_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <random>
#include <vector>

using namespace monaca;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kFps = 120.0;
const Vec3 kY{0, 1, 0}, kZ{0, 0, 1};

RoleMap one_joint_per_role() {
    RoleMap r;
    for (int i = 0; i < kNumRoles; ++i) r.joints[static_cast<std::size_t>(i)] = i;
    return r;
}

// Horizontal direction at `deg` from +Z toward +X (the character's left when facing +Z).
Vec3 yaw_dir(double deg) {
    const double a = deg * kPi / 180.0;
    return {std::sin(a), 0.0, std::cos(a)};
}

double yaw_of(const Vec3& v) { return std::atan2(v.x, v.z) * 180.0 / kPi; }

// A T-pose in the vertical plane with normal `plane_normal`, facing `face` by its shoulders
// and thighs ((L − R) × Y = face). Its largest triangle (wrists + ankle) has normal
// ±plane_normal, oriented toward `face`.
void plane_pose(Positions& p, int f, const Vec3& plane_normal, const Vec3& face,
                const Vec3& centre) {
    const Vec3 t = glm::cross(kY, plane_normal);
    const Vec3 side = glm::cross(kY, face);
    auto in_plane = [&](double u, double v) { return centre + u * t + v * kY; };
    p.at(f, static_cast<int>(Role::Head)) = in_plane(0.0, 1.7);
    p.at(f, static_cast<int>(Role::Hips)) = in_plane(0.0, 1.0);
    p.at(f, static_cast<int>(Role::LeftElbow)) = in_plane(0.5, 1.5);
    p.at(f, static_cast<int>(Role::RightElbow)) = in_plane(-0.5, 1.5);
    p.at(f, static_cast<int>(Role::LeftWrist)) = in_plane(0.8, 1.5);
    p.at(f, static_cast<int>(Role::RightWrist)) = in_plane(-0.8, 1.5);
    p.at(f, static_cast<int>(Role::LeftKnee)) = in_plane(0.1, 0.5);
    p.at(f, static_cast<int>(Role::RightKnee)) = in_plane(-0.1, 0.5);
    p.at(f, static_cast<int>(Role::LeftAnkle)) = in_plane(0.1, 0.05);
    p.at(f, static_cast<int>(Role::RightAnkle)) = in_plane(-0.1, 0.05);
    p.at(f, static_cast<int>(Role::LeftShoulder)) = centre + 0.2 * side + 1.5 * kY;
    p.at(f, static_cast<int>(Role::RightShoulder)) = centre - 0.2 * side + 1.5 * kY;
    p.at(f, static_cast<int>(Role::LeftThigh)) = centre + 0.1 * side + 0.95 * kY;
    p.at(f, static_cast<int>(Role::RightThigh)) = centre - 0.1 * side + 0.95 * kY;
}

struct IntervalSpec {
    int frames;       // source frames from this key to the next
    double view_deg;  // the interval's pose-triangle normal (yaw from +Z)
    double speed;     // S_3D on the interval
    double face_deg = 0.0;
};

struct TestClip {
    Positions positions;
    std::vector<double> speed;
    std::vector<int> keys;  // 0, k_1, …, F − 1
    int num_frames() const { return positions.num_frames; }
};

// Frame f in [k_i, k_{i+1}) holds interval i's pose; the last frame holds the last one's.
// The character drifts along +X so that cameras of different cuts frame different boxes.
TestClip make_clip(const std::vector<IntervalSpec>& iv) {
    TestClip c;
    c.keys.push_back(0);
    for (const IntervalSpec& i : iv) c.keys.push_back(c.keys.back() + i.frames);
    const int F = c.keys.back() + 1;
    c.positions = Positions(F, kNumRoles);
    c.speed.assign(static_cast<std::size_t>(F), 0.0);
    std::size_t i = 0;
    for (int f = 0; f < F; ++f) {
        while (i + 1 < iv.size() && f >= c.keys[i + 1]) ++i;
        plane_pose(c.positions, f, yaw_dir(iv[i].view_deg), yaw_dir(iv[i].face_deg),
                   Vec3(0.002 * f, 0.0, 0.0));
        c.speed[static_cast<std::size_t>(f)] = iv[i].speed;
    }
    return c;
}

CutPlan plan(const TestClip& c, CutSettings s = {}) {
    return plan_cuts(c.positions, one_joint_per_role(), c.speed, c.keys, kFps, 1.7, s);
}

// The properties every plan with more than one cut must have (spec §3.3).
void check_plan_rules(const TestClip& c, const CutPlan& p, const CutSettings& s) {
    REQUIRE(!p.cuts.empty());
    CHECK(p.cuts.front().frames.first == 0);
    CHECK(p.cuts.back().frames.last == c.num_frames() - 1);
    CHECK(p.cuts.front().intervals.first == 0);
    CHECK(p.cuts.back().intervals.last == static_cast<int>(c.keys.size()) - 2);
    const ViewAnalysis a = analyse_views(c.positions, one_joint_per_role());
    for (std::size_t i = 0; i < p.cuts.size(); ++i) {
        const PlannedCut& cut = p.cuts[i];
        if (i > 0) {  // the cuts tile the clip and the key intervals
            CHECK(cut.frames.first == p.cuts[i - 1].frames.last + 1);
            CHECK(cut.intervals.first == p.cuts[i - 1].intervals.last + 1);
        }
        CHECK(cut.frames.first == c.keys[static_cast<std::size_t>(cut.intervals.first)]);
        CHECK(cut.duration == doctest::Approx(cut.frames.length() / kFps));
        CHECK(cut.view.y == 0.0);
        CHECK(glm::length(cut.view) == doctest::Approx(1.0).epsilon(1e-12));
        // Camera on the circle at the root's height, from the cut's view direction.
        CHECK(cut.camera.position.y == doctest::Approx(cut.camera.target.y).epsilon(1e-12));
        CHECK_VEC3_NEAR(glm::normalize(cut.camera.position - cut.camera.target), cut.view, 1e-12);
        if (p.cuts.size() == 1) continue;
        // All cameras on one side of the imaginary line.
        CHECK(glm::dot(cut.view, p.line.camera_side) >= -1e-12);
        // None shorter than τ; none closer than 30° to its neighbour.
        CHECK(cut.duration >= s.min_duration);
        if (i > 0) CHECK(view_angle_deg(p.cuts[i - 1].view, cut.view) >= s.min_angle_deg);
        // Its view is Eq. (1) over its key range, kept on the camera side.
        const FrameRange r{cut.frames.first, c.keys[static_cast<std::size_t>(cut.intervals.last) + 1]};
        CHECK_VEC3_NEAR(cut.view, keep_camera_side(optimal_view(a, c.speed, r), p.line), 1e-12);
    }
}

}  // namespace

TEST_CASE("cuts: the pair of adjacent views closer than 30 deg merges, the others stay") {
    const TestClip c = make_clip({{240, 20, 1}, {240, 70, 1}, {240, 75, 1}, {240, 20, 1}});
    const CutPlan p = plan(c);
    REQUIRE(p.cuts.size() == 3);
    CHECK(p.cuts[0].frames == FrameRange{0, 239});
    CHECK(p.cuts[1].frames == FrameRange{240, 719});
    CHECK(p.cuts[2].frames == FrameRange{720, 960});
    CHECK(p.cuts[1].intervals == FrameRange{1, 2});
    // Eq. (1) over the merged range: 70° scores 240 + 240 cos 5° + cos 50°, 75° scores
    // 240 cos 5° + 240 + cos 55° (the closing key frame holds the next pose).
    CHECK(yaw_of(p.cuts[0].view) == doctest::Approx(20.0).epsilon(1e-9));
    CHECK(yaw_of(p.cuts[1].view) == doctest::Approx(70.0).epsilon(1e-9));
    CHECK(yaw_of(p.cuts[2].view) == doctest::Approx(20.0).epsilon(1e-9));
    CHECK_VEC3_NEAR(p.line.direction, kZ, 1e-12);
    check_plan_rules(c, p, CutSettings{});
}

TEST_CASE("cuts: a view across the imaginary line is mirrored to the cameras' side") {
    // The faster first interval wins the side vote: the cameras stay on the character's left.
    const TestClip c = make_clip({{240, 40, 2}, {240, -80, 1}});
    const CutPlan p = plan(c);
    CHECK_VEC3_NEAR(p.line.camera_side, Vec3(1, 0, 0), 1e-12);
    REQUIRE(p.cuts.size() == 2);
    CHECK(yaw_of(p.cuts[0].view) == doctest::Approx(40.0).epsilon(1e-9));
    CHECK(yaw_of(p.cuts[1].view) == doctest::Approx(80.0).epsilon(1e-9));  // −80° mirrored
    CHECK(p.cuts[1].camera.position.x > p.cuts[1].camera.target.x);
    check_plan_rules(c, p, CutSettings{});

    // The other way round: the right side wins and the first view is mirrored.
    const TestClip d = make_clip({{240, 40, 1}, {240, -80, 2}});
    const CutPlan q = plan(d);
    CHECK_VEC3_NEAR(q.line.camera_side, Vec3(-1, 0, 0), 1e-12);
    REQUIRE(q.cuts.size() == 2);
    CHECK(yaw_of(q.cuts[0].view) == doctest::Approx(-40.0).epsilon(1e-9));
    CHECK(yaw_of(q.cuts[1].view) == doctest::Approx(-80.0).epsilon(1e-9));
    check_plan_rules(d, q, CutSettings{});

    // Mirroring keeps the front/back component (the face stays in view).
    ImaginaryLine line;
    CHECK_VEC3_NEAR(keep_camera_side(yaw_dir(-30), line), yaw_dir(30), 1e-12);
    CHECK_VEC3_NEAR(keep_camera_side(yaw_dir(-150), line), yaw_dir(150), 1e-12);
    CHECK_VEC3_NEAR(keep_camera_side(yaw_dir(30), line), yaw_dir(30), 1e-12);
}

TEST_CASE("cuts: a cut shorter than tau merges with its shorter neighbour") {
    // Views 35° apart; the 0.2 s middle interval joins the 1.5 s first one, not the 2 s last.
    const TestClip c = make_clip({{180, 10, 1}, {24, 45, 1}, {240, 80, 1}});
    const CutPlan p = plan(c);
    REQUIRE(p.cuts.size() == 2);
    CHECK(p.cuts[0].intervals == FrameRange{0, 1});
    CHECK(p.cuts[0].frames == FrameRange{0, 203});
    CHECK(p.cuts[1].frames == FrameRange{204, 444});
    CHECK(yaw_of(p.cuts[0].view) == doctest::Approx(10.0).epsilon(1e-9));
    CHECK(yaw_of(p.cuts[1].view) == doctest::Approx(80.0).epsilon(1e-9));
    check_plan_rules(c, p, CutSettings{});

    // τ = 0 keeps it.
    CutSettings keep;
    keep.min_duration = 0.0;
    CHECK(plan(c, keep).cuts.size() == 3);
}

TEST_CASE("cuts: the 30 deg rule is applied again after a merge for length") {
    // A: 0.3 s at 60° and fast, B: 2 s at 20°, C: 2 s at 85°, D: 2 s at 10°. No pair is
    // closer than 30°; A is too short and joins B, and A∪B's view is A's 60° (A's speed
    // dominates Eq. (1)), only 25° from C. Algorithm 3 as printed stops here; the rules of
    // §5.5 (and this planner) merge A∪B with C, whose view (60°) stays 50° from D.
    const TestClip c = make_clip({{36, 60, 10}, {240, 20, 1}, {240, 85, 1}, {240, 10, 1}});
    const CutPlan p = plan(c);
    REQUIRE(p.cuts.size() == 2);
    CHECK(p.cuts[0].intervals == FrameRange{0, 2});
    CHECK(p.cuts[1].intervals == FrameRange{3, 3});
    CHECK(yaw_of(p.cuts[0].view) == doctest::Approx(60.0).epsilon(1e-9));
    CHECK(yaw_of(p.cuts[1].view) == doctest::Approx(10.0).epsilon(1e-9));
    check_plan_rules(c, p, CutSettings{});
}

TEST_CASE("cuts: random view sequences always satisfy the rules") {
    std::mt19937 rng(2024);
    std::uniform_int_distribution<int> count(2, 12), length(10, 300);
    std::uniform_real_distribution<double> face(-20.0, 20.0), off(-80.0, 80.0), speed(0.1, 3.0);
    for (int trial = 0; trial < 40; ++trial) {
        std::vector<IntervalSpec> iv(static_cast<std::size_t>(count(rng)));
        for (IntervalSpec& i : iv) {
            i.face_deg = face(rng);
            i.view_deg = i.face_deg + off(rng);
            i.frames = length(rng);
            i.speed = speed(rng);
        }
        const TestClip c = make_clip(iv);
        CutSettings s;
        s.min_duration = (trial % 2) ? 1.0 : 0.5;
        s.min_angle_deg = (trial % 3) ? 30.0 : 45.0;
        CAPTURE(trial);
        check_plan_rules(c, plan(c, s), s);
    }
}

namespace {

// Algorithm 3 as the paper's loops read (cuts.hpp), kept straightforward as the reference
// of plan_cuts' heaps and incremental ranges: every pass scans all pairs (all cuts), and
// every merged cut's view is Eq. (1) recomputed from scratch over its whole key range.
std::vector<PlannedCut> naive_cuts(const Positions& world, const ViewAnalysis& a,
                                   const std::vector<double>& speed, const std::vector<int>& keys,
                                   const CutSettings& s) {
    const int F = world.num_frames;
    std::vector<int> b = keys;
    if (b.front() != 0) b.insert(b.begin(), 0);
    if (b.back() != F - 1) b.push_back(F - 1);
    const int n = static_cast<int>(b.size()) - 1;
    const ImaginaryLine line = imaginary_line(a, speed);
    struct Seg {
        int first, last;
        Vec3 view;
    };
    const auto shown = [&](int first, int last) {
        const int end = b[static_cast<std::size_t>(last) + 1];
        return FrameRange{b[static_cast<std::size_t>(first)], last + 2 == static_cast<int>(b.size()) ? end : end - 1};
    };
    const auto view_of = [&](int first, int last) {
        return keep_camera_side(
            optimal_view(a, speed, {b[static_cast<std::size_t>(first)], b[static_cast<std::size_t>(last) + 1]}), line);
    };
    std::vector<Seg> segs;
    for (int i = 0; i < n; ++i) segs.push_back({i, i, view_of(i, i)});
    const auto merge = [&](std::size_t i) {
        segs[i] = {segs[i].first, segs[i + 1].last, view_of(segs[i].first, segs[i + 1].last)};
        segs.erase(segs.begin() + static_cast<std::ptrdiff_t>(i) + 1);
    };
    while (segs.size() > 1) {
        std::size_t best = 0;
        double best_angle = 1e300;
        int best_frames = 0;
        for (std::size_t i = 0; i + 1 < segs.size(); ++i) {
            const double d = view_angle_deg(segs[i].view, segs[i + 1].view);
            const int f = shown(segs[i].first, segs[i].last).length() +
                          shown(segs[i + 1].first, segs[i + 1].last).length();
            if (d < best_angle || (d == best_angle && f < best_frames)) {
                best_angle = d;
                best_frames = f;
                best = i;
            }
        }
        if (best_angle < s.min_angle_deg) {
            merge(best);
            continue;
        }
        std::size_t shortest = 0;
        double shortest_d = 1e300;
        for (std::size_t i = 0; i < segs.size(); ++i) {
            const double d = shown(segs[i].first, segs[i].last).length() / kFps;
            if (d < shortest_d) {
                shortest_d = d;
                shortest = i;
            }
        }
        if (!(shortest_d < s.min_duration)) break;
        if (shortest + 1 == segs.size()) {
            merge(shortest - 1);
        } else if (shortest == 0) {
            merge(0);
        } else {
            const double prev = shown(segs[shortest - 1].first, segs[shortest - 1].last).length() / kFps;
            const double next = shown(segs[shortest + 1].first, segs[shortest + 1].last).length() / kFps;
            merge(prev < next ? shortest - 1 : shortest);
        }
    }
    std::vector<PlannedCut> out;
    if (segs.size() <= 1) segs = {{0, n - 1, optimal_view(a, speed, {0, F - 1})}};
    for (const Seg& g : segs) {
        PlannedCut c;
        c.frames = shown(g.first, g.last);
        c.intervals = {g.first, g.last};
        c.view = g.view;
        c.camera = fit_camera(world, one_joint_per_role(), c.frames, c.view, 1.7);
        out.push_back(c);
    }
    return out;
}

void check_equals_naive(const Positions& world, const std::vector<double>& speed,
                        const std::vector<int>& keys, const CutSettings& s) {
    const ViewAnalysis a = analyse_views(world, one_joint_per_role());
    const CutPlan p = plan_cuts(world, one_joint_per_role(), a, speed, keys, kFps, 1.7, s);
    const std::vector<PlannedCut> q = naive_cuts(world, a, speed, keys, s);
    REQUIRE(p.cuts.size() == q.size());
    for (std::size_t i = 0; i < q.size(); ++i) {
        CAPTURE(i);
        CHECK(p.cuts[i].frames == q[i].frames);
        CHECK(p.cuts[i].intervals == q[i].intervals);
        CHECK(glm::length(p.cuts[i].view - q[i].view) == 0.0);
        CHECK(glm::length(p.cuts[i].camera.position - q[i].camera.position) == 0.0);
        CHECK(glm::length(p.cuts[i].camera.target - q[i].camera.target) == 0.0);
    }
}

// A random walk of every joint (any pose, no planted views), turning slowly in yaw so that
// key intervals have views a few degrees to tens of degrees apart.
Positions turning_walk(int frames, unsigned seed, double turn_deg_per_frame) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Positions base(frames, kNumRoles), p(frames, kNumRoles);
    for (int j = 0; j < kNumRoles; ++j) base.at(0, j) = Vec3(u(rng), 1.0 + u(rng), 0.3 * u(rng));
    for (int f = 1; f < frames; ++f)
        for (int j = 0; j < kNumRoles; ++j)
            base.at(f, j) = 0.98 * base.at(f - 1, j) + 0.02 * base.at(0, j) + 0.03 * Vec3(u(rng), u(rng), u(rng));
    for (int f = 0; f < frames; ++f) {
        const double a = turn_deg_per_frame * f * kPi / 180.0;
        for (int j = 0; j < kNumRoles; ++j) {
            const Vec3 q = base.at(f, j);
            p.at(f, j) = Vec3(std::cos(a) * q.x + std::sin(a) * q.z, q.y, -std::sin(a) * q.x + std::cos(a) * q.z);
        }
    }
    return p;
}

}  // namespace

TEST_CASE("cuts: plan_cuts equals the straightforward Algorithm 3 on random clips") {
    std::mt19937 rng(77);
    for (int trial = 0; trial < 24; ++trial) {
        CAPTURE(trial);
        const int F = 300 + static_cast<int>(rng() % 3000);
        const Positions p = turning_walk(F, 100u + static_cast<unsigned>(trial), (trial % 4) * 0.05);
        std::uniform_real_distribution<double> sp(0.0, 2.0);
        std::vector<double> speed(static_cast<std::size_t>(F));
        for (double& x : speed) x = sp(rng);
        if (trial % 3 == 0)  // a still stretch: those intervals weigh by area alone
            for (int k = F / 4; k < F / 2; ++k) speed[static_cast<std::size_t>(k)] = 0.0;
        std::vector<int> keys;
        for (int k = static_cast<int>(rng() % 5); k < F; k += 5 + static_cast<int>(rng() % 120)) keys.push_back(k);
        CutSettings s;
        s.min_angle_deg = std::vector<double>{30.0, 10.0, 60.0, 2.0}[static_cast<std::size_t>(trial % 4)];
        s.min_duration = std::vector<double>{1.0, 0.0, 0.4}[static_cast<std::size_t>(trial % 3)];
        check_equals_naive(p, speed, keys, s);
    }
}

TEST_CASE("cuts: one cut absorbing its neighbours one by one (long ranges) equals the reference") {
    // Near-identical views over 20,000 frames and 400 keys: the growing cut is soon longer
    // than 4096 frames, so its view comes from the branch and bound, not the sweep.
    const int F = 20000;
    const Positions p = turning_walk(F, 5u, 0.0);
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> sp(0.5, 1.5);
    std::vector<double> speed(static_cast<std::size_t>(F));
    for (double& x : speed) x = sp(rng);
    std::vector<int> keys;
    for (int k = 0; k < F; k += 50) keys.push_back(k);
    CutSettings s;
    check_equals_naive(p, speed, keys, s);
    s.min_angle_deg = 3.0;
    s.min_duration = 0.0;
    check_equals_naive(p, speed, keys, s);
}

TEST_CASE("cuts off: one cut, one camera, Eq. (1) over the whole clip") {
    const TestClip c = make_clip({{240, 20, 1}, {240, 70, 1}, {240, -60, 1}});
    CutSettings off;
    off.enabled = false;
    const CutPlan p = plan(c, off);
    REQUIRE(p.cuts.size() == 1);
    CHECK(p.cuts[0].frames == FrameRange{0, c.num_frames() - 1});
    CHECK(p.cuts[0].intervals == FrameRange{0, 2});
    const RoleMap roles = one_joint_per_role();
    const ViewAnalysis a = analyse_views(c.positions, roles);
    const Vec3 v = optimal_view(a, c.speed, {0, c.num_frames() - 1});
    CHECK_VEC3_NEAR(p.cuts[0].view, v, 1e-12);
    const Camera cam = fit_camera(c.positions, roles, {0, c.num_frames() - 1}, v, 1.7);
    CHECK_VEC3_NEAR(p.cuts[0].camera.position, cam.position, 1e-12);
    CHECK_VEC3_NEAR(p.cuts[0].camera.target, cam.target, 1e-12);
    CHECK(p.cuts[0].duration == doctest::Approx(c.num_frames() / kFps));

    // Cuts on, but all views within 30°: everything merges into the same single camera.
    const TestClip d = make_clip({{240, 20, 1}, {240, 35, 1}, {240, 45, 1}});
    const CutPlan q = plan(d);
    REQUIRE(q.cuts.size() == 1);
    off.enabled = false;
    CHECK_VEC3_NEAR(q.cuts[0].view, plan(d, off).cuts[0].view, 1e-12);
}

TEST_CASE("cuts: a caller's camera is used as is") {
    Camera cam;
    cam.position = Vec3(3.0, 2.0, 4.0);
    cam.target = Vec3(0.0, 1.0, 0.0);
    cam.fov_deg = 25.0;
    const CutPlan p = single_camera_plan(cam, 100, {0, 40, 99}, kFps);
    REQUIRE(p.cuts.size() == 1);
    CHECK(p.cuts[0].frames == FrameRange{0, 99});
    CHECK(p.cuts[0].intervals == FrameRange{0, 1});
    CHECK(p.cuts[0].camera.position == cam.position);
    CHECK(p.cuts[0].camera.fov_deg == 25.0);
    CHECK_VEC3_NEAR(p.cuts[0].view, Vec3(0.6, 0.0, 0.8), 1e-12);
}

TEST_CASE("cuts: key frames are completed with the clip's ends; bad input is named") {
    const TestClip c = make_clip({{240, 20, 1}, {240, 70, 1}});
    const RoleMap roles = one_joint_per_role();
    // Only the middle key given: 0 and F − 1 are added.
    const CutPlan p = plan_cuts(c.positions, roles, c.speed, {240}, kFps, 1.7);
    REQUIRE(p.cuts.size() == 2);
    CHECK(p.cuts[1].frames == FrameRange{240, 480});

    // A one-frame clip has one cut.
    Positions one(1, kNumRoles);
    plane_pose(one, 0, kZ, kZ, Vec3(0.0));
    const CutPlan single = plan_cuts(one, roles, {1.0}, {0}, kFps, 1.7);
    REQUIRE(single.cuts.size() == 1);
    CHECK(single.cuts[0].frames == FrameRange{0, 0});

    auto parameter_of = [&](auto&& call) -> std::string {
        try {
            call();
        } catch (const SettingsError& e) {
            return e.parameter();
        }
        return "(no error)";
    };
    CutSettings s;
    s.min_angle_deg = -1.0;
    CHECK(parameter_of([&] { plan(c, s); }) == "cuts.min_angle_deg");
    s = CutSettings{};
    s.min_duration = std::nan("");
    CHECK(parameter_of([&] { plan(c, s); }) == "cuts.min_duration");
    CHECK(parameter_of([&] { plan_cuts(c.positions, roles, c.speed, {0, 300, 200}, kFps, 1.7); }) ==
          "keyposes");
    CHECK(parameter_of([&] { plan_cuts(c.positions, roles, c.speed, {0, 481}, kFps, 1.7); }) ==
          "keyposes");
    CHECK(parameter_of([&] { plan_cuts(c.positions, roles, c.speed, c.keys, 0.0, 1.7); }) == "fps");
    ViewSettings vs;
    vs.fov_deg = 200.0;
    CHECK(parameter_of([&] {
              plan_cuts(c.positions, roles, c.speed, c.keys, kFps, 1.7, CutSettings{}, vs);
          }) == "view.fov_deg");
    CHECK_THROWS_AS(plan_cuts(c.positions, roles, std::vector<double>(3, 1.0), c.keys, kFps, 1.7),
                    InputError);
}
