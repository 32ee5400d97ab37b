// Capture defects: jumps, spikes, seams, frozen spans (spec §3.1, issue 16).
#include "monaca/defects.hpp"

#include "monaca/error.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace monaca {

void DefectSettings::validate() const { detail::check_rows(*this); }

const char* to_string(DefectKind kind) {
    switch (kind) {
        case DefectKind::Spike: return "spike";
        case DefectKind::Seam: return "seam";
        case DefectKind::Tpose: return "tpose";
        case DefectKind::Frozen: return "frozen";
    }
    return "?";
}

const char* to_string(DefectAction action) {
    switch (action) {
        case DefectAction::Repaired: return "repaired";
        case DefectAction::Split: return "split";
        case DefectAction::Excluded: return "excluded";
        case DefectAction::Held: return "held";
    }
    return "?";
}

DefectKind defect_kind_from_string(const std::string& name, const char* parameter) {
    for (DefectKind k : {DefectKind::Spike, DefectKind::Seam, DefectKind::Tpose, DefectKind::Frozen})
        if (name == to_string(k)) return k;
    throw SettingsError(parameter, "unknown defect kind '" + name + "'; expected spike, seam, tpose or frozen");
}

DefectAction defect_action_from_string(const std::string& name, const char* parameter) {
    for (DefectAction a : {DefectAction::Repaired, DefectAction::Split, DefectAction::Excluded, DefectAction::Held})
        if (name == to_string(a)) return a;
    throw SettingsError(parameter, "unknown defect action '" + name + "'; expected repaired, split, excluded or held");
}

namespace {

// A synthetic T-pose is the rest pose: most joints at exactly zero rotation. 60% (decision):
// the CMU conversions' added frame has 77% of its joints at zero rotation (24 of 31), their
// captured frames at most 16% (the finger joints that carry no data), the other shared
// takes at most 5%.
constexpr double kTposeShare = 0.6;

bool is_rest_pose(const Motion& m, int f) {
    const int J = m.num_joints();
    if (J == 0) return false;
    int zero = 0;
    for (int j = 0; j < J; ++j) {
        const Quat& q = m.rotations().at(f, j);
        if (std::abs(q.x) < 1e-12 && std::abs(q.y) < 1e-12 && std::abs(q.z) < 1e-12) ++zero;
    }
    return zero >= kTposeShare * J;
}

double median_of(std::vector<double>& v) {
    if (v.empty()) return 0.0;
    const std::size_t mid = v.size() / 2;
    std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
    const double hi = v[mid];
    if (v.size() % 2 == 1) return hi;
    const double lo = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
    return 0.5 * (lo + hi);
}

// A run of jump transitions [s, e] less than the gap apart.
struct Event {
    int s = 0, e = 0;
    int max_joints = 0;     // most joints jumping in one transition of the event
    int joint = -1;         // the joint of the largest jump
    double size = 0.0;      // that jump, units
};

}  // namespace

DefectReport detect_defects(const Motion& motion, const Positions& world, double height,
                            const DefectSettings& settings, int first_frame) {
    settings.validate();
    const int F = world.num_frames, J = world.num_joints;
    if (F != motion.num_frames() || J != motion.num_joints() ||
        world.data.size() != static_cast<std::size_t>(F) * static_cast<std::size_t>(J))
        throw InputError("defects: the world positions do not match the motion (frames × joints)");
    const double fps = motion.fps();
    if (!(std::isfinite(fps) && fps > 0.0)) throw InputError("defects: fps must be positive and finite");
    if (!(std::isfinite(height) && height > 0.0)) throw SettingsError("defects.height", "must be positive");
    if (F > 0) require_range("defects.first_frame", first_frame, 0, F - 1);
    DefectReport rep;
    rep.jump_thresholds.assign(static_cast<std::size_t>(J), 0.0);
    if (F == 0) return rep;
    rep.takes.push_back({first_frame, F - 1});
    // Transitions k in [k0, F − 1] (from frame k − 1 to k); transition 1 belongs to the
    // frame-0 T-pose guard.
    const int k0 = std::max(first_frame + 1, 2);
    const int nt = F - k0;
    if (nt < 1 || J == 0) return rep;
    auto disp = [&](int k, int j) { return glm::length(world.at(k, j) - world.at(k - 1, j)); };

    // Robust per-joint thresholds: median + jump_mads · 1.4826 · MAD, and the speed floor.
    const double floor_disp = settings.jump_speed * height / fps;
    std::vector<double>& thr = rep.jump_thresholds;
    {
        std::vector<double> col(static_cast<std::size_t>(nt)), dev(static_cast<std::size_t>(nt));
        for (int j = 0; j < J; ++j) {
            for (int k = k0; k < F; ++k) col[static_cast<std::size_t>(k - k0)] = disp(k, j);
            dev = col;
            const double med = median_of(dev);
            for (std::size_t i = 0; i < col.size(); ++i) dev[i] = std::abs(col[i] - med);
            const double sigma = 1.4826 * median_of(dev);
            thr[static_cast<std::size_t>(j)] = std::max(med + settings.jump_mads * sigma, floor_disp);
        }
    }

    // One pass over the transitions: jumps (grouped into events) and still transitions.
    const int gap = std::max(1, static_cast<int>(std::lround(settings.spike_max_duration * fps)));
    const double still_tol = settings.frozen_tolerance * height;
    std::vector<Event> events;
    std::vector<FrameRange> still_runs;  // runs of still transitions [k_first, k_last]
    int run_start = -1;
    // Still transitions from the first usable frame on (a clip still from its frame 0 is
    // frozen from frame 0); jumps from k0 on.
    for (int k = first_frame + 1; k < F; ++k) {
        int jumping = 0, top = -1;
        double top_ratio = 0.0, top_size = 0.0, most = 0.0;
        for (int j = 0; j < J; ++j) {
            const double d = disp(k, j);
            most = std::max(most, d);
            const double t = thr[static_cast<std::size_t>(j)];
            if (k >= k0 && d > t) {
                ++jumping;
                if (d / t > top_ratio) {
                    top_ratio = d / t;
                    top = j;
                    top_size = d;
                }
            }
        }
        if (jumping > 0 && (settings.spikes || settings.seams || settings.frozen)) {
            if (!events.empty() && k - events.back().e <= gap) {
                Event& ev = events.back();
                ev.e = k;
                ev.max_joints = std::max(ev.max_joints, jumping);
                if (top_size > ev.size) {
                    ev.size = top_size;
                    ev.joint = top;
                }
            } else {
                events.push_back({k, k, jumping, top, top_size});
            }
        }
        const bool still = most <= still_tol;
        if (still && run_start < 0) run_start = k;
        if ((!still || k == F - 1) && run_start >= 0) {
            still_runs.push_back({run_start, still ? k : k - 1});
            run_start = -1;
        }
    }

    // Frozen spans; a jump event touching one (the tracker catching up) belongs to it.
    const int min_still = std::max(1, static_cast<int>(std::ceil(settings.frozen_min_duration * fps - 1e-9)));
    std::vector<char> absorbed(events.size(), 0);
    if (settings.frozen) {
        for (const FrameRange& r : still_runs) {
            if (r.length() < min_still) continue;
            const int a = r.first - 1, b = r.last;  // frames a..b hold one pose
            int resume = std::min(b + 1, F - 1);
            for (std::size_t i = 0; i < events.size(); ++i) {
                const Event& ev = events[i];
                if (ev.e >= a - gap && ev.s <= a) absorbed[i] = 1;  // a jump into the span
                if (ev.s >= b + 1 && ev.s <= b + 1 + gap) {          // the catch-up after it
                    absorbed[i] = 1;
                    resume = std::max(resume, ev.e);
                }
            }
            Defect d;
            d.kind = DefectKind::Frozen;
            d.frames = {a, b};
            d.action = DefectAction::Held;
            d.size = (b - a) / fps;
            rep.defects.push_back(d);
            if (resume > a) rep.holds.push_back({a, resume});
        }
    }

    // Classify the other events.
    struct Break { int a, b; };  // a take ends at a, the next begins at b
    std::vector<Break> breaks;
    for (std::size_t i = 0; i < events.size(); ++i) {
        if (absorbed[i]) continue;
        const Event& ev = events[i];
        const int a = ev.s - 1, b = ev.e;
        int tpose_frame = -1;
        for (int f = ev.s; f < ev.e && tpose_frame < 0; ++f)
            if (is_rest_pose(motion, f)) tpose_frame = f;
        // Returns: every joint's anchors are no farther apart than the jump speed allows over
        // the event, so the pose after it continues the pose before it.
        const double allowed = floor_disp * (b - a);
        bool returns = true;
        for (int j = 0; j < J && returns; ++j)
            if (glm::length(world.at(b, j) - world.at(a, j)) > allowed) returns = false;
        // … and the joint that jumped farthest goes out and back: its largest distance from
        // the chord between its anchors is at least the chord. A glitch leaves the chord
        // (2 H out, next to nothing between the anchors); a limb passing through at speed,
        // a throw faster than the jump speed, follows it (the synthetic clip's throw at 3 s
        // scale peaks at 34 H/s with 0.36 H off a 0.69 H chord).
        if (returns && ev.joint >= 0 && b - a >= 2) {
            const Vec3 pa = world.at(a, ev.joint), pb = world.at(b, ev.joint);
            double excursion = 0.0;
            for (int f = a + 1; f < b; ++f) {
                const double t = static_cast<double>(f - a) / (b - a);
                excursion = std::max(excursion, static_cast<double>(glm::length(world.at(f, ev.joint) - (pa + (pb - pa) * t))));
            }
            if (excursion < glm::length(pb - pa)) returns = false;
        }
        const bool short_enough = b - a - 1 <= gap;
        const bool many = 2 * ev.max_joints >= J;
        if (settings.seams && (tpose_frame >= 0 || (!returns && many))) {
            breaks.push_back({a, b});
            if (tpose_frame >= 0) {
                Defect t;
                t.kind = DefectKind::Tpose;
                t.frames = {tpose_frame, tpose_frame};
                t.action = DefectAction::Excluded;
                rep.defects.push_back(t);
            }
            Defect d;
            d.kind = DefectKind::Seam;
            d.frames = {a, b};
            d.action = DefectAction::Split;
            d.joint = ev.joint;
            d.size = ev.size / height;
            rep.defects.push_back(d);
        } else if (settings.spikes && returns && short_enough && b - a >= 2) {
            Defect d;
            d.kind = DefectKind::Spike;
            d.frames = {a + 1, b - 1};
            d.action = DefectAction::Repaired;
            d.joint = ev.joint;
            d.size = ev.size / height;
            rep.defects.push_back(d);
            rep.spikes.push_back(d.frames);
        }
    }

    // Takes between the seams; a fragment of fewer than two frames is no take: its frames
    // are excluded with the seams around it.
    if (!breaks.empty()) {
        std::vector<FrameRange> takes;
        int start = first_frame;
        for (const Break& br : breaks) {
            if (br.a >= start) takes.push_back({start, br.a});
            start = std::max(start, br.b);
        }
        takes.push_back({start, F - 1});
        std::vector<FrameRange> kept;
        for (const FrameRange& t : takes) {
            if (t.length() >= 2) {
                kept.push_back(t);
            } else {
                Defect d;
                d.kind = DefectKind::Seam;
                d.frames = t;
                d.action = DefectAction::Excluded;
                rep.defects.push_back(d);
            }
        }
        if (!kept.empty()) rep.takes = kept;
        // A hold must lie inside one take.
        std::vector<FrameRange> holds;
        for (const FrameRange& h : rep.holds)
            for (const FrameRange& t : rep.takes)
                if (t.contains(h.first) && t.contains(h.last)) holds.push_back(h);
        rep.holds = holds;
    }
    std::stable_sort(rep.defects.begin(), rep.defects.end(), [](const Defect& x, const Defect& y) {
        return x.frames.first < y.frames.first;
    });
    return rep;
}

void repair_spikes(Motion& motion, Positions& world, const std::vector<FrameRange>& spikes) {
    const int F = motion.num_frames(), J = motion.num_joints();
    const int T = static_cast<int>(motion.translated_joints().size());
    for (const FrameRange& r : spikes) {
        if (r.first < 1 || r.last > F - 2 || r.last < r.first) {
            std::ostringstream os;
            os << "spike frames [" << r.first << ", " << r.last << "] need a frame on both sides inside [0, " << F - 1
               << "]";
            throw SettingsError("defects.spikes", os.str());
        }
        const int a = r.first - 1, b = r.last + 1;
        for (int f = r.first; f <= r.last; ++f) {
            const double t = static_cast<double>(f - a) / (b - a);
            for (int j = 0; j < J; ++j) {
                const Quat q0 = motion.rotations().at(a, j);
                Quat q1 = motion.rotations().at(b, j);
                if (glm::dot(q0, q1) < 0.0) q1 = -q1;  // the shorter arc
                motion.rotations().at(f, j) = glm::normalize(glm::slerp(q0, q1, t));
            }
            for (int s = 0; s < T; ++s) {
                const Vec3 t0 = motion.translations().at(a, s), t1 = motion.translations().at(b, s);
                motion.translations().at(f, s) = t0 + (t1 - t0) * t;
            }
            const std::vector<Vec3> p = world_positions_at(motion, f);
            if (world.num_frames == F && world.num_joints == J) std::copy(p.begin(), p.end(), world.frame(f));
        }
    }
}

}  // namespace monaca
