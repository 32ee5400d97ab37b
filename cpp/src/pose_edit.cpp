// Minute torso rotation omission and IK pinning (spec §3.6; paper §5.4, §6). The readings
// of the paper and the decisions are documented in pose_edit.hpp.
#include "monaca/pose_edit.hpp"

#include "monaca/error.hpp"
#include "parallel.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <limits>
#include <map>
#include <string>

namespace monaca {

namespace {

const Quat kIdentity(1.0, 0.0, 0.0, 0.0);
const Vec3 kUp(0.0, 1.0, 0.0);

std::string drawing_name(int i) { return "pose_edit: drawing " + std::to_string(i); }

// Forward kinematics of one pose (same recurrence as forward_kinematics in motion.cpp).
void pose_fk(const std::vector<int>& parent, const std::vector<Vec3>& local_t,
             const std::vector<Quat>& local_q, std::vector<Vec3>& wp, std::vector<Quat>& wq) {
    const std::size_t J = parent.size();
    wp.resize(J);
    wq.resize(J);
    for (std::size_t j = 0; j < J; ++j) {
        const int p = parent[j];
        if (p < 0) {
            wp[j] = local_t[j];
            wq[j] = local_q[j];
        } else {
            const std::size_t u = static_cast<std::size_t>(p);
            wp[j] = wp[u] + wq[u] * local_t[j];
            wq[j] = wq[u] * local_q[j];
        }
    }
}

// Sum of |copy − own| for drawings lo..hi (inclusive) copying value v.
double copy_cost(const std::vector<double>& t, int lo, int hi, double v) {
    double s = 0.0;
    for (int i = lo; i <= hi; ++i) s += std::abs(wrap_degrees(t[static_cast<std::size_t>(i)] - v));
    return s;
}

// Deviation of drawing i copying value v: |wrap(v − own twist)|.
double deviation(const std::vector<double>& t, int i, double v) {
    return std::abs(wrap_degrees(v - t[static_cast<std::size_t>(i)]));
}

// Which gaps admit a switch under the deviation bound B. For a gap between changing
// drawings p < q, the switch place k (the last drawing copying t[p]; k = p: all copy t[q])
// keeps every drawing of the gap within B of what it copies iff
//   take[q] ≤ k ≤ hold[p],
// where hold[p] = the largest k ≥ p with drawings p+1..k all within B of t[p], and
// take[q] = the smallest k ≤ q−1 with drawings k+1..q−1 all within B of t[q].
// O(n²) to build (each scan stops at the first drawing out of the bound).
struct SwitchLimits {
    std::vector<int> hold, take;
    int lo(int p, int q) const { return std::max(p, take[static_cast<std::size_t>(q)]); }
    int hi(int p, int q) const { return std::min(q - 1, hold[static_cast<std::size_t>(p)]); }
    bool admits(int p, int q) const { return lo(p, q) <= hi(p, q); }
};

SwitchLimits switch_limits(const std::vector<double>& t, double bound) {
    const int n = static_cast<int>(t.size());
    SwitchLimits L;
    L.hold.resize(static_cast<std::size_t>(n));
    L.take.resize(static_cast<std::size_t>(n));
    for (int p = 0; p < n; ++p) {
        int k = p;
        while (k + 1 <= n - 1 && deviation(t, k + 1, t[static_cast<std::size_t>(p)]) <= bound) ++k;
        L.hold[static_cast<std::size_t>(p)] = k;
    }
    for (int q = 0; q < n; ++q) {
        int k = q - 1;
        while (k >= 1 && deviation(t, k, t[static_cast<std::size_t>(q)]) <= bound) --k;
        L.take[static_cast<std::size_t>(q)] = k;
    }
    return L;
}

// Fills the drawings strictly between changing drawings p and q with copies of t[p] then
// t[q], switching once where the summed deviation is smallest among the switch places the
// bound allows (limits.lo..limits.hi, non-empty); ties hold t[p] longer.
void fill_gap(const std::vector<double>& t, int p, int q, const SwitchLimits& limits,
              std::vector<double>& out) {
    const double tp = t[static_cast<std::size_t>(p)], tq = t[static_cast<std::size_t>(q)];
    const int lo = limits.lo(p, q), hi = limits.hi(p, q);
    int best_k = lo;
    double best = std::numeric_limits<double>::infinity();
    // k = last drawing that copies t[p] (k = p: all copy t[q]). O(gap²) is fine: gaps are a
    // handful of drawings, and this keeps the cost exact rather than a running sum.
    for (int k = lo; k <= hi; ++k) {
        const double c = copy_cost(t, p + 1, k, tp) + copy_cost(t, k + 1, q - 1, tq);
        if (c <= best) {  // `<=`: among equal costs the later switch wins
            best = c;
            best_k = k;
        }
    }
    for (int i = p + 1; i <= q - 1; ++i) out[static_cast<std::size_t>(i)] = i <= best_k ? tp : tq;
}

// The programme of paper §5.4 over admissible gaps: the chain of changing drawings with the
// fewest edges all ≥ φ, among those the largest smallest edge. `feasible` false: no such
// chain; the chain returned is then the c with the largest best[c][n−1] (smallest c among
// equals). Always returns a chain: the chain of all drawings has no gaps, so it is
// admissible under any bound. O(n²) per c, c ≤ n − 1.
std::vector<int> programme(const std::vector<double>& t, double phi, const SwitchLimits& limits,
                           bool& feasible) {
    const int n = static_cast<int>(t.size());
    auto change = [&](int a, int b) {
        return std::abs(wrap_degrees(t[static_cast<std::size_t>(b)] - t[static_cast<std::size_t>(a)]));
    };
    // best[c][i]: the largest smallest edge over chains 0 → … → i of exactly c admissible
    // edges (intermediate nodes in-betweens, increasing); −1 marks "no such chain".
    const double inf = std::numeric_limits<double>::infinity();
    std::vector<std::vector<double>> best(1, std::vector<double>(static_cast<std::size_t>(n), -1.0));
    std::vector<std::vector<int>> from(1, std::vector<int>(static_cast<std::size_t>(n), -1));
    best[0][0] = inf;
    int chosen_c = -1;
    int fallback_c = -1;
    double fallback_value = -1.0;
    for (int c = 1; c <= n - 1; ++c) {  // at most n − 1 edges: bounded
        best.emplace_back(static_cast<std::size_t>(n), -1.0);
        from.emplace_back(static_cast<std::size_t>(n), -1);
        const std::vector<double>& prev = best[static_cast<std::size_t>(c - 1)];
        std::vector<double>& cur = best[static_cast<std::size_t>(c)];
        std::vector<int>& arg = from[static_cast<std::size_t>(c)];
        for (int i = c; i <= n - 1; ++i) {
            for (int p = c - 1; p < i; ++p) {
                const double bp = prev[static_cast<std::size_t>(p)];
                if (bp < 0.0 || !limits.admits(p, i)) continue;
                const double v = std::min(bp, change(p, i));
                if (v > cur[static_cast<std::size_t>(i)]) {  // strict: the earliest p among equals
                    cur[static_cast<std::size_t>(i)] = v;
                    arg[static_cast<std::size_t>(i)] = p;
                }
            }
        }
        const double end_value = cur[static_cast<std::size_t>(n - 1)];
        if (end_value > fallback_value) {  // strict: the smallest c among equals
            fallback_value = end_value;
            fallback_c = c;
        }
        if (end_value >= phi) {
            chosen_c = c;
            break;
        }
    }
    feasible = chosen_c > 0;
    const int c_final = feasible ? chosen_c : fallback_c;
    std::vector<int> chain(static_cast<std::size_t>(c_final + 1), 0);
    int i = n - 1;
    for (int c = c_final; c >= 0; --c) {
        chain[static_cast<std::size_t>(c)] = i;
        if (c > 0) i = from[static_cast<std::size_t>(c)][static_cast<std::size_t>(i)];
    }
    return chain;
}

void finish_plan(TwistPlan& plan, const std::vector<double>& own, double phi, double bound) {
    const std::vector<double>& s = plan.twist;
    plan.changes = 0;
    plan.smallest_change = 0.0;
    double smallest = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i + 1 < s.size(); ++i) {
        const double d = std::abs(wrap_degrees(s[i + 1] - s[i]));
        if (d > 0.0) {
            ++plan.changes;
            smallest = std::min(smallest, d);
        }
    }
    if (plan.changes > 0) plan.smallest_change = smallest;
    plan.below_threshold = plan.changes > 0 && plan.smallest_change < phi;
    plan.deviation_bound = bound;
    plan.largest_deviation = 0.0;
    for (std::size_t i = 0; i < s.size(); ++i)
        plan.largest_deviation = std::max(plan.largest_deviation, deviation(own, static_cast<int>(i), s[i]));
    plan.above_deviation_bound = plan.largest_deviation > bound;
}

struct LimbJoints {
    Role upper, mid, end;
};
const LimbJoints kLimbs[kNumLimbs] = {
    {Role::LeftShoulder, Role::LeftElbow, Role::LeftWrist},
    {Role::RightShoulder, Role::RightElbow, Role::RightWrist},
    {Role::LeftThigh, Role::LeftKnee, Role::LeftAnkle},
    {Role::RightThigh, Role::RightKnee, Role::RightAnkle},
};

bool is_ancestor(const Skeleton& sk, int ancestor, int j) {
    for (int k = sk.parent(j); k >= 0; k = sk.parent(k))
        if (k == ancestor) return true;
    return false;
}

PoseEditSettings effective(const PoseEditSettings& s, const PoseEditOverride* o) {
    PoseEditSettings e = s;
    if (!o) return e;
    if (o->twist_threshold_deg) e.twist_threshold_deg = *o->twist_threshold_deg;
    if (o->max_deviation_deg) e.max_deviation_deg = *o->max_deviation_deg;
    if (o->twist_omission) e.twist_omission = *o->twist_omission;
    if (o->hand_pinning) e.hand_pinning = *o->hand_pinning;
    if (o->foot_pinning) e.foot_pinning = *o->foot_pinning;
    return e;
}

}  // namespace

double wrap_degrees(double d) {
    double r = std::fmod(d, 360.0);
    if (r <= -180.0) r += 360.0;
    else if (r > 180.0) r -= 360.0;
    return r;
}

const char* to_string(TwistPlanKind kind) {
    switch (kind) {
        case TwistPlanKind::Minute: return "minute";
        case TwistPlanKind::Changes: return "changes";
        case TwistPlanKind::Forced: return "forced";
        case TwistPlanKind::Off: return "off";
    }
    return "?";
}

const char* to_string(Limb limb) {
    static const char* names[kNumLimbs] = {"left_arm", "right_arm", "left_leg", "right_leg"};
    return names[static_cast<int>(limb)];
}

void PoseEditSettings::validate() const { detail::check_rows(*this); }

std::vector<double> torso_twist(const Positions& world, const RoleMap& roles) {
    const int F = world.num_frames, J = world.num_joints;
    for (Role r : {Role::LeftShoulder, Role::RightShoulder, Role::LeftThigh, Role::RightThigh})
        if (roles[r] < 0 || roles[r] >= J)
            throw RoleError(std::string("torso twist: role '") + to_string(r) +
                            "' is not a joint of the positions (" + std::to_string(J) + " joints)");
    std::vector<double> heading(static_cast<std::size_t>(F), 0.0);
    std::vector<bool> valid(static_cast<std::size_t>(F), false);
    for (int f = 0; f < F; ++f) {
        Vec3 lateral(0.0);
        const Vec3 s = world.at(f, roles[Role::LeftShoulder]) - world.at(f, roles[Role::RightShoulder]);
        const Vec3 h = world.at(f, roles[Role::LeftThigh]) - world.at(f, roles[Role::RightThigh]);
        if (glm::length(s) > 0.0) lateral += glm::normalize(s);
        if (glm::length(h) > 0.0) lateral += glm::normalize(h);
        const Vec3 forward = glm::cross(lateral, kUp);  // (−l.z, 0, l.x)
        // |lateral| is at most 2; a horizontal part below 1e-6 of that has no heading.
        if (std::hypot(forward.x, forward.z) > 2e-6) {
            heading[static_cast<std::size_t>(f)] = glm::degrees(std::atan2(forward.x, forward.z));
            valid[static_cast<std::size_t>(f)] = true;
        }
    }
    // Frames without a heading copy the nearest earlier one (the first valid one at the start).
    int first_valid = -1;
    for (int f = 0; f < F && first_valid < 0; ++f)
        if (valid[static_cast<std::size_t>(f)]) first_valid = f;
    std::vector<double> out(static_cast<std::size_t>(F), 0.0);
    if (first_valid < 0) return out;
    double prev_heading = heading[static_cast<std::size_t>(first_valid)];
    double unwrapped = prev_heading;
    for (int f = 0; f < F; ++f) {
        const std::size_t u = static_cast<std::size_t>(f);
        if (f > first_valid && valid[u]) {
            unwrapped += wrap_degrees(heading[u] - prev_heading);
            prev_heading = heading[u];
        }
        out[u] = unwrapped;
    }
    return out;
}

TwistPlan plan_interval_twist(const std::vector<double>& t, double phi, double max_deviation) {
    require_range("pose_edit.twist_threshold_deg", phi, 0.0, 180.0);
    require_range("pose_edit.max_deviation_deg", max_deviation, 0.0, 180.0);
    const double bound = max_deviation == 0.0 ? phi : max_deviation;
    const int n = static_cast<int>(t.size());
    if (n < 2)
        throw InputError("pose_edit: an interval needs at least its two key drawings, got " +
                         std::to_string(n));
    for (int i = 0; i < n; ++i)
        if (!std::isfinite(t[static_cast<std::size_t>(i)]))
            throw InputError("pose_edit: twist of drawing " + std::to_string(i) +
                             " of the interval is not finite");
    auto change = [&](int a, int b) {
        return std::abs(wrap_degrees(t[static_cast<std::size_t>(b)] - t[static_cast<std::size_t>(a)]));
    };

    TwistPlan plan;
    plan.twist = t;
    bool minute = change(0, n - 1) < phi;
    for (int i = 0; i + 1 < n && minute; ++i) minute = change(i, i + 1) < phi;
    // Without a bound every switch place is allowed (a wrapped deviation is at most 180).
    const SwitchLimits unbounded = switch_limits(t, 180.0);
    std::vector<int> chain;
    const SwitchLimits* limits = &unbounded;
    SwitchLimits bounded;
    if (minute) {
        plan.kind = TwistPlanKind::Minute;
        chain = {0, n - 1};
    } else {
        bounded = switch_limits(t, bound);
        bool feasible = false;
        chain = programme(t, phi, bounded, feasible);
        if (feasible) {
            plan.kind = TwistPlanKind::Changes;
            limits = &bounded;
        } else {
            // No plan keeps both every change ≥ φ and every deviation ≤ B: the bound-free plan.
            chain = programme(t, phi, unbounded, feasible);
            plan.kind = TwistPlanKind::Forced;
        }
    }
    for (std::size_t k = 0; k + 1 < chain.size(); ++k) fill_gap(t, chain[k], chain[k + 1], *limits, plan.twist);
    plan.changing = chain;
    finish_plan(plan, t, phi, bound);
    return plan;
}

PoseEditResult edit_drawings(const Motion& motion, const RoleMap& roles,
                             const std::vector<DrawingRef>& drawings,
                             const std::array<std::vector<FrameRange>, 2>& foot_contacts,
                             const PoseEditSettings& settings,
                             const std::vector<PoseEditOverride>& per_interval, double fps,
                             const Positions* world, int threads) {
    settings.validate();
    require_range("threads", threads, 0, kMaxThreads);
    require_range("pose_edit.fps", fps, 1e-3, 1e4);
    const Skeleton& sk = motion.skeleton();
    const int F = motion.num_frames(), J = motion.num_joints();
    const int N = static_cast<int>(drawings.size());

    // --- validate roles, drawings, contacts and overrides -------------------------------
    for (int r = 0; r < kNumRoles; ++r)
        if (roles.joints[static_cast<std::size_t>(r)] < 0 || roles.joints[static_cast<std::size_t>(r)] >= J)
            throw RoleError(std::string("pose_edit: role '") + to_string(static_cast<Role>(r)) +
                            "' is not a joint of the skeleton");
    const int hips = roles[Role::Hips];
    for (int l = 0; l < kNumLimbs; ++l) {
        const LimbJoints& lj = kLimbs[l];
        const int u = roles[lj.upper], m = roles[lj.mid], e = roles[lj.end];
        if (!is_ancestor(sk, u, m) || !is_ancestor(sk, m, e))
            throw RoleError(std::string("pose_edit: ") + to_string(static_cast<Limb>(l)) +
                            " is not a chain: '" + sk.joint(m).name + "' must be below '" +
                            sk.joint(u).name + "' and '" + sk.joint(e).name + "' below '" +
                            sk.joint(m).name + "'");
        if (!is_ancestor(sk, hips, u))
            throw RoleError("pose_edit: the hips '" + sk.joint(hips).name + "' must be above '" +
                            sk.joint(u).name + "' so that turning the hips turns the body");
    }
    if (N == 0) {
        PoseEditResult empty;
        empty.motion = motion.select_frames({}, fps);
        return empty;
    }
    for (int i = 0; i < N; ++i) {
        const DrawingRef& d = drawings[static_cast<std::size_t>(i)];
        if (d.source_frame < 0 || d.source_frame >= F)
            throw InputError(drawing_name(i) + ": source frame " + std::to_string(d.source_frame) +
                             " is outside 0.." + std::to_string(F - 1));
    }
    if (!drawings.front().key || !drawings.back().key)
        throw InputError(std::string("pose_edit: the ") + (drawings.front().key ? "last" : "first") +
                         " drawing must be a key pose (intervals run from key to key)");
    for (int foot = 0; foot < 2; ++foot)
        for (std::size_t s = 0; s < foot_contacts[static_cast<std::size_t>(foot)].size(); ++s) {
            const FrameRange& r = foot_contacts[static_cast<std::size_t>(foot)][s];
            if (r.first < 0 || r.last >= F || r.first > r.last)
                throw InputError(std::string("pose_edit: ") + (foot ? "right" : "left") +
                                 " foot contact span " + std::to_string(s) + " [" +
                                 std::to_string(r.first) + ", " + std::to_string(r.last) +
                                 "] is not inside 0.." + std::to_string(F - 1));
        }

    // Intervals: from each key to the next key.
    struct Segment { int first, last, interval; };
    std::vector<Segment> segments;
    for (int i = 0; i + 1 < N;) {
        int k = i + 1;
        while (!drawings[static_cast<std::size_t>(k)].key) {
            if (drawings[static_cast<std::size_t>(k)].interval != drawings[static_cast<std::size_t>(i)].interval)
                throw InputError(drawing_name(k) + ": in-between of interval " +
                                 std::to_string(drawings[static_cast<std::size_t>(k)].interval) +
                                 " follows the key of interval " +
                                 std::to_string(drawings[static_cast<std::size_t>(i)].interval));
            ++k;
        }
        segments.push_back({i, k, drawings[static_cast<std::size_t>(i)].interval});
        i = k;
    }
    std::map<int, int> segment_of_interval;
    for (std::size_t s = 0; s < segments.size(); ++s)
        if (!segment_of_interval.emplace(segments[s].interval, static_cast<int>(s)).second)
            throw InputError("pose_edit: interval " + std::to_string(segments[s].interval) +
                             " starts at two key drawings (" + std::to_string(segments[segment_of_interval[segments[s].interval]].first) +
                             " and " + std::to_string(segments[s].first) + ")");
    std::map<int, const PoseEditOverride*> override_of;
    for (std::size_t k = 0; k < per_interval.size(); ++k) {
        const PoseEditOverride& o = per_interval[k];
        const std::string name = "pose_edit.per_interval[" + std::to_string(k) + "]";
        if (!segment_of_interval.count(o.interval))
            throw SettingsError(name + ".interval", "interval " + std::to_string(o.interval) +
                                                        " has no drawings");
        if (!override_of.emplace(o.interval, &o).second)
            throw SettingsError(name + ".interval", "interval " + std::to_string(o.interval) +
                                                        " is overridden twice");
        if (o.twist_threshold_deg)
            require_range((name + ".twist_threshold_deg").c_str(), *o.twist_threshold_deg, 0.0, 180.0);
        if (o.max_deviation_deg)
            require_range((name + ".max_deviation_deg").c_str(), *o.max_deviation_deg, 0.0, 180.0);
    }

    // --- the source: forward kinematics, twist, contact targets -------------------------
    // Positions of every frame (the twist is unwrapped over all of them, contacts average
    // over their spans); world rotations only at the drawings' frames, below.
    if (world && (world->num_frames != F || world->num_joints != J))
        throw InputError("pose_edit: the world positions given have " + std::to_string(world->num_frames) + " frames × " +
                         std::to_string(world->num_joints) + " joints, the motion " + std::to_string(F) + " × " +
                         std::to_string(J));
    Positions own_world;
    if (!world) own_world = world_positions(motion);
    const Positions& P = world ? *world : own_world;
    const std::vector<double> twist_all = torso_twist(P, roles);
    // Mean ankle position of every contact span (paper §6: "接地中の足座標の平均値").
    std::array<std::vector<Vec3>, 2> contact_mean;
    for (int foot = 0; foot < 2; ++foot) {
        const int ankle = roles[foot == 0 ? Role::LeftAnkle : Role::RightAnkle];
        for (const FrameRange& r : foot_contacts[static_cast<std::size_t>(foot)]) {
            Vec3 sum(0.0);
            for (int f = r.first; f <= r.last; ++f) sum += P.at(f, ankle);
            contact_mean[static_cast<std::size_t>(foot)].push_back(sum / static_cast<double>(r.length()));
        }
    }

    PoseEditResult result;
    result.drawings.resize(static_cast<std::size_t>(N));
    std::vector<PoseEditSettings> drawing_settings(static_cast<std::size_t>(N), settings);
    for (int i = 0; i < N; ++i) {
        DrawingEdit& de = result.drawings[static_cast<std::size_t>(i)];
        de.twist_original = twist_all[static_cast<std::size_t>(drawings[static_cast<std::size_t>(i)].source_frame)];
        de.twist = de.twist_original;
    }

    // --- twist plans per interval ---------------------------------------------------------
    for (const Segment& seg : segments) {
        IntervalEdit ie;
        ie.interval = seg.interval;
        ie.first_drawing = seg.first;
        ie.last_drawing = seg.last;
        auto it = override_of.find(seg.interval);
        ie.settings = effective(settings, it == override_of.end() ? nullptr : it->second);
        // The in-betweens and the start key are edited with the interval's settings; the end
        // key is the next interval's start (or the last drawing, which takes this interval's).
        for (int i = seg.first; i < seg.last; ++i) drawing_settings[static_cast<std::size_t>(i)] = ie.settings;
        if (seg.last == N - 1) drawing_settings[static_cast<std::size_t>(seg.last)] = ie.settings;
        std::vector<double> t;
        for (int i = seg.first; i <= seg.last; ++i) t.push_back(result.drawings[static_cast<std::size_t>(i)].twist_original);
        if (ie.settings.twist_omission) {
            ie.plan = plan_interval_twist(t, ie.settings.twist_threshold_deg, ie.settings.max_deviation_deg);
            for (int i = seg.first + 1; i < seg.last; ++i)  // keys keep their own twist
                result.drawings[static_cast<std::size_t>(i)].twist =
                    ie.plan.twist[static_cast<std::size_t>(i - seg.first)];
            ie.forced = ie.plan.below_threshold || ie.plan.above_deviation_bound;
        } else {
            ie.plan.kind = TwistPlanKind::Off;
            ie.plan.twist = t;
            ie.plan.changing.resize(t.size());
            for (std::size_t k = 0; k < t.size(); ++k) ie.plan.changing[k] = static_cast<int>(k);
            finish_plan(ie.plan, t, ie.settings.twist_threshold_deg,
                        ie.settings.max_deviation_deg == 0.0 ? ie.settings.twist_threshold_deg
                                                             : ie.settings.max_deviation_deg);
            ie.plan.below_threshold = false;  // nothing was planned, nothing is forced
        }
        if (ie.forced) result.forced_intervals.push_back(static_cast<int>(result.intervals.size()));
        result.intervals.push_back(std::move(ie));
    }

    // --- apply per drawing ----------------------------------------------------------------
    std::vector<int> frames(static_cast<std::size_t>(N));
    for (int i = 0; i < N; ++i) frames[static_cast<std::size_t>(i)] = drawings[static_cast<std::size_t>(i)].source_frame;
    result.motion = motion.select_frames(frames, fps);
    const std::vector<int> parent = sk.parents();
    auto world_of_parent = [&](const std::vector<Quat>& rot, int j) {
        const int p = parent[static_cast<std::size_t>(j)];
        return p < 0 ? kIdentity : rot[static_cast<std::size_t>(p)];
    };

    // Each drawing is edited on its own (its twist was planned above), so ranges of drawings
    // run on separate threads; every result lands in its drawing's place.
    std::atomic<int> unreachable{0};
    detail::parallel_chunks(N, threads, 1024, [&](int first_drawing, int last_drawing) {
        std::vector<Vec3> local_t(static_cast<std::size_t>(J));
        std::vector<Quat> local_q(static_cast<std::size_t>(J));
        std::vector<Vec3> wp, Pw;
        std::vector<Quat> wq, Wo;
        for (int i = first_drawing; i < last_drawing; ++i) {
            const int f = frames[static_cast<std::size_t>(i)];
            DrawingEdit& de = result.drawings[static_cast<std::size_t>(i)];
            const PoseEditSettings& s = drawing_settings[static_cast<std::size_t>(i)];
            const Vec3* Po = P.frame(f);
            for (int j = 0; j < J; ++j) {
                local_t[static_cast<std::size_t>(j)] = motion.local_translation(f, j);
                local_q[static_cast<std::size_t>(j)] = motion.rotations().at(f, j);
            }
            pose_fk(parent, local_t, local_q, Pw, Wo);  // the source pose's world rotations
            // 1. Root yaw about the vertical through the hips (spec: yaw only, lean and bend kept).
            de.yaw_correction = wrap_degrees(de.twist - de.twist_original);
            const bool turned = de.yaw_correction != 0.0;
            if (turned) {
                const Quat yaw = glm::angleAxis(glm::radians(de.yaw_correction), kUp);
                const Quat ph = parent[static_cast<std::size_t>(hips)] < 0 ? kIdentity : Wo[parent[static_cast<std::size_t>(hips)]];
                local_q[static_cast<std::size_t>(hips)] = glm::normalize(glm::inverse(ph) * (yaw * Wo[hips]));
            }
            pose_fk(parent, local_t, local_q, wp, wq);

            // 2–3. Two-bone IK per limb; the limbs are disjoint subtrees, so one pass of FK
            // after the turn serves all four (no limb's solve moves another's parent).
            bool any_ik = false;
            for (int l = 0; l < kNumLimbs; ++l) {
                LimbEdit& le = de.limbs[static_cast<std::size_t>(l)];
                const bool leg = l >= 2;
                const int u = roles[kLimbs[l].upper], m = roles[kLimbs[l].mid], e = roles[kLimbs[l].end];
                le.target = Po[e];
                if (leg && s.foot_pinning) {
                    const auto& spans = foot_contacts[static_cast<std::size_t>(l - 2)];
                    for (std::size_t k = 0; k < spans.size(); ++k)
                        if (spans[k].contains(f)) {
                            le.target = contact_mean[static_cast<std::size_t>(l - 2)][k];
                            le.contact = true;
                            break;
                        }
                }
                const bool enabled = leg ? s.foot_pinning : s.hand_pinning;
                if (!enabled || (!turned && !le.contact)) continue;

                // Reference: the original limb carried along with its upper joint.
                const Vec3 root = wp[static_cast<std::size_t>(u)];
                TwoBoneIkInput in;
                in.root = root;
                in.mid = root + (Po[m] - Po[u]);
                in.end = root + (Po[e] - Po[u]);
                in.target = le.target;
                const double limb_length = glm::length(Po[m] - Po[u]) + glm::length(Po[e] - Po[m]);
                const Vec3 reach = Po[e] - Po[u];
                Vec3 bend = Po[m] - Po[u];
                if (glm::length(reach) > 0.0) bend -= glm::normalize(reach) * glm::dot(bend, glm::normalize(reach));
                in.pole = glm::length(bend) > 1e-9 * limb_length ? Po[m] + glm::normalize(bend) * limb_length : Po[m];
                const TwoBoneIkResult ik = two_bone_ik(in);

                TwoBoneChainRotations rot;
                rot.upper_parent = world_of_parent(wq, u);
                rot.upper = Wo[u];
                rot.mid_parent = parent[static_cast<std::size_t>(m)] < 0 ? kIdentity : Wo[parent[static_cast<std::size_t>(m)]];
                rot.mid = Wo[m];
                rot.end_parent = parent[static_cast<std::size_t>(e)] < 0 ? kIdentity : Wo[parent[static_cast<std::size_t>(e)]];
                rot.end = Wo[e];
                const TwoBoneLocals loc = two_bone_locals(ik, rot);
                local_q[static_cast<std::size_t>(u)] = loc.upper;
                local_q[static_cast<std::size_t>(m)] = loc.mid;
                local_q[static_cast<std::size_t>(e)] = loc.end;
                le.pinned = true;
                le.reached = ik.reached;
                le.pole_fallback = ik.pole_fallback;
                if (!ik.reached) ++unreachable;
                any_ik = true;
            }
            if (any_ik) pose_fk(parent, local_t, local_q, wp, wq);
            for (int l = 0; l < kNumLimbs; ++l) {
                LimbEdit& le = de.limbs[static_cast<std::size_t>(l)];
                le.error = glm::length(wp[static_cast<std::size_t>(roles[kLimbs[l].end])] - le.target);
            }
            std::copy(local_q.begin(), local_q.end(), result.motion.rotations().frame(i));
        }
    });
    result.unreachable = unreachable.load();
    return result;
}

}  // namespace monaca
