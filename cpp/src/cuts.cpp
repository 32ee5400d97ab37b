// Cuts across viewpoints (paper §5.5, Algorithm 3; spec §3.3). See cuts.hpp for the rules
// and the decisions.
#include "monaca/cuts.hpp"

#include "monaca/error.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <memory>
#include <queue>
#include <sstream>

namespace monaca {

namespace {

constexpr double kPi = 3.14159265358979323846;

void check_fps(double fps) {
    if (!(fps > 0.0) || !std::isfinite(fps)) {
        std::ostringstream os;
        os << "value " << fps << " must be a positive finite frame rate";
        throw SettingsError("fps", os.str());
    }
}

void check_speed(const std::vector<double>& speed, int num_frames) {
    if (static_cast<int>(speed.size()) != num_frames) {
        std::ostringstream os;
        os << "speed: " << speed.size() << " values given for " << num_frames << " frames";
        throw InputError(os.str());
    }
    for (std::size_t k = 0; k < speed.size(); ++k)
        if (!(speed[k] >= 0.0) || !std::isfinite(speed[k])) {
            std::ostringstream os;
            os << "speed: frame " << k << ": value " << speed[k] << " is not a finite speed >= 0";
            throw InputError(os.str());
        }
}

// Interval boundaries: the key frames with 0 and F − 1 added. A single-frame clip has the
// one interval [0, 0].
std::vector<int> interval_bounds(const std::vector<int>& keyposes, int num_frames) {
    for (std::size_t i = 0; i < keyposes.size(); ++i) {
        const int k = keyposes[i];
        if (k < 0 || k >= num_frames) {
            std::ostringstream os;
            os << "key pose frame " << k << " is outside the clip's frames [0, " << num_frames - 1
               << "]";
            throw SettingsError("keyposes", os.str());
        }
        if (i > 0 && k <= keyposes[i - 1]) {
            std::ostringstream os;
            os << "key pose frames must be strictly increasing; " << k << " follows "
               << keyposes[i - 1];
            throw SettingsError("keyposes", os.str());
        }
    }
    std::vector<int> b;
    b.reserve(keyposes.size() + 2);
    if (keyposes.empty() || keyposes.front() != 0) b.push_back(0);
    b.insert(b.end(), keyposes.begin(), keyposes.end());
    if (b.back() != num_frames - 1) b.push_back(num_frames - 1);
    if (b.size() == 1) b.push_back(b.front());  // F == 1
    return b;
}

// A run of key intervals [bounds[first], bounds[last + 1]] with its Eq. (1) state, a node of
// the doubly linked list of the current cuts.
struct Segment {
    int first;  // interval indices
    int last;
    RangeView range;  // frames [bounds[first], bounds[last + 1]]
    Vec3 view;        // Eq. (1) over `range`, on the camera side
    Vec3 raw_view;    // Eq. (1) over `range`, as found
    int prev = -1, next = -1;  // neighbouring segments; -1 at the clip's ends
    int version = 0;           // bumped whenever the segment changes; stale heap entries
    bool alive = true;
};

struct Planner {
    const std::vector<int>& bounds;
    const ImaginaryLine& line;
    double fps;
    std::shared_ptr<const RangeView::Clip> clip;

    // Frames Eq. (1) is taken over: inclusive of the closing key, as VIEWPOINT(L[i], L[i+1]).
    FrameRange view_range(int first, int last) const {
        return {bounds[static_cast<std::size_t>(first)], bounds[static_cast<std::size_t>(last) + 1]};
    }
    // Frames shown: up to the frame before the next cut's first key; the last cut to F − 1.
    FrameRange shown(int first, int last) const {
        const bool is_last = last + 2 == static_cast<int>(bounds.size());
        const int end = bounds[static_cast<std::size_t>(last) + 1];
        return {bounds[static_cast<std::size_t>(first)], is_last ? end : end - 1};
    }
    double duration(const Segment& s) const { return shown(s.first, s.last).length() / fps; }
    int num_shown(const Segment& s) const { return shown(s.first, s.last).length(); }

    Segment interval(int i) const {
        RangeView r(clip, view_range(i, i));
        const Vec3 raw = r.best_view();
        return {i, i, std::move(r), keep_camera_side(raw, line), raw};
    }
};

// Candidates of rule 1: an adjacent pair, ordered as the paper's scan picks it — smallest
// angle, then fewer frames, then leftmost.
struct PairEntry {
    double angle;
    int frames;
    int first;  // the left segment's first interval: the pair's position along the clip
    int left, right, left_version, right_version;
    bool operator>(const PairEntry& o) const {
        if (angle != o.angle) return angle > o.angle;
        if (frames != o.frames) return frames > o.frames;
        return first > o.first;
    }
};

// Candidates of rule 2: a cut, shortest first, then earliest.
struct LengthEntry {
    double duration;
    int first;
    int segment, version;
    bool operator>(const LengthEntry& o) const {
        return duration != o.duration ? duration > o.duration : first > o.first;
    }
};

template <class T>
using MinHeap = std::priority_queue<T, std::vector<T>, std::greater<T>>;

}  // namespace

void CutSettings::validate() const { detail::check_rows(*this); }

double view_angle_deg(const Vec3& a, const Vec3& b) {
    const double la = glm::length(a), lb = glm::length(b);
    if (!(la > 0.0) || !(lb > 0.0)) return 0.0;
    // atan2 of |cross| and dot is accurate near 0° and 180°, where acos is not.
    return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / kPi;
}

ImaginaryLine imaginary_line(const ViewAnalysis& a, const std::vector<double>& speed) {
    if (a.num_frames() <= 0) throw InputError("positions: the clip has no frames");
    check_speed(speed, a.num_frames());

    ImaginaryLine line;
    Vec3 sum(0.0);
    for (const Vec3& f : a.face) sum += f;
    const double len = std::hypot(sum.x, sum.z);
    // Face directions that cancel (|mean| < 1e-9) carry no dominant line of sight.
    line.direction = (len > 1e-9 * a.num_frames()) ? Vec3(sum.x / len, 0.0, sum.z / len)
                                                   : a.face.front();
    const Vec3 left = glm::cross(Vec3(0.0, 1.0, 0.0), line.direction);  // unit, horizontal

    bool any_weight = false;
    for (int k = 0; k < a.num_frames(); ++k)
        any_weight = any_weight ||
                     a.triangles[static_cast<std::size_t>(k)].area * speed[static_cast<std::size_t>(k)] > 0.0;
    double vote = 0.0;
    for (int k = 0; k < a.num_frames(); ++k) {
        const double area = a.triangles[static_cast<std::size_t>(k)].area;
        const double w = any_weight ? area * speed[static_cast<std::size_t>(k)] : area;
        vote += w * glm::dot(a.candidates[static_cast<std::size_t>(k)], left);
    }
    line.camera_side = vote >= 0.0 ? left : -left;
    return line;
}

Vec3 keep_camera_side(const Vec3& view, const ImaginaryLine& line) {
    const double d = glm::dot(view, line.camera_side);
    return d < 0.0 ? view - 2.0 * d * line.camera_side : view;
}

CutPlan plan_cuts(const Positions& world, const RoleMap& roles, const ViewAnalysis& analysis,
                  const std::vector<double>& speed, const std::vector<int>& keyposes, double fps,
                  double height, const CutSettings& settings, const ViewSettings& view_settings) {
    settings.validate();
    view_settings.validate();
    check_fps(fps);
    const int F = analysis.num_frames();
    if (F <= 0) throw InputError("positions: the clip has no frames");
    if (world.num_frames != F) {
        std::ostringstream os;
        os << "positions: " << world.num_frames << " frames, but the view analysis has " << F;
        throw InputError(os.str());
    }
    const std::vector<int> bounds = interval_bounds(keyposes, F);
    const int num_intervals = static_cast<int>(bounds.size()) - 1;

    CutPlan plan;
    plan.line = imaginary_line(analysis, speed);  // validates the speed once for the clip
    const Planner P{bounds, plan.line, fps, RangeView::clip(analysis, speed)};

    std::vector<Segment> segs;
    int num_alive = 0;
    if (settings.enabled) {
        segs.reserve(static_cast<std::size_t>(num_intervals));
        for (int i = 0; i < num_intervals; ++i) {
            segs.push_back(P.interval(i));
            segs.back().prev = i - 1;
            segs.back().next = i + 1 < num_intervals ? i + 1 : -1;
        }
        num_alive = num_intervals;
        // The paper's loops scan every pair (every cut) per merge, O(K²) in all; heaps with
        // lazy deletion pick the same pair (the same cut) in O(log K).
        MinHeap<PairEntry> pairs;
        MinHeap<LengthEntry> lengths;
        const auto push_pair = [&](int l) {
            const int r = l < 0 ? -1 : segs[static_cast<std::size_t>(l)].next;
            if (l < 0 || r < 0) return;
            const Segment& a = segs[static_cast<std::size_t>(l)];
            const Segment& b = segs[static_cast<std::size_t>(r)];
            pairs.push({view_angle_deg(a.view, b.view), P.num_shown(a) + P.num_shown(b), a.first,
                        l, r, a.version, b.version});
        };
        const auto push_length = [&](int i) {
            const Segment& s = segs[static_cast<std::size_t>(i)];
            lengths.push({P.duration(s), s.first, i, s.version});
        };
        for (int i = 0; i < num_intervals; ++i) {
            push_pair(i);
            push_length(i);
        }
        const auto current = [&](int i, int version) {
            return segs[static_cast<std::size_t>(i)].alive &&
                   segs[static_cast<std::size_t>(i)].version == version;
        };
        const auto merge = [&](int l) {  // segment l absorbs the next one
            Segment& a = segs[static_cast<std::size_t>(l)];
            Segment& b = segs[static_cast<std::size_t>(a.next)];
            a.range = RangeView::merged(std::move(a.range), std::move(b.range));
            a.raw_view = a.range.best_view();
            a.view = keep_camera_side(a.raw_view, plan.line);
            a.last = b.last;
            a.next = b.next;
            if (b.next >= 0) segs[static_cast<std::size_t>(b.next)].prev = l;
            b.alive = false;
            ++a.version;
            --num_alive;
            push_pair(a.prev);
            push_pair(l);
            push_length(l);
        };
        // Each pass merges one pair, so the loop ends after at most num_intervals − 1 passes.
        while (num_alive > 1) {
            // Rule 1 (Algorithm 3 lines 7–11): the adjacent pair with the smallest angle.
            // Among equal angles (identical poses give exact ties) the pair with fewer
            // frames goes first: merges stay balanced instead of one cut growing by one
            // interval at a time.
            while (!pairs.empty() && !(current(pairs.top().left, pairs.top().left_version) &&
                                       current(pairs.top().right, pairs.top().right_version)))
                pairs.pop();
            if (!pairs.empty() && pairs.top().angle < settings.min_angle_deg) {
                const int l = pairs.top().left;
                pairs.pop();
                merge(l);
                continue;
            }
            // Rule 2 (lines 12–16): the shortest cut with its shorter neighbour. The paper
            // merges with the next one (L[i + 2]), which does not exist for the last cut and
            // can make a long cut longer when the previous one is short.
            while (!current(lengths.top().segment, lengths.top().version)) lengths.pop();
            if (!(lengths.top().duration < settings.min_duration)) break;
            const int shortest = lengths.top().segment;
            const Segment& s = segs[static_cast<std::size_t>(shortest)];
            if (s.next < 0) {
                merge(s.prev);
            } else if (s.prev < 0) {
                merge(shortest);
            } else {
                const double prev = P.duration(segs[static_cast<std::size_t>(s.prev)]);
                const double next = P.duration(segs[static_cast<std::size_t>(s.next)]);
                merge(prev < next ? s.prev : shortest);
            }
        }
    }
    // One camera: no other camera to stay consistent with, so Eq. (1) over the clip,
    // not mirrored.
    const bool single = num_alive <= 1;
    // When every interval merged, the one segment spans [0, F − 1] and its view as found is
    // optimal_view over the clip, bit for bit (view.hpp): no need to build the range again.
    const Vec3 single_view = !single ? Vec3(0.0)
                             : num_alive == 1 ? segs.front().raw_view
                                              : optimal_view(analysis, speed, {0, F - 1});

    const auto add_cut = [&](int first, int last, const Vec3& view) {
        PlannedCut c;
        c.frames = P.shown(first, last);
        c.intervals = {first, last};
        c.view = view;
        c.camera = fit_camera(world, roles, c.frames, c.view, height, view_settings);
        c.duration = c.frames.length() / fps;
        plan.cuts.push_back(c);
    };
    if (single) {
        add_cut(0, num_intervals - 1, single_view);
    } else {
        plan.cuts.reserve(static_cast<std::size_t>(num_alive));
        for (int i = 0; i >= 0; i = segs[static_cast<std::size_t>(i)].next)
            add_cut(segs[static_cast<std::size_t>(i)].first, segs[static_cast<std::size_t>(i)].last,
                    segs[static_cast<std::size_t>(i)].view);
    }
    return plan;
}

CutPlan plan_cuts(const Positions& world, const RoleMap& roles, const std::vector<double>& speed,
                  const std::vector<int>& keyposes, double fps, double height,
                  const CutSettings& settings, const ViewSettings& view_settings,
                  const std::vector<Vec3>& face_directions) {
    // Cheap checks first, so bad settings are reported before the per-frame analysis.
    settings.validate();
    view_settings.validate();
    check_fps(fps);
    const ViewAnalysis analysis = analyse_views(world, roles, face_directions);
    return plan_cuts(world, roles, analysis, speed, keyposes, fps, height, settings,
                     view_settings);
}

CutPlan single_camera_plan(const Camera& camera, int num_frames, const std::vector<int>& keyposes,
                           double fps) {
    camera.validate();
    check_fps(fps);
    if (num_frames <= 0) throw InputError("positions: the clip has no frames");
    const std::size_t intervals = interval_bounds(keyposes, num_frames).size() - 1;
    return fixed_camera_plan({camera}, std::vector<int>(intervals, 0), num_frames, keyposes, fps);
}

std::vector<int> host_cut_starts(const std::vector<HostCut>& plan, const std::vector<int>& keyposes) {
    if (keyposes.size() < 2) throw SettingsError("keyposes", "a cut plan needs at least two key poses");
    std::vector<int> starts;
    starts.reserve(plan.size());
    for (std::size_t c = 0; c < plan.size(); ++c) {
        const int f = plan[c].first_frame;
        const auto after = std::lower_bound(keyposes.begin(), keyposes.end(), f);
        std::size_t k = static_cast<std::size_t>(after - keyposes.begin());
        if (k == keyposes.size() || (k > 0 && f - keyposes[k - 1] <= keyposes[k] - f)) --k;
        if (c == 0) k = 0;
        const std::string name = "cuts.plan[" + std::to_string(c) + "]";
        if (c > 0 && static_cast<int>(k) <= starts.back())
            throw SettingsError(name, "starts at frame " + std::to_string(f) + ", whose nearest key pose (" +
                                          std::to_string(keyposes[k]) + ") is where cuts.plan[" + std::to_string(c - 1) +
                                          "] (frame " + std::to_string(plan[c - 1].first_frame) +
                                          ") already starts; a cut changes camera only at a key pose");
        if (k + 1 == keyposes.size())
            throw SettingsError(name, "starts at frame " + std::to_string(f) + ", nearest the clip's last key pose (" +
                                          std::to_string(keyposes[k]) + "): the cut would show nothing");
        starts.push_back(static_cast<int>(k));
    }
    return starts;
}

CutPlan fixed_camera_plan(const std::vector<Camera>& cameras, const std::vector<int>& camera_of_interval,
                          int num_frames, const std::vector<int>& keyposes, double fps) {
    for (const Camera& c : cameras) c.validate();
    check_fps(fps);
    if (num_frames <= 0) throw InputError("positions: the clip has no frames");
    const std::vector<int> bounds = interval_bounds(keyposes, num_frames);
    const int intervals = static_cast<int>(bounds.size()) - 1;
    if (static_cast<int>(camera_of_interval.size()) != intervals)
        throw SettingsError("camera_of_interval", "expected one camera per key interval (" + std::to_string(intervals) +
                                                      "), got " + std::to_string(camera_of_interval.size()));
    for (int i : camera_of_interval)
        if (i < 0 || i >= static_cast<int>(cameras.size()))
            throw SettingsError("camera_of_interval", "camera " + std::to_string(i) + " is not one of the " +
                                                          std::to_string(cameras.size()) + " cameras");
    CutPlan plan;
    for (int first = 0; first < intervals;) {
        int last = first;
        while (last + 1 < intervals && camera_of_interval[last + 1] == camera_of_interval[first]) ++last;
        const Camera& camera = cameras[static_cast<std::size_t>(camera_of_interval[first])];
        PlannedCut c;
        c.frames = {bounds[static_cast<std::size_t>(first)],
                    last + 1 == intervals ? num_frames - 1 : bounds[static_cast<std::size_t>(last) + 1] - 1};
        c.intervals = {first, last};
        const Vec3 back = camera.position - camera.target;
        const double h = std::hypot(back.x, back.z);
        c.view = h > 1e-12 * glm::length(back) ? Vec3(back.x / h, 0.0, back.z / h) : Vec3(0.0, 0.0, 1.0);
        c.camera = camera;
        c.duration = c.frames.length() / fps;
        plan.cuts.push_back(c);
        first = last + 1;
    }
    return plan;
}

}  // namespace monaca
