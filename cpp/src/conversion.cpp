#include "monaca/conversion.hpp"

#include "inbetween_method.hpp"
#include "monaca/bvh.hpp"
#include "monaca/error.hpp"
#include "monaca/fast_motion.hpp"
#include "monaca/inbetween_count.hpp"
#include "monaca/timing.hpp"
#include "monaca/view.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <numeric>
#include <sstream>

namespace monaca {
namespace detail {

// The context every stage reads and writes: the input (shared, never copied), the
// settings, the result being built, and what one stage hands the next that is not a
// result field (kept here so that Analysis and ConversionResult keep their meanings).
struct ConversionState {
    std::shared_ptr<const Motion> input;
    Settings settings;
    std::string source_path;
    int threads = 0;
    ConversionResult res;

    // Per stage: whether its results are current, the JSON text of the settings it ran
    // with, where its notices and wall-time entries end, how many times it ran.
    struct Mark {
        bool done = false;
        std::string inputs;
        std::size_t notices_end = 0, times_end = 0;
        int runs = 0;
    };
    std::vector<Mark> marks;

    // "analysis"
    std::vector<double> raw_speed;  // S before the per-take valley selection
    TposeCheck tpose;
    int first = 0;                  // first usable frame (after the T-pose guard)
    // "keyposes"
    int K = 0;                      // key intervals
    std::vector<int> take_of_interval;
    std::vector<double> take_reference;
    // "cuts"
    std::vector<int> cut_of_interval;
    // "inbetweens"
    std::vector<int> key_out;
    std::vector<IntervalTiming> timing;

    std::chrono::steady_clock::time_point clock_start;

    Analysis& an() { return res.analysis; }
    Schedule& sch() { return res.schedule; }
    const Analysis& an() const { return res.analysis; }
    const Motion& work() const { return res.analysis.working_is_input ? *input : res.analysis.working; }
    int frames() const { return work().num_frames(); }
    const std::vector<FrameRange>& takes() const { return res.analysis.defects.takes; }
    int take_of(int f) const {
        const std::vector<FrameRange>& t = takes();
        for (std::size_t i = 0; i < t.size(); ++i)
            if (t[i].contains(f)) return static_cast<int>(i);
        return -1;
    }
    // Wall time per stage, for hosts and benchmarks that show where a conversion spends it.
    void lap(const char* stage) {
        const auto now = std::chrono::steady_clock::now();
        res.analysis.stages.push_back({stage, std::chrono::duration<double>(now - clock_start).count()});
        clock_start = now;
    }
};

}  // namespace detail

namespace {

using State = detail::ConversionState;

const IntervalOverride* override_for(const Settings& s, int interval) {
    const IntervalOverride* found = nullptr;
    for (const IntervalOverride& o : s.intervals)
        if (o.interval == interval) found = &o;  // the last one given wins
    return found;
}

Positions slice(const Positions& p, int first, int last) {
    Positions out(last - first + 1, p.num_joints);
    std::copy(p.frame(first), p.frame(last) + p.num_joints, out.data.begin());
    return out;
}

Positions2D slice(const Positions2D& p, int first, int last) {
    Positions2D out(last - first + 1, p.num_joints);
    std::copy(p.frame(first), p.frame(last) + p.num_joints, out.data.begin());
    return out;
}

// User frames (fixed keys, a complete key set) must lie in a take of the clip.
void require_in_take(const State& s, const std::vector<int>& frames, const char* parameter) {
    const int F = s.frames();
    for (int f : frames) {
        if (f < 0 || f >= F)
            throw SettingsError(parameter, "key pose " + std::to_string(f) + " is outside the clip 0.." + std::to_string(F - 1));
        if (f < s.first)
            throw SettingsError(parameter, "frame " + std::to_string(f) + " is the synthetic T-pose frame excluded by the guard "
                                               "(disable keyposes.tpose_guard to use it)");
        if (s.take_of(f) < 0)
            throw SettingsError(parameter, "frame " + std::to_string(f) + " is not in a take: it is part of a seam "
                                               "(a jump or a synthetic T-pose; see the schedule's defects)");
    }
}

void require_spans_in_clip(const std::array<std::vector<FrameRange>, 2>& spans, int F) {
    for (const std::vector<FrameRange>& side : spans)
        for (const FrameRange& r : side)
            if (r.first < 0 || r.last >= F || r.last < r.first)
                throw SettingsError("contacts.spans", "span [" + std::to_string(r.first) + ", " + std::to_string(r.last) +
                                                          "] is outside the frames 0.." + std::to_string(F - 1));
}

// ---- "analysis": working rate, FK, H, roles, T-pose guard, capture defects ----

void inputs_analysis(const Settings& from, Settings& to) {
    to.working_fps = from.working_fps;
    to.roles = from.roles;
    to.keyposes.tpose = from.keyposes.tpose;
    to.defects = from.defects;
}

void validate_analysis(const State& s) {
    s.settings.defects.validate();
    // The memory of a conversion grows with working frames × joints: the budget of
    // BvhLimits is checked before any of it is allocated.
    const Motion& input = *s.input;
    const double frames = std::floor((input.num_frames() - 1) * s.settings.working_fps / input.fps() + 1e-9) + 1.0;
    const double budget = static_cast<double>(BvhLimits::max_frame_joints);
    if (frames * input.num_joints() > budget) {
        std::ostringstream os;
        os << "the motion is " << static_cast<long long>(frames) << " frames at the working rate ("
           << s.settings.working_fps << " fps) × " << input.num_joints() << " joints, more than the supported "
           << BvhLimits::max_frame_joints << " frame-joints (about 7 GB to convert); convert it in parts";
        throw InputError(os.str());
    }
}

void clear_analysis(State& s) {
    Analysis& an = s.an();
    an.working = Motion();
    an.working_is_input = false;
    an.world = Positions();
    an.height = 0.0;
    an.roles = RoleMap();
    an.defects = DefectReport();
    s.raw_speed.clear();
    s.tpose = TposeCheck();
    s.first = 0;
}

void run_analysis(State& s) {
    const Motion& input = *s.input;
    const Settings& settings = s.settings;
    Analysis& an = s.an();
    // Working rate (paper §7: captures analysed at 120 fps). A source already at the working
    // rate is used in place, not copied (an hour of a 31-joint capture is 0.4 GB of
    // rotations), unless spikes are repaired below.
    an.working_is_input = std::abs(input.fps() - settings.working_fps) < 1e-9;
    if (!an.working_is_input) an.working = resample(input, settings.working_fps);
    const double fps = s.work().fps();
    s.lap("working rate");
    an.world = world_positions(s.work(), s.threads);
    s.lap("forward kinematics");
    an.height = character_height(an.world);
    if (!(an.height > 0.0))
        throw InputError("the character has no height (every joint at the same height in every frame)");
    an.roles = detect_roles(s.work().skeleton(), settings.roles);

    // The synthetic T-pose frame 0 (speed.hpp), then the capture defects (defects.hpp, issue
    // 16): spikes are repaired in the working motion and its positions before anything is
    // measured on them, seams split the clip into takes.
    s.raw_speed = speed_distribution(an.world, fps);
    s.tpose = detect_tpose_frame(s.raw_speed, settings.keyposes.tpose);
    s.first = s.tpose.first_usable_frame;
    an.defects = detect_defects(s.work(), an.world, an.height, settings.defects, s.first);
    if (!an.defects.spikes.empty()) {
        if (an.working_is_input) {
            an.working = input;
            an.working_is_input = false;
        }
        repair_spikes(an.working, an.world, an.defects.spikes);
        s.raw_speed = speed_distribution(an.world, fps);
    }
    s.lap("capture defects");

    Schedule& sch = s.sch();
    if (s.first > 0)
        sch.notices.push_back("frame 0 looks like a synthetic T-pose (speed spike at frame 1, " +
                              std::to_string(static_cast<int>(s.tpose.ratio)) +
                              "x the clip's 95th percentile); it was excluded");
    if (!an.defects.defects.empty() || s.first > 0) {
        // One line for the command's output and the schedule (issue 16); the schedule's
        // `defects` lists every one.
        int spikes = 0, seams = 0, excluded = 0, frozen = 0;
        std::string where;
        for (const Defect& d : an.defects.defects) {
            if (d.kind == DefectKind::Spike) ++spikes;
            else if (d.kind == DefectKind::Seam && d.action == DefectAction::Split) ++seams;
            else if (d.kind == DefectKind::Frozen) ++frozen;
            else ++excluded;
        }
        const std::size_t takes = an.defects.takes.size();
        std::string line = "capture defects:";
        auto item = [&](int n, const std::string& what) {
            if (n > 0) line += (line.back() == ':' ? " " : "; ") + std::to_string(n) + " " + what;
        };
        item(spikes, spikes == 1 ? "spike frame repaired" : "spike frames repaired");
        item(seams, seams == 1 ? "seam: converted as " + std::to_string(takes) + " takes"
                               : "seams: converted as " + std::to_string(takes) + " takes");
        item(excluded, "excluded (synthetic T-pose or fragment)");
        item(frozen, frozen == 1 ? "frozen span held" : "frozen spans held");
        constexpr std::size_t kListed = 6;
        for (std::size_t k = 0; k < std::min(an.defects.defects.size(), kListed); ++k) {
            const Defect& d = an.defects.defects[k];
            where += (k == 0 ? "" : ", ") + std::string(to_string(d.kind)) + " " + std::to_string(d.frames.first) +
                     (d.frames.last != d.frames.first ? "-" + std::to_string(d.frames.last) : "");
        }
        if (an.defects.defects.size() > kListed) where += ", ...";
        if (!where.empty()) sch.notices.push_back(line + " (" + where + ")");
    }
}

// ---- "contacts": foot contacts (§6 (B)), split at the seams; the user's spans replace them ----

void inputs_contacts(const Settings& from, Settings& to) {
    to.contacts = from.contacts;
    to.contact_spans = from.contact_spans;
}

void validate_contacts(const State& s) {
    s.settings.contacts.validate();
    if (s.settings.contact_spans) require_spans_in_clip(*s.settings.contact_spans, s.frames());
}

void clear_contacts(State& s) { s.an().contacts.clear(); }

void run_contacts(State& s) {
    Analysis& an = s.an();
    const int F = s.frames();
    const std::vector<FrameRange>& takes = s.takes();
    an.contacts = foot_contacts(an.world, s.work().fps(), an.height, {an.roles[Role::LeftAnkle], an.roles[Role::RightAnkle]},
                                s.settings.contacts, s.first);
    if (takes.size() > 1 || takes.back().last < F - 1)
        for (FootContacts& c : an.contacts) {
            std::vector<FrameRange> kept;
            for (const FrameRange& sp : c.spans)
                for (const FrameRange& t : takes) {
                    const FrameRange piece{std::max(sp.first, t.first), std::min(sp.last, t.last)};
                    if (piece.last >= piece.first) kept.push_back(piece);
                }
            c.spans = kept;
        }
    if (s.settings.contact_spans)
        for (std::size_t side = 0; side < 2; ++side) an.contacts[side].spans = (*s.settings.contact_spans)[side];
    s.lap("foot contacts");
}

// ---- "keyposes": valleys per take (§4.1), then every source merged (issue 20) ----

void inputs_keyposes(const Settings& from, Settings& to) {
    to.keyposes = from.keyposes;
    to.extremes = from.extremes;
    to.fixed_keyposes = from.fixed_keyposes;
    to.keyposes_frames = from.keyposes_frames;
}

void validate_keyposes(const State& s) {
    s.settings.keyposes.validate();
    s.settings.extremes.validate();
    require_in_take(s, s.settings.fixed_keyposes, "keyposes.fixed");
    if (!s.settings.keyposes_frames.empty()) require_in_take(s, s.settings.keyposes_frames, "keyposes.frames");
}

void clear_keyposes(State& s) {
    Analysis& an = s.an();
    an.keyposes = KeyposeResult();
    an.keypose_kinds.clear();
    an.extremes.clear();
    an.held.clear();
    s.K = 0;
    s.take_of_interval.clear();
    s.take_reference.clear();
}

void run_keyposes(State& s) {
    const Settings& settings = s.settings;
    Analysis& an = s.an();
    const std::vector<FrameRange>& takes = s.takes();
    const int F = s.frames(), first = s.first;
    const double fps = s.work().fps(), H = an.height;
    // Per take, each as a clip of its own; a complete user set replaces the automatic ones
    // (the takes' ends stay keys: nothing of a seam is drawn).
    const bool user_set = !settings.keyposes_frames.empty();
    {
        KeyposeSettings ks = settings.keyposes;
        ks.tpose.enabled = false;  // the guard ran on the clip in "analysis"
        if (user_set) ks.count = 0;
        KeyposeResult& kr = an.keyposes;
        kr.tpose = s.tpose;
        kr.first_usable_frame = first;
        kr.speed.assign(static_cast<std::size_t>(F), 0.0);
        kr.filtered_speed.assign(static_cast<std::size_t>(F), 0.0);
        kr.fixed = settings.fixed_keyposes;
        std::sort(kr.fixed.begin(), kr.fixed.end());
        kr.fixed.erase(std::unique(kr.fixed.begin(), kr.fixed.end()), kr.fixed.end());
        for (const FrameRange& t : takes) {
            // S as if the take began at its first frame: d_j(first) := d_j(first + 1).
            std::vector<double> sub(s.raw_speed.begin() + t.first, s.raw_speed.begin() + t.last + 1);
            if (sub.size() >= 2) sub[0] = sub[1];
            std::vector<int> fixed;
            if (!user_set)
                for (int f : kr.fixed)
                    if (t.contains(f)) fixed.push_back(f - t.first);
            const KeyposeResult r = select_keyposes_from_speed(sub, fps, ks, fixed);
            std::copy(r.speed.begin(), r.speed.end(), kr.speed.begin() + t.first);
            std::copy(r.filtered_speed.begin(), r.filtered_speed.end(), kr.filtered_speed.begin() + t.first);
            for (KeyposeCandidate c : r.candidates) {
                c.frame += t.first;
                kr.candidates.push_back(c);
            }
            for (int f : r.automatic) kr.automatic.push_back(f + t.first);
            kr.speed_range = std::max(kr.speed_range, r.speed_range);
            kr.automatic_count += r.automatic_count;
            kr.window_frames = r.window_frames;
            kr.min_separation_frames = r.min_separation_frames;
        }
        // Frames in no take (before the first, at seams, after the last) hold the value of the
        // frame before them (the first take's first value before it).
        for (int f = 0; f < F; ++f)
            if (s.take_of(f) < 0) {
                const std::size_t src = static_cast<std::size_t>(f < first ? first : std::max(0, f - 1));
                kr.speed[static_cast<std::size_t>(f)] = kr.speed[src];
                kr.filtered_speed[static_cast<std::size_t>(f)] = kr.filtered_speed[src];
            }
    }

    // The key poses from their sources (issue 20): fixed (clip and take ends, user keys, the
    // ends of frozen holds), extremes, contact landings, valleys — merged by priority under
    // the minimum separation.
    {
        std::vector<KeySource> sources;
        for (const FrameRange& t : takes) {
            sources.push_back({t.first, KeyKind::Fixed});
            sources.push_back({t.last, KeyKind::Fixed});
        }
        if (user_set) {
            for (int f : settings.keyposes_frames) sources.push_back({f, KeyKind::Fixed});
        } else {
            for (int f : an.keyposes.fixed) sources.push_back({f, KeyKind::Fixed});
            for (const FrameRange& h : an.defects.holds) {
                sources.push_back({h.first, KeyKind::Fixed});
                sources.push_back({h.last, KeyKind::Fixed});
            }
            if (settings.extremes.enabled) {
                const std::vector<int> limbs{an.roles[Role::LeftWrist], an.roles[Role::RightWrist],
                                             an.roles[Role::LeftAnkle], an.roles[Role::RightAnkle]};
                for (const FrameRange& t : takes) {
                    std::vector<Extreme> found =
                        limb_extremes(an.world, fps, H, limbs, an.roles[Role::Hips], t, settings.extremes);
                    for (const Extreme& e : root_apexes(an.world, fps, H, an.roles[Role::Hips], t, an.contacts, settings.extremes))
                        found.push_back(e);
                    std::stable_sort(found.begin(), found.end(), [](const Extreme& a, const Extreme& b) { return a.frame < b.frame; });
                    for (const Extreme& e : group_extremes(an.world, an.roles[Role::Hips], found,
                                                           an.keyposes.min_separation_frames, H, settings.extremes))
                        an.extremes.push_back(e);
                }
                // Most prominent first, each relative to its own setting, so that a jump's
                // apex and a kick's extension compete on equal terms.
                std::vector<const Extreme*> order;
                for (const Extreme& e : an.extremes) order.push_back(&e);
                const auto rel = [&](const Extreme* e) {
                    return e->prominence / (e->apex ? settings.extremes.apex_prominence : settings.extremes.prominence);
                };
                std::stable_sort(order.begin(), order.end(), [&](const Extreme* a, const Extreme* b) { return rel(a) > rel(b); });
                for (const Extreme* e : order) sources.push_back({e->frame, KeyKind::Extreme});
            }
            if (settings.extremes.contact_keys) {
                std::vector<int> landings;
                for (const FootContacts& c : an.contacts)
                    for (const FrameRange& sp : c.spans) landings.push_back(sp.first);
                std::sort(landings.begin(), landings.end());
                for (int f : landings) sources.push_back({f, KeyKind::Contact});
            }
            for (int f : an.keyposes.automatic) sources.push_back({f, KeyKind::Valley});
        }
        const MergedKeyposes merged =
            merge_keyposes(sources, an.keyposes.min_separation_frames, takes, user_set ? std::vector<FrameRange>{} : an.defects.holds);
        an.keyposes.keyposes = merged.keyposes;
        an.keypose_kinds = merged.kinds;
        for (KeyposeCandidate& c : an.keyposes.candidates) {
            const auto it = std::lower_bound(merged.keyposes.begin(), merged.keyposes.end(), c.frame);
            c.selected = it != merged.keyposes.end() && *it == c.frame &&
                         merged.kinds[static_cast<std::size_t>(it - merged.keyposes.begin())] == KeyKind::Valley;
        }
        for (Extreme& e : an.extremes) {
            const auto it = std::lower_bound(merged.keyposes.begin(), merged.keyposes.end(), e.frame);
            e.selected = it != merged.keyposes.end() && *it == e.frame &&
                         merged.kinds[static_cast<std::size_t>(it - merged.keyposes.begin())] == KeyKind::Extreme;
        }
    }
    s.lap("key poses");
    const std::vector<int>& keys = an.keyposes.keyposes;
    if (keys.size() < 2) throw InputError("the motion has fewer than two usable frames");
    const int K = static_cast<int>(keys.size()) - 1;
    s.K = K;
    // Held intervals: the seams between takes and the frozen spans' holds.
    an.held.assign(static_cast<std::size_t>(K), false);
    s.take_of_interval.assign(static_cast<std::size_t>(K), -1);
    for (int i = 0; i < K; ++i) {
        const int a = keys[static_cast<std::size_t>(i)], b = keys[static_cast<std::size_t>(i) + 1];
        const int ta = s.take_of(a);
        if (ta >= 0 && takes[static_cast<std::size_t>(ta)].contains(b)) s.take_of_interval[static_cast<std::size_t>(i)] = ta;
        else an.held[static_cast<std::size_t>(i)] = true;  // it crosses a seam
        for (const FrameRange& h : an.defects.holds)
            if (!user_set && h.first == a && h.last == b) an.held[static_cast<std::size_t>(i)] = true;
    }
    // The fast test's reference per take (the 99th percentile of its S, fast_motion.hpp).
    for (const FrameRange& t : takes) s.take_reference.push_back(fast_reference_speed(an.keyposes.speed, t));
}

// ---- "cuts": cameras and cuts per take (§4.2, §5.5), then the 2D projection ----

void inputs_cuts(const Settings& from, Settings& to) {
    to.face_joint = from.face_joint;
    to.face_axis = from.face_axis;
    to.camera = from.camera;
    to.cut_plan = from.cut_plan;
    to.view = from.view;
    to.cuts = from.cuts;
}

void validate_cuts(const State& s) {
    s.settings.view.validate();
    s.settings.cuts.validate();
    if (s.settings.camera) s.settings.camera->validate();
    // A host cut's key pose is known now that "keyposes" has run.
    if (!s.settings.cut_plan.empty()) host_cut_starts(s.settings.cut_plan, s.an().keyposes.keyposes);
    if (!s.settings.face_joint.empty() && s.work().skeleton().find(s.settings.face_joint) < 0)
        throw SettingsError("face.joint", "no joint named '" + s.settings.face_joint + "'");
}

void clear_cuts(State& s) {
    Analysis& an = s.an();
    an.cut_plan = CutPlan();
    an.projected = Positions2D();
    an.interval_ends = Positions2D();
    s.cut_of_interval.clear();
}

void run_cuts(State& s) {
    const Settings& settings = s.settings;
    Analysis& an = s.an();
    const Motion& m = s.work();
    const std::vector<FrameRange>& takes = s.takes();
    const std::vector<int>& keys = an.keyposes.keyposes;
    const std::vector<double>& speed = an.keyposes.speed;
    const int F = s.frames(), first = s.first, last = takes.back().last, K = s.K;
    const double fps = m.fps(), H = an.height;
    // A host face bone gives the face direction (§6 (D)).
    std::vector<Vec3> face;
    if (!settings.face_joint.empty())
        face = face_directions_from_bone(world_rotations(m), m.skeleton().find(settings.face_joint), settings.face_axis);

    // Per take: a seam is always a cut. The cut planner tiles its frames and adds the first
    // as a key when it is missing; an excluded T-pose frame 0 therefore joins the first
    // interval here, so that the planner's interval indices are the schedule's. A seam's
    // interval (last frame of one take to the first of the next) joins the last cut of the
    // take before it; frames after the last take join the last cut.
    // A host's cut plan (§6 (D)): each key interval's camera, by the host cut it falls in.
    const bool host_plan = !settings.cut_plan.empty();
    std::vector<Camera> host_cameras;
    std::vector<int> host_camera_of_interval;
    if (host_plan) {
        const std::vector<int> starts = host_cut_starts(settings.cut_plan, keys);
        for (const HostCut& c : settings.cut_plan) host_cameras.push_back(c.camera);
        host_camera_of_interval.assign(static_cast<std::size_t>(K), 0);
        for (std::size_t c = 0; c < starts.size(); ++c)
            std::fill(host_camera_of_interval.begin() + starts[c],
                      c + 1 < starts.size() ? host_camera_of_interval.begin() + starts[c + 1] : host_camera_of_interval.end(),
                      static_cast<int>(c));
    }
    {
        const bool whole = takes.size() == 1 && last == F - 1;
        ViewAnalysis views;
        if (!settings.camera && !host_plan) views = analyse_views(an.world, an.roles, face, s.threads);
        int interval_base = 0;
        for (std::size_t t = 0; t < takes.size(); ++t) {
            const int f0 = t == 0 ? 0 : takes[t].first, f1 = takes[t].last;
            std::vector<int> tk;
            for (int k : keys)
                if (k >= takes[t].first && k <= f1) tk.push_back(k - f0);
            tk.front() = 0;
            CutPlan plan;
            if (settings.camera) {
                plan = single_camera_plan(*settings.camera, f1 - f0 + 1, tk, fps);
            } else if (host_plan) {
                const auto from = host_camera_of_interval.begin() + interval_base;
                plan = fixed_camera_plan(host_cameras, std::vector<int>(from, from + static_cast<std::ptrdiff_t>(tk.size()) - 1),
                                         f1 - f0 + 1, tk, fps);
            } else if (whole) {
                plan = plan_cuts(an.world, an.roles, views, speed, tk, fps, H, settings.cuts, settings.view);
            } else {
                ViewAnalysis sub;
                sub.triangles.assign(views.triangles.begin() + f0, views.triangles.begin() + f1 + 1);
                sub.face.assign(views.face.begin() + f0, views.face.begin() + f1 + 1);
                sub.candidates.assign(views.candidates.begin() + f0, views.candidates.begin() + f1 + 1);
                plan = plan_cuts(slice(an.world, f0, f1), an.roles, sub,
                                 std::vector<double>(speed.begin() + f0, speed.begin() + f1 + 1), tk, fps, H, settings.cuts,
                                 settings.view);
            }
            if (t == 0) an.cut_plan.line = plan.line;
            const int next_first = t + 1 < takes.size() ? takes[t + 1].first : F;
            for (std::size_t c = 0; c < plan.cuts.size(); ++c) {
                PlannedCut pc = plan.cuts[c];
                pc.frames.first += f0;
                pc.frames.last += f0;
                pc.intervals.first += interval_base;
                pc.intervals.last += interval_base;
                if (c + 1 == plan.cuts.size()) {
                    pc.frames.last = next_first - 1;
                    if (t + 1 < takes.size()) pc.intervals.last += 1;  // the seam's interval
                    pc.duration = pc.frames.length() / fps;
                }
                an.cut_plan.cuts.push_back(pc);
            }
            interval_base += static_cast<int>(tk.size()) - 1 + (t + 1 < takes.size() ? 1 : 0);
        }
    }
    s.lap("cameras and cuts");
    s.cut_of_interval.assign(static_cast<std::size_t>(K), 0);
    an.projected = Positions2D(F, m.num_joints());
    for (std::size_t c = 0; c < an.cut_plan.cuts.size(); ++c) {
        const PlannedCut& pc = an.cut_plan.cuts[c];
        for (int i = std::max(0, pc.intervals.first); i <= std::min(K - 1, pc.intervals.last); ++i)
            s.cut_of_interval[static_cast<std::size_t>(i)] = static_cast<int>(c);
    }
    // Each interval is seen through its own cut's camera, key frames included at both ends.
    // The end key is the next interval's start key too: `projected` keeps the next one's view
    // of it, `interval_ends` this one's, so that an interval before a cut is measured (§5.1's
    // D, the DTW count) wholly through its own camera.
    // Intervals in parallel: interval i writes frames a..b−1 and its row of interval_ends,
    // the last one frame b too, so no two write the same frame.
    an.interval_ends = Positions2D(K, m.num_joints());
    detail::parallel_for(K, s.threads, [&](int i) {
        const Camera& cam = an.cut_plan.cuts[static_cast<std::size_t>(s.cut_of_interval[static_cast<std::size_t>(i)])].camera;
        const int a = keys[static_cast<std::size_t>(i)], b = keys[static_cast<std::size_t>(i) + 1];
        const Positions2D p = project(slice(an.world, a, b), cam, H);
        const int keep = i + 1 == K ? b - a + 1 : b - a;
        std::copy(p.frame(0), p.frame(0) + static_cast<std::ptrdiff_t>(keep) * m.num_joints(), an.projected.frame(a));
        std::copy(p.frame(b - a), p.frame(b - a) + m.num_joints(), an.interval_ends.frame(i));
    });
    if (first > 0) std::copy(an.projected.frame(first), an.projected.frame(first) + m.num_joints(), an.projected.frame(0));
    s.lap("projection");
}

// ---- "inbetweens": per interval (§5.1–5.3), the method's frames and the fast-motion techniques ----

void inputs_inbetweens(const Settings& from, Settings& to) {
    to.method = from.method;
    to.inbetweens = from.inbetweens;
    to.fast = from.fast;
    to.timing = from.timing;
    to.intervals = from.intervals;
}

void validate_inbetweens(const State& s) {
    s.settings.inbetweens.validate();
    s.settings.fast.validate();
}

void clear_inbetweens(State& s) {
    Analysis& an = s.an();
    an.inbetweens.clear();
    an.fast.clear();
    an.fast_motion.clear();
    an.weights.clear();
    s.sch().intervals.clear();
    s.key_out.clear();
    s.timing.clear();
}

void run_inbetweens(State& s) {
    const Settings& settings = s.settings;
    Analysis& an = s.an();
    Schedule& sch = s.sch();
    const detail::InbetweenMethod& method = detail::inbetween_method(settings.method);
    const std::vector<int>& keys = an.keyposes.keyposes;
    const std::vector<double>& speed = an.keyposes.speed;
    const int K = s.K, first = s.first, last = s.takes().back().last;
    const double fps = s.work().fps(), H = an.height;
    std::vector<int> komas(static_cast<std::size_t>(K));
    for (int i = 0; i < K; ++i) {
        const IntervalOverride* o = override_for(settings, i);
        komas[static_cast<std::size_t>(i)] = o && o->koma ? *o->koma : settings.timing.koma;
    }
    s.key_out = key_out_frames(keys, komas, fps, settings.timing.fps_out);
    const std::vector<int> slots = interval_slots(s.key_out, komas);
    std::vector<int> shifted_keys;
    for (int k : keys) shifted_keys.push_back(k - first);
    const JointWeighting weighting = joint_weighting(slice(an.projected, first, last), shifted_keys);

    s.timing.assign(static_cast<std::size_t>(K), IntervalTiming());
    sch.intervals.assign(static_cast<std::size_t>(K), IntervalSchedule());
    an.inbetweens.assign(static_cast<std::size_t>(K), InbetweenResult());
    an.fast.assign(static_cast<std::size_t>(K), false);
    an.fast_motion.assign(static_cast<std::size_t>(K), FastMotionResult());
    an.weights.assign(static_cast<std::size_t>(K), std::vector<double>());
    std::vector<detail::IntervalJob> jobs(static_cast<std::size_t>(K));
    for (int i = 0; i < K; ++i) {
        const std::size_t u = static_cast<std::size_t>(i);
        const IntervalOverride* o = override_for(settings, i);
        const int a = keys[u], b = keys[u + 1], N = b - a;
        InbetweenSettings is = settings.inbetweens;
        if (o && o->count) is.count = *o->count;
        if (o && o->curve) is.curve = *o->curve;
        if (o && o->spacing) is.spacing = *o->spacing;
        FastMotionSettings fs = settings.fast;
        if (o && o->omission) fs.omission = *o->omission;
        const HoldPlacement hold = o && o->hold ? *o->hold : method.hold(settings.timing.hold);
        const int koma = komas[u];
        const int obake_hold = settings.timing.obake_hold == 0 ? koma : std::min(settings.timing.obake_hold, koma);
        const bool held = an.held[u];
        const int take = s.take_of_interval[u];
        bool fast = !held && (o && o->fast ? *o->fast
                                           : (method.detects_fast() && settings.fast.enabled &&
                                              is_fast_interval(speed, FrameRange{a, b}, H, fs,
                                                               s.take_reference[static_cast<std::size_t>(take)])));
        an.fast[u] = fast;
        if (fast && obake_hold == koma && slots[u] - 1 < fs.obake) {
            // Too short for its obake on the koma grid: drawn as an ordinary interval.
            fast = false;
            an.fast[u] = false;
            sch.notices.push_back("interval " + std::to_string(i) + " is fast but has " + std::to_string(slots[u]) +
                                  " koma slot(s), too few for its obake; drawn without the fast-motion techniques");
        }
        const int reserved = fast && obake_hold == koma ? fs.obake : 0;
        // An extreme key is held for timing.extreme_hold slots (issue 20); its interval's
        // in-betweens give way to the hold, the obake do not.
        // The same for every method: the baselines share the key poses, counts and timing.
        const bool extreme = an.keypose_kinds[u] == KeyKind::Extreme;
        const int key_slots = extreme ? settings.timing.extreme_hold : 1;
        const int max_count = held ? 0 : std::max(0, std::min(slots[u] - reserved - key_slots, N - 1));
        if (held && is.count > 0 && o && o->count)
            sch.notices.push_back("interval " + std::to_string(i) +
                                  " is held (a seam between takes or a frozen span): drawn without in-betweens");
        if (held) is.count = 0;
        if (is.count > max_count) {
            sch.notices.push_back("interval " + std::to_string(i) + ": " + std::to_string(is.count) +
                                  " in-betweens asked for, " + std::to_string(max_count) + " fit its " +
                                  std::to_string(slots[u]) + " koma slots");
            is.count = max_count;
        }
        IntervalSchedule& iv = sch.intervals[u];
        iv.start = a;
        iv.end = b;
        iv.koma = koma;
        iv.curve = to_string(is.curve);
        iv.hold = to_string(hold);
        IntervalTiming& t = s.timing[u];
        t.start = a;
        t.end = b;
        t.koma = koma;
        t.hold = hold;
        t.obake_hold = obake_hold;
        t.key_slots = key_slots;
        jobs[u] = detail::IntervalJob{is, fs, fast, max_count, std::min(reserved, std::max(0, N - 1 - max_count))};
    }
    // The intervals' in-betweens are independent of each other once the cameras, the joint
    // weighting and the slots are fixed, and they are most of a conversion's cost (§5.1–5.3
    // per interval): they run on `threads` workers, each taking the next interval, and every
    // result lands in its interval's place, so the output does not depend on the count. The
    // costliest first, by the solver's states: length² × (in-betweens + 1), three phases for a
    // fast interval (placement.hpp).
    std::vector<char> not_fast(static_cast<std::size_t>(K), 0);  // fast, but F1–F3 out of reach
    std::vector<double> cost(static_cast<std::size_t>(K));
    for (std::size_t u = 0; u < cost.size(); ++u) {
        const double N = keys[u + 1] - keys[u];
        cost[u] = N * N * (1.0 + jobs[u].max_count) * (jobs[u].fast ? 3.0 : 1.0);
    }
    std::vector<int> order(static_cast<std::size_t>(K));
    std::iota(order.begin(), order.end(), 0);
    std::stable_sort(order.begin(), order.end(), [&](int x, int y) {
        return cost[static_cast<std::size_t>(x)] > cost[static_cast<std::size_t>(y)];
    });
    detail::parallel_for(K, s.threads, [&](int i) {
        const std::size_t u = static_cast<std::size_t>(i);
        const int a = keys[u], b = keys[u + 1], N = b - a;
        Positions2D sub = slice(an.projected, a, b);
        std::copy(an.interval_ends.frame(i), an.interval_ends.frame(i) + sub.num_joints, sub.frame(N));
        an.weights[u] = joint_weights(sub, weighting);
        const detail::IntervalProblem problem{sub, a, b, jobs[u], an.weights[u], fastest_frame(sub), an.world};
        detail::IntervalSolution solution{sch.intervals[u], an.inbetweens[u], an.fast_motion[u]};
        method.solve(problem, solution);
        not_fast[u] = solution.not_fast ? 1 : 0;
        IntervalTiming& t = s.timing[u];
        t.inbetweens = sch.intervals[u].inbetweens;
        t.obake = sch.intervals[u].obake;
    }, order);
    s.lap("in-betweens");
    for (int i = 0; i < K; ++i)
        if (not_fast[static_cast<std::size_t>(i)]) {
            an.fast[static_cast<std::size_t>(i)] = false;
            sch.notices.push_back("interval " + std::to_string(i) +
                                  " is fast, but no span around its fastest frame reaches the omission share " +
                                  "(fast.omission) on the drawn curves; drawn as an ordinary interval");
        }
    std::string capped;
    for (int i = 0; i < K; ++i)
        if (sch.intervals[static_cast<std::size_t>(i)].count_capped) capped += (capped.empty() ? "" : ", ") + std::to_string(i);
    if (!capped.empty())
        sch.notices.push_back("the automatic in-between count was capped by the koma slots in intervals " + capped);
}

// ---- "timing": koma timing (§3.7) and cuts in output frames ----

void inputs_timing(const Settings& from, Settings& to) {
    to.timing = from.timing;
    to.method = from.method;
}

// Its settings (timing.*, method) are scalars: the settings table's ranges, checked by
// Settings::validate whenever the settings are set.
void validate_timing(const State&) {}

void clear_timing(State& s) {
    Schedule& sch = s.sch();
    sch.drawings.clear();
    sch.cuts.clear();
    sch.source = ScheduleSource();
    sch.fps_out = Schedule().fps_out;
    sch.method = Schedule().method;
    sch.keyposes.clear();
    sch.keyposes_kind.clear();
    sch.takes.clear();
    sch.defects.clear();
}

void run_timing(State& s) {
    const Settings& settings = s.settings;
    const Analysis& an = s.an();
    Schedule& sch = s.sch();
    const double fps = s.work().fps();
    const int first = s.first;
    sch.drawings = lay_out(s.timing, fps, settings.timing.fps_out);
    for (Drawing& d : sch.drawings) d.cut = s.cut_of_interval[static_cast<std::size_t>(d.interval)];
    const int out_frames = sch.drawings.back().out_frame + sch.drawings.back().hold;
    for (std::size_t c = 0; c < an.cut_plan.cuts.size(); ++c) {
        const PlannedCut& pc = an.cut_plan.cuts[c];
        Cut cut;
        cut.out_start = s.key_out[static_cast<std::size_t>(std::max(0, pc.intervals.first))];
        cut.out_end = c + 1 < an.cut_plan.cuts.size()
                          ? s.key_out[static_cast<std::size_t>(an.cut_plan.cuts[c + 1].intervals.first)]
                          : out_frames;
        cut.camera = pc.camera;
        sch.cuts.push_back(cut);
    }
    sch.source.path = s.source_path;
    sch.source.fps = fps;
    sch.source.num_frames = s.frames();
    sch.source.height = an.height;
    sch.source.file_fps = s.input->fps();
    sch.source.file_frames = s.input->num_frames();
    sch.source.first_frame = first;
    sch.fps_out = settings.timing.fps_out;
    sch.method = to_string(settings.method);
    sch.keyposes = an.keyposes.keyposes;
    for (KeyKind k : an.keypose_kinds) sch.keyposes_kind.push_back(to_string(k));
    sch.takes = s.takes();
    if (first > 0) sch.defects.push_back({to_string(DefectKind::Tpose), FrameRange{0, first - 1}, to_string(DefectAction::Excluded)});
    for (const Defect& d : an.defects.defects) sch.defects.push_back({to_string(d.kind), d.frames, to_string(d.action)});
    s.lap("koma timing");
}

// ---- "pose_edit": torso-twist omission and IK pinning on the drawings (§5.4) ----

void inputs_pose_edit(const Settings& from, Settings& to) {
    to.pose_edit = from.pose_edit;
    to.intervals = from.intervals;
    to.timing = from.timing;
}

void validate_pose_edit(const State& s) { s.settings.pose_edit.validate(); }

void clear_pose_edit(State& s) { s.an().pose_edit = PoseEditResult(); }

void run_pose_edit(State& s) {
    const Settings& settings = s.settings;
    Analysis& an = s.an();
    Schedule& sch = s.sch();
    std::vector<DrawingRef> refs;
    for (const Drawing& d : sch.drawings) refs.push_back({d.source_frame, d.interval, d.role == DrawingRole::Key});
    std::vector<PoseEditOverride> pe_over;
    for (const IntervalOverride& o : settings.intervals) {
        PoseEditOverride p;
        p.interval = o.interval;
        p.twist_omission = o.twist_omission;
        p.hand_pinning = o.hand_pinning;
        p.foot_pinning = o.foot_pinning;
        pe_over.push_back(p);
    }
    an.pose_edit = edit_drawings(s.work(), an.roles, refs, {an.contacts[0].spans, an.contacts[1].spans}, settings.pose_edit,
                                 pe_over, settings.timing.fps_out, &an.world, s.threads);
    if (an.pose_edit.unreachable > 0)
        sch.notices.push_back(std::to_string(an.pose_edit.unreachable) +
                              " hand or foot targets were out of reach; those limbs were straightened toward them");
    if (!an.pose_edit.forced_intervals.empty()) {
        // The first few intervals by number, and how many in all: an hour-long capture has
        // thousands, and a notice is one line of the schedule file and of the command's output.
        constexpr std::size_t kListed = 12;
        const std::vector<int>& fi = an.pose_edit.forced_intervals;
        std::string forced;
        for (std::size_t k = 0; k < std::min(fi.size(), kListed); ++k)
            forced += (k == 0 ? "" : ", ") + std::to_string(an.pose_edit.intervals[static_cast<std::size_t>(fi[k])].interval);
        if (fi.size() > kListed) forced += ", ...";
        sch.notices.push_back("torso twist: the key poses force a change below phi or a drawing beyond the deviation bound in " +
                              std::to_string(fi.size()) + (fi.size() == 1 ? " interval: " : " intervals: ") + forced);
    }
    s.lap("pose editing");
}

// ---- "output": the stepped motion at fps_out; the schedule's settings and invariants ----

// The schedule records every setting (spec §6 "settings"), so this stage reads them all.
void inputs_output(const Settings& from, Settings& to) { to = from; }

void validate_output(const State&) {}  // every setting was validated when it was set

void clear_output(State& s) {
    s.sch().settings_json = Schedule().settings_json;
    s.res.drawings = Motion();
    s.res.motion = Motion();
}

void run_output(State& s) {
    Schedule& sch = s.sch();
    sch.settings_json = format_settings(s.settings);
    sch.validate();
    s.res.drawings = s.an().pose_edit.motion;
    s.res.motion = s.res.drawings.select_frames(sch.drawing_per_out_frame(), s.settings.timing.fps_out);
    s.lap("output motion");
}

struct StageJob {
    const char* name;
    void (*inputs)(const Settings& from, Settings& to);  // copies the settings the stage reads
    void (*validate)(const State&);                      // throws before anything is changed
    void (*clear)(State&);                               // empties the results it owns
    void (*run)(State&);
};

const std::vector<StageJob>& stage_jobs() {
    static const std::vector<StageJob> jobs{
        {"analysis", inputs_analysis, validate_analysis, clear_analysis, run_analysis},
        {"contacts", inputs_contacts, validate_contacts, clear_contacts, run_contacts},
        {"keyposes", inputs_keyposes, validate_keyposes, clear_keyposes, run_keyposes},
        {"cuts", inputs_cuts, validate_cuts, clear_cuts, run_cuts},
        {"inbetweens", inputs_inbetweens, validate_inbetweens, clear_inbetweens, run_inbetweens},
        {"timing", inputs_timing, validate_timing, clear_timing, run_timing},
        {"pose_edit", inputs_pose_edit, validate_pose_edit, clear_pose_edit, run_pose_edit},
        {"output", inputs_output, validate_output, clear_output, run_output},
    };
    return jobs;
}

std::size_t stage_index(const std::string& name) {
    const std::vector<StageJob>& jobs = stage_jobs();
    for (std::size_t i = 0; i < jobs.size(); ++i)
        if (name == jobs[i].name) return i;
    std::string known;
    for (const StageJob& j : jobs) known += (known.empty() ? "" : ", ") + std::string(j.name);
    throw SettingsError("stage", "unknown stage '" + name + "'; the stages are " + known);
}

std::string stage_inputs(std::size_t i, const Settings& settings) {
    Settings mine;
    stage_jobs()[i].inputs(settings, mine);
    return format_settings(mine);
}

// Discards stage i's results and every later stage's, notices and wall times included.
void discard_from(State& s, std::size_t i) {
    const std::vector<StageJob>& jobs = stage_jobs();
    for (std::size_t j = i; j < jobs.size(); ++j) {
        jobs[j].clear(s);
        s.marks[j].done = false;
    }
    const std::size_t notices = i == 0 ? 0 : s.marks[i - 1].notices_end;
    const std::size_t times = i == 0 ? 0 : s.marks[i - 1].times_end;
    s.sch().notices.resize(std::min(notices, s.sch().notices.size()));
    s.an().stages.resize(std::min(times, s.an().stages.size()));
}

void run_through(State& s, std::size_t last) {
    const std::vector<StageJob>& jobs = stage_jobs();
    for (std::size_t i = 0; i <= last; ++i) {
        State::Mark& mark = s.marks[i];
        std::string inputs = stage_inputs(i, s.settings);
        if (mark.done && mark.inputs == inputs) continue;
        discard_from(s, i);
        jobs[i].validate(s);
        s.clock_start = std::chrono::steady_clock::now();
        try {
            jobs[i].run(s);
        } catch (...) {
            discard_from(s, i);  // nothing half-written stays behind
            throw;
        }
        mark.done = true;
        mark.inputs = std::move(inputs);
        mark.notices_end = s.sch().notices.size();
        mark.times_end = s.an().stages.size();
        ++mark.runs;
    }
}

const State& checked(const std::unique_ptr<State>& state) {
    if (!state) throw InputError("this Conversion was moved from");
    return *state;
}

State& checked(std::unique_ptr<State>& state) {
    if (!state) throw InputError("this Conversion was moved from");
    return *state;
}

}  // namespace

const std::vector<std::string>& Conversion::stage_names() {
    static const std::vector<std::string> names = [] {
        std::vector<std::string> n;
        for (const StageJob& j : stage_jobs()) n.emplace_back(j.name);
        return n;
    }();
    return names;
}

Conversion::Conversion(const Motion& motion, Settings settings, std::string source_path, int threads)
    // Not owned: the caller keeps the motion alive (convert() does, for its whole call).
    : Conversion(std::shared_ptr<const Motion>(std::shared_ptr<const Motion>(), &motion), std::move(settings),
                 std::move(source_path), threads) {}

Conversion::Conversion(std::shared_ptr<const Motion> motion, Settings settings, std::string source_path, int threads)
    : state_(std::make_unique<State>()) {
    if (!motion) throw InputError("no motion to convert");
    settings.validate();
    require_range("threads", threads, 0, kMaxThreads);
    if (motion->num_frames() < 2)
        throw InputError("the motion has " + std::to_string(motion->num_frames()) +
                         " frame(s); a conversion needs at least two");
    state_->input = std::move(motion);
    state_->settings = std::move(settings);
    state_->source_path = std::move(source_path);
    state_->threads = threads;
    state_->marks.resize(stage_jobs().size());
}

Conversion::~Conversion() = default;
Conversion::Conversion(Conversion&&) noexcept = default;
Conversion& Conversion::operator=(Conversion&&) noexcept = default;

void Conversion::run() { run_through(checked(state_), stage_jobs().size() - 1); }

void Conversion::run_until(const std::string& stage) { run_through(checked(state_), stage_index(stage)); }

std::string Conversion::next_stage() const {
    const State& s = checked(state_);
    for (std::size_t i = 0; i < s.marks.size(); ++i)
        if (!s.marks[i].done || s.marks[i].inputs != stage_inputs(i, s.settings)) return stage_jobs()[i].name;
    return "";
}

bool Conversion::has_run(const std::string& stage) const {
    const State& s = checked(state_);
    const std::size_t i = stage_index(stage);
    for (std::size_t j = 0; j <= i; ++j)
        if (!s.marks[j].done || s.marks[j].inputs != stage_inputs(j, s.settings)) return false;
    return true;
}

int Conversion::run_count(const std::string& stage) const { return checked(state_).marks[stage_index(stage)].runs; }

void Conversion::discard(const std::string& stage) { discard_from(checked(state_), stage_index(stage)); }

const Motion& Conversion::input() const { return *checked(state_).input; }
const Settings& Conversion::settings() const { return checked(state_).settings; }
int Conversion::threads() const { return checked(state_).threads; }

void Conversion::set_settings(const Settings& settings) {
    State& s = checked(state_);
    settings.validate();
    s.settings = settings;
}

void Conversion::set_keyposes(const std::vector<int>& frames) {
    State& s = checked(state_);
    for (std::size_t k = 0; k < frames.size(); ++k) {
        if (frames[k] < 0)
            throw SettingsError("keyposes.frames", "key pose " + std::to_string(frames[k]) + " is before the clip's frame 0");
        if (k > 0 && frames[k] <= frames[k - 1])
            throw SettingsError("keyposes.frames", "key poses must be strictly increasing: " + std::to_string(frames[k]) +
                                                       " follows " + std::to_string(frames[k - 1]));
    }
    // The clip's working frames, its T-pose frame and its seams are known once "analysis" ran.
    if (s.marks[0].done && s.marks[0].inputs == stage_inputs(0, s.settings)) require_in_take(s, frames, "keyposes.frames");
    s.settings.keyposes_frames = frames;
}

void Conversion::set_camera(const std::optional<Camera>& camera) {
    State& s = checked(state_);
    Settings next = s.settings;
    next.camera = camera;
    next.validate();  // the camera, and not beside a cut plan
    s.settings.camera = camera;
}

void Conversion::set_cut_plan(const std::vector<HostCut>& plan) {
    State& s = checked(state_);
    Settings next = s.settings;
    next.cut_plan = plan;
    next.validate();
    s.settings.cut_plan = plan;
}

void Conversion::set_contact_spans(const std::optional<std::array<std::vector<FrameRange>, 2>>& spans) {
    State& s = checked(state_);
    if (spans) {
        for (const std::vector<FrameRange>& side : *spans)
            for (const FrameRange& r : side)
                if (r.first < 0 || r.last < r.first)
                    throw SettingsError("contacts.spans", "span [" + std::to_string(r.first) + ", " + std::to_string(r.last) +
                                                              "] must have 0 <= first <= last");
        if (s.marks[0].done && s.marks[0].inputs == stage_inputs(0, s.settings)) require_spans_in_clip(*spans, s.frames());
    }
    s.settings.contact_spans = spans;
}

void Conversion::set_threads(int threads) {
    State& s = checked(state_);
    require_range("threads", threads, 0, kMaxThreads);
    s.threads = threads;
}

const Analysis& Conversion::analysis() const { return checked(state_).res.analysis; }
const Schedule& Conversion::schedule() const { return checked(state_).res.schedule; }
const Motion& Conversion::motion() const { return checked(state_).res.motion; }
const Motion& Conversion::drawings() const { return checked(state_).res.drawings; }

ConversionResult Conversion::take_result() {
    State& s = checked(state_);
    if (!has_run(stage_jobs().back().name))
        throw SettingsError("stage", "the conversion has not run to its end (next stage: '" + next_stage() + "')");
    ConversionResult out = std::move(s.res);
    s.res = ConversionResult();
    for (State::Mark& m : s.marks) m.done = false;
    discard_from(s, 0);
    return out;
}

}  // namespace monaca
