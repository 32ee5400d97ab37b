// Pose editing (pose_edit.hpp): the minute-rotation rule and the dynamic programme against
// known optima and brute force, the torso twist, and edit_drawings on a generated body.
#include "monaca/pose_edit.hpp"

#include "monaca/error.hpp"

#include "test_helpers.hpp"

#include <cmath>
#include <limits>
#include <random>

using namespace monaca;

namespace {

// --- brute force over all subsets of in-betweens ----------------------------------------

struct Brute {
    bool feasible = false;   // some chain has every edge >= phi
    int edges = 0;           // fewest edges among feasible chains (or of the forced choice)
    double value = -1.0;     // largest smallest edge among those
};

double wrapped(double a, double b) { return std::abs(wrap_degrees(b - a)); }

Brute brute_force(const std::vector<double>& t, double phi) {
    const int n = static_cast<int>(t.size()), m = n - 2;
    Brute feasible, any;
    for (unsigned mask = 0; mask < (1u << m); ++mask) {
        std::vector<int> chain{0};
        for (int k = 0; k < m; ++k)
            if (mask & (1u << k)) chain.push_back(k + 1);
        chain.push_back(n - 1);
        double v = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k + 1 < chain.size(); ++k)
            v = std::min(v, wrapped(t[static_cast<std::size_t>(chain[k])], t[static_cast<std::size_t>(chain[k + 1])]));
        const int e = static_cast<int>(chain.size()) - 1;
        if (v >= phi && (!feasible.feasible || e < feasible.edges || (e == feasible.edges && v > feasible.value))) {
            feasible.feasible = true;
            feasible.edges = e;
            feasible.value = v;
        }
        if (v > any.value || (v == any.value && e < any.edges)) {
            any.value = v;
            any.edges = e;
        }
    }
    return feasible.feasible ? feasible : any;
}

// Deviation of a drawing of own twist `own` shown with twist `v`.
double dev(double own, double v) { return std::abs(wrap_degrees(v - own)); }

// Switch places k (last drawing copying t[a]) of the gap a..b that keep every drawing of the
// gap within `bound` of what it copies — checked drawing by drawing, no shortcuts.
std::vector<int> allowed_switches(const std::vector<double>& t, int a, int b, double bound) {
    std::vector<int> ks;
    for (int k = a; k <= b - 1; ++k) {
        bool ok = true;
        for (int i = a + 1; i <= b - 1; ++i)
            ok = ok && dev(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(i <= k ? a : b)]) <= bound;
        if (ok) ks.push_back(k);
    }
    return ks;
}

double gap_cost(const std::vector<double>& t, int a, int b, int k) {
    double c = 0.0;
    for (int i = a + 1; i <= b - 1; ++i)
        c += dev(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(i <= k ? a : b)]);
    return c;
}

// Brute force over all plans (every subset of in-betweens as changing drawings, every switch
// place in every gap) under both constraints: every edge >= phi, every deviation <= bound.
Brute brute_force_bounded(const std::vector<double>& t, double phi, double bound) {
    const int n = static_cast<int>(t.size()), m = n - 2;
    Brute best;
    for (unsigned mask = 0; mask < (1u << m); ++mask) {
        std::vector<int> chain{0};
        for (int k = 0; k < m; ++k)
            if (mask & (1u << k)) chain.push_back(k + 1);
        chain.push_back(n - 1);
        double v = std::numeric_limits<double>::infinity();
        bool ok = true;
        for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
            v = std::min(v, wrapped(t[static_cast<std::size_t>(chain[k])], t[static_cast<std::size_t>(chain[k + 1])]));
            ok = ok && !allowed_switches(t, chain[k], chain[k + 1], bound).empty();
        }
        const int e = static_cast<int>(chain.size()) - 1;
        if (ok && v >= phi && (!best.feasible || e < best.edges || (e == best.edges && v > best.value))) {
            best.feasible = true;
            best.edges = e;
            best.value = v;
        }
    }
    return best;
}

// The plan as it was before the deviation bound (the previous plan_interval_twist, verbatim
// in substance): the reference for "bound = 180 reproduces the old plan".
std::vector<double> old_plan(const std::vector<double>& t, double phi, TwistPlanKind* kind) {
    const int n = static_cast<int>(t.size());
    auto change = [&](int a, int b) { return wrapped(t[static_cast<std::size_t>(a)], t[static_cast<std::size_t>(b)]); };
    std::vector<double> out = t;
    bool minute = change(0, n - 1) < phi;
    for (int i = 0; i + 1 < n && minute; ++i) minute = change(i, i + 1) < phi;
    std::vector<int> chain;
    if (minute) {
        *kind = TwistPlanKind::Minute;
        chain = {0, n - 1};
    } else {
        std::vector<std::vector<double>> best(1, std::vector<double>(static_cast<std::size_t>(n), -1.0));
        std::vector<std::vector<int>> from(1, std::vector<int>(static_cast<std::size_t>(n), -1));
        best[0][0] = std::numeric_limits<double>::infinity();
        int chosen = -1, fallback = -1;
        double fallback_value = -1.0;
        for (int c = 1; c <= n - 1; ++c) {
            best.emplace_back(static_cast<std::size_t>(n), -1.0);
            from.emplace_back(static_cast<std::size_t>(n), -1);
            for (int i = c; i <= n - 1; ++i)
                for (int p = c - 1; p < i; ++p) {
                    const double bp = best[static_cast<std::size_t>(c - 1)][static_cast<std::size_t>(p)];
                    if (bp < 0.0) continue;
                    const double v = std::min(bp, change(p, i));
                    if (v > best[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)]) {
                        best[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)] = v;
                        from[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)] = p;
                    }
                }
            const double end = best[static_cast<std::size_t>(c)][static_cast<std::size_t>(n - 1)];
            if (end > fallback_value) {
                fallback_value = end;
                fallback = c;
            }
            if (end >= phi) {
                chosen = c;
                break;
            }
        }
        *kind = chosen > 0 ? TwistPlanKind::Changes : TwistPlanKind::Forced;
        const int cf = chosen > 0 ? chosen : fallback;
        chain.assign(static_cast<std::size_t>(cf + 1), 0);
        int i = n - 1;
        for (int c = cf; c >= 0; --c) {
            chain[static_cast<std::size_t>(c)] = i;
            if (c > 0) i = from[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)];
        }
    }
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) {
        const int p = chain[k], q = chain[k + 1];
        int best_k = p;
        double best = std::numeric_limits<double>::infinity();
        for (int kk = p; kk <= q - 1; ++kk) {
            // Summed as the old code did (the part copying t[p], plus the part copying t[q]),
            // so that near-ties break the same way.
            double head = 0.0, tail = 0.0;
            for (int i = p + 1; i <= kk; ++i) head += dev(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(p)]);
            for (int i = kk + 1; i <= q - 1; ++i) tail += dev(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(q)]);
            const double c = head + tail;
            if (c <= best) {
                best = c;
                best_k = kk;
            }
        }
        for (int i = p + 1; i < q; ++i) out[static_cast<std::size_t>(i)] = t[static_cast<std::size_t>(i <= best_k ? p : q)];
    }
    return out;
}

double plan_deviation(const std::vector<double>& t, const TwistPlan& p) {
    double d = 0.0;
    for (std::size_t i = 0; i < t.size(); ++i) d = std::max(d, dev(t[i], p.twist[i]));
    return d;
}

// Properties every plan has, whatever its kind.
void check_plan_shape(const std::vector<double>& t, const TwistPlan& p) {
    const std::size_t n = t.size();
    REQUIRE(p.twist.size() == n);
    CHECK(p.twist.front() == t.front());  // keys keep their own twist
    CHECK(p.twist.back() == t.back());
    REQUIRE(p.changing.size() >= 2);
    CHECK(p.changing.front() == 0);
    CHECK(p.changing.back() == static_cast<int>(n) - 1);
    for (std::size_t k = 0; k + 1 < p.changing.size(); ++k) {
        const int a = p.changing[k], b = p.changing[k + 1];
        CHECK(a < b);
        CHECK(p.twist[static_cast<std::size_t>(a)] == t[static_cast<std::size_t>(a)]);
        // Between changing drawings: copies of the two ends, switching once.
        bool switched = false;
        for (int i = a + 1; i < b; ++i) {
            const double v = p.twist[static_cast<std::size_t>(i)];
            const bool is_a = v == t[static_cast<std::size_t>(a)], is_b = v == t[static_cast<std::size_t>(b)];
            CHECK((is_a || is_b));
            if (is_b && !is_a) switched = true;
            if (switched) CHECK(is_b);
        }
    }
}

// --- a generated body ---------------------------------------------------------------------

enum J {
    Hips, Spine, Chest, Neck, Head, LClav, LArm, LFore, LHand, RClav, RArm, RFore, RHand,
    LUp, LLeg, LFoot, LToe, RUp, RLeg, RFoot, RToe, NJ
};

Skeleton body_skeleton() {
    struct B { const char* name; int parent; Vec3 offset; };
    const B bones[NJ] = {
        {"Hips", -1, Vec3(0.0)}, {"Spine", Hips, Vec3(0, 0.10, 0)}, {"Chest", Spine, Vec3(0, 0.20, 0)},
        {"Neck", Chest, Vec3(0, 0.20, 0)}, {"Head", Neck, Vec3(0, 0.10, 0)},
        {"LeftShoulder", Chest, Vec3(0.05, 0.15, 0)}, {"LeftArm", LClav, Vec3(0.12, 0, 0)},
        {"LeftForeArm", LArm, Vec3(0.28, 0, 0)}, {"LeftHand", LFore, Vec3(0.25, 0, 0)},
        {"RightShoulder", Chest, Vec3(-0.05, 0.15, 0)}, {"RightArm", RClav, Vec3(-0.12, 0, 0)},
        {"RightForeArm", RArm, Vec3(-0.28, 0, 0)}, {"RightHand", RFore, Vec3(-0.25, 0, 0)},
        {"LeftUpLeg", Hips, Vec3(0.09, -0.05, 0)}, {"LeftLeg", LUp, Vec3(0, -0.42, 0)},
        {"LeftFoot", LLeg, Vec3(0, -0.42, 0)}, {"LeftToeBase", LFoot, Vec3(0, -0.05, 0.12)},
        {"RightUpLeg", Hips, Vec3(-0.09, -0.05, 0)}, {"RightLeg", RUp, Vec3(0, -0.42, 0)},
        {"RightFoot", RLeg, Vec3(0, -0.42, 0)}, {"RightToeBase", RFoot, Vec3(0, -0.05, 0.12)},
    };
    std::vector<Joint> joints;
    for (const B& b : bones) {
        Joint j;
        j.name = b.name;
        j.parent = b.parent;
        j.offset = b.offset;
        j.channels = {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation};
        joints.push_back(j);
    }
    joints[0].channels.insert(joints[0].channels.begin(), {Channel::Xposition, Channel::Yposition, Channel::Zposition});
    return Skeleton(joints);
}

RoleMap body_roles() {
    RoleMap r;
    r[Role::Head] = Head;
    r[Role::Hips] = Hips;
    r[Role::LeftShoulder] = LArm;
    r[Role::RightShoulder] = RArm;
    r[Role::LeftElbow] = LFore;
    r[Role::RightElbow] = RFore;
    r[Role::LeftWrist] = LHand;
    r[Role::RightWrist] = RHand;
    r[Role::LeftThigh] = LUp;
    r[Role::RightThigh] = RUp;
    r[Role::LeftKnee] = LLeg;
    r[Role::RightKnee] = RLeg;
    r[Role::LeftAnkle] = LFoot;
    r[Role::RightAnkle] = RFoot;
    r.torso_chain = {Hips, Spine, Chest, Neck, Head};
    return r;
}

Quat axis_deg(double deg, const Vec3& axis) { return glm::angleAxis(glm::radians(deg), glm::normalize(axis)); }

/// A body whose hips yaw follows `yaw_deg(f)`, with bent arms and knees, a little lean, some
/// wobble on every joint and a forward drift of the hips (so a planted foot slides a bit).
template <class YawFn>
Motion body_motion(int frames, YawFn yaw_deg, unsigned seed = 1) {
    std::mt19937 rng(seed);
    std::uniform_real_distribution<double> phase(0.0, 6.28);
    std::vector<double> ph(NJ);
    for (double& p : ph) p = phase(rng);
    Rotations rot(frames, NJ);
    Positions tr(frames, 1);
    for (int f = 0; f < frames; ++f) {
        const double s = f / 120.0;
        auto wob = [&](int j, double amp) {
            return axis_deg(amp * std::sin(3.0 * s + ph[static_cast<std::size_t>(j)]),
                            Vec3(std::sin(ph[static_cast<std::size_t>(j)]), 1.0, std::cos(ph[static_cast<std::size_t>(j)])));
        };
        for (int j = 0; j < NJ; ++j) rot.at(f, j) = wob(j, 4.0);
        rot.at(f, Hips) = axis_deg(yaw_deg(f), Vec3(0, 1, 0)) * axis_deg(6.0, Vec3(1, 0, 0.3));
        rot.at(f, LArm) = axis_deg(-60.0, Vec3(0, 0, 1)) * axis_deg(20.0, Vec3(0, 1, 0)) * wob(LArm, 10.0);
        rot.at(f, RArm) = axis_deg(60.0, Vec3(0, 0, 1)) * axis_deg(-25.0, Vec3(0, 1, 0)) * wob(RArm, 10.0);
        rot.at(f, LFore) = axis_deg(50.0 + 10.0 * std::sin(2.0 * s), Vec3(0, 1, 0));
        rot.at(f, RFore) = axis_deg(-45.0, Vec3(0, 1, 0)) * wob(RFore, 5.0);
        rot.at(f, LUp) = axis_deg(-20.0, Vec3(1, 0, 0)) * wob(LUp, 3.0);
        rot.at(f, RUp) = axis_deg(-15.0 + 5.0 * std::sin(s), Vec3(1, 0, 0));
        rot.at(f, LLeg) = axis_deg(30.0, Vec3(1, 0, 0)) * wob(LLeg, 2.0);
        rot.at(f, RLeg) = axis_deg(25.0, Vec3(1, 0, 0.1));
        tr.at(f, 0) = Vec3(0.01 * std::sin(s), 0.92, 0.05 * s);
    }
    return Motion(body_skeleton(), 120.0, rot, {0}, tr);
}

double height_of(const Motion& m) { return character_height(world_positions(m)); }

/// Drawings: keys at `keys`, in-betweens every `step` source frames between them.
std::vector<DrawingRef> schedule(const std::vector<int>& keys, int step) {
    std::vector<DrawingRef> d;
    for (std::size_t k = 0; k + 1 < keys.size(); ++k) {
        d.push_back({keys[k], static_cast<int>(k), true});
        for (int f = keys[k] + step; f < keys[k + 1]; f += step) d.push_back({f, static_cast<int>(k), false});
    }
    d.push_back({keys.back(), static_cast<int>(keys.size()) - 1, true});
    return d;
}

void check_bone_lengths(const Motion& m) {
    const Positions P = world_positions(m);
    const Skeleton& sk = m.skeleton();
    for (int f = 0; f < m.num_frames(); ++f)
        for (int j = 1; j < sk.num_joints(); ++j)
            CHECK(std::abs(glm::length(P.at(f, j) - P.at(f, sk.parent(j))) - glm::length(sk.joint(j).offset)) <= 1e-12);
}

}  // namespace

TEST_CASE("wrap_degrees brings angles to (-180, 180]") {
    CHECK(wrap_degrees(0.0) == 0.0);
    CHECK(wrap_degrees(180.0) == 180.0);
    CHECK(wrap_degrees(-180.0) == 180.0);
    CHECK(wrap_degrees(190.0) == doctest::Approx(-170.0));
    CHECK(wrap_degrees(-190.0) == doctest::Approx(170.0));
    CHECK(wrap_degrees(720.0 + 15.0) == doctest::Approx(15.0));
}

TEST_CASE("plan_interval_twist: the minute rule removes all in-between twist") {
    const std::vector<double> t{0.0, 5.0, 10.0, 8.0};
    const TwistPlan p = plan_interval_twist(t, 15.0);
    check_plan_shape(t, p);
    CHECK(p.kind == TwistPlanKind::Minute);
    // Copy costs: switch before 5 → |5−8| + |10−8| = 5; after 5 → 5 + 2 = 7; after 10 → 15.
    CHECK(p.twist == std::vector<double>{0.0, 8.0, 8.0, 8.0});
    CHECK(p.changes == 1);
    CHECK(p.smallest_change == doctest::Approx(8.0));
    CHECK(p.below_threshold);  // the keys differ by 8° < φ: forced, reported
    // Keys with the same twist: nothing left at all.
    const TwistPlan q = plan_interval_twist({3.0, 7.0, -2.0, 3.0}, 15.0);
    CHECK(q.twist == std::vector<double>{3.0, 3.0, 3.0, 3.0});
    CHECK(q.changes == 0);
    CHECK_FALSE(q.below_threshold);
    CHECK_FALSE(q.above_deviation_bound);  // 7 − 3 = 4, 3 − (−2) = 5: within φ
    CHECK(q.largest_deviation == doctest::Approx(5.0));
    // The deviation bound does not touch a minute interval: all in-between twist is removed
    // even where a drawing drifted further than the bound from both keys (the paper: the
    // interval has no torso rotation). The plan says so, for edit_drawings to report.
    const std::vector<double> drift{0.0, 14.0, 28.0, 14.0, 5.0};
    for (double bound : {0.0, 5.0, 15.0, 180.0}) {
        const TwistPlan d = plan_interval_twist(drift, 15.0, bound);
        check_plan_shape(drift, d);
        CHECK(d.kind == TwistPlanKind::Minute);
        CHECK(d.twist == std::vector<double>{0.0, 5.0, 5.0, 5.0, 5.0});  // 9 + 23 + 9: least
        CHECK(d.deviation_bound == (bound == 0.0 ? 15.0 : bound));
        CHECK(d.largest_deviation == doctest::Approx(23.0));
        CHECK(d.above_deviation_bound == (bound != 180.0));
    }
    CHECK(plan_interval_twist(t, 15.0, 180.0).twist == p.twist);
}

TEST_CASE("plan_interval_twist: known optima") {
    SUBCASE("a steady turn: without a bound it changes once, at the keys") {
        const std::vector<double> t{0.0, 20.0, 40.0, 60.0, 90.0};
        const TwistPlan p = plan_interval_twist(t, 15.0, 180.0);
        check_plan_shape(t, p);
        CHECK(p.kind == TwistPlanKind::Changes);
        CHECK(p.changing == std::vector<int>{0, 4});
        CHECK(p.twist == std::vector<double>{0.0, 0.0, 0.0, 90.0, 90.0});  // 40 is nearer 0
        CHECK(p.largest_deviation == doctest::Approx(40.0));
        // With the default bound (= φ) no in-between may move 20° or more: every step is at
        // least φ, so every drawing keeps its own twist.
        const TwistPlan b = plan_interval_twist(t, 15.0);
        check_plan_shape(t, b);
        CHECK(b.kind == TwistPlanKind::Changes);
        CHECK(b.changing == std::vector<int>{0, 1, 2, 3, 4});
        CHECK(b.twist == t);
        CHECK(b.largest_deviation == 0.0);
        // A bound of 25° lets 20 and 60 copy a neighbour 20° away, not 40 one 40° away.
        const TwistPlan w = plan_interval_twist(t, 15.0, 25.0);
        check_plan_shape(t, w);
        CHECK(w.kind == TwistPlanKind::Changes);
        CHECK(w.changing == std::vector<int>{0, 2, 4});
        CHECK(w.twist == std::vector<double>{0.0, 0.0, 40.0, 40.0, 90.0});  // 60: 20 from 40, 30 from 90
        CHECK(w.largest_deviation == doctest::Approx(20.0));
    }
    SUBCASE("an excursion of at least phi out and back is kept") {
        const std::vector<double> t{0.0, 4.0, 30.0, 27.0, 3.0, 0.0};
        const TwistPlan p = plan_interval_twist(t, 15.0);
        check_plan_shape(t, p);
        CHECK(p.kind == TwistPlanKind::Changes);
        CHECK(p.changing == std::vector<int>{0, 2, 5});
        CHECK(p.twist == std::vector<double>{0.0, 0.0, 30.0, 30.0, 0.0, 0.0});
        CHECK(p.smallest_change == doctest::Approx(30.0));
    }
    SUBCASE("among equally few changes the largest smallest change wins") {
        // Keys equal: one edge is 0 < φ; two edges via 18 (min 18), via 32 (32), via 20 (20).
        const std::vector<double> g{0.0, 18.0, 32.0, 20.0, 0.0};
        const TwistPlan p = plan_interval_twist(g, 15.0);
        check_plan_shape(g, p);
        CHECK(p.kind == TwistPlanKind::Changes);
        CHECK(p.changing == std::vector<int>{0, 2, 4});
        CHECK(p.smallest_change == doctest::Approx(32.0));
        // Keys 0 and 40: without a bound the keys alone (one edge of 40) already satisfy
        // φ = 15 — fewest wins, and 18 is turned by 18°.
        const std::vector<double> t{0.0, 18.0, 32.0, 20.0, 40.0};
        CHECK(plan_interval_twist(t, 15.0, 180.0).changing == std::vector<int>{0, 4});
        // With the bound (= φ) 18 can copy neither key: two changes, via 18 (min 18, 32 and
        // 20 copy 18) or via 20 (min 20, 18 and 32 copy 20); 20 wins.
        const TwistPlan b = plan_interval_twist(t, 15.0);
        check_plan_shape(t, b);
        CHECK(b.kind == TwistPlanKind::Changes);
        CHECK(b.changing == std::vector<int>{0, 3, 4});
        CHECK(b.twist == std::vector<double>{0.0, 20.0, 20.0, 20.0, 40.0});
        CHECK(b.smallest_change == doctest::Approx(20.0));
        // With φ = 45 every step and the keys are below φ: minute, not a programme.
        CHECK(plan_interval_twist(t, 45.0).kind == TwistPlanKind::Minute);
        // Keys 0 and 30, a jump to 50: φ = 45 is met by no chain (best per count: 30, 20,
        // 20): forced, and the keys alone have the largest smallest change.
        const std::vector<double> u{0.0, 50.0, 10.0, 30.0};
        const TwistPlan f = plan_interval_twist(u, 45.0);
        check_plan_shape(u, f);
        CHECK(f.kind == TwistPlanKind::Forced);
        CHECK(f.changing == std::vector<int>{0, 3});
        CHECK(f.smallest_change == doctest::Approx(30.0));
        CHECK(f.below_threshold);
    }
    SUBCASE("keys closer than phi with no detour: forced, reported") {
        const std::vector<double> t{0.0, 18.0, 10.0};
        const TwistPlan p = plan_interval_twist(t, 15.0);
        check_plan_shape(t, p);
        CHECK(p.kind == TwistPlanKind::Forced);
        CHECK(p.changing == std::vector<int>{0, 2});  // 10 beats min(18, 8) = 8
        CHECK(p.twist == std::vector<double>{0.0, 10.0, 10.0});
        CHECK(p.below_threshold);
        CHECK(p.smallest_change == doctest::Approx(10.0));
    }
    SUBCASE("differences are wrapped: a full pirouette is not a change") {
        const std::vector<double> t{0.0, 90.0, 180.0, 270.0, 360.0};
        const TwistPlan p = plan_interval_twist(t, 15.0, 180.0);
        check_plan_shape(t, p);
        CHECK(p.kind == TwistPlanKind::Changes);
        CHECK(p.changing == std::vector<int>{0, 2, 4});  // via 180: 180, 180
        CHECK(p.twist == std::vector<double>{0.0, 0.0, 180.0, 180.0, 360.0});  // ties hold the earlier
        // With the bound a spin keeps every drawing (each would be turned by 90°).
        const TwistPlan b = plan_interval_twist(t, 15.0);
        CHECK(b.kind == TwistPlanKind::Changes);
        CHECK(b.twist == t);
        // Deviations are wrapped too: 350 copying 0 is 10° off, within the bound.
        const std::vector<double> w{0.0, 350.0, 180.0};
        const TwistPlan c = plan_interval_twist(w, 15.0);
        check_plan_shape(w, c);
        CHECK(c.kind == TwistPlanKind::Changes);
        CHECK(c.twist == std::vector<double>{0.0, 0.0, 180.0});
        CHECK(c.largest_deviation == doctest::Approx(10.0));
    }
    SUBCASE("the bound forces: the bound-free plan, reported") {
        // Keys 0 and 60; 30 is 30° from both, so with a bound of 15 it must change itself,
        // and then both edges are 30 ≥ φ: fine. But with φ = 40 no chain has every edge ≥ φ
        // except the keys alone, which turns 30 by 30° > 15: forced, and the plan is the
        // bound-free one (the keys alone; 30 ties and holds the earlier value).
        const std::vector<double> t{0.0, 30.0, 60.0};
        const TwistPlan ok = plan_interval_twist(t, 15.0);
        CHECK(ok.kind == TwistPlanKind::Changes);
        CHECK(ok.twist == t);
        const TwistPlan f = plan_interval_twist(t, 40.0, 15.0);
        check_plan_shape(t, f);
        CHECK(f.kind == TwistPlanKind::Forced);
        CHECK(f.changing == std::vector<int>{0, 2});
        CHECK(f.twist == std::vector<double>{0.0, 0.0, 60.0});
        CHECK_FALSE(f.below_threshold);  // the one change, 60, is ≥ φ …
        CHECK(f.above_deviation_bound);  // … but 30 is turned by 30
        CHECK(f.largest_deviation == doctest::Approx(30.0));
        CHECK(plan_interval_twist(t, 40.0, 180.0).kind == TwistPlanKind::Changes);  // no bound: fine
    }
    SUBCASE("two keys only") {
        CHECK(plan_interval_twist({0.0, 40.0}, 15.0).kind == TwistPlanKind::Changes);
        const TwistPlan p = plan_interval_twist({0.0, 4.0}, 15.0);
        CHECK(p.kind == TwistPlanKind::Minute);
        CHECK(p.below_threshold);
    }
}

TEST_CASE("plan_interval_twist: bound 180 is the bound-free plan, optimal by brute force") {
    std::mt19937 rng(2024);
    std::uniform_int_distribution<int> size(2, 11);
    std::uniform_real_distribution<double> scale_pick(0.0, 1.0);
    int minute = 0, changes = 0, forced = 0;
    for (int trial = 0; trial < 3000; ++trial) {
        const int n = size(rng);
        const double scale = scale_pick(rng) < 0.3 ? 6.0 : (scale_pick(rng) < 0.5 ? 20.0 : 60.0);
        std::normal_distribution<double> step(0.0, scale);
        std::vector<double> t{std::uniform_real_distribution<double>(-180.0, 180.0)(rng)};
        for (int i = 1; i < n; ++i) t.push_back(t.back() + step(rng));
        const double phi = 15.0;
        const TwistPlan p = plan_interval_twist(t, phi, 180.0);
        check_plan_shape(t, p);
        // Exactly the plan of before the bound, ties included.
        TwistPlanKind old_kind{};
        CHECK(p.twist == old_plan(t, phi, &old_kind));
        CHECK(p.kind == old_kind);
        CHECK_FALSE(p.above_deviation_bound);
        bool all_small = wrapped(t.front(), t.back()) < phi;
        for (int i = 0; i + 1 < n; ++i) all_small = all_small && wrapped(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(i) + 1]) < phi;
        if (all_small) {
            CHECK(p.kind == TwistPlanKind::Minute);
            CHECK(p.changing == std::vector<int>{0, n - 1});
            ++minute;
            continue;
        }
        const Brute b = brute_force(t, phi);
        const int edges = static_cast<int>(p.changing.size()) - 1;
        double v = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k + 1 < p.changing.size(); ++k)
            v = std::min(v, wrapped(t[static_cast<std::size_t>(p.changing[k])], t[static_cast<std::size_t>(p.changing[k + 1])]));
        CHECK(edges == b.edges);
        CHECK(v == b.value);
        if (b.feasible) {
            CHECK(p.kind == TwistPlanKind::Changes);
            // Every non-zero change of the plan is >= phi, and there are exactly `edges`.
            for (int i = 0; i + 1 < n; ++i) {
                const double d = wrapped(p.twist[static_cast<std::size_t>(i)], p.twist[static_cast<std::size_t>(i) + 1]);
                CHECK((d == 0.0 || d >= phi));
            }
            CHECK(p.changes == edges);
            CHECK_FALSE(p.below_threshold);
            ++changes;
        } else {
            CHECK(p.kind == TwistPlanKind::Forced);
            CHECK(p.below_threshold == (p.changes > 0));
            ++forced;
        }
    }
    // The generator must exercise every branch, or the comparison proves little.
    CHECK(minute > 100);
    CHECK(changes > 100);
    CHECK(forced > 20);
}

TEST_CASE("plan_interval_twist: matches brute force over all plans under the deviation bound") {
    std::mt19937 rng(7);
    std::uniform_int_distribution<int> size(2, 10);
    std::uniform_real_distribution<double> unit(0.0, 1.0);
    const double phis[] = {10.0, 15.0, 30.0};
    const double bounds[] = {0.0, 5.0, 15.0, 25.0, 60.0, 180.0};
    int minute = 0, changes = 0, forced_phi = 0, forced_bound = 0, bound_mattered = 0;
    for (int trial = 0; trial < 4000; ++trial) {
        const int n = size(rng);
        const double u = unit(rng);
        const double scale = u < 0.25 ? 6.0 : (u < 0.6 ? 14.0 : (u < 0.85 ? 25.0 : 60.0));
        std::normal_distribution<double> step(scale * 0.3, scale);  // drifts: turns, not just noise
        std::vector<double> t{std::uniform_real_distribution<double>(-180.0, 180.0)(rng)};
        for (int i = 1; i < n; ++i) t.push_back(t.back() + step(rng));
        const double phi = phis[trial % 3];
        const double given = bounds[(trial / 3) % 6];
        const double bound = given == 0.0 ? phi : given;
        const TwistPlan p = plan_interval_twist(t, phi, given);
        check_plan_shape(t, p);
        CHECK(p.deviation_bound == bound);
        CHECK(p.largest_deviation == doctest::Approx(plan_deviation(t, p)).epsilon(1e-15));
        bool all_small = wrapped(t.front(), t.back()) < phi;
        for (int i = 0; i + 1 < n; ++i) all_small = all_small && wrapped(t[static_cast<std::size_t>(i)], t[static_cast<std::size_t>(i) + 1]) < phi;
        TwistPlanKind old_kind{};
        const std::vector<double> before = old_plan(t, phi, &old_kind);
        if (all_small) {  // minute: unchanged by the bound
            CHECK(p.kind == TwistPlanKind::Minute);
            CHECK(p.twist == before);
            ++minute;
            continue;
        }
        const Brute b = brute_force_bounded(t, phi, bound);
        if (!b.feasible) {
            // No plan keeps both: the bound-free plan, and it does break one of them.
            CHECK(p.kind == TwistPlanKind::Forced);
            CHECK(p.twist == before);
            CHECK((p.below_threshold || p.above_deviation_bound));
            if (old_kind == TwistPlanKind::Changes) {
                CHECK(p.above_deviation_bound);
                ++forced_bound;
            } else {
                ++forced_phi;
            }
            continue;
        }
        CHECK(p.kind == TwistPlanKind::Changes);
        const int edges = static_cast<int>(p.changing.size()) - 1;
        double v = std::numeric_limits<double>::infinity();
        for (std::size_t k = 0; k + 1 < p.changing.size(); ++k)
            v = std::min(v, wrapped(t[static_cast<std::size_t>(p.changing[k])], t[static_cast<std::size_t>(p.changing[k + 1])]));
        CHECK(edges == b.edges);  // fewest changes …
        CHECK(v == b.value);      // … and among those the largest smallest change
        // The plan itself: every non-zero change >= phi, exactly `edges` of them, every
        // drawing within the bound of its own twist; nothing to report.
        for (int i = 0; i + 1 < n; ++i) {
            const double d = wrapped(p.twist[static_cast<std::size_t>(i)], p.twist[static_cast<std::size_t>(i) + 1]);
            CHECK((d == 0.0 || d >= phi));
        }
        CHECK(p.changes == edges);
        CHECK(plan_deviation(t, p) <= bound);
        CHECK_FALSE(p.below_threshold);
        CHECK_FALSE(p.above_deviation_bound);
        // The copy rule: in each gap the least summed deviation among the allowed switches.
        for (std::size_t k = 0; k + 1 < p.changing.size(); ++k) {
            const int a = p.changing[k], c = p.changing[k + 1];
            double least = std::numeric_limits<double>::infinity();
            for (int sw : allowed_switches(t, a, c, bound)) least = std::min(least, gap_cost(t, a, c, sw));
            double cost = 0.0;
            for (int i = a + 1; i < c; ++i) cost += dev(t[static_cast<std::size_t>(i)], p.twist[static_cast<std::size_t>(i)]);
            CHECK(cost == doctest::Approx(least).epsilon(1e-12));
        }
        if (p.twist != before) ++bound_mattered;
        ++changes;
    }
    // Every branch must be exercised, or the comparison proves little.
    CHECK(minute > 100);
    CHECK(changes > 300);
    CHECK(bound_mattered > 100);
    CHECK(forced_phi > 20);
    CHECK(forced_bound > 20);
    MESSAGE("minute " << minute << ", changes " << changes << " (bound mattered " << bound_mattered
                      << "), forced by phi " << forced_phi << ", forced by the bound " << forced_bound);
}

TEST_CASE("plan_interval_twist: a steady turn becomes a staircase, not one jump") {
    SUBCASE("0, 15, ..., 90") {
        std::vector<double> t;
        for (int i = 0; i <= 6; ++i) t.push_back(15.0 * i);
        const TwistPlan p = plan_interval_twist(t, 15.0);
        check_plan_shape(t, p);
        CHECK(p.kind == TwistPlanKind::Changes);
        CHECK(p.changing == std::vector<int>{0, 3, 6});
        CHECK(p.twist == std::vector<double>{0.0, 0.0, 45.0, 45.0, 45.0, 90.0, 90.0});
        CHECK(p.changes == 2);
        CHECK(p.smallest_change == 45.0);
        CHECK(p.largest_deviation == 15.0);  // at the bound, not beyond
        CHECK_FALSE(p.above_deviation_bound);
        // Without the bound: one jump of 90°, in-betweens turned by up to 45°.
        const TwistPlan j = plan_interval_twist(t, 15.0, 180.0);
        CHECK(j.changes == 1);
        CHECK(j.largest_deviation == 45.0);
    }
    SUBCASE("six in-betweens, every step below phi (90/7 = 12.9°)") {
        std::vector<double> t;
        for (int i = 0; i <= 7; ++i) t.push_back(90.0 * i / 7.0);
        const TwistPlan p = plan_interval_twist(t, 15.0);
        check_plan_shape(t, p);
        CHECK(p.kind == TwistPlanKind::Changes);
        CHECK(p.changes == 3);  // two changes cannot keep 25.7° or 38.6° within φ
        CHECK(p.smallest_change >= 15.0);
        CHECK(p.largest_deviation <= 15.0);
        for (std::size_t i = 0; i + 1 < t.size(); ++i) {
            const double d = wrapped(p.twist[i], p.twist[i + 1]);
            CHECK((d == 0.0 || d >= 15.0));
            CHECK(p.twist[i + 1] >= p.twist[i]);  // a staircase: never back
        }
        const Brute b = brute_force_bounded(t, 15.0, 15.0);
        CHECK(b.edges == 3);
        CHECK(p.smallest_change == doctest::Approx(b.value));
        const TwistPlan j = plan_interval_twist(t, 15.0, 180.0);
        CHECK(j.changes == 1);  // the literal reading: one 90° jump
        CHECK(j.largest_deviation == doctest::Approx(270.0 / 7.0));
    }
}

TEST_CASE("plan_interval_twist: bad input") {
    CHECK_THROWS_AS(plan_interval_twist({1.0}, 15.0), InputError);
    CHECK_THROWS_AS(plan_interval_twist({0.0, NAN, 3.0}, 15.0), InputError);
    try {
        plan_interval_twist({0.0, 1.0}, 181.0);
        FAIL("expected a SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "pose_edit.twist_threshold_deg");
    }
    for (double bad : {-1.0, 180.5, static_cast<double>(NAN)}) {
        try {
            plan_interval_twist({0.0, 1.0}, 15.0, bad);
            FAIL("expected a SettingsError");
        } catch (const SettingsError& e) {
            CHECK(e.parameter() == "pose_edit.max_deviation_deg");
        }
    }
    PoseEditSettings s;
    s.max_deviation_deg = 200.0;
    CHECK_THROWS_WITH_AS(s.validate(), doctest::Contains("pose_edit.max_deviation_deg"), SettingsError);
}

TEST_CASE("torso_twist: the yaw of the hips, unwrapped past 360") {
    const Motion m = body_motion(241, [](int f) { return 3.0 * f; });  // 720° over two seconds
    const std::vector<double> tw = torso_twist(world_positions(m), body_roles());
    REQUIRE(tw.size() == 241);
    // The lean and the wobble tilt the lines a little, so the heading follows the hips'
    // yaw to within a few degrees, without ever jumping by 360.
    for (int f = 0; f < 241; ++f) CHECK(std::abs(tw[static_cast<std::size_t>(f)] - (tw[0] + 3.0 * f)) < 6.0);
    CHECK(tw.back() - tw.front() == doctest::Approx(720.0).epsilon(0.01));

    // A straight, unposed body facing +Z has twist 0; turned by 90° about +Y it faces +X: 90.
    Rotations rot(2, NJ);
    rot.at(1, Hips) = axis_deg(90.0, Vec3(0, 1, 0));
    Positions tr(2, 1, Vec3(0, 1, 0));
    const Motion still(body_skeleton(), 120.0, rot, {0}, tr);
    const std::vector<double> t2 = torso_twist(world_positions(still), body_roles());
    CHECK(t2[0] == doctest::Approx(0.0).epsilon(1e-12));
    CHECK(t2[1] == doctest::Approx(90.0));
}

TEST_CASE("edit_drawings: minute twist removed, hands and feet pinned back exactly") {
    // Yaw wobbles by ±6°: every interval is minute.
    const Motion m = body_motion(161, [](int f) { return 6.0 * std::sin(f / 15.0); });
    const RoleMap roles = body_roles();
    const double H = height_of(m);
    const std::vector<DrawingRef> d = schedule({0, 40, 80, 120, 160}, 8);
    const PoseEditResult r = edit_drawings(m, roles, d, {}, PoseEditSettings{}, {}, 24.0);
    REQUIRE(r.motion.num_frames() == static_cast<int>(d.size()));
    CHECK(r.motion.fps() == 24.0);
    REQUIRE(r.intervals.size() == 4);

    const Positions P0 = world_positions(m);
    Positions P1;
    Rotations W1;
    forward_kinematics(r.motion, &P1, &W1);
    const Rotations W0 = world_rotations(m);
    const std::vector<double> tw1 = torso_twist(P1, roles);
    int turned = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const DrawingEdit& e = r.drawings[i];
        const int f = d[i].source_frame;
        if (d[i].key) CHECK(e.yaw_correction == 0.0);
        // The edited pose has exactly the planned twist (the root yaw realises it).
        CHECK(std::abs(wrap_degrees(tw1[i] - e.twist)) <= 1e-9);
        if (e.yaw_correction != 0.0) ++turned;
        for (int l = 0; l < kNumLimbs; ++l) {
            const LimbEdit& le = e.limbs[static_cast<std::size_t>(l)];
            const int end = roles[l == 0 ? Role::LeftWrist : l == 1 ? Role::RightWrist : l == 2 ? Role::LeftAnkle : Role::RightAnkle];
            CHECK(le.pinned == (e.yaw_correction != 0.0));
            REQUIRE(le.reached);
            CHECK(glm::length(P1.at(static_cast<int>(i), end) - P0.at(f, end)) <= 1e-9 * H);
            CHECK(le.error <= 1e-9 * H);
            CHECK_QUAT_EQ(W1.at(static_cast<int>(i), end), W0.at(f, end), 1e-9);  // hands/feet do not spin
        }
        // Everything above the limbs but the hips' yaw is as it was: the head has turned
        // about the vertical through the hips and kept its height.
        CHECK(P1.at(static_cast<int>(i), Head).y == doctest::Approx(P0.at(f, Head).y).epsilon(1e-12));
    }
    CHECK(turned > 5);
    // Within each interval the twist takes only key values: at most one change, of the
    // key-to-key difference, and that interval is reported as forced when it is non-zero.
    for (std::size_t k = 0; k < r.intervals.size(); ++k) {
        const IntervalEdit& ie = r.intervals[k];
        CHECK(ie.plan.kind == TwistPlanKind::Minute);
        const double t0 = r.drawings[static_cast<std::size_t>(ie.first_drawing)].twist;
        const double t1 = r.drawings[static_cast<std::size_t>(ie.last_drawing)].twist;
        for (int i = ie.first_drawing; i <= ie.last_drawing; ++i) {
            const double v = r.drawings[static_cast<std::size_t>(i)].twist;
            CHECK((v == t0 || v == t1));
        }
        const bool listed = std::find(r.forced_intervals.begin(), r.forced_intervals.end(), static_cast<int>(k)) != r.forced_intervals.end();
        CHECK(listed == (t0 != t1));
    }
    check_bone_lengths(r.motion);
}

TEST_CASE("edit_drawings: a real turn keeps changes of at least phi; contacts pin a foot") {
    // Yaw: 0 until frame 40, swings out to 60° and back by frame 100, then 0. (A swing to
    // 30° would be minute: sampled every 6 frames no step reaches 15°, and the paper's rule
    // looks at steps and at the keys, not at the excursion.)
    auto yaw = [](int f) {
        if (f < 40 || f > 100) return 0.0;
        return 60.0 * std::sin((f - 40) * glm::pi<double>() / 60.0);
    };
    const Motion m = body_motion(141, yaw, 5);
    const RoleMap roles = body_roles();
    const double H = height_of(m);
    const std::vector<DrawingRef> d = schedule({0, 40, 100, 140}, 6);
    const std::array<std::vector<FrameRange>, 2> contacts{std::vector<FrameRange>{{30, 90}}, std::vector<FrameRange>{}};
    const PoseEditResult r = edit_drawings(m, roles, d, contacts);
    const Positions P0 = world_positions(m);
    const Positions P1 = world_positions(r.motion);
    {
        // The pipeline hands over the world positions it has: the same edit, to the bit.
        const PoseEditResult given = edit_drawings(m, roles, d, contacts, {}, {}, 1.0, &P0);
        CHECK(given.motion.rotations().data == r.motion.rotations().data);
        CHECK(given.unreachable == r.unreachable);
        const Positions short_world(P0.num_frames - 1, P0.num_joints);
        CHECK_THROWS_AS(edit_drawings(m, roles, d, contacts, {}, {}, 1.0, &short_world), InputError);
    }

    const IntervalEdit& turn = r.intervals[1];
    CHECK(turn.plan.kind == TwistPlanKind::Changes);
    CHECK_FALSE(turn.forced);
    for (int i = turn.first_drawing; i < turn.last_drawing; ++i) {
        const double dd = std::abs(wrap_degrees(r.drawings[static_cast<std::size_t>(i + 1)].twist - r.drawings[static_cast<std::size_t>(i)].twist));
        CHECK((dd == 0.0 || dd >= 15.0));
    }
    CHECK(turn.plan.changes >= 2);  // out and back
    for (int i = turn.first_drawing; i <= turn.last_drawing; ++i)  // no drawing moved beyond φ
        CHECK(std::abs(r.drawings[static_cast<std::size_t>(i)].yaw_correction) <= 15.0);

    Vec3 mean(0.0);
    for (int f = 30; f <= 90; ++f) mean += P0.at(f, LFoot);
    mean /= 61.0;
    int pinned = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const LimbEdit& le = r.drawings[i].limbs[static_cast<int>(Limb::LeftLeg)];
        const bool inside = d[i].source_frame >= 30 && d[i].source_frame <= 90;
        CHECK(le.contact == inside);
        if (!inside) continue;
        CHECK(le.pinned);  // keys too
        CHECK_VEC3_NEAR(le.target, mean, 1e-12);
        if (le.reached) {
            CHECK(glm::length(P1.at(static_cast<int>(i), LFoot) - mean) <= 1e-9 * H);
            ++pinned;
        }
        CHECK(r.drawings[i].limbs[static_cast<int>(Limb::RightLeg)].contact == false);
    }
    CHECK(pinned >= 5);
    check_bone_lengths(r.motion);
}

TEST_CASE("edit_drawings: a steady turn is drawn as a staircase within the bound") {
    // 90° over two seconds (0.75°/frame), keys at 0 and 120, in-betweens every 20 frames:
    // steps of about 15°, and a quieter second interval.
    const Motion m = body_motion(241, [](int f) { return f <= 120 ? 0.75 * f : 90.0 + 3.0 * std::sin(f / 20.0); }, 3);
    const RoleMap roles = body_roles();
    const double H = height_of(m);
    const std::vector<DrawingRef> d = schedule({0, 120, 240}, 20);
    const PoseEditResult r = edit_drawings(m, roles, d, {});
    const IntervalEdit& turn = r.intervals[0];
    REQUIRE(turn.plan.kind == TwistPlanKind::Changes);
    CHECK_FALSE(turn.forced);
    CHECK(turn.plan.changes >= 2);  // not one jump
    CHECK(turn.plan.deviation_bound == 15.0);
    for (int i = turn.first_drawing; i <= turn.last_drawing; ++i) {
        const DrawingEdit& e = r.drawings[static_cast<std::size_t>(i)];
        CHECK(std::abs(e.yaw_correction) <= 15.0);
        for (int l = 0; l < kNumLimbs; ++l) {
            CHECK(e.limbs[static_cast<std::size_t>(l)].reached);
            CHECK(e.limbs[static_cast<std::size_t>(l)].error <= 1e-9 * H);
        }
    }
    for (int i = turn.first_drawing; i < turn.last_drawing; ++i) {
        const double dd = std::abs(wrap_degrees(r.drawings[static_cast<std::size_t>(i + 1)].twist - r.drawings[static_cast<std::size_t>(i)].twist));
        CHECK((dd == 0.0 || dd >= 15.0));
    }
    // Bound 180 (globally, or for the one interval): the literal plan, one change of the
    // keys' difference, the in-betweens turned by up to about 45°.
    PoseEditSettings loose;
    loose.max_deviation_deg = 180.0;
    PoseEditOverride o;
    o.interval = 0;
    o.max_deviation_deg = 180.0;
    for (const PoseEditResult& q : {edit_drawings(m, roles, d, {}, loose), edit_drawings(m, roles, d, {}, {}, {o})}) {
        CHECK(q.intervals[0].settings.max_deviation_deg == 180.0);
        CHECK(q.intervals[0].plan.changes == 1);
        CHECK(q.intervals[0].plan.largest_deviation > 30.0);
        CHECK_FALSE(q.intervals[0].forced);
        double largest = 0.0;
        for (int i = 0; i <= q.intervals[0].last_drawing; ++i)
            largest = std::max(largest, std::abs(q.drawings[static_cast<std::size_t>(i)].yaw_correction));
        CHECK(largest == doctest::Approx(q.intervals[0].plan.largest_deviation));
    }
    // The override reaches only its interval; the second keeps the default.
    const PoseEditResult q = edit_drawings(m, roles, d, {}, {}, {o});
    CHECK(q.intervals[1].settings.max_deviation_deg == 0.0);
    CHECK(q.intervals[1].plan.deviation_bound == 15.0);
    check_bone_lengths(r.motion);
}

TEST_CASE("edit_drawings: switches, globally and per interval") {
    const Motion m = body_motion(161, [](int f) { return 6.0 * std::sin(f / 15.0); });
    const RoleMap roles = body_roles();
    const std::vector<DrawingRef> d = schedule({0, 40, 80, 120, 160}, 8);
    const Positions P0 = world_positions(m);

    PoseEditSettings no_hands;
    no_hands.hand_pinning = false;
    const PoseEditResult a = edit_drawings(m, roles, d, {}, no_hands);
    const Positions Pa = world_positions(a.motion);
    bool moved = false;
    for (std::size_t i = 0; i < d.size(); ++i) {
        const DrawingEdit& e = a.drawings[i];
        CHECK_FALSE(e.limbs[0].pinned);
        CHECK(e.limbs[2].pinned == (e.yaw_correction != 0.0));
        if (std::abs(e.yaw_correction) > 0.5)
            moved = moved || glm::length(Pa.at(static_cast<int>(i), LHand) - P0.at(d[i].source_frame, LHand)) > 1e-3;
    }
    CHECK(moved);  // the hands turned with the body

    // Interval 1 keeps its own twist; interval 2 uses a φ so small that its minute steps are
    // no longer minute.
    PoseEditOverride keep;
    keep.interval = 1;
    keep.twist_omission = false;
    PoseEditOverride tiny;
    tiny.interval = 2;
    tiny.twist_threshold_deg = 0.01;
    const PoseEditResult b = edit_drawings(m, roles, d, {}, PoseEditSettings{}, {keep, tiny});
    for (const IntervalEdit& ie : b.intervals) {
        for (int i = ie.first_drawing + 1; i < ie.last_drawing; ++i) {
            const DrawingEdit& e = b.drawings[static_cast<std::size_t>(i)];
            if (ie.interval == 1) {
                CHECK(e.yaw_correction == 0.0);
                CHECK_FALSE(ie.settings.twist_omission);
                CHECK(ie.plan.kind == TwistPlanKind::Off);
            }
        }
        if (ie.interval == 2) {
            CHECK(ie.settings.twist_threshold_deg == 0.01);
            CHECK(ie.plan.kind != TwistPlanKind::Minute);
        }
        if (ie.interval == 1) CHECK_FALSE(ie.forced);
    }
    // Everything off: the drawings are the source frames exactly.
    PoseEditSettings off;
    off.twist_omission = false;
    const PoseEditResult c = edit_drawings(m, roles, d, {}, off);
    for (std::size_t i = 0; i < d.size(); ++i)
        for (int j = 0; j < NJ; ++j)
            CHECK(c.motion.rotations().at(static_cast<int>(i), j) == m.rotations().at(d[i].source_frame, j));
}

TEST_CASE("edit_drawings: bad input names what is wrong") {
    const Motion m = body_motion(41, [](int) { return 0.0; });
    const RoleMap roles = body_roles();
    std::vector<DrawingRef> d = schedule({0, 20, 40}, 5);
    CHECK_NOTHROW(edit_drawings(m, roles, d, {}));

    std::vector<DrawingRef> bad = d;
    bad.front().key = false;
    CHECK_THROWS_AS(edit_drawings(m, roles, bad, {}), InputError);
    bad = d;
    bad[2].source_frame = 41;
    CHECK_THROWS_WITH_AS(edit_drawings(m, roles, bad, {}), doctest::Contains("drawing 2"), InputError);
    bad = d;
    bad[2].interval = 1;  // an in-between of interval 0 claiming interval 1
    CHECK_THROWS_AS(edit_drawings(m, roles, bad, {}), InputError);

    const std::array<std::vector<FrameRange>, 2> outside{std::vector<FrameRange>{}, std::vector<FrameRange>{{30, 50}}};
    CHECK_THROWS_WITH_AS(edit_drawings(m, roles, d, outside), doctest::Contains("right foot"), InputError);

    PoseEditSettings s;
    s.twist_threshold_deg = -1.0;
    try {
        edit_drawings(m, roles, d, {}, s);
        FAIL("expected a SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "pose_edit.twist_threshold_deg");
    }
    s = PoseEditSettings{};
    s.max_deviation_deg = 181.0;
    try {
        edit_drawings(m, roles, d, {}, s);
        FAIL("expected a SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "pose_edit.max_deviation_deg");
    }
    PoseEditOverride bad_bound;
    bad_bound.interval = 1;
    bad_bound.max_deviation_deg = -2.0;
    try {
        edit_drawings(m, roles, d, {}, {}, {bad_bound});
        FAIL("expected a SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "pose_edit.per_interval[0].max_deviation_deg");
    }
    PoseEditOverride o;
    o.interval = 7;
    try {
        edit_drawings(m, roles, d, {}, {}, {o});
        FAIL("expected a SettingsError");
    } catch (const SettingsError& e) {
        CHECK(e.parameter() == "pose_edit.per_interval[0].interval");
    }
    RoleMap wrong = roles;
    wrong[Role::LeftElbow] = RFore;  // not below the left upper arm
    CHECK_THROWS_AS(edit_drawings(m, wrong, d, {}), RoleError);
}

TEST_CASE("edit_drawings on several threads equals the one-thread result") {
    // 2,500 drawings (several ranges of 1024): a body turning back and forth, feet pinned.
    auto yaw = [](int f) { return 50.0 * std::sin(f * glm::pi<double>() / 300.0); };
    const Motion m = body_motion(5001, yaw, 5);
    const RoleMap roles = body_roles();
    std::vector<int> keys;
    for (int k = 0; k <= 5000; k += 250) keys.push_back(k);
    const std::vector<DrawingRef> d = schedule(keys, 2);
    const std::array<std::vector<FrameRange>, 2> contacts{std::vector<FrameRange>{{100, 900}, {2000, 2600}},
                                                          std::vector<FrameRange>{{1200, 1900}}};
    const Positions world = world_positions(m);
    const PoseEditResult one = edit_drawings(m, roles, d, contacts, {}, {}, 24.0, &world, 1);
    REQUIRE(d.size() > 2048);
    for (int threads : {2, 3, 0}) {
        CAPTURE(threads);
        const PoseEditResult r = edit_drawings(m, roles, d, contacts, {}, {}, 24.0, &world, threads);
        CHECK(r.motion.rotations().data == one.motion.rotations().data);
        CHECK(r.unreachable == one.unreachable);
        for (std::size_t i = 0; i < d.size(); ++i) CHECK(r.drawings[i].twist == one.drawings[i].twist);
    }
    CHECK_THROWS_AS(edit_drawings(m, roles, d, contacts, {}, {}, 24.0, &world, 257), SettingsError);
}
