#include "monaca/bvh.hpp"
#include "monaca/error.hpp"
#include "monaca/motion.hpp"
#include "test_helpers.hpp"

#include <random>

using namespace monaca;

TEST_CASE("euler angles round-trip through quaternions for every rotation order") {
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> deg(-179.0, 179.0), mid(-89.0, 89.0);
    for (RotationOrder order : {RotationOrder::XYZ, RotationOrder::XZY, RotationOrder::YXZ, RotationOrder::YZX,
                                RotationOrder::ZXY, RotationOrder::ZYX}) {
        CAPTURE(to_string(order));
        for (int i = 0; i < 500; ++i) {
            const double in[3] = {deg(rng), mid(rng), deg(rng)};
            const Quat q = euler_to_quat(order, in);
            double out[3];
            quat_to_euler(order, q, out);
            // Angles may differ by an equivalent solution; the rotation must not.
            CHECK_QUAT_EQ(euler_to_quat(order, out), q, 1e-9);
            CHECK(std::abs(out[1] - in[1]) < 1e-7);  // the middle angle is unique in (-90, 90)
        }
        // Gimbal lock: the middle angle at ±90°.
        const double lock[3] = {30.0, 90.0, 20.0};
        double out[3];
        quat_to_euler(order, euler_to_quat(order, lock), out);
        CHECK_QUAT_EQ(euler_to_quat(order, out), euler_to_quat(order, lock), 1e-7);
    }
}

TEST_CASE("euler_to_quat composes intrinsic channel rotations in file order") {
    // ZXY with only Z = 90°: +X turns into +Y.
    const double z90[3] = {90.0, 0.0, 0.0};
    const Quat q = euler_to_quat(RotationOrder::ZXY, z90);
    CHECK_VEC3_NEAR(q * Vec3(1, 0, 0), Vec3(0, 1, 0), 1e-12);
    // R = Rz(90) Rx(90): applied to +Y, Rx first takes it to +Z, Rz leaves +Z.
    const double zx[3] = {90.0, 90.0, 0.0};
    CHECK_VEC3_NEAR(euler_to_quat(RotationOrder::ZXY, zx) * Vec3(0, 1, 0), Vec3(0, 0, 1), 1e-12);
}

TEST_CASE("forward kinematics follows the hierarchy") {
    Motion m = parse_bvh(monaca_test::small_bvh(1, "Zrotation Xrotation Yrotation"));
    // Rebuild by hand: all joints rotated; check the hand against a manual chain product.
    Positions p = world_positions(m);
    Rotations r = world_rotations(m);
    const Skeleton& sk = m.skeleton();
    for (int j = 0; j < sk.num_joints(); ++j) {
        const int par = sk.parent(j);
        if (par < 0) {
            CHECK_VEC3_NEAR(p.at(0, j), m.local_translation(0, j), 1e-12);
            continue;
        }
        CHECK_VEC3_NEAR(p.at(0, j), p.at(0, par) + r.at(0, par) * sk.joint(j).offset, 1e-9);
        CHECK_QUAT_EQ(r.at(0, j), r.at(0, par) * m.rotations().at(0, j), 1e-12);
    }
    // Bone lengths equal offsets' lengths.
    for (int j = 1; j < sk.num_joints(); ++j)
        CHECK(std::abs(glm::length(p.at(0, j) - p.at(0, sk.parent(j))) - glm::length(sk.joint(j).offset)) < 1e-9);
}

TEST_CASE("resampling 30 fps to 120 fps keeps source frame k at working frame 4k") {
    std::string text = monaca_test::small_bvh(5);
    text.replace(text.find("0.0083333"), 9, "0.0333333");
    Motion m = parse_bvh(text);
    CHECK(m.fps() == 30.0);  // the rounded frame time is snapped to the nominal rate
    Motion w = resample(m, 120.0);
    CHECK(w.num_frames() == 4 * (m.num_frames() - 1) + 1);
    Positions a = world_positions(m), b = world_positions(w);
    for (int k = 0; k < m.num_frames(); ++k)
        for (int j = 0; j < m.num_joints(); ++j) CHECK_VEC3_NEAR(a.at(k, j), b.at(4 * k, j), 1e-9);
    // In between, rotations are slerped: halfway frame 2 lies between 0 and 4 in angle.
    const Quat q0 = w.rotations().at(0, 1), q2 = w.rotations().at(2, 1), q4 = w.rotations().at(4, 1);
    CHECK(std::abs(monaca_test::quat_angle(q0, q2) - monaca_test::quat_angle(q2, q4)) < 1e-9);
    CHECK_THROWS_AS(resample(m, -1.0), SettingsError);
}

TEST_CASE("character height is the 95th percentile of the vertical extent") {
    Positions p(100, 2);
    for (int f = 0; f < 100; ++f) {
        p.at(f, 0) = Vec3(0, 0, 0);
        p.at(f, 1) = Vec3(0, f, 0);  // extents 0..99
    }
    CHECK(character_height(p) == doctest::Approx(0.95 * 99));
}

TEST_CASE("Motion rejects non-finite data naming the frame and joint") {
    Motion m = parse_bvh(monaca_test::small_bvh(3));
    Rotations r = m.rotations();
    r.at(2, 3).x = std::nan("");
    try {
        Motion bad(m.skeleton(), m.fps(), r, m.translated_joints(), m.translations());
        FAIL("expected InputError");
    } catch (const InputError& e) {
        const std::string w = e.what();
        CHECK(w.find("frame 2") != std::string::npos);
        CHECK(w.find(m.skeleton().joint(3).name) != std::string::npos);
    }
}

TEST_CASE("world_positions on several threads equals the serial result to the bit") {
    const Motion m = parse_bvh(monaca_test::small_bvh(9001));
    const Positions serial = world_positions(m);
    for (int threads : {1, 2, 3, 0}) {
        CAPTURE(threads);
        const Positions p = world_positions(m, threads);
        CHECK(p.num_frames == serial.num_frames);
        CHECK(p.data == serial.data);
    }
    CHECK_THROWS_AS(world_positions(m, -1), SettingsError);
    CHECK_THROWS_AS(world_positions(m, 257), SettingsError);
}
