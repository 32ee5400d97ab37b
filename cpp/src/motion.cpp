#include "monaca/motion.hpp"

#include "monaca/bvh.hpp"  // BvhLimits
#include "monaca/error.hpp"
#include "parallel.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace monaca {

const char* to_string(RootConvention convention) {
    return convention == RootConvention::Replace ? "replace" : "add";
}

static bool finite3(const Vec3& v) {
    return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z);
}

Motion::Motion(Skeleton skeleton, double fps, Rotations rotations,
               std::vector<int> translated_joints, Positions translations,
               RootConvention convention)
    : skeleton_(std::move(skeleton)), fps_(fps), rotations_(std::move(rotations)),
      translated_joints_(std::move(translated_joints)), translations_(std::move(translations)),
      convention_(convention) {
    const int J = skeleton_.num_joints();
    if (!(fps_ > 0.0) || !std::isfinite(fps_))
        throw InputError("motion: fps must be a positive number, got " + std::to_string(fps_));
    if (rotations_.num_joints != J)
        throw InputError("motion: rotations have " + std::to_string(rotations_.num_joints) +
                         " joints, the skeleton has " + std::to_string(J));
    const int F = rotations_.num_frames;
    const int T = static_cast<int>(translated_joints_.size());
    if (translations_.num_frames != F || translations_.num_joints != T)
        throw InputError("motion: translations must be " + std::to_string(F) + " x " +
                         std::to_string(T) + " (frames x translated joints)");
    slot_of_.assign(static_cast<std::size_t>(J), -1);
    for (int s = 0; s < T; ++s) {
        const int j = translated_joints_[static_cast<std::size_t>(s)];
        if (j < 0 || j >= J || (s > 0 && j <= translated_joints_[static_cast<std::size_t>(s - 1)]))
            throw InputError("motion: translated joint indices must be increasing joint indices");
        slot_of_[static_cast<std::size_t>(j)] = s;
    }
    for (int f = 0; f < F; ++f) {
        for (int j = 0; j < J; ++j) {
            const Quat& q = rotations_.at(f, j);
            if (!std::isfinite(q.w) || !std::isfinite(q.x) || !std::isfinite(q.y) || !std::isfinite(q.z))
                throw InputError("motion: frame " + std::to_string(f) + ", joint '" +
                                 skeleton_.joint(j).name + "': rotation is not finite");
            // Hosts hand over quaternions that drifted from unit length; a zero one is no rotation.
            const double n = glm::length(q);
            if (!(n > 1e-12))
                throw InputError("motion: frame " + std::to_string(f) + ", joint '" + skeleton_.joint(j).name +
                                 "': rotation quaternion has zero length");
            if (std::abs(n - 1.0) > 1e-12) rotations_.at(f, j) = q / n;
        }
        for (int s = 0; s < T; ++s)
            if (!finite3(translations_.at(f, s)))
                throw InputError("motion: frame " + std::to_string(f) + ", joint '" +
                                 skeleton_.joint(translated_joints_[static_cast<std::size_t>(s)]).name +
                                 "': translation is not finite");
    }
}

Vec3 Motion::local_translation(int f, int j) const {
    const int s = slot_of_[static_cast<std::size_t>(j)];
    return s >= 0 ? translations_.at(f, s) : skeleton_.joint(j).offset;
}

Motion Motion::select_frames(const std::vector<int>& frames, double fps) const {
    const int J = num_joints(), T = static_cast<int>(translated_joints_.size());
    Rotations rot(static_cast<int>(frames.size()), J);
    Positions tr(static_cast<int>(frames.size()), T);
    for (std::size_t i = 0; i < frames.size(); ++i) {
        const int f = frames[i];
        if (f < 0 || f >= num_frames())
            throw InputError("motion: frame " + std::to_string(f) + " is outside 0.." +
                             std::to_string(num_frames() - 1));
        std::copy(rotations_.frame(f), rotations_.frame(f) + J, rot.frame(static_cast<int>(i)));
        std::copy(translations_.frame(f), translations_.frame(f) + T, tr.frame(static_cast<int>(i)));
    }
    return Motion(skeleton_, fps, std::move(rot), translated_joints_, std::move(tr), convention_);
}

namespace {

// Forward kinematics of frames [first, last) into pos (and rot when not null); every frame
// on its own, so ranges can run on separate threads.
void fk_frames(const Motion& motion, int first, int last, Positions& pos, Rotations* rot) {
    const int J = motion.num_joints();
    const Skeleton& sk = motion.skeleton();
    std::vector<int> parent = sk.parents();
    std::vector<Vec3> offset(static_cast<std::size_t>(J));
    std::vector<int> slot(static_cast<std::size_t>(J));
    for (int j = 0; j < J; ++j) {
        offset[static_cast<std::size_t>(j)] = sk.joint(j).offset;
        slot[static_cast<std::size_t>(j)] = motion.translation_slot(j);
    }
    // World rotations of every frame only when asked for: world_positions alone would
    // otherwise hold F × J quaternions it throws away (0.4 GB for an hour of 31 joints).
    std::vector<Quat> scratch(rot ? 0 : static_cast<std::size_t>(J));
    const Rotations& local = motion.rotations();
    const Positions& tr = motion.translations();
    for (int f = first; f < last; ++f) {
        const Quat* lq = local.frame(f);
        const Vec3* lt = tr.frame(f);
        Vec3* wp = pos.frame(f);
        Quat* wq = rot ? rot->frame(f) : scratch.data();
        for (int j = 0; j < J; ++j) {
            const std::size_t u = static_cast<std::size_t>(j);
            const Vec3 t = slot[u] >= 0 ? lt[slot[u]] : offset[u];
            const int p = parent[u];
            if (p < 0) {
                wp[j] = t;
                wq[j] = lq[j];
            } else {
                wp[j] = wp[p] + wq[p] * t;
                wq[j] = wq[p] * lq[j];
            }
        }
    }
}

}  // namespace

void forward_kinematics(const Motion& motion, Positions* positions, Rotations* rotations) {
    const int F = motion.num_frames(), J = motion.num_joints();
    Positions pos(F, J);
    Rotations rot(rotations ? F : 0, J);
    fk_frames(motion, 0, F, pos, rotations ? &rot : nullptr);
    if (positions) *positions = std::move(pos);
    if (rotations) *rotations = std::move(rot);
}

Positions world_positions(const Motion& motion) {
    Positions p;
    forward_kinematics(motion, &p, nullptr);
    return p;
}

Positions world_positions(const Motion& motion, int threads) {
    require_range("threads", threads, 0, kMaxThreads);
    Positions pos(motion.num_frames(), motion.num_joints());
    detail::parallel_chunks(motion.num_frames(), threads, 4096,
                            [&](int first, int last) { fk_frames(motion, first, last, pos, nullptr); });
    return pos;
}

Rotations world_rotations(const Motion& motion) {
    Positions p;
    Rotations r;
    forward_kinematics(motion, &p, &r);
    return r;
}

std::vector<Vec3> world_positions_at(const Motion& motion, int frame) {
    Motion one = motion.select_frames({frame}, motion.fps());
    Positions p = world_positions(one);
    return p.data;
}

double character_height(const Positions& world) {
    const int F = world.num_frames, J = world.num_joints;
    if (F == 0 || J == 0) return 0.0;
    std::vector<double> extent(static_cast<std::size_t>(F));
    for (int f = 0; f < F; ++f) {
        double lo = world.at(f, 0).y, hi = lo;
        for (int j = 1; j < J; ++j) {
            lo = std::min(lo, world.at(f, j).y);
            hi = std::max(hi, world.at(f, j).y);
        }
        extent[static_cast<std::size_t>(f)] = hi - lo;
    }
    // numpy's default (linear) percentile, so Python and C++ agree on H.
    const double pos = 0.95 * (F - 1);
    const std::size_t k = static_cast<std::size_t>(std::floor(pos));
    std::nth_element(extent.begin(), extent.begin() + static_cast<long>(k), extent.end());
    const double a = extent[k];
    if (k + 1 >= extent.size()) return a;
    const double b = *std::min_element(extent.begin() + static_cast<long>(k) + 1, extent.end());
    return a + (pos - static_cast<double>(k)) * (b - a);
}

Motion resample(const Motion& motion, double fps) {
    require_range("fps", fps, 1e-3, 1e4);
    const int F = motion.num_frames();
    if (F == 0 || fps == motion.fps()) return motion;
    // Counting frames from the duration (not F · ratio) keeps the last source frame the last
    // frame of the result when the rates divide, e.g. 30 -> 120 gives 4(F - 1) + 1 frames.
    const double ratio = motion.fps() / fps;
    const double count = std::floor((F - 1) / ratio + 1e-9) + 1.0;
    if (!(count <= static_cast<double>(BvhLimits::max_frames))) {  // before the int conversion
        std::ostringstream os;
        os << "motion: " << F << " frames at " << motion.fps() << " fps would become more than "
           << BvhLimits::max_frames << " frames at " << fps << " fps (the frame limit)";
        throw InputError(os.str());
    }
    const int out = static_cast<int>(count);
    const int J = motion.num_joints();
    const int T = static_cast<int>(motion.translated_joints().size());
    Rotations rot(out, J);
    Positions tr(out, T);
    for (int k = 0; k < out; ++k) {
        const double u = k * ratio;
        int i0 = static_cast<int>(std::floor(u + 1e-9));
        i0 = std::min(i0, F - 1);
        const double a = std::clamp(u - i0, 0.0, 1.0);
        const int i1 = std::min(i0 + 1, F - 1);
        for (int j = 0; j < J; ++j) {
            const Quat& q0 = motion.rotations().at(i0, j);
            if (a < 1e-9 || i1 == i0) {
                rot.at(k, j) = q0;
            } else {
                Quat q1 = motion.rotations().at(i1, j);
                if (glm::dot(q0, q1) < 0.0) q1 = -q1;  // shortest arc
                rot.at(k, j) = glm::normalize(glm::slerp(q0, q1, a));
            }
        }
        for (int s = 0; s < T; ++s) {
            const Vec3& t0 = motion.translations().at(i0, s);
            const Vec3& t1 = motion.translations().at(i1, s);
            tr.at(k, s) = a < 1e-9 ? t0 : t0 + (t1 - t0) * a;
        }
    }
    return Motion(motion.skeleton(), fps, std::move(rot), motion.translated_joints(),
                  std::move(tr), motion.convention());
}

static Vec3 axis_vector(int axis) {
    Vec3 v(0.0);
    v[axis] = 1.0;
    return v;
}

Quat euler_to_quat(RotationOrder order, const double degrees[3]) {
    int ax[3];
    axes_of(order, ax);
    Quat q(1.0, 0.0, 0.0, 0.0);
    for (int i = 0; i < 3; ++i)
        q = q * glm::angleAxis(glm::radians(degrees[i]), axis_vector(ax[i]));
    return q;
}

void quat_to_euler(RotationOrder order, const Quat& q, double degrees[3]) {
    // R = R_i(a) R_j(b) R_k(c) for the channel axes (i, j, k). With s = +1 for an even
    // permutation of XYZ and -1 for an odd one: sin b = s·R[i][k], tan a = -s·R[j][k] / R[k][k],
    // tan c = -s·R[i][j] / R[i][i]. GLM matrices are column-major: R[row][col] = m[col][row].
    int ax[3];
    axes_of(order, ax);
    const int i = ax[0], j = ax[1], k = ax[2];
    const double s = ((j - i + 3) % 3 == 1) ? 1.0 : -1.0;
    const Mat3 m = glm::mat3_cast(glm::normalize(q));
    auto R = [&](int row, int col) { return m[col][row]; };
    const double sb = std::clamp(s * R(i, k), -1.0, 1.0);
    double a, b, c;
    b = std::asin(sb);
    if (std::abs(sb) < 1.0 - 1e-12) {
        a = std::atan2(-s * R(j, k), R(k, k));
        c = std::atan2(-s * R(i, j), R(i, i));
    } else {
        // Gimbal lock: only a + c (or a - c) is defined; put it all in a.
        c = 0.0;
        a = std::atan2(s * R(k, j), R(j, j));
    }
    degrees[0] = glm::degrees(a);
    degrees[1] = glm::degrees(b);
    degrees[2] = glm::degrees(c);
}

}  // namespace monaca
