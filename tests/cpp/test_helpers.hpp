// Test helpers that read like the domain (ACL / ozz style).
#pragma once

#include "monaca/motion.hpp"
#include "monaca/types.hpp"

#include <doctest/doctest.h>

#include <algorithm>
#include <cmath>
#include <string>

namespace monaca_test {

/// A 2D interval for the in-between solver: a joint accelerating then decelerating along a
/// bent path (ease-in/ease-out, speed peak at `peak` · N), a second joint swinging with it,
/// the others still.
inline monaca::Positions2D ease_motion(int N, double peak = 0.5, int joints = 3) {
    const double pi = std::acos(-1.0);
    monaca::Positions2D p(N + 1, joints);
    for (int k = 0; k <= N; ++k) {
        const double u = static_cast<double>(k) / N;
        // Piecewise warp so that the speed peaks at u = peak: progress goes through ½ there.
        const double w = u < peak ? 0.5 * u / peak : 0.5 + 0.5 * (u - peak) / (1.0 - peak);
        const double x = 0.5 * (1.0 - std::cos(pi * w));  // 0 → 1, fastest at w = ½
        p.at(k, 0) = monaca::Vec2(x, 0.2 * std::sin(pi * x));
        if (joints > 1) p.at(k, 1) = monaca::Vec2(0.3 * std::cos(2.0 * x), 0.3 * std::sin(2.0 * x) + 0.5);
        for (int j = 2; j < joints; ++j) p.at(k, j) = monaca::Vec2(0.1 * j, -0.3);
    }
    return p;
}

inline double quat_angle(const monaca::Quat& a, const monaca::Quat& b) {
    // atan2 of the relative rotation keeps precision near 0, where acos(dot) loses half the digits.
    const monaca::Quat r = glm::inverse(glm::normalize(a)) * glm::normalize(b);
    return 2.0 * std::atan2(std::sqrt(r.x * r.x + r.y * r.y + r.z * r.z), std::abs(r.w));
}

#define CHECK_QUAT_EQ(a, b, tol) CHECK(monaca_test::quat_angle((a), (b)) <= (tol))
#define CHECK_VEC3_NEAR(a, b, tol) CHECK(glm::length((a) - (b)) <= (tol))

/// A small two-legged chain skeleton written as BVH text: Hips (6 ch) -> Spine -> Head,
/// Hips -> LeftUpLeg -> LeftLeg -> LeftFoot, RightUpLeg ... , arms on the spine.
inline std::string small_bvh(int frames = 3, const char* order = "Zrotation Xrotation Yrotation") {
    std::string o(order);
    std::string s = "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition " + o +
                    "\n  JOINT Spine\n  {\n    OFFSET 0 10 0\n    CHANNELS 3 " + o +
                    "\n    JOINT Head\n    {\n      OFFSET 0 10 0\n      CHANNELS 3 " + o +
                    "\n      End Site\n      {\n        OFFSET 0 5 0\n      }\n    }\n" +
                    "    JOINT LeftArm\n    {\n      OFFSET 5 8 0\n      CHANNELS 3 " + o +
                    "\n      JOINT LeftForeArm\n      {\n        OFFSET 10 0 0\n        CHANNELS 3 " + o +
                    "\n        JOINT LeftHand\n        {\n          OFFSET 10 0 0\n          CHANNELS 3 " + o +
                    "\n        }\n      }\n    }\n" +
                    "    JOINT RightArm\n    {\n      OFFSET -5 8 0\n      CHANNELS 3 " + o +
                    "\n      JOINT RightForeArm\n      {\n        OFFSET -10 0 0\n        CHANNELS 3 " + o +
                    "\n        JOINT RightHand\n        {\n          OFFSET -10 0 0\n          CHANNELS 3 " + o +
                    "\n        }\n      }\n    }\n  }\n" +
                    "  JOINT LeftUpLeg\n  {\n    OFFSET 3 0 0\n    CHANNELS 3 " + o +
                    "\n    JOINT LeftLeg\n    {\n      OFFSET 0 -10 0\n      CHANNELS 3 " + o +
                    "\n      JOINT LeftFoot\n      {\n        OFFSET 0 -10 0\n        CHANNELS 3 " + o +
                    "\n      }\n    }\n  }\n" +
                    "  JOINT RightUpLeg\n  {\n    OFFSET -3 0 0\n    CHANNELS 3 " + o +
                    "\n    JOINT RightLeg\n    {\n      OFFSET 0 -10 0\n      CHANNELS 3 " + o +
                    "\n      JOINT RightFoot\n      {\n        OFFSET 0 -10 0\n        CHANNELS 3 " + o +
                    "\n      }\n    }\n  }\n}\n";
    s += "MOTION\nFrames: " + std::to_string(frames) + "\nFrame Time: 0.0083333\n";
    for (int f = 0; f < frames; ++f) {
        s += std::to_string(f) + " 20 0";
        for (int j = 0; j < 15; ++j)
            s += " " + std::to_string(3.0 * f + j) + " " + std::to_string(-2.0 * f) + " " + std::to_string(1.5 * j);
        s += "\n";
    }
    return s;
}

}  // namespace monaca_test
