#include "monaca/pipeline.hpp"

#include "monaca/baselines.hpp"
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
#include <set>
#include <sstream>

namespace monaca {
namespace {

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

// What the parallel part of the in-between stage needs of one interval (decided serially,
// in interval order, with the notices that go with it).
struct IntervalJob {
    InbetweenSettings inbetweens;
    FastMotionSettings fast_motion;
    bool fast = false;
    int max_count = 0;
    int reserved = 0;  // slots kept for a fast interval's obake
};

}  // namespace

ConversionResult convert(const Motion& input, const Settings& settings, const std::string& source_path, int threads) {
    settings.validate();
    require_range("threads", threads, 0, kMaxThreads);
    if (input.num_frames() < 2)
        throw InputError("the motion has " + std::to_string(input.num_frames()) +
                         " frame(s); a conversion needs at least two");
    ConversionResult res;
    Analysis& an = res.analysis;
    Schedule& sch = res.schedule;
    // Wall time per stage, for hosts and benchmarks that show where a conversion spends it.
    auto clock_start = std::chrono::steady_clock::now();
    const auto lap = [&](const char* stage) {
        const auto now = std::chrono::steady_clock::now();
        an.stages.push_back({stage, std::chrono::duration<double>(now - clock_start).count()});
        clock_start = now;
    };

    // Working rate (paper §7: captures analysed at 120 fps). The memory of a conversion grows
    // with working frames × joints: the budget of BvhLimits is checked before any of it.
    {
        const double frames = std::floor((input.num_frames() - 1) * settings.working_fps / input.fps() + 1e-9) + 1.0;
        const double budget = static_cast<double>(BvhLimits::max_frame_joints);
        if (frames * input.num_joints() > budget) {
            std::ostringstream os;
            os << "the motion is " << static_cast<long long>(frames) << " frames at the working rate ("
               << settings.working_fps << " fps) × " << input.num_joints() << " joints, more than the supported "
               << BvhLimits::max_frame_joints << " frame-joints (about 7 GB to convert); convert it in parts";
            throw InputError(os.str());
        }
    }
    // A source already at the working rate is used in place, not copied (an hour of a
    // 31-joint capture is 0.4 GB of rotations), unless spikes are repaired below.
    an.working_is_input = std::abs(input.fps() - settings.working_fps) < 1e-9;
    if (!an.working_is_input) an.working = resample(input, settings.working_fps);
    const Motion* work = an.working_is_input ? &input : &an.working;
    const double fps = work->fps();
    const int F = work->num_frames();
    lap("working rate");
    an.world = world_positions(*work, threads);
    lap("forward kinematics");
    an.height = character_height(an.world);
    if (!(an.height > 0.0))
        throw InputError("the character has no height (every joint at the same height in every frame)");
    const double H = an.height;
    an.roles = detect_roles(work->skeleton(), settings.roles);

    // The synthetic T-pose frame 0 (speed.hpp), then the capture defects (defects.hpp, issue
    // 16): spikes are repaired in the working motion and its positions before anything is
    // measured on them, seams split the clip into takes.
    std::vector<double> raw_speed = speed_distribution(an.world, fps);
    const TposeCheck tpose = detect_tpose_frame(raw_speed, settings.keyposes.tpose);
    const int first = tpose.first_usable_frame;
    an.defects = detect_defects(*work, an.world, H, settings.defects, first);
    if (!an.defects.spikes.empty()) {
        if (an.working_is_input) {
            an.working = input;
            an.working_is_input = false;
        }
        repair_spikes(an.working, an.world, an.defects.spikes);
        work = &an.working;
        raw_speed = speed_distribution(an.world, fps);
    }
    const Motion& m = *work;
    const std::vector<FrameRange>& takes = an.defects.takes;
    const int last = takes.back().last;
    lap("capture defects");

    // Key poses (§4.1) per take, each as a clip of its own; a complete user set replaces the
    // automatic ones (the takes' ends stay keys: nothing of a seam is drawn).
    auto take_of = [&](int f) {
        for (std::size_t t = 0; t < takes.size(); ++t)
            if (takes[t].contains(f)) return static_cast<int>(t);
        return -1;
    };
    auto require_in_take = [&](const std::vector<int>& frames, const char* parameter) {
        for (int f : frames) {
            if (f < 0 || f >= F)
                throw SettingsError(parameter, "key pose " + std::to_string(f) + " is outside the clip 0.." + std::to_string(F - 1));
            if (f < first)
                throw SettingsError(parameter, "frame " + std::to_string(f) + " is the synthetic T-pose frame excluded by the guard "
                                                   "(disable keyposes.tpose_guard to use it)");
            if (take_of(f) < 0)
                throw SettingsError(parameter, "frame " + std::to_string(f) + " is not in a take: it is part of a seam "
                                                   "(a jump or a synthetic T-pose; see the schedule's defects)");
        }
    };
    const bool user_set = !settings.keyposes_frames.empty();
    require_in_take(settings.fixed_keyposes, "keyposes.fixed");
    if (user_set) require_in_take(settings.keyposes_frames, "keyposes.frames");
    {
        KeyposeSettings ks = settings.keyposes;
        ks.tpose.enabled = false;  // the guard ran on the clip above
        if (user_set) ks.count = 0;
        KeyposeResult& kr = an.keyposes;
        kr.tpose = tpose;
        kr.first_usable_frame = first;
        kr.speed.assign(static_cast<std::size_t>(F), 0.0);
        kr.filtered_speed.assign(static_cast<std::size_t>(F), 0.0);
        kr.fixed = settings.fixed_keyposes;
        std::sort(kr.fixed.begin(), kr.fixed.end());
        kr.fixed.erase(std::unique(kr.fixed.begin(), kr.fixed.end()), kr.fixed.end());
        for (const FrameRange& t : takes) {
            // S as if the take began at its first frame: d_j(first) := d_j(first + 1).
            std::vector<double> sub(raw_speed.begin() + t.first, raw_speed.begin() + t.last + 1);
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
            if (take_of(f) < 0) {
                const std::size_t src = static_cast<std::size_t>(f < first ? first : std::max(0, f - 1));
                kr.speed[static_cast<std::size_t>(f)] = kr.speed[src];
                kr.filtered_speed[static_cast<std::size_t>(f)] = kr.filtered_speed[src];
            }
    }
    std::vector<double> speed = an.keyposes.speed;

    // Foot contacts (§6 (B)), split at the seams; spans edited by the user replace them.
    an.contacts = foot_contacts(an.world, fps, H, {an.roles[Role::LeftAnkle], an.roles[Role::RightAnkle]},
                                settings.contacts, first);
    if (takes.size() > 1 || last < F - 1)
        for (FootContacts& c : an.contacts) {
            std::vector<FrameRange> kept;
            for (const FrameRange& s : c.spans)
                for (const FrameRange& t : takes) {
                    const FrameRange piece{std::max(s.first, t.first), std::min(s.last, t.last)};
                    if (piece.last >= piece.first) kept.push_back(piece);
                }
            c.spans = kept;
        }
    if (settings.contact_spans) {
        for (std::size_t side = 0; side < 2; ++side) {
            for (const FrameRange& r : (*settings.contact_spans)[side])
                if (r.first < 0 || r.last >= F || r.last < r.first)
                    throw SettingsError("contacts.spans", "span [" + std::to_string(r.first) + ", " + std::to_string(r.last) +
                                                              "] is outside the frames 0.." + std::to_string(F - 1));
            an.contacts[side].spans = (*settings.contact_spans)[side];
        }
    }
    lap("foot contacts");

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
                    for (const FrameRange& s : c.spans) landings.push_back(s.first);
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
    lap("key poses");
    const std::vector<int>& keys = an.keyposes.keyposes;
    if (first > 0)
        sch.notices.push_back("frame 0 looks like a synthetic T-pose (speed spike at frame 1, " +
                              std::to_string(static_cast<int>(tpose.ratio)) +
                              "x the clip's 95th percentile); it was excluded");
    if (keys.size() < 2) throw InputError("the motion has fewer than two usable frames");
    const int K = static_cast<int>(keys.size()) - 1;  // intervals
    // Held intervals: the seams between takes and the frozen spans' holds.
    an.held.assign(static_cast<std::size_t>(K), false);
    std::vector<int> take_of_interval(static_cast<std::size_t>(K), -1);
    for (int i = 0; i < K; ++i) {
        const int a = keys[static_cast<std::size_t>(i)], b = keys[static_cast<std::size_t>(i) + 1];
        const int ta = take_of(a);
        if (ta >= 0 && takes[static_cast<std::size_t>(ta)].contains(b)) take_of_interval[static_cast<std::size_t>(i)] = ta;
        else an.held[static_cast<std::size_t>(i)] = true;  // it crosses a seam
        for (const FrameRange& h : an.defects.holds)
            if (!user_set && h.first == a && h.last == b) an.held[static_cast<std::size_t>(i)] = true;
    }
    // The fast test's reference per take (the 99th percentile of its S, fast_motion.hpp).
    std::vector<double> take_reference;
    for (const FrameRange& t : takes) take_reference.push_back(fast_reference_speed(speed, t));
    if (!an.defects.defects.empty() || first > 0) {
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
        std::string line = "capture defects:";
        auto item = [&](int n, const std::string& what) {
            if (n > 0) line += (line.back() == ':' ? " " : "; ") + std::to_string(n) + " " + what;
        };
        item(spikes, spikes == 1 ? "spike frame repaired" : "spike frames repaired");
        item(seams, seams == 1 ? "seam: converted as " + std::to_string(takes.size()) + " takes"
                               : "seams: converted as " + std::to_string(takes.size()) + " takes");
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

    // A host face bone gives the face direction (§6 (D)).
    std::vector<Vec3> face;
    if (!settings.face_joint.empty()) {
        const int fj = m.skeleton().find(settings.face_joint);
        if (fj < 0) throw SettingsError("face.joint", "no joint named '" + settings.face_joint + "'");
        face = face_directions_from_bone(world_rotations(m), fj, settings.face_axis);
    }

    // Cameras and cuts (§4.2, §5.5), per take: a seam is always a cut. The cut planner tiles
    // its frames and adds the first as a key when it is missing; an excluded T-pose frame 0
    // therefore joins the first interval here, so that the planner's interval indices are the
    // schedule's. A seam's interval (last frame of one take to the first of the next) joins
    // the last cut of the take before it; frames after the last take join the last cut.
    {
        const bool whole = takes.size() == 1 && last == F - 1;
        ViewAnalysis views;
        if (!settings.camera) views = analyse_views(an.world, an.roles, face, threads);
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
    lap("cameras and cuts");
    std::vector<int> cut_of_interval(static_cast<std::size_t>(K), 0);
    an.projected = Positions2D(F, m.num_joints());
    for (std::size_t c = 0; c < an.cut_plan.cuts.size(); ++c) {
        const PlannedCut& pc = an.cut_plan.cuts[c];
        for (int i = std::max(0, pc.intervals.first); i <= std::min(K - 1, pc.intervals.last); ++i)
            cut_of_interval[static_cast<std::size_t>(i)] = static_cast<int>(c);
    }
    // Each interval is seen through its own cut's camera, key frames included at both ends.
    // The end key is the next interval's start key too: `projected` keeps the next one's view
    // of it, `interval_ends` this one's, so that an interval before a cut is measured (§5.1's
    // D, the DTW count) wholly through its own camera.
    // Intervals in parallel: interval i writes frames a..b−1 and its row of interval_ends,
    // the last one frame b too, so no two write the same frame.
    an.interval_ends = Positions2D(K, m.num_joints());
    detail::parallel_for(K, threads, [&](int i) {
        const Camera& cam = an.cut_plan.cuts[static_cast<std::size_t>(cut_of_interval[static_cast<std::size_t>(i)])].camera;
        const int a = keys[static_cast<std::size_t>(i)], b = keys[static_cast<std::size_t>(i) + 1];
        const Positions2D p = project(slice(an.world, a, b), cam, H);
        const int keep = i + 1 == K ? b - a + 1 : b - a;
        std::copy(p.frame(0), p.frame(0) + static_cast<std::ptrdiff_t>(keep) * m.num_joints(), an.projected.frame(a));
        std::copy(p.frame(b - a), p.frame(b - a) + m.num_joints(), an.interval_ends.frame(i));
    });
    if (first > 0) std::copy(an.projected.frame(first), an.projected.frame(first) + m.num_joints(), an.projected.frame(0));

    lap("projection");
    // In-betweens per interval (§5.1–5.3).
    std::vector<int> komas(static_cast<std::size_t>(K));
    for (int i = 0; i < K; ++i) {
        const IntervalOverride* o = override_for(settings, i);
        komas[static_cast<std::size_t>(i)] = o && o->koma ? *o->koma : settings.timing.koma;
    }
    const std::vector<int> key_out = key_out_frames(keys, komas, fps, settings.timing.fps_out);
    const std::vector<int> slots = interval_slots(key_out, komas);
    std::vector<int> shifted_keys;
    for (int k : keys) shifted_keys.push_back(k - first);
    const JointWeighting weighting = joint_weighting(slice(an.projected, first, last), shifted_keys);

    std::vector<IntervalTiming> timing(static_cast<std::size_t>(K));
    sch.intervals.resize(static_cast<std::size_t>(K));
    an.inbetweens.resize(static_cast<std::size_t>(K));
    an.fast.assign(static_cast<std::size_t>(K), false);
    an.fast_motion.resize(static_cast<std::size_t>(K));
    an.weights.resize(static_cast<std::size_t>(K));
    std::vector<IntervalJob> jobs(static_cast<std::size_t>(K));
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
        // DS places each drawing at the slot of its source time, which is what uniform
        // downsampling looks like; the other methods use the chosen hold placement.
        const HoldPlacement hold = o && o->hold                       ? *o->hold
                                   : settings.method == Method::Ds ? HoldPlacement::SourceTime
                                                                   : settings.timing.hold;
        const int koma = komas[u];
        const int obake_hold = settings.timing.obake_hold == 0 ? koma : std::min(settings.timing.obake_hold, koma);
        const bool held = an.held[u];
        const int take = take_of_interval[u];
        bool fast = !held && (o && o->fast ? *o->fast
                                           : (settings.method == Method::Monaca && settings.fast.enabled &&
                                              is_fast_interval(speed, FrameRange{a, b}, H, fs,
                                                               take_reference[static_cast<std::size_t>(take)])));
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
        IntervalTiming& t = timing[u];
        t.start = a;
        t.end = b;
        t.koma = koma;
        t.hold = hold;
        t.obake_hold = obake_hold;
        t.key_slots = key_slots;
        jobs[u] = IntervalJob{is, fs, fast, max_count, std::min(reserved, std::max(0, N - 1 - max_count))};
    }
    // The intervals' in-betweens are independent of each other once the cameras, the joint
    // weighting and the slots are fixed, and they are most of a conversion's cost (§5.1–5.3
    // per interval): they run on `threads` workers, each taking the next interval, and every
    // result lands in its interval's place, so the output does not depend on the count.
    std::vector<char> not_fast(static_cast<std::size_t>(K), 0);  // fast, but F1–F3 out of reach
    detail::parallel_for(K, threads, [&](int i) {
        const std::size_t u = static_cast<std::size_t>(i);
        const IntervalJob& job = jobs[u];
        const int a = keys[u], b = keys[u + 1], N = b - a;
        IntervalSchedule& iv = sch.intervals[u];
        Positions2D sub = slice(an.projected, a, b);
        std::copy(an.interval_ends.frame(i), an.interval_ends.frame(i) + sub.num_joints, sub.frame(N));
        const std::vector<double> w = joint_weights(sub, weighting);
        an.weights[u] = w;
        const int kh = fastest_frame(sub);
        const auto local = [&](const std::vector<int>& inbetweens) {
            std::vector<int> frames{0};
            for (int f : inbetweens) frames.push_back(f - a);
            frames.push_back(N);
            return frames;
        };
        if (settings.method == Method::Monaca && job.fast) {
            const InbetweenCount c = count_inbetweens(sub, job.max_count, job.inbetweens, w, kh);
            FastMotionResult fm = apply_fast_motion(sub, c.count, job.fast_motion, job.inbetweens, w, kh);
            iv.count_capped = c.cap_hit && job.inbetweens.count < 0;
            if (fm.applied) {
                iv.spacing = to_string(job.inbetweens.spacing);
                iv.fast = true;
                for (std::size_t k = 1; k + 1 < fm.frames.size(); ++k) iv.inbetweens.push_back(a + fm.frames[k]);
                iv.omitted = FrameRange{a + fm.omitted.first, a + fm.omitted.last};
                for (int f : fm.obake) iv.obake.push_back(a + f);
                iv.requested = fm.requested;
                iv.relaxation = to_string(fm.relaxation);
                InbetweenResult r = measure_inbetweens(sub, fm.frames, job.inbetweens, w, kh);
                r.dtw_error = c.dtw_error;
                r.cap_hit = c.cap_hit;
                r.requested = fm.requested;
                r.relaxation = fm.relaxation;
                an.inbetweens[u] = std::move(r);
                an.fast_motion[u] = std::move(fm);
            } else {
                not_fast[u] = 1;
            }
        }
        if (settings.method == Method::Monaca && !iv.fast) {
            // A fast interval the fast rule could not place keeps no slot for an obake.
            const int slots = job.max_count + (job.fast ? job.reserved : 0);
            InbetweenResult r = choose_inbetweens(sub, slots, job.inbetweens, w, kh);
            iv.count_capped = r.cap_hit && job.inbetweens.count < 0;
            iv.spacing = to_string(job.inbetweens.spacing);
            for (int f : r.inbetweens()) iv.inbetweens.push_back(a + f);
            iv.requested = r.requested;
            iv.relaxation = to_string(r.relaxation);
            an.inbetweens[u] = std::move(r);
        } else if (settings.method != Method::Monaca) {
            // Baselines (spec §4) take MoNACA's count, the same key poses and timing; only
            // which frames differ. Morishima and Roberts measure poses in 3D world space, as
            // their papers do.
            const InbetweenCount c = count_inbetweens(sub, job.max_count, job.inbetweens, w, kh);
            iv.count_capped = c.cap_hit && job.inbetweens.count < 0;
            const PoseView poses = pose_view(an.world);
            if (settings.method == Method::Ds) {
                iv.inbetweens = downsample_frames(a, b, c.count);
                iv.spacing = "ds";
            } else if (settings.method == Method::Morishima) {
                iv.inbetweens = morishima_inbetweens(poses, a, b, c.count).inbetweens();
                iv.spacing = "morishima";
            } else {
                iv.inbetweens = roberts_inbetweens(poses, a, b, c.count, RobertsOptions{}).inbetweens();
                iv.spacing = "roberts";
            }
            iv.requested = c.count;
            InbetweenResult r = measure_inbetweens(sub, local(iv.inbetweens), job.inbetweens, w, kh);
            r.dtw_error = c.dtw_error;
            r.cap_hit = c.cap_hit;
            an.inbetweens[u] = std::move(r);
        }
        IntervalTiming& t = timing[u];
        t.inbetweens = iv.inbetweens;
        t.obake = iv.obake;
    });
    lap("in-betweens");
    for (int i = 0; i < K; ++i)
        if (not_fast[static_cast<std::size_t>(i)]) {
            an.fast[static_cast<std::size_t>(i)] = false;
            sch.notices.push_back("interval " + std::to_string(i) +
                                  " is fast, but no span around its fastest frame reaches the omission share " +
                                  "(fast.omission) on the drawn curves; drawn as an ordinary interval");
        }
    {
        std::string capped;
        for (int i = 0; i < K; ++i)
            if (sch.intervals[static_cast<std::size_t>(i)].count_capped) capped += (capped.empty() ? "" : ", ") + std::to_string(i);
        if (!capped.empty())
            sch.notices.push_back("the automatic in-between count was capped by the koma slots in intervals " + capped);
    }

    // Koma timing (§3.7) and cuts in output frames.
    sch.drawings = lay_out(timing, fps, settings.timing.fps_out);
    for (Drawing& d : sch.drawings) d.cut = cut_of_interval[static_cast<std::size_t>(d.interval)];
    const int out_frames = sch.drawings.back().out_frame + sch.drawings.back().hold;
    for (std::size_t c = 0; c < an.cut_plan.cuts.size(); ++c) {
        const PlannedCut& pc = an.cut_plan.cuts[c];
        Cut cut;
        cut.out_start = key_out[static_cast<std::size_t>(std::max(0, pc.intervals.first))];
        cut.out_end = c + 1 < an.cut_plan.cuts.size()
                          ? key_out[static_cast<std::size_t>(an.cut_plan.cuts[c + 1].intervals.first)]
                          : out_frames;
        cut.camera = pc.camera;
        sch.cuts.push_back(cut);
    }
    sch.source.path = source_path;
    sch.source.fps = fps;
    sch.source.num_frames = F;
    sch.source.height = H;
    sch.source.file_fps = input.fps();
    sch.source.file_frames = input.num_frames();
    sch.source.first_frame = first;
    sch.fps_out = settings.timing.fps_out;
    sch.method = to_string(settings.method);
    sch.keyposes = keys;
    for (KeyKind k : an.keypose_kinds) sch.keyposes_kind.push_back(to_string(k));
    sch.takes = takes;
    if (first > 0) sch.defects.push_back({to_string(DefectKind::Tpose), FrameRange{0, first - 1}, to_string(DefectAction::Excluded)});
    for (const Defect& d : an.defects.defects) sch.defects.push_back({to_string(d.kind), d.frames, to_string(d.action)});
    sch.settings_json = format_settings(settings);
    sch.validate();

    lap("koma timing");
    // Pose editing (§5.4) on the drawings, then the stepped motion at fps_out.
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
    an.pose_edit = edit_drawings(m, an.roles, refs, {an.contacts[0].spans, an.contacts[1].spans}, settings.pose_edit,
                                 pe_over, settings.timing.fps_out, &an.world, threads);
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
    lap("pose editing");
    res.drawings = an.pose_edit.motion;
    res.motion = res.drawings.select_frames(sch.drawing_per_out_frame(), settings.timing.fps_out);
    lap("output motion");
    return res;
}

}  // namespace monaca
