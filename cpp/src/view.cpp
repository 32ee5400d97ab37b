// Optimal viewpoint (paper §4.2, spec §3.2). See view.hpp for the decisions; comments here
// say why an implementation step is the way it is.
#include "monaca/view.hpp"

#include "monaca/error.hpp"
#include "huge_pages.hpp"
#include "int128.hpp"
#include "parallel.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <limits>
#include <memory>
#include <queue>
#include <sstream>
#include <string>
#include <utility>

namespace monaca {

namespace {

constexpr double kPi = 3.14159265358979323846;
const Vec3 kUp{0.0, 1.0, 0.0};

// A line (or axis) whose horizontal part is shorter than this fraction of its length is
// within about 6° of vertical: its horizontal normal would be noise.
constexpr double kNearVertical = 0.1;

bool finite(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

void check_roles(const RoleMap& roles, int num_joints, std::initializer_list<Role> needed) {
    for (Role r : needed) {
        const int j = roles[r];
        if (j < 0 || j >= num_joints) {
            std::ostringstream os;
            os << "role " << to_string(r) << " maps to joint index " << j
               << ", outside the positions' " << num_joints << " joints";
            throw RoleError(os.str());
        }
    }
}

void check_range(FrameRange frames, int num_frames) {
    if (frames.first < 0 || frames.last < frames.first || frames.last >= num_frames) {
        std::ostringstream os;
        os << "frame range [" << frames.first << ", " << frames.last
           << "] is not inside the clip's frames [0, " << num_frames - 1 << "]";
        throw SettingsError("frames", os.str());
    }
}

void check_height(double height) {
    if (!(height > 0.0) || !std::isfinite(height)) {
        std::ostringstream os;
        os << "value " << height << " must be a positive finite length (the character height H)";
        throw SettingsError("height", os.str());
    }
}

// Horizontal unit normal of a left-minus-right line: (L − R) × Y, see face_directions.
bool horizontal_normal_of_line(const Vec3& s, Vec3* out) {
    const double horizontal = std::hypot(s.x, s.z);
    const double length = glm::length(s);
    if (!(horizontal > 0.0) || horizontal < kNearVertical * length) return false;
    *out = Vec3(-s.z, 0.0, s.x) / horizontal;  // (s.x, s.y, s.z) × (0, 1, 0)
    return true;
}

bool horizontal_unit(const Vec3& v, Vec3* out) {
    const double horizontal = std::hypot(v.x, v.z);
    const double length = glm::length(v);
    if (!(horizontal > 0.0) || horizontal < kNearVertical * length) return false;
    *out = Vec3(v.x / horizontal, 0.0, v.z / horizontal);
    return true;
}

// Frames without a direction take the nearest frame's (the earlier one on a tie): a face
// direction is continuous in time, so the nearest neighbour is the best guess we have.
void fill_from_nearest(std::vector<Vec3>& dirs, const std::vector<char>& valid, const char* what) {
    const int n = static_cast<int>(dirs.size());
    std::vector<int> prev(static_cast<std::size_t>(n), -1), next(static_cast<std::size_t>(n), -1);
    int last = -1;
    for (int f = 0; f < n; ++f) {
        if (valid[static_cast<std::size_t>(f)]) last = f;
        prev[static_cast<std::size_t>(f)] = last;
    }
    last = -1;
    for (int f = n - 1; f >= 0; --f) {
        if (valid[static_cast<std::size_t>(f)]) last = f;
        next[static_cast<std::size_t>(f)] = last;
    }
    if (n > 0 && prev[static_cast<std::size_t>(n - 1)] < 0)
        throw InputError(std::string(what) +
                         ": no frame gives a horizontal face direction (the line or axis is "
                         "vertical or zero in every frame)");
    for (int f = 0; f < n; ++f) {
        if (valid[static_cast<std::size_t>(f)]) continue;
        const int p = prev[static_cast<std::size_t>(f)], q = next[static_cast<std::size_t>(f)];
        const int src = (p < 0) ? q : (q < 0) ? p : (f - p <= q - f ? p : q);
        dirs[static_cast<std::size_t>(f)] = dirs[static_cast<std::size_t>(src)];
    }
}

// Horizontal unit versions of caller-given directions, degenerate frames filled.
std::vector<Vec3> horizontal_directions(const std::vector<Vec3>& given, const char* what) {
    std::vector<Vec3> out(given.size(), Vec3(0.0));
    std::vector<char> valid(given.size(), 0);
    for (std::size_t f = 0; f < given.size(); ++f) {
        if (!finite(given[f])) {
            std::ostringstream os;
            os << what << ": frame " << f << ": the direction is not finite";
            throw InputError(os.str());
        }
        valid[f] = horizontal_unit(given[f], &out[f]) ? 1 : 0;
    }
    fill_from_nearest(out, valid, what);
    return out;
}

// Camera axes, computed once per projection.
struct CameraFrame {
    Vec3 position, right, up, forward;
    double target_depth = 1.0;
    bool orthographic = false;

    explicit CameraFrame(const Camera& c) {
        c.validate();
        position = c.position;
        forward = c.forward();
        right = glm::normalize(glm::cross(forward, c.up));
        up = glm::cross(right, forward);
        target_depth = glm::length(c.target - c.position);
        orthographic = c.orthographic;
    }
};

}  // namespace

std::array<int, kNumPoseTriangleJoints> pose_triangle_joints(const RoleMap& roles) {
    return {roles[Role::Head],      roles[Role::LeftElbow], roles[Role::RightElbow],
            roles[Role::LeftWrist], roles[Role::RightWrist], roles[Role::LeftKnee],
            roles[Role::RightKnee], roles[Role::LeftAnkle], roles[Role::RightAnkle],
            roles[Role::Hips]};
}

std::vector<Vec3> face_directions(const Positions& world, const RoleMap& roles) {
    check_roles(roles, world.num_joints,
                {Role::LeftShoulder, Role::RightShoulder, Role::LeftThigh, Role::RightThigh});
    const int F = world.num_frames;
    std::vector<Vec3> out(static_cast<std::size_t>(F), Vec3(0.0));
    std::vector<char> valid(static_cast<std::size_t>(F), 0);
    for (int f = 0; f < F; ++f) {
        const Vec3& ls = world.at(f, roles[Role::LeftShoulder]);
        const Vec3& rs = world.at(f, roles[Role::RightShoulder]);
        const Vec3& lt = world.at(f, roles[Role::LeftThigh]);
        const Vec3& rt = world.at(f, roles[Role::RightThigh]);
        if (!finite(ls) || !finite(rs) || !finite(lt) || !finite(rt)) {
            std::ostringstream os;
            os << "positions: frame " << f << ": a shoulder or thigh position is not finite";
            throw InputError(os.str());
        }
        Vec3 d;
        // Shoulders first (spec §2); the hip line when the shoulders are stacked vertically.
        valid[static_cast<std::size_t>(f)] =
            (horizontal_normal_of_line(ls - rs, &d) || horizontal_normal_of_line(lt - rt, &d)) ? 1
                                                                                               : 0;
        if (valid[static_cast<std::size_t>(f)]) out[static_cast<std::size_t>(f)] = d;
    }
    fill_from_nearest(out, valid, "face direction (shoulder and hip lines)");
    return out;
}

std::vector<Vec3> face_directions_from_bone(const Rotations& world_rotations, int joint,
                                            const Vec3& axis) {
    if (joint < 0 || joint >= world_rotations.num_joints) {
        std::ostringstream os;
        os << "joint index " << joint << " is outside [0, " << world_rotations.num_joints - 1
           << "]";
        throw SettingsError("face_bone", os.str());
    }
    if (!finite(axis) || !(glm::length(axis) > 0.0))
        throw SettingsError("face_axis", "the bone axis must be a finite non-zero vector");
    std::vector<Vec3> dirs(static_cast<std::size_t>(world_rotations.num_frames));
    for (int f = 0; f < world_rotations.num_frames; ++f)
        dirs[static_cast<std::size_t>(f)] = world_rotations.at(f, joint) * axis;
    return horizontal_directions(dirs, "face bone");
}

std::vector<PoseTriangle> pose_triangles(const Positions& world, const RoleMap& roles,
                                         const std::vector<Vec3>& face) {
    return pose_triangles(world, roles, face, 1);
}

std::vector<PoseTriangle> pose_triangles(const Positions& world, const RoleMap& roles,
                                         const std::vector<Vec3>& face, int threads) {
    require_range("threads", threads, 0, kMaxThreads);
    check_roles(roles, world.num_joints,
                {Role::Head, Role::LeftElbow, Role::RightElbow, Role::LeftWrist,
                 Role::RightWrist, Role::LeftKnee, Role::RightKnee, Role::LeftAnkle,
                 Role::RightAnkle, Role::Hips});
    const int F = world.num_frames;
    if (static_cast<int>(face.size()) != F) {
        std::ostringstream os;
        os << "face_directions: " << face.size() << " directions given for " << F << " frames";
        throw InputError(os.str());
    }
    const auto joints = pose_triangle_joints(roles);

    // The C(10, 3) = 120 index triples, in lexicographic order (ties keep the first).
    std::array<std::array<int, 3>, 120> triples{};
    {
        int t = 0;
        for (int a = 0; a < kNumPoseTriangleJoints; ++a)
            for (int b = a + 1; b < kNumPoseTriangleJoints; ++b)
                for (int c = b + 1; c < kNumPoseTriangleJoints; ++c)
                    triples[static_cast<std::size_t>(t++)] = {a, b, c};
    }

    std::vector<PoseTriangle> out(static_cast<std::size_t>(F));
    // Every frame on its own (120 triangles each: the cost of the view analysis), so ranges
    // of frames run on separate threads; an error names the first bad frame as in one pass
    // (a range is only started after every earlier one).
    detail::parallel_chunks(F, threads, 8192, [&](int first, int last) {
        std::array<Vec3, kNumPoseTriangleJoints> p;
        for (int f = first; f < last; ++f) {
            Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
            for (int i = 0; i < kNumPoseTriangleJoints; ++i) {
                p[static_cast<std::size_t>(i)] = world.at(f, joints[static_cast<std::size_t>(i)]);
                if (!finite(p[static_cast<std::size_t>(i)])) {
                    std::ostringstream os;
                    os << "positions: frame " << f << ", joint " << joints[static_cast<std::size_t>(i)]
                       << ": the position is not finite";
                    throw InputError(os.str());
                }
                lo = glm::min(lo, p[static_cast<std::size_t>(i)]);
                hi = glm::max(hi, p[static_cast<std::size_t>(i)]);
            }
            const Vec3& fk = face[static_cast<std::size_t>(f)];
            if (!finite(fk)) {
                std::ostringstream os;
                os << "face_directions: frame " << f << ": the direction is not finite";
                throw InputError(os.str());
            }
            // Compare |cross|² (twice the area, squared): no square root in the inner loop.
            double best2 = -1.0;
            Vec3 best_cross(0.0);
            int best_t = 0;
            for (int t = 0; t < 120; ++t) {
                const auto& tr = triples[static_cast<std::size_t>(t)];
                const Vec3& a = p[static_cast<std::size_t>(tr[0])];
                const Vec3 c = glm::cross(p[static_cast<std::size_t>(tr[1])] - a,
                                          p[static_cast<std::size_t>(tr[2])] - a);
                const double l2 = glm::dot(c, c);
                if (l2 > best2) {
                    best2 = l2;
                    best_cross = c;
                    best_t = t;
                }
            }
            PoseTriangle& tri = out[static_cast<std::size_t>(f)];
            const auto& tr = triples[static_cast<std::size_t>(best_t)];
            tri.joints = {joints[static_cast<std::size_t>(tr[0])], joints[static_cast<std::size_t>(tr[1])],
                          joints[static_cast<std::size_t>(tr[2])]};
            const Vec3 extent = hi - lo;
            const double extent2 = glm::dot(extent, extent);
            const double len = std::sqrt(best2);
            // A triangle far smaller than the pose (relative 1e-12 of its squared extent) has a
            // numerically meaningless normal: treat the frame as degenerate.
            if (!(len > 1e-12 * extent2)) {
                tri.area = 0.0;
                Vec3 h;
                tri.normal = horizontal_unit(fk, &h) ? h : Vec3(0.0, 0.0, 1.0);
                continue;
            }
            tri.area = 0.5 * len;
            tri.normal = best_cross / len;
            // §4.2: of the triangle's two normals, the one closer to where the face points.
            if (glm::dot(tri.normal, fk) < 0.0) tri.normal = -tri.normal;
        }
    });
    return out;
}

ViewAnalysis analyse_views(const Positions& world, const RoleMap& roles,
                           const std::vector<Vec3>& face_directions_given) {
    return analyse_views(world, roles, face_directions_given, 1);
}

ViewAnalysis analyse_views(const Positions& world, const RoleMap& roles,
                           const std::vector<Vec3>& face_directions_given, int threads) {
    if (world.num_frames <= 0 || world.num_joints <= 0)
        throw InputError("positions: the clip has no frames or no joints");
    ViewAnalysis a;
    if (face_directions_given.empty()) {
        a.face = face_directions(world, roles);
        a.triangles = pose_triangles(world, roles, a.face, threads);
    } else {
        if (static_cast<int>(face_directions_given.size()) != world.num_frames) {
            std::ostringstream os;
            os << "face_directions: " << face_directions_given.size() << " directions given for "
               << world.num_frames << " frames";
            throw InputError(os.str());
        }
        // A host face bone is used as is for the orientation (it may look up or down); the
        // candidate fallback needs its horizontal part.
        a.triangles = pose_triangles(world, roles, face_directions_given, threads);
        a.face = horizontal_directions(face_directions_given, "face_directions");
    }
    a.candidates.resize(a.triangles.size());
    for (std::size_t k = 0; k < a.triangles.size(); ++k) {
        const Vec3& n = a.triangles[k].normal;
        const double horizontal = std::hypot(n.x, n.z);  // |n| = 1
        a.candidates[k] = (a.triangles[k].area > 0.0 && horizontal >= kVerticalNormalHorizontal)
                              ? Vec3(n.x / horizontal, 0.0, n.z / horizontal)
                              : a.face[k];
    }
    return a;
}

namespace {

void check_speed(const ViewAnalysis& a, const std::vector<double>& speed, FrameRange frames) {
    if (static_cast<int>(speed.size()) != a.num_frames()) {
        std::ostringstream os;
        os << "speed: " << speed.size() << " values given for " << a.num_frames() << " frames";
        throw InputError(os.str());
    }
    check_range(frames, a.num_frames());
    for (int k = frames.first; k <= frames.last; ++k) {
        const double s = speed[static_cast<std::size_t>(k)];
        if (!(s >= 0.0) || !std::isfinite(s)) {
            std::ostringstream os;
            os << "speed: frame " << k << ": value " << s << " is not a finite speed >= 0";
            throw InputError(os.str());
        }
    }
}

}  // namespace

double view_score(const ViewAnalysis& a, const std::vector<double>& speed, FrameRange frames,
                  const Vec3& v) {
    check_speed(a, speed, frames);
    double sum = 0.0;
    for (int k = frames.first; k <= frames.last; ++k) {
        const PoseTriangle& t = a.triangles[static_cast<std::size_t>(k)];
        sum += t.area * std::abs(glm::dot(t.normal, v)) * speed[static_cast<std::size_t>(k)];
    }
    return sum;
}

namespace {

// Folds a 2D vector into the upper half-plane (angle in [0, π)): |h · u| = |−h · u|, and the
// score F(u) = F(−u), so both the weights and the candidates can be folded.
Vec2 fold(Vec2 v) {
    if (v.y < 0.0 || (v.y == 0.0 && v.x < 0.0)) v = -v;
    return v;
}

double folded_angle(const Vec2& folded) {
    const double a = std::atan2(folded.y, folded.x);  // in [0, π] after the fold
    return a >= kPi ? 0.0 : a;  // (−x, +0) cannot occur after the fold; guard rounding
}

// Exact sums: integer addition is associative, so a half-plane sum is the same whatever
// runs it is assembled from (view.hpp: bit for bit across merges and searches).
using i128 = detail::Int128;

// Each term is at most 2^60 units and a clip has fewer than 2^31 frames, so sums of
// terms and of their lengths stay below 2^92: far inside 128 bits.
constexpr int kUnitBits = 60;

int unit_exponent(double max_component) {
    return max_component > 0.0 && std::isfinite(max_component)
               ? std::ilogb(max_component) + 1 - kUnitBits
               : 0;
}

// 2^e as a factor: a product with a power of two is rounded exactly as ldexp rounds, and
// far cheaper; ldexp itself only where 2^e is not a normal double.
struct PowerOfTwo {
    int e;
    double factor;
    explicit PowerOfTwo(int exponent)
        : e(exponent), factor(exponent >= -1022 && exponent <= 1023 ? std::ldexp(1.0, exponent) : 0.0) {}
    double operator()(double x) const { return factor != 0.0 ? x * factor : std::ldexp(x, e); }
};

std::int64_t quantize(double x, const PowerOfTwo& inverse_unit) {
    return static_cast<std::int64_t>(std::nearbyint(inverse_unit(x)));
}

double to_double(i128 v, const PowerOfTwo& unit) { return unit(static_cast<double>(v)); }

Vec2 folded_h(const PoseTriangle& t) { return fold(Vec2(t.area * t.normal.x, t.area * t.normal.z)); }

Vec2 folded_candidate(const Vec3& c) { return fold(Vec2(c.x, c.z)); }

}  // namespace

// A sorted run: the frames with a non-zero h by (angle, frame), with prefix sums of their
// quantized weights, and every frame's candidate by (angle, frame). Immutable once built,
// so RangeViews copied from one another share it.
struct RangeView::Run {
    std::vector<double> item_angle;
    std::vector<int> item_frame;
    std::vector<std::int64_t> qx, qy, ql;  // quantized weight (x, y) and its length
    std::vector<i128> px, py, pl;          // prefix sums (size items + 1) of qx, qy and ql
    std::vector<double> cand_angle;
    std::vector<int> cand_frame;
    int num_frames = 0;
    bool weighted = false;   // the weights are a_k S_k (n_k)_h (else a_k (n_k)_h)

    int size_class() const { return std::ilogb(static_cast<double>(num_frames)); }
    std::size_t num_items() const { return item_angle.size(); }

    // The items' quantized weights for the current weighting, then their prefix sums.
    void quantize_items(const Clip& clip) {
        const ViewAnalysis& a = *clip.analysis;
        const std::vector<double>& speed = *clip.speed;
        const PowerOfTwo e(-(weighted ? clip.exponent_weighted : clip.exponent_area));
        const std::size_t n = num_items();
        qx.resize(n);
        qy.resize(n);
        ql.resize(n);
        for (std::size_t i = 0; i < n; ++i) {
            const std::size_t k = static_cast<std::size_t>(item_frame[i]);
            Vec2 h = folded_h(a.triangles[k]);
            if (weighted) h = h * speed[k];  // as a_k S_k, bit for bit the product Eq. (1) sums
            qx[i] = quantize(h.x, e);
            qy[i] = quantize(h.y, e);
            ql[i] = quantize(glm::length(h), e);
        }
        sum_up();
    }
    void sum_up() {
        const std::size_t n = num_items();
        px.resize(n + 1);
        py.resize(n + 1);
        pl.resize(n + 1);
        px[0] = py[0] = pl[0] = 0;
        for (std::size_t i = 0; i < n; ++i) {
            px[i + 1] = px[i] + qx[i];
            py[i + 1] = py[i] + qy[i];
            pl[i + 1] = pl[i] + ql[i];
        }
    }
    // Index of the first item whose angle is >= x (> x when `after`).
    std::size_t item_bound(double x, bool after) const {
        const auto it = after ? std::upper_bound(item_angle.begin(), item_angle.end(), x)
                              : std::lower_bound(item_angle.begin(), item_angle.end(), x);
        return static_cast<std::size_t>(it - item_angle.begin());
    }
};

namespace {

using Run = RangeView::Run;

// The total order (angle, frame) of view.cpp's runs: sorting a range and merging sorted
// runs give the same arrays.
bool before(double angle_a, int frame_a, double angle_b, int frame_b) {
    return angle_a < angle_b || (angle_a == angle_b && frame_a < frame_b);
}

std::shared_ptr<Run> build_run(const RangeView::Clip& clip, int first, int last, bool weighted) {
    const ViewAnalysis& a = *clip.analysis;
    struct Entry {
        double angle;
        int frame;
    };
    std::vector<Entry> items, cands;
    items.reserve(static_cast<std::size_t>(last - first + 1));
    cands.reserve(static_cast<std::size_t>(last - first + 1));
    auto run = std::make_shared<Run>();
    for (int k = first; k <= last; ++k) {
        const Vec2 h = folded_h(a.triangles[static_cast<std::size_t>(k)]);
        if (h.x != 0.0 || h.y != 0.0)  // a zero h adds nothing to any score
            items.push_back({folded_angle(h), k});
        cands.push_back({folded_angle(folded_candidate(a.candidates[static_cast<std::size_t>(k)])), k});
    }
    const auto order = [](const Entry& x, const Entry& y) {
        return before(x.angle, x.frame, y.angle, y.frame);
    };
    std::sort(items.begin(), items.end(), order);
    std::sort(cands.begin(), cands.end(), order);
    for (const Entry& e : items) {
        run->item_angle.push_back(e.angle);
        run->item_frame.push_back(e.frame);
    }
    for (const Entry& e : cands) {
        run->cand_angle.push_back(e.angle);
        run->cand_frame.push_back(e.frame);
    }
    run->num_frames = last - first + 1;
    run->weighted = weighted;
    run->quantize_items(clip);
    return run;
}

// Two runs of disjoint frames as one, in linear time (the logarithmic method's merge step).
std::shared_ptr<Run> merge_runs(const Run& x, const Run& y) {
    auto r = std::make_shared<Run>();
    const std::size_t ni = x.num_items() + y.num_items();
    r->item_angle.resize(ni);
    r->item_frame.resize(ni);
    r->qx.resize(ni);
    r->qy.resize(ni);
    r->ql.resize(ni);
    for (std::size_t i = 0, j = 0, o = 0; o < ni; ++o) {
        const bool take_x = j == y.num_items() ||
                            (i < x.num_items() && before(x.item_angle[i], x.item_frame[i],
                                                         y.item_angle[j], y.item_frame[j]));
        const Run& s = take_x ? x : y;
        const std::size_t k = take_x ? i++ : j++;
        r->item_angle[o] = s.item_angle[k];
        r->item_frame[o] = s.item_frame[k];
        r->qx[o] = s.qx[k];
        r->qy[o] = s.qy[k];
        r->ql[o] = s.ql[k];
    }
    const std::size_t nc = x.cand_angle.size() + y.cand_angle.size();
    r->cand_angle.resize(nc);
    r->cand_frame.resize(nc);
    for (std::size_t i = 0, j = 0, o = 0; o < nc; ++o) {
        const bool take_x = j == y.cand_angle.size() ||
                            (i < x.cand_angle.size() && before(x.cand_angle[i], x.cand_frame[i],
                                                               y.cand_angle[j], y.cand_frame[j]));
        const Run& s = take_x ? x : y;
        const std::size_t k = take_x ? i++ : j++;
        r->cand_angle[o] = s.cand_angle[k];
        r->cand_frame[o] = s.cand_frame[k];
    }
    r->num_frames = x.num_frames + y.num_frames;
    r->weighted = x.weighted;
    r->sum_up();
    return r;
}

// Exact sums over all runs of a range, and Eq. (1) scores from them.
struct Sums {
    i128 x = 0, y = 0, l = 0;
};

struct Scorer {
    const std::vector<const Run*>& runs;
    PowerOfTwo unit;
    Sums total;

    explicit Scorer(const std::vector<const Run*>& r, int e) : runs(r), unit(e) {
        for (const Run* run : runs) {
            const std::size_t n = run->num_items();
            total.x += run->px[n];
            total.y += run->py[n];
            total.l += run->pl[n];
        }
    }
    // Σ over items with angle in [lo, hi) (`hi_inclusive`: [lo, hi]).
    Sums sum(double lo, double hi, bool hi_inclusive) const {
        Sums s;
        for (const Run* run : runs) {
            const std::size_t i0 = run->item_bound(lo, false), i1 = run->item_bound(hi, hi_inclusive);
            if (i1 <= i0) continue;
            s.x += run->px[i1] - run->px[i0];
            s.y += run->py[i1] - run->py[i0];
            s.l += run->pl[i1] - run->pl[i0];
        }
        return s;
    }
    // V(θ) = 2 S_+(θ) − T, S_+ over the half-plane run [θ − π/2, θ + π/2) of the sorted angles
    // (terms at its ends have h · u = 0, so including them changes nothing).
    Vec2 signed_sum(double angle) const {
        return signed_sum_of(sum(angle - 0.5 * kPi, angle + 0.5 * kPi, false));
    }
    Vec2 signed_sum_of(const Sums& half) const {
        return Vec2(to_double(half.x + half.x - total.x, unit), to_double(half.y + half.y - total.y, unit));
    }
    // The one place a score is computed, so that every search agrees to the bit.
    double score_of(const Sums& half, const Vec2& u) const {
        const Vec2 v = signed_sum_of(half);
        return u.x * v.x + u.y * v.y;
    }
    double score(double angle, const Vec2& u) const {
        return score_of(sum(angle - 0.5 * kPi, angle + 0.5 * kPi, false), u);
    }
    double weight() const { return to_double(total.l, unit); }
    // An upper bound of the score of every candidate with angle in [t0, t1] (view.hpp);
    // u0, u1 are the unit vectors of the two end candidates.
    double bound(double t0, double t1, const Vec2& u0, const Vec2& u1, double margin) const {
        const Vec2 v = signed_sum(t0);
        const i128 cross = sum(t0 - 0.5 * kPi, t1 - 0.5 * kPi, true).l +
                           sum(t0 + 0.5 * kPi, t1 + 0.5 * kPi, true).l;
        // max over the arc of u · v: |v| when v points into the arc, else at an end.
        const auto det = [](const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; };
        const double lin = (det(u0, v) >= 0.0 && det(v, u1) >= 0.0)
                               ? glm::length(v)
                               : std::max(glm::dot(u0, v), glm::dot(u1, v));
        // sin of the arc's width, 1 beyond 90°.
        const double sin_w = glm::dot(u0, u1) > 0.0 ? std::max(det(u0, u1), 0.0) : 1.0;
        return lin + 2.0 * to_double(cross, unit) * sin_w + margin;
    }
};

}  // namespace

std::shared_ptr<const RangeView::Clip> RangeView::clip(const ViewAnalysis& a,
                                                       const std::vector<double>& speed) {
    if (static_cast<int>(speed.size()) != a.num_frames()) {
        std::ostringstream os;
        os << "speed: " << speed.size() << " values given for " << a.num_frames() << " frames";
        throw InputError(os.str());
    }
    // The unit is a function of the whole clip (not of the range), so that every range
    // quantizes a frame's weight alike; frames with an invalid speed are left out here and
    // rejected by the range that contains them.
    double max_w = 0.0, max_a = 0.0;
    for (int k = 0; k < a.num_frames(); ++k) {
        const Vec2 h = folded_h(a.triangles[static_cast<std::size_t>(k)]);
        max_a = std::max({max_a, std::abs(h.x), std::abs(h.y)});
        const double s = speed[static_cast<std::size_t>(k)];
        if (s >= 0.0 && std::isfinite(s)) {
            const Vec2 q = h * s;
            max_w = std::max({max_w, std::abs(q.x), std::abs(q.y)});
        }
    }
    auto c = std::make_shared<Clip>();
    c->analysis = &a;
    c->speed = &speed;
    c->exponent_weighted = unit_exponent(max_w);
    c->exponent_area = unit_exponent(max_a);
    return c;
}

RangeView::RangeView(const ViewAnalysis& a, const std::vector<double>& speed, FrameRange frames)
    : RangeView(clip(a, speed), frames) {}

RangeView::RangeView(std::shared_ptr<const Clip> c, FrameRange frames)
    : clip_(std::move(c)), frames_(frames) {
    const ViewAnalysis& a = *clip_->analysis;
    const std::vector<double>& speed = *clip_->speed;
    check_speed(a, speed, frames);
    for (int k = frames.first; k <= frames.last; ++k) {
        const Vec2 h = folded_h(a.triangles[static_cast<std::size_t>(k)]);
        const bool item = h.x != 0.0 || h.y != 0.0;
        has_items_ = has_items_ || item;
        any_speed_weight_ = any_speed_weight_ || (item && speed[static_cast<std::size_t>(k)] > 0.0);
    }
    if (frames.last > frames.first)
        runs_.push_back(build_run(*clip_, frames.first, frames.last - 1, any_speed_weight_));
    last_ = build_run(*clip_, frames.last, frames.last, any_speed_weight_);
}

void RangeView::requantize() {
    // A still range merged with a moving one: its frames now weigh a_k S_k. Each frame is
    // requantized at most once (a range never becomes still again), O(F log F) in all.
    const auto redo = [&](std::shared_ptr<Run>& r) {
        if (!r || r->weighted == any_speed_weight_) return;
        auto w = std::make_shared<Run>(*r);
        w->weighted = any_speed_weight_;
        w->quantize_items(*clip_);
        r = std::move(w);
    };
    for (auto& r : runs_) redo(r);
    redo(last_);
}

void RangeView::add_run(std::shared_ptr<Run> r) {
    // At most one run per size class: equal classes merge (each merge raises a frame's class,
    // so a frame is merged at most log2 F times).
    for (;;) {
        const auto same = std::find_if(runs_.begin(), runs_.end(), [&](const std::shared_ptr<Run>& x) {
            return x->size_class() == r->size_class();
        });
        if (same == runs_.end()) break;
        r = merge_runs(**same, *r);
        runs_.erase(same);
    }
    runs_.push_back(std::move(r));
}

RangeView RangeView::merged(const RangeView& a, const RangeView& b) {
    return merged(RangeView(a), RangeView(b));
}

RangeView RangeView::merged(RangeView&& a, RangeView&& b) {
    if (!a.clip_ || !b.clip_ || a.clip_->analysis != b.clip_->analysis ||
        a.clip_->speed != b.clip_->speed)
        throw SettingsError("frames", "the ranges to merge come from different clips");
    if (b.frames_.first != a.frames_.last && b.frames_.first != a.frames_.last + 1) {
        std::ostringstream os;
        os << "range [" << b.frames_.first << ", " << b.frames_.last
           << "] does not follow [" << a.frames_.first << ", " << a.frames_.last << "]";
        throw SettingsError("frames", os.str());
    }
    const bool shared_key = b.frames_.first == a.frames_.last;
    RangeView& big = a.frames_.length() >= b.frames_.length() ? a : b;
    RangeView& small = &big == &a ? b : a;
    RangeView r;
    r.clip_ = big.clip_;
    r.frames_ = {a.frames_.first, b.frames_.last};
    r.any_speed_weight_ = a.any_speed_weight_ || b.any_speed_weight_;
    r.has_items_ = a.has_items_ || b.has_items_;
    r.runs_ = std::move(big.runs_);
    r.last_ = std::move(b.last_);
    r.requantize();
    std::vector<std::shared_ptr<Run>> extra = std::move(small.runs_);
    // a's last frame is b's first: held by b already when the ranges share the key frame.
    if (!shared_key) extra.push_back(std::move(a.last_));
    for (auto& x : extra) {
        if (x->weighted != r.any_speed_weight_) {
            auto w = std::make_shared<Run>(*x);
            w->weighted = r.any_speed_weight_;
            w->quantize_items(*r.clip_);
            x = std::move(w);
        }
        r.add_run(std::move(x));
    }
    return r;
}

Vec3 RangeView::best_view(Search search) const {
    const ViewAnalysis& a = *clip_->analysis;
    if (!has_items_) {
        // No triangle shows any area on the camera circle: the mean face direction.
        Vec3 m(0.0);
        for (int k = frames_.first; k <= frames_.last; ++k) m += a.face[static_cast<std::size_t>(k)];
        Vec3 h;
        return horizontal_unit(m, &h) ? h : a.face[static_cast<std::size_t>(frames_.first)];
    }
    std::vector<const Run*> runs;
    for (const auto& r : runs_) runs.push_back(r.get());
    runs.push_back(last_.get());
    // Weights a_k S_k, or a_k alone for a still range (documented in the header).
    const Scorer scorer(runs, any_speed_weight_ ? clip_->exponent_weighted : clip_->exponent_area);
    const double total_weight = scorer.weight();
    const double tol = 1e-12 * total_weight;
    // What the bound may lose: rounding of its own arithmetic (a few ulps of the total
    // weight) and the quantization of each term (under 2 units of length and direction).
    std::size_t num_items = 0;
    for (const Run* r : runs) num_items += r->num_items();
    const double margin = 1e-13 * total_weight + scorer.unit(4.0 * static_cast<double>(num_items));

    // Branch and bound over the candidates' angles (view.hpp). A node is a range of
    // candidates [begin, end) in every run; the best-bounded node is opened first.
    struct Node {
        double bound;
        std::vector<std::pair<std::size_t, std::size_t>> ranges;
        bool operator<(const Node& o) const { return bound < o.bound; }
    };
    const auto extent = [&](const Node& n, double* t0, double* t1, std::size_t* count,
                            int* f0 = nullptr, int* f1 = nullptr) {
        *t0 = std::numeric_limits<double>::infinity();
        *t1 = -*t0;
        *count = 0;
        for (std::size_t i = 0; i < runs.size(); ++i) {
            const auto [b, e] = n.ranges[i];
            if (b == e) continue;
            if (runs[i]->cand_angle[b] < *t0) {
                *t0 = runs[i]->cand_angle[b];
                if (f0) *f0 = runs[i]->cand_frame[b];
            }
            if (runs[i]->cand_angle[e - 1] > *t1) {
                *t1 = runs[i]->cand_angle[e - 1];
                if (f1) *f1 = runs[i]->cand_frame[e - 1];
            }
            *count += e - b;
        }
    };
    const auto node_bound = [&](const Node& n) {
        double t0, t1;
        std::size_t count;
        int f0 = 0, f1 = 0;
        extent(n, &t0, &t1, &count, &f0, &f1);
        return scorer.bound(t0, t1, folded_candidate(a.candidates[static_cast<std::size_t>(f0)]),
                            folded_candidate(a.candidates[static_cast<std::size_t>(f1)]), margin);
    };
    double best = -std::numeric_limits<double>::infinity();
    std::vector<std::pair<double, int>> scored;  // (score, frame) of every candidate scored
    const auto winner = [&] {
        // Every candidate left unscored is below best − tol, so the earliest frame within
        // the tolerance of the best is among the scored ones.
        int best_frame = std::numeric_limits<int>::max();
        for (const auto& [sc, frame] : scored)
            if (sc >= best - tol) best_frame = std::min(best_frame, frame);
        return a.candidates[static_cast<std::size_t>(best_frame)];
    };
    std::size_t num_candidates = 0;
    for (const Run* r : runs) num_candidates += r->cand_angle.size();
    // A sweep scores every candidate in O(L · runs); below a few thousand frames it is
    // cheaper than bounding arcs (most key intervals), above the search is.
    constexpr std::size_t kSweepBelow = 4096;
    if (search == Search::Sweep || (search == Search::Automatic && num_candidates < kSweepBelow)) {
        scored.reserve(num_candidates);
        for (const Run* rc : runs) {
            // Candidates ascend in angle, so every run's half-plane ends only move forward.
            std::vector<std::pair<std::size_t, std::size_t>> ends(runs.size(), {0, 0});
            for (std::size_t c = 0; c < rc->cand_angle.size(); ++c) {
                const double angle = rc->cand_angle[c];
                const double lo = angle - 0.5 * kPi, hi = angle + 0.5 * kPi;
                Sums half;
                for (std::size_t i = 0; i < runs.size(); ++i) {
                    const Run& ri = *runs[i];
                    auto& [i0, i1] = ends[i];
                    while (i0 < ri.num_items() && ri.item_angle[i0] < lo) ++i0;
                    while (i1 < ri.num_items() && ri.item_angle[i1] < hi) ++i1;
                    half.x += ri.px[i1] - ri.px[i0];
                    half.y += ri.py[i1] - ri.py[i0];
                }
                const int frame = rc->cand_frame[c];
                const double sc = scorer.score_of(
                    half, folded_candidate(a.candidates[static_cast<std::size_t>(frame)]));
                scored.emplace_back(sc, frame);
                best = std::max(best, sc);
            }
        }
        return winner();
    }
    std::priority_queue<Node> open;
    {
        Node root;
        for (const Run* r : runs) root.ranges.emplace_back(0, r->cand_angle.size());
        root.bound = node_bound(root);
        open.push(std::move(root));
    }
    // Below this many candidates scoring each is cheaper than bounding arcs (a key interval
    // of a few hundred frames is mostly scored directly).
    constexpr std::size_t kLeaf = 48;
    while (!open.empty() && !(open.top().bound < best - tol)) {
        Node n = open.top();
        open.pop();
        double t0, t1;
        std::size_t count;
        extent(n, &t0, &t1, &count);
        // Split at the middle angle; when that leaves one side empty (the angles are equal
        // or adjacent doubles) or the node is small, score its candidates.
        const double mid = t0 + 0.5 * (t1 - t0);
        Node lo, hi;
        std::size_t lo_count = 0, hi_count = 0;
        if (count > kLeaf && t0 < t1) {
            for (std::size_t i = 0; i < runs.size(); ++i) {
                const auto [b, e] = n.ranges[i];
                const auto& ang = runs[i]->cand_angle;
                const std::size_t m = static_cast<std::size_t>(
                    std::upper_bound(ang.begin() + static_cast<std::ptrdiff_t>(b),
                                     ang.begin() + static_cast<std::ptrdiff_t>(e), mid) -
                    ang.begin());
                lo.ranges.emplace_back(b, m);
                hi.ranges.emplace_back(m, e);
                lo_count += m - b;
                hi_count += e - m;
            }
        }
        if (lo_count == 0 || hi_count == 0) {
            // Equal candidates (identical poses, all at one angle) score equally: score each
            // distinct one once.
            const bool one_angle = t0 == t1;
            std::vector<std::pair<Vec2, std::size_t>> seen;
            for (std::size_t i = 0; i < runs.size(); ++i) {
                for (std::size_t c = n.ranges[i].first; c < n.ranges[i].second; ++c) {
                    const int frame = runs[i]->cand_frame[c];
                    const Vec2 u = folded_candidate(a.candidates[static_cast<std::size_t>(frame)]);
                    const auto it = !one_angle ? seen.end()
                                               : std::find_if(seen.begin(), seen.end(), [&](const auto& s) {
                                                     return s.first.x == u.x && s.first.y == u.y;
                                                 });
                    if (it != seen.end()) {
                        auto& rec = scored[it->second];
                        rec.second = std::min(rec.second, frame);
                        continue;
                    }
                    const double s = scorer.score(runs[i]->cand_angle[c], u);
                    if (one_angle) seen.emplace_back(u, scored.size());  // only searched then
                    scored.emplace_back(s, frame);
                    best = std::max(best, s);
                }
            }
            continue;
        }
        for (Node* child : {&lo, &hi}) {
            child->bound = node_bound(*child);
            if (!(child->bound < best - tol)) open.push(std::move(*child));
        }
    }
    return winner();
}

Vec3 optimal_view(const ViewAnalysis& a, const std::vector<double>& speed, FrameRange frames) {
    return RangeView(a, speed, frames).best_view();
}

void Camera::validate() const {
    if (!finite(position)) throw SettingsError("camera.position", "must be finite");
    if (!finite(target)) throw SettingsError("camera.target", "must be finite");
    if (!finite(up)) throw SettingsError("camera.up", "must be finite");
    const Vec3 axis = target - position;
    const double dist = glm::length(axis);
    if (!(dist > 0.0))
        throw SettingsError("camera.target", "must differ from camera.position");
    const double up_len = glm::length(up);
    if (!(up_len > 0.0)) throw SettingsError("camera.up", "must be a non-zero vector");
    if (glm::length(glm::cross(axis / dist, up / up_len)) < 1e-6)
        throw SettingsError("camera.up", "must not be parallel to the viewing direction");
    require_range("camera.fov_deg", fov_deg, 1.0, 170.0);
    if (!(ortho_scale > 0.0) || !std::isfinite(ortho_scale))
        throw SettingsError("camera.ortho_scale", "must be a positive finite length");
}

Vec3 Camera::forward() const { return glm::normalize(target - position); }

void ViewSettings::validate() const { detail::check_rows(*this); }

Camera fit_camera(const Positions& world, const RoleMap& roles, FrameRange frames,
                  const Vec3& view, double height, const ViewSettings& settings) {
    settings.validate();
    check_height(height);
    check_range(frames, world.num_frames);
    check_roles(roles, world.num_joints, {Role::Hips});
    Vec3 v;
    if (!finite(view) || !horizontal_unit(view, &v))
        throw SettingsError("view", "the view direction must be finite and not near vertical");

    Vec3 lo(std::numeric_limits<double>::infinity()), hi(-lo);
    double root_y = 0.0;
    for (int f = frames.first; f <= frames.last; ++f) {
        for (int j = 0; j < world.num_joints; ++j) {
            const Vec3& p = world.at(f, j);
            if (!finite(p)) {
                std::ostringstream os;
                os << "positions: frame " << f << ", joint " << j << ": the position is not finite";
                throw InputError(os.str());
            }
            lo = glm::min(lo, p);
            hi = glm::max(hi, p);
        }
        root_y += world.at(f, roles[Role::Hips]).y;
    }
    root_y /= frames.length();
    const Vec3 target(0.5 * (lo.x + hi.x), root_y, 0.5 * (lo.z + hi.z));
    const double pad = settings.margin * height;
    lo -= Vec3(pad);
    hi += Vec3(pad);

    const Vec3 right = glm::normalize(glm::cross(-v, kUp));
    const double tan_half = std::tan(0.5 * settings.fov_deg * kPi / 180.0);
    double radius = 0.0, max_along = -std::numeric_limits<double>::infinity(), half_extent = 0.0;
    for (int c = 0; c < 8; ++c) {
        const Vec3 corner((c & 1) ? hi.x : lo.x, (c & 2) ? hi.y : lo.y, (c & 4) ? hi.z : lo.z);
        const Vec3 d = corner - target;
        const double along = glm::dot(d, v);  // toward the camera
        const double lateral = std::max(std::abs(glm::dot(d, right)), std::abs(d.y));
        // In view iff lateral <= tan(fov/2) · depth, depth = radius − along.
        radius = std::max(radius, along + lateral / tan_half);
        max_along = std::max(max_along, along);
        half_extent = std::max(half_extent, lateral);
    }
    // Keep the camera outside the box even for a degenerate (point-like) box.
    radius = std::max(radius, max_along + 1e-6 * height);

    Camera cam;
    cam.target = target;
    cam.position = target + radius * v;
    cam.up = kUp;
    cam.fov_deg = settings.fov_deg;
    cam.orthographic = settings.orthographic;
    cam.ortho_scale = half_extent > 0.0 ? 2.0 * half_extent : height;
    return cam;
}

namespace {

// One point through a camera frame. Returns false (and the depth) when the point cannot be
// projected, so the callers word the error with the frame and joint they know.
bool project_with(const CameraFrame& cf, const Vec3& p, double height, Vec2* out, double* depth) {
    if (!finite(p)) return false;
    const Vec3 d = p - cf.position;
    const double x = glm::dot(d, cf.right), y = glm::dot(d, cf.up);
    if (cf.orthographic) {
        *out = Vec2(x, y) / height;
        return true;
    }
    *depth = glm::dot(d, cf.forward);
    if (!(*depth > 1e-9 * cf.target_depth)) return false;
    *out = Vec2(x, y) * (cf.target_depth / *depth) / height;
    return true;
}

[[noreturn]] void throw_projection_error(const std::string& where, const Vec3& p, double depth) {
    std::ostringstream os;
    os << "positions: " << where;
    if (!finite(p))
        os << ": the position is not finite";
    else
        os << ": the point is not in front of the perspective camera (depth " << depth
           << " along the view axis)";
    throw InputError(os.str());
}

}  // namespace

Vec2 project_point(const Vec3& point, const Camera& camera, double height) {
    check_height(height);
    const CameraFrame cf(camera);
    Vec2 out;
    double depth = 0.0;
    if (!project_with(cf, point, height, &out, &depth)) {
        std::ostringstream where;
        where << "point (" << point.x << ", " << point.y << ", " << point.z << ")";
        throw_projection_error(where.str(), point, depth);
    }
    return out;
}

Positions2D project(const Positions& world, const Camera& camera, double height) {
    check_height(height);
    const CameraFrame cf(camera);
    // Filled in one pass on huge pages (huge_pages.hpp): sizing the array first would
    // zero-fill it and then overwrite it, two passes over (at 100,000 frames) 35 MB of fresh
    // memory.
    Positions2D out;
    out.num_frames = world.num_frames;
    out.num_joints = world.num_joints;
    detail::reserve_huge(out.data, world.data.size());
    double depth = 0.0;
    Vec2 q;
    for (int f = 0; f < world.num_frames; ++f)
        for (int j = 0; j < world.num_joints; ++j) {
            if (!project_with(cf, world.at(f, j), height, &q, &depth))
                throw_projection_error(
                    "frame " + std::to_string(f) + ", joint " + std::to_string(j),
                    world.at(f, j), depth);
            out.data.push_back(q);
        }
    return out;
}

}  // namespace monaca
