// Optimal viewpoint (paper §4.2, spec §3.2): pose triangles, face directions, Eq. (1),
// camera fitting and projection, on constructed poses whose answers are known.
#include "monaca/error.hpp"
#include "monaca/view.hpp"

#include "test_helpers.hpp"

#include <doctest/doctest.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <string>
#include <vector>

using namespace monaca;

namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec3 kX{1, 0, 0}, kY{0, 1, 0}, kZ{0, 0, 1};

// One joint per role, joint index = role index (no skeleton needed).
RoleMap one_joint_per_role() {
    RoleMap r;
    for (int i = 0; i < kNumRoles; ++i) r.joints[static_cast<std::size_t>(i)] = i;
    return r;
}

// Rotation about +Y by `deg`: +Z goes to (sin, 0, cos), +X to (cos, 0, −sin).
Vec3 yaw(const Vec3& p, double deg) {
    const double a = deg * kPi / 180.0, c = std::cos(a), s = std::sin(a);
    return {c * p.x + s * p.z, p.y, -s * p.x + c * p.z};
}

Vec3 yaw_dir(double deg) { return yaw(kZ, deg); }

// A T-pose whose 10 triangle joints lie in the vertical plane through `centre` with
// horizontal normal `plane_normal`, and whose shoulders and thighs make it face `face`
// (left − right = Y × face, so (L − R) × Y = face). With plane_normal = face = +Z this is
// an ordinary T-pose facing +Z, left side at +X.
void plane_pose(Positions& p, int f, const Vec3& plane_normal, const Vec3& face,
                const Vec3& centre = Vec3(0.0)) {
    const Vec3 t = glm::cross(kY, plane_normal);  // in-plane horizontal axis (+X for +Z)
    const Vec3 side = glm::cross(kY, face);       // the character's left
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

Positions t_pose_clip(int frames, double yaw_deg = 0.0) {
    Positions p(frames, kNumRoles);
    for (int f = 0; f < frames; ++f) plane_pose(p, f, yaw_dir(yaw_deg), yaw_dir(yaw_deg));
    return p;
}

// A non-planar, asymmetric pose per frame (a random walk of every joint), for properties
// that must hold for any pose.
Positions random_clip(int frames, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    Positions p(frames, kNumRoles);
    for (int j = 0; j < kNumRoles; ++j) p.at(0, j) = Vec3(u(rng), 1.0 + u(rng), u(rng));
    for (int f = 1; f < frames; ++f)
        for (int j = 0; j < kNumRoles; ++j)
            p.at(f, j) = p.at(f - 1, j) + 0.08 * Vec3(u(rng), u(rng), u(rng));
    return p;
}

std::vector<double> random_speed(int frames, unsigned seed) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> u(0.0, 2.0);
    std::vector<double> s(static_cast<std::size_t>(frames));
    for (double& x : s) x = u(rng);
    return s;
}

// Eq. (1) by its definition: score every candidate of the range, O(L²).
double brute_force_best_score(const ViewAnalysis& a, const std::vector<double>& speed,
                              FrameRange r) {
    double best = -1.0;
    for (int k = r.first; k <= r.last; ++k)
        best = std::max(best, view_score(a, speed, r, a.candidates[static_cast<std::size_t>(k)]));
    return best;
}

// The camera-space coordinates of a point: right, up, depth along the view axis.
Vec3 camera_space(const Camera& c, const Vec3& p) {
    const Vec3 fwd = glm::normalize(c.target - c.position);
    const Vec3 right = glm::normalize(glm::cross(fwd, c.up));
    const Vec3 up = glm::cross(right, fwd);
    const Vec3 d = p - c.position;
    return {glm::dot(d, right), glm::dot(d, up), glm::dot(d, fwd)};
}

}  // namespace

TEST_CASE("face direction: (L - R) x Y points where an anatomically labelled T-pose faces") {
    const RoleMap roles = one_joint_per_role();
    for (double deg : {0.0, 90.0, -135.0, 200.0}) {
        const auto f = face_directions(t_pose_clip(3, deg), roles);
        REQUIRE(f.size() == 3);
        for (const Vec3& d : f) CHECK_VEC3_NEAR(d, yaw_dir(deg), 1e-12);
    }
}

TEST_CASE("face direction: hip line when the shoulders are stacked, nearest frame when both are") {
    const RoleMap roles = one_joint_per_role();
    Positions p = t_pose_clip(5);
    // Frame 1: shoulders one above the other (a cartwheel): the thighs still say +Z.
    p.at(1, static_cast<int>(Role::LeftShoulder)) = Vec3(0.0, 1.7, 0.0);
    p.at(1, static_cast<int>(Role::RightShoulder)) = Vec3(0.0, 1.3, 0.0);
    // Frame 3: facing -Z by the thighs, shoulders stacked: the hip line decides.
    p.at(3, static_cast<int>(Role::LeftShoulder)) = Vec3(0.0, 1.7, 0.0);
    p.at(3, static_cast<int>(Role::RightShoulder)) = Vec3(0.0, 1.3, 0.0);
    p.at(3, static_cast<int>(Role::LeftThigh)) = Vec3(-0.1, 0.95, 0.0);
    p.at(3, static_cast<int>(Role::RightThigh)) = Vec3(0.1, 0.95, 0.0);
    // Frame 4: both lines vertical: takes frame 3's direction (the nearest).
    p.at(4, static_cast<int>(Role::LeftShoulder)) = Vec3(0.0, 1.7, 0.0);
    p.at(4, static_cast<int>(Role::RightShoulder)) = Vec3(0.0, 1.3, 0.0);
    p.at(4, static_cast<int>(Role::LeftThigh)) = Vec3(0.0, 1.0, 0.0);
    p.at(4, static_cast<int>(Role::RightThigh)) = Vec3(0.0, 0.9, 0.0);
    const auto f = face_directions(p, roles);
    CHECK_VEC3_NEAR(f[1], kZ, 1e-12);
    CHECK_VEC3_NEAR(f[3], -kZ, 1e-12);
    CHECK_VEC3_NEAR(f[4], -kZ, 1e-12);

    // No frame with a horizontal shoulder or hip line: nothing to fill from.
    for (int k = 0; k < 5; ++k) {
        p.at(k, static_cast<int>(Role::LeftShoulder)) = Vec3(0.0, 1.7, 0.0);
        p.at(k, static_cast<int>(Role::RightShoulder)) = Vec3(0.0, 1.3, 0.0);
        p.at(k, static_cast<int>(Role::LeftThigh)) = Vec3(0.0, 1.0, 0.0);
        p.at(k, static_cast<int>(Role::RightThigh)) = Vec3(0.0, 0.9, 0.0);
    }
    CHECK_THROWS_AS(face_directions(p, roles), InputError);
}

TEST_CASE("face direction from a face bone: world rotation times the bone axis, horizontal") {
    Rotations rot(3, 2, Quat(1, 0, 0, 0));
    rot.at(1, 1) = glm::angleAxis(0.5 * kPi, kY);   // yaw 90°: +Z -> +X
    rot.at(2, 1) = glm::angleAxis(-0.5 * kPi, kX);  // pitch: +Z -> +Y, straight up
    const auto f = face_directions_from_bone(rot, 1, kZ);
    CHECK_VEC3_NEAR(f[0], kZ, 1e-12);
    CHECK_VEC3_NEAR(f[1], kX, 1e-12);
    CHECK_VEC3_NEAR(f[2], kX, 1e-12);  // straight up: the nearest frame's direction
    CHECK_THROWS_AS(face_directions_from_bone(rot, 2, kZ), SettingsError);
    CHECK_THROWS_AS(face_directions_from_bone(rot, 1, Vec3(0.0)), SettingsError);
}

TEST_CASE("pose triangle: the T-pose's largest triangle is wrists + ankle, normal to the face") {
    const RoleMap roles = one_joint_per_role();
    const Positions p = t_pose_clip(1);
    const auto tri = pose_triangles(p, roles, face_directions(p, roles));
    REQUIRE(tri.size() == 1);
    // Wrists at (±0.8, 1.5), left ankle at (0.1, 0.05): base 1.6, height 1.45. The right
    // ankle ties; the lexicographic first (left ankle) is kept.
    CHECK(tri[0].area == doctest::Approx(0.5 * 1.6 * 1.45).epsilon(1e-12));
    CHECK(tri[0].joints == std::array<int, 3>{static_cast<int>(Role::LeftWrist),
                                              static_cast<int>(Role::RightWrist),
                                              static_cast<int>(Role::LeftAnkle)});
    CHECK_VEC3_NEAR(tri[0].normal, kZ, 1e-12);

    // Given a face direction toward -Z, the other normal is chosen.
    const auto back = pose_triangles(p, roles, {-kZ});
    CHECK_VEC3_NEAR(back[0].normal, -kZ, 1e-12);
}

TEST_CASE("pose triangle: on any pose, the largest of the 120, unit normal facing the face") {
    const RoleMap roles = one_joint_per_role();
    const Positions p = random_clip(50, 7);
    const auto face = face_directions(p, roles);
    const auto tri = pose_triangles(p, roles, face);
    const auto joints = pose_triangle_joints(roles);
    for (int f = 0; f < p.num_frames; ++f) {
        const PoseTriangle& t = tri[static_cast<std::size_t>(f)];
        double largest = 0.0;
        for (int a = 0; a < 10; ++a)
            for (int b = a + 1; b < 10; ++b)
                for (int c = b + 1; c < 10; ++c) {
                    const Vec3 A = p.at(f, joints[a]), B = p.at(f, joints[b]), C = p.at(f, joints[c]);
                    largest = std::max(largest, 0.5 * glm::length(glm::cross(B - A, C - A)));
                }
        CHECK(t.area == doctest::Approx(largest).epsilon(1e-12));
        const Vec3 A = p.at(f, t.joints[0]), B = p.at(f, t.joints[1]), C = p.at(f, t.joints[2]);
        CHECK(0.5 * glm::length(glm::cross(B - A, C - A)) == doctest::Approx(t.area).epsilon(1e-12));
        CHECK(glm::length(t.normal) == doctest::Approx(1.0).epsilon(1e-12));
        CHECK(std::abs(glm::dot(t.normal, B - A)) < 1e-9);
        CHECK(std::abs(glm::dot(t.normal, C - A)) < 1e-9);
        CHECK(glm::dot(t.normal, face[static_cast<std::size_t>(f)]) >= 0.0);
    }
}

TEST_CASE("pose triangle: degenerate pose, bad values and roles are reported") {
    const RoleMap roles = one_joint_per_role();
    Positions line(1, kNumRoles);
    for (int j = 0; j < kNumRoles; ++j) line.at(0, j) = Vec3(0.0, 0.1 * j, 0.0);  // collinear
    const auto tri = pose_triangles(line, roles, {kX});
    CHECK(tri[0].area == 0.0);
    CHECK_VEC3_NEAR(tri[0].normal, kX, 1e-12);

    Positions p = t_pose_clip(2);
    CHECK_THROWS_AS(pose_triangles(p, roles, {kZ}), InputError);  // one direction, two frames
    p.at(1, static_cast<int>(Role::LeftKnee)).y = std::nan("");
    CHECK_THROWS_AS(pose_triangles(p, roles, {kZ, kZ}), InputError);
    RoleMap bad = roles;
    bad[Role::Head] = kNumRoles;  // outside the positions
    CHECK_THROWS_AS(pose_triangles(t_pose_clip(1), bad, {kZ}), RoleError);
}

TEST_CASE("Eq. (1): a T-pose is seen from the front, where its projected triangle is largest") {
    const RoleMap roles = one_joint_per_role();
    const Positions p = t_pose_clip(20);
    const ViewAnalysis a = analyse_views(p, roles);
    const std::vector<double> speed(20, 1.0);
    const Vec3 v = optimal_view(a, speed, {0, 19});
    CHECK_VEC3_NEAR(v, kZ, 1e-12);  // front/back axis, on the face side
    // No horizontal direction shows more projected area: check a 1° grid.
    const double front = view_score(a, speed, {0, 19}, v);
    // (From behind, 180°, the same area shows: |n · v| does not see the side.)
    for (int deg = 1; deg < 360; ++deg) {
        const double score = view_score(a, speed, {0, 19}, yaw_dir(deg));
        if (deg == 180)
            CHECK(score == doctest::Approx(front).epsilon(1e-12));
        else
            CHECK(score < front);
    }
    CHECK(front == doctest::Approx(20 * 0.5 * 1.6 * 1.45).epsilon(1e-12));
}

TEST_CASE("Eq. (1): rotating the pose by 90 deg about Y rotates the chosen view by 90 deg") {
    const RoleMap roles = one_joint_per_role();
    const std::vector<double> speed(20, 1.0);
    const Vec3 v0 = optimal_view(analyse_views(t_pose_clip(20, 0.0), roles), speed, {0, 19});
    const Vec3 v90 = optimal_view(analyse_views(t_pose_clip(20, 90.0), roles), speed, {0, 19});
    CHECK_VEC3_NEAR(v90, yaw(v0, 90.0), 1e-12);
    CHECK_VEC3_NEAR(v90, kX, 1e-12);

    // The same for an asymmetric, moving 3D pose and an arbitrary angle.
    const Positions p = random_clip(200, 11);
    const std::vector<double> s = random_speed(200, 12);
    for (double deg : {90.0, 37.0}) {
        Positions q = p;
        for (Vec3& x : q.data) x = yaw(x, deg);
        const Vec3 a = optimal_view(analyse_views(p, roles), s, {0, 199});
        const Vec3 b = optimal_view(analyse_views(q, roles), s, {0, 199});
        CHECK_VEC3_NEAR(b, yaw(a, deg), 1e-9);
    }
}

TEST_CASE("Eq. (1): the optimal view is the best candidate that brute force finds") {
    const RoleMap roles = one_joint_per_role();
    for (unsigned seed : {1u, 2u, 3u}) {
        const Positions p = random_clip(400, seed);
        const ViewAnalysis a = analyse_views(p, roles);
        std::vector<double> speed = random_speed(400, seed + 100);
        for (int k = 50; k < 60; ++k) speed[static_cast<std::size_t>(k)] = 0.0;  // a still stretch
        for (FrameRange r : {FrameRange{0, 399}, FrameRange{10, 30}, FrameRange{123, 124},
                             FrameRange{77, 77}, FrameRange{40, 250}}) {
            const Vec3 v = optimal_view(a, speed, r);
            CHECK(v.y == 0.0);
            CHECK(glm::length(v) == doctest::Approx(1.0).epsilon(1e-12));
            const double best = brute_force_best_score(a, speed, r);
            CHECK(view_score(a, speed, r, v) >= best * (1.0 - 1e-9));
            // The answer is one of the range's candidates (Eq. (1) picks among v_i..v_j).
            bool is_candidate = false;
            for (int k = r.first; k <= r.last; ++k)
                is_candidate = is_candidate ||
                               glm::length(v - a.candidates[static_cast<std::size_t>(k)]) == 0.0;
            CHECK(is_candidate);
        }
    }
}

TEST_CASE("Eq. (1): merged ranges give exactly the view of the whole range") {
    const RoleMap roles = one_joint_per_role();
    const Positions p = random_clip(300, 5);
    const ViewAnalysis a = analyse_views(p, roles);
    const std::vector<double> speed = random_speed(300, 6);
    // Key intervals share their key frame ([0, 40] + [40, 130]) or just touch.
    const RangeView ab = RangeView::merged(RangeView(a, speed, {0, 40}), RangeView(a, speed, {40, 130}));
    CHECK(ab.frames() == FrameRange{0, 130});
    CHECK(glm::length(ab.best_view() - optimal_view(a, speed, {0, 130})) == 0.0);
    const RangeView abc = RangeView::merged(ab, RangeView(a, speed, {131, 299}));
    CHECK(glm::length(abc.best_view() - optimal_view(a, speed, {0, 299})) == 0.0);
    // A still range merged with a moving one uses the speed again.
    std::vector<double> still = speed;
    for (int k = 0; k <= 40; ++k) still[static_cast<std::size_t>(k)] = 0.0;
    const RangeView m = RangeView::merged(RangeView(a, still, {0, 40}), RangeView(a, still, {40, 299}));
    CHECK(glm::length(m.best_view() - optimal_view(a, still, {0, 299})) == 0.0);
    CHECK_THROWS_AS(RangeView::merged(RangeView(a, speed, {0, 40}), RangeView(a, speed, {42, 50})),
                    SettingsError);
    CHECK_THROWS_AS(RangeView::merged(RangeView(a, speed, {0, 40}), RangeView(a, still, {40, 50})),
                    SettingsError);
}

// Eq. (1) by its definition with the documented tie rule, in long double: every
// candidate's score, then the earliest frame within 1e-12 of the total weight of the best.
static Vec3 brute_force_view(const ViewAnalysis& a, const std::vector<double>& speed, FrameRange r) {
    bool moving = false;
    for (int k = r.first; k <= r.last; ++k) {
        const PoseTriangle& t = a.triangles[static_cast<std::size_t>(k)];
        moving = moving || (std::hypot(t.normal.x, t.normal.z) * t.area > 0.0 &&
                            speed[static_cast<std::size_t>(k)] > 0.0);
    }
    std::vector<long double> score(static_cast<std::size_t>(r.length()), 0.0L);
    long double total = 0.0L, best = -1.0L;
    for (int k = r.first; k <= r.last; ++k) {
        const PoseTriangle& t = a.triangles[static_cast<std::size_t>(k)];
        const long double w = t.area * (moving ? speed[static_cast<std::size_t>(k)] : 1.0);
        total += w * std::hypot(static_cast<long double>(t.normal.x), static_cast<long double>(t.normal.z));
    }
    for (int c = r.first; c <= r.last; ++c) {
        const Vec3& u = a.candidates[static_cast<std::size_t>(c)];
        long double s = 0.0L;
        for (int k = r.first; k <= r.last; ++k) {
            const PoseTriangle& t = a.triangles[static_cast<std::size_t>(k)];
            const long double w = t.area * (moving ? speed[static_cast<std::size_t>(k)] : 1.0);
            s += w * std::abs(static_cast<long double>(t.normal.x) * u.x +
                              static_cast<long double>(t.normal.z) * u.z);
        }
        score[static_cast<std::size_t>(c - r.first)] = s;
        best = std::max(best, s);
    }
    for (int c = r.first; c <= r.last; ++c)
        if (score[static_cast<std::size_t>(c - r.first)] >= best - 1e-12L * total)
            return a.candidates[static_cast<std::size_t>(c)];
    return Vec3(0.0);
}

TEST_CASE("Eq. (1): the sweep, the branch and bound and brute force agree") {
    const RoleMap roles = one_joint_per_role();
    for (unsigned seed : {11u, 12u}) {
        // Long enough for the automatic choice to take the branch and bound (>= 4096 frames).
        const int F = 5000;
        const Positions p = random_clip(F, seed);
        const ViewAnalysis a = analyse_views(p, roles);
        std::vector<double> speed = random_speed(F, seed + 7);
        for (int k = 600; k < 900; ++k) speed[static_cast<std::size_t>(k)] = 0.0;
        std::mt19937 rng(seed);
        for (int trial = 0; trial < 12; ++trial) {
            int x = static_cast<int>(rng() % F), y = static_cast<int>(rng() % F);
            if (trial == 0) x = 0, y = F - 1;
            if (trial == 1) x = 600, y = 899;  // still: the areas alone
            if (x > y) std::swap(x, y);
            const FrameRange r{x, y};
            CAPTURE(x);
            CAPTURE(y);
            const RangeView v(a, speed, r);
            const Vec3 sweep = v.best_view(RangeView::Search::Sweep);
            const Vec3 bb = v.best_view(RangeView::Search::BranchAndBound);
            CHECK(glm::length(sweep - bb) == 0.0);
            CHECK(glm::length(optimal_view(a, speed, r) - bb) == 0.0);
            if (r.length() <= 1500) CHECK(glm::length(brute_force_view(a, speed, r) - bb) == 0.0);
        }
    }
}

TEST_CASE("Eq. (1): identical poses tie exactly and the earliest frame wins") {
    const RoleMap roles = one_joint_per_role();
    // 40 copies of one 150-frame clip: every candidate recurs 40 times with equal scores.
    const Positions base = random_clip(150, 21);
    Positions p(6000, kNumRoles);
    for (int f = 0; f < 6000; ++f)
        for (int j = 0; j < kNumRoles; ++j) p.at(f, j) = base.at(f % 150, j);
    const ViewAnalysis a = analyse_views(p, roles);
    std::vector<double> speed(6000);
    const std::vector<double> s0 = random_speed(150, 22);
    for (int f = 0; f < 6000; ++f) speed[static_cast<std::size_t>(f)] = s0[static_cast<std::size_t>(f % 150)];
    const RangeView v(a, speed, {0, 5999});
    const Vec3 bb = v.best_view(RangeView::Search::BranchAndBound);
    CHECK(glm::length(v.best_view(RangeView::Search::Sweep) - bb) == 0.0);
    CHECK(glm::length(bb - brute_force_view(a, speed, {0, 149})) == 0.0);
}

TEST_CASE("Eq. (1): a range merged from many pieces equals the range built at once") {
    const RoleMap roles = one_joint_per_role();
    const int F = 9000;
    const Positions p = random_clip(F, 31);
    const ViewAnalysis a = analyse_views(p, roles);
    std::vector<double> speed = random_speed(F, 32);
    for (int k = 0; k < 700; ++k) speed[static_cast<std::size_t>(k)] = 0.0;  // a still start
    const auto clip = RangeView::clip(a, speed);
    std::mt19937 rng(33);
    std::uniform_int_distribution<int> len(1, 400);
    // Grow one range piece by piece, on the left and on the right, pieces sharing their
    // first frame with the range or starting after it (both forms of key intervals).
    const int mid = F / 2;
    RangeView grown(clip, {mid, mid + len(rng)});
    int step = 0;
    while (grown.frames().first > 0 || grown.frames().last < F - 1) {
        const bool left = (step++ % 3 == 0 && grown.frames().first > 0) || grown.frames().last == F - 1;
        const bool share = rng() % 2 == 0;
        if (left) {
            const int last = share ? grown.frames().first : grown.frames().first - 1;
            const int first = std::max(0, last - len(rng));
            grown = RangeView::merged(RangeView(clip, {first, last}), std::move(grown));
        } else {
            const int first = share ? grown.frames().last : grown.frames().last + 1;
            const int last = std::min(F - 1, first + len(rng));
            grown = RangeView::merged(std::move(grown), RangeView(clip, {first, last}));
        }
        CHECK(grown.num_runs() <= static_cast<int>(std::log2(grown.frames().length())) + 2);
        if (step % 7 == 0 || grown.frames().length() == F) {
            CAPTURE(step);
            const RangeView whole(a, speed, grown.frames());
            CHECK(glm::length(grown.best_view() - whole.best_view(RangeView::Search::Sweep)) == 0.0);
            CHECK(glm::length(grown.best_view(RangeView::Search::Sweep) -
                              grown.best_view(RangeView::Search::BranchAndBound)) == 0.0);
        }
    }
    CHECK(grown.frames() == FrameRange{0, F - 1});
}

// A clip from raw 64-bit draws (no std:: distribution, whose output is the library's own)
// at a given scale, so that its poses are the same wherever the test runs.
static Positions portable_clip(int frames, std::uint64_t seed, double scale) {
    std::mt19937_64 rng(seed);
    const auto u = [&] { return std::ldexp(static_cast<double>(rng() >> 11), -52) - 1.0; };  // [-1, 1)
    Positions p(frames, kNumRoles);
    for (int j = 0; j < kNumRoles; ++j) p.at(0, j) = scale * Vec3(u(), 1.0 + u(), u());
    for (int f = 1; f < frames; ++f)
        for (int j = 0; j < kNumRoles; ++j) p.at(f, j) = p.at(f - 1, j) + 0.08 * scale * Vec3(u(), u(), u());
    return p;
}

TEST_CASE("Eq. (1): the views are the same with either 128-bit integer") {
    // The winners' frames on clips of three scales (the fixed-point unit follows the clip's
    // largest component), speeds with still stretches and a clip of repeated poses (exact
    // ties), recorded from the build with the compiler's __int128. scripts/sanitize.sh builds
    // with the portable one (MONACA_SCALAR), so CI checks that both give these same views;
    // test_int128.cpp checks the arithmetic itself. A change to view.cpp that moves a winner
    // on purpose updates the list from the default build. (The candidates' angles come from
    // the C library's atan2, glibc's here; another libm may break a near-tie differently.)
    const RoleMap roles = one_joint_per_role();
    std::vector<int> winners;
    for (const double scale : {1e-4, 1.0, 3e5}) {
        for (const std::uint64_t seed : {11u, 12u}) {
            Positions p = portable_clip(600, seed * 7 + static_cast<std::uint64_t>(scale), scale);
            if (seed == 12u)  // 60-frame poses repeated: every candidate recurs ten times
                for (int f = 60; f < 600; ++f)
                    for (int j = 0; j < kNumRoles; ++j) p.at(f, j) = p.at(f % 60, j);
            const ViewAnalysis a = analyse_views(p, roles);
            std::mt19937_64 rng(seed);
            std::vector<double> speed(600);
            for (double& s : speed) s = std::ldexp(static_cast<double>(rng() >> 11), -52);
            if (seed == 12u)  // and their speeds: equal scores
                for (int f = 60; f < 600; ++f) speed[static_cast<std::size_t>(f)] = speed[static_cast<std::size_t>(f % 60)];
            for (int k = 200; k < 260; ++k) speed[static_cast<std::size_t>(k)] = 0.0;
            const auto clip = RangeView::clip(a, speed);
            for (FrameRange r : {FrameRange{0, 599}, FrameRange{0, 59}, FrameRange{37, 211},
                                 FrameRange{200, 259}, FrameRange{205, 300}, FrameRange{400, 401},
                                 FrameRange{123, 517}}) {
                const Vec3 v = RangeView(clip, r).best_view();
                int frame = -1;
                for (int k = r.first; k <= r.last && frame < 0; ++k)
                    if (glm::length(v - a.candidates[static_cast<std::size_t>(k)]) == 0.0) frame = k;
                winners.push_back(frame);
            }
        }
    }
    const std::vector<int> expected = {454, 38, 135, 256, 284, 401, 398, 24,  24,  84,  259, 205, 400, 144,
                                       350, 23, 98,  202, 293, 401, 444, 44,  44,  44,  224, 227, 400, 164,
                                       278, 16, 185, 254, 228, 401, 359, 25,  25,  85,  205, 207, 400, 145};
    std::string got;
    for (int w : winners) got += std::to_string(w) + ", ";
    CAPTURE(got);
    CHECK(winners == expected);
}

TEST_CASE("Eq. (1): candidates are horizontal; a near-vertical normal falls back to the face") {
    const RoleMap roles = one_joint_per_role();
    // Lying flat on the floor, face up and toward +X by the shoulders: the largest triangle
    // is horizontal, so its normal (+Y) gives no camera direction on the circle.
    Positions p(1, kNumRoles);
    plane_pose(p, 0, kZ, kZ);
    for (Vec3& x : p.data) x = Vec3(x.x, 0.0, -x.y);  // tip over backwards onto the floor
    // Left − right = −Z, so (L − R) × Y = +X.
    p.at(0, static_cast<int>(Role::LeftShoulder)) = Vec3(0.0, 0.0, -0.2);
    p.at(0, static_cast<int>(Role::RightShoulder)) = Vec3(0.0, 0.0, 0.2);
    const ViewAnalysis a = analyse_views(p, roles);
    CHECK(std::abs(a.triangles[0].normal.y) == doctest::Approx(1.0).epsilon(1e-12));
    CHECK_VEC3_NEAR(a.face[0], kX, 1e-12);
    CHECK_VEC3_NEAR(a.candidates[0], kX, 1e-12);

    // A tilted normal is projected and renormalized.
    Positions q(1, kNumRoles);
    plane_pose(q, 0, kZ, kZ);
    for (Vec3& x : q.data) x = Vec3(x.x, x.y * std::cos(0.3), x.y * std::sin(0.3));  // lean 17°
    const ViewAnalysis b = analyse_views(q, roles);
    CHECK_VEC3_NEAR(b.candidates[0], kZ, 1e-12);
}

TEST_CASE("Eq. (1): still ranges, caller face directions and bad input") {
    const RoleMap roles = one_joint_per_role();
    const Positions p = t_pose_clip(10, 30.0);
    const ViewAnalysis a = analyse_views(p, roles);
    // Speed zero everywhere: the widest silhouette still decides.
    CHECK_VEC3_NEAR(optimal_view(a, std::vector<double>(10, 0.0), {0, 9}), yaw_dir(30.0), 1e-12);

    // A host face bone looking the other way flips the normals and so the camera side.
    const ViewAnalysis b = analyse_views(p, roles, std::vector<Vec3>(10, -yaw_dir(30.0)));
    CHECK_VEC3_NEAR(optimal_view(b, std::vector<double>(10, 1.0), {0, 9}), -yaw_dir(30.0), 1e-12);

    const std::vector<double> ok(10, 1.0);
    CHECK_THROWS_AS(optimal_view(a, std::vector<double>(9, 1.0), {0, 8}), InputError);
    std::vector<double> negative = ok;
    negative[3] = -1.0;
    CHECK_THROWS_AS(optimal_view(a, negative, {0, 9}), InputError);
    CHECK_THROWS_AS(optimal_view(a, ok, {0, 10}), SettingsError);
    CHECK_THROWS_AS(optimal_view(a, ok, {5, 4}), SettingsError);
    CHECK_THROWS_AS(analyse_views(p, roles, std::vector<Vec3>(3, kZ)), InputError);
    CHECK_THROWS_AS(analyse_views(Positions(0, kNumRoles), roles), InputError);
}

TEST_CASE("camera: fitted at the root's height, every joint inside the field of view, tight") {
    const RoleMap roles = one_joint_per_role();
    // A T-pose walking 3 units along +X while bobbing: the box is wide.
    Positions p(60, kNumRoles);
    for (int f = 0; f < 60; ++f)
        plane_pose(p, f, kZ, kZ, Vec3(0.05 * f, 0.05 * std::sin(0.3 * f), 0.0));
    const double H = 1.7;
    for (double deg : {0.0, 40.0, 90.0, 200.0}) {
        ViewSettings vs;
        vs.fov_deg = 35.0;
        vs.margin = 0.1;
        const Vec3 view = yaw_dir(deg);
        const Camera c = fit_camera(p, roles, {0, 59}, view, H, vs);
        double hips_y = 0.0;
        for (int f = 0; f < 60; ++f) hips_y += p.at(f, static_cast<int>(Role::Hips)).y;
        hips_y /= 60.0;
        CHECK(c.position.y == doctest::Approx(hips_y).epsilon(1e-12));
        CHECK(c.target.y == doctest::Approx(hips_y).epsilon(1e-12));
        CHECK_VEC3_NEAR(glm::normalize(c.position - c.target), view, 1e-12);
        CHECK(c.fov_deg == 35.0);
        CHECK_FALSE(c.orthographic);

        // Every padded bounding-box corner lies inside the view cone, and one is on its edge.
        Vec3 lo(1e300), hi(-1e300);
        for (const Vec3& x : p.data) lo = glm::min(lo, x), hi = glm::max(hi, x);
        lo -= Vec3(0.1 * H);
        hi += Vec3(0.1 * H);
        const double t = std::tan(0.5 * 35.0 * kPi / 180.0);
        double worst = 0.0;
        for (int k = 0; k < 8; ++k) {
            const Vec3 corner((k & 1) ? hi.x : lo.x, (k & 2) ? hi.y : lo.y, (k & 4) ? hi.z : lo.z);
            const Vec3 cs = camera_space(c, corner);
            REQUIRE(cs.z > 0.0);
            worst = std::max(worst, std::max(std::abs(cs.x), std::abs(cs.y)) / (t * cs.z));
        }
        CHECK(worst == doctest::Approx(1.0).epsilon(1e-9));
        for (const Vec3& x : p.data) {
            const Vec3 cs = camera_space(c, x);
            CHECK(std::abs(cs.x) <= t * cs.z);
            CHECK(std::abs(cs.y) <= t * cs.z);
        }
    }
    ViewSettings ortho;
    ortho.orthographic = true;
    const Camera o = fit_camera(p, roles, {0, 59}, kZ, H, ortho);
    CHECK(o.orthographic);
    // Front view of the walk: the box's widest extent across the view is its x extent.
    Vec3 lo(1e300), hi(-1e300);
    for (const Vec3& x : p.data) lo = glm::min(lo, x), hi = glm::max(hi, x);
    CHECK(o.ortho_scale == doctest::Approx(hi.x - lo.x + 0.2 * H).epsilon(1e-12));

    CHECK_THROWS_AS(fit_camera(p, roles, {0, 59}, kY, H), SettingsError);     // vertical view
    CHECK_THROWS_AS(fit_camera(p, roles, {0, 60}, kZ, H), SettingsError);     // range
    CHECK_THROWS_AS(fit_camera(p, roles, {0, 59}, kZ, 0.0), SettingsError);   // height
}

TEST_CASE("projection: known points, perspective and orthographic, in units of H") {
    Camera c;
    c.position = Vec3(0.0, 0.0, 10.0);
    c.target = Vec3(0.0);
    const double H = 2.0;
    // On the target plane both modes keep the world size (divided by H).
    CHECK_VEC3_NEAR(Vec3(project_point(Vec3(1, 2, 0), c, H), 0.0), Vec3(0.5, 1.0, 0.0), 1e-12);
    // Twice as deep: half the size in perspective, unchanged in orthographic.
    CHECK_VEC3_NEAR(Vec3(project_point(Vec3(1, -2, -10), c, H), 0.0), Vec3(0.25, -0.5, 0.0), 1e-12);
    Camera o = c;
    o.orthographic = true;
    CHECK_VEC3_NEAR(Vec3(project_point(Vec3(1, -2, -10), o, H), 0.0), Vec3(0.5, -1.0, 0.0), 1e-12);
    CHECK_VEC3_NEAR(Vec3(project_point(Vec3(1, 2, 0), o, H), 0.0), Vec3(0.5, 1.0, 0.0), 1e-12);

    // Looking along +X with Y up, +Z is to the right (right-handed).
    Camera side;
    side.position = Vec3(-5.0, 1.0, 0.0);
    side.target = Vec3(0.0, 1.0, 0.0);
    CHECK_VEC3_NEAR(Vec3(project_point(Vec3(0, 1, 1), side, 1.0), 0.0), Vec3(1, 0, 0), 1e-12);
    CHECK_VEC3_NEAR(Vec3(project_point(Vec3(5, 3, 0), side, 1.0), 0.0), Vec3(0, 1, 0), 1e-12);

    // Whole arrays agree with single points; the camera is used as is.
    Positions p(2, 3);
    for (int k = 0; k < 6; ++k) p.data[static_cast<std::size_t>(k)] = Vec3(0.3 * k, 0.1 - 0.2 * k, 0.5 * k - 1.0);
    const Positions2D q = project(p, c, H);
    REQUIRE(q.num_frames == 2);
    REQUIRE(q.num_joints == 3);
    for (int k = 0; k < 6; ++k) {
        const Vec2 e = project_point(p.data[static_cast<std::size_t>(k)], c, H);
        CHECK(glm::length(q.data[static_cast<std::size_t>(k)] - e) == 0.0);
    }

    // Behind the camera, or a broken camera.
    CHECK_THROWS_AS(project_point(Vec3(0, 0, 11), c, H), InputError);
    p.at(1, 2) = Vec3(0, 0, 12);
    CHECK_THROWS_AS(project(p, c, H), InputError);
    CHECK_NOTHROW(project(p, o, H));  // orthographic has no "behind"
    Camera bad = c;
    bad.target = bad.position;
    CHECK_THROWS_AS(project_point(Vec3(0.0), bad, H), SettingsError);
    bad = c;
    bad.up = Vec3(0, 0, 1);  // parallel to the view axis
    CHECK_THROWS_AS(project_point(Vec3(0.0), bad, H), SettingsError);
    CHECK_THROWS_AS(project_point(Vec3(0.0), c, -1.0), SettingsError);
}

TEST_CASE("view settings: ranges are checked and name the parameter") {
    ViewSettings s;
    CHECK_NOTHROW(s.validate());
    s.fov_deg = 0.5;
    try {
        s.validate();
        FAIL("expected SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "view.fov_deg");
    }
    s = ViewSettings{};
    s.margin = std::nan("");
    try {
        s.validate();
        FAIL("expected SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "view.margin");
    }
    Camera c;
    c.fov_deg = 171.0;
    CHECK_THROWS_AS(c.validate(), SettingsError);
}

TEST_CASE("pose triangles and the view analysis on several threads equal the one-thread result") {
    // A long clip (several ranges of 8192 frames) of random poses.
    Positions world = random_clip(20000, 11);
    const RoleMap roles = one_joint_per_role();
    const ViewAnalysis serial = analyse_views(world, roles);
    for (int threads : {2, 3, 0}) {
        CAPTURE(threads);
        const ViewAnalysis a = analyse_views(world, roles, {}, threads);
        REQUIRE(a.triangles.size() == serial.triangles.size());
        for (std::size_t k = 0; k < a.triangles.size(); ++k) {
            CHECK(a.triangles[k].area == serial.triangles[k].area);
            CHECK(a.triangles[k].normal == serial.triangles[k].normal);
        }
        CHECK(a.candidates == serial.candidates);
    }
    // An error names the first bad frame, as in one pass.
    world.at(15000, static_cast<int>(Role::Head)) = Vec3(std::nan(""), 0.0, 0.0);
    world.at(17000, static_cast<int>(Role::Head)) = Vec3(std::nan(""), 0.0, 0.0);
    CHECK_THROWS_WITH_AS(pose_triangles(world, roles, serial.face, 2), doctest::Contains("frame 15000"), InputError);
    CHECK_THROWS_AS(pose_triangles(world, roles, serial.face, -1), SettingsError);
}
