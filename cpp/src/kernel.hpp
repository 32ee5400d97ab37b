// The in-between engine's private kernel (distance.cpp): argument checks shared by the
// solver, the count and fast motion, and the per-joint curves through a placement, from
// which every exact D, every rebuilt trajectory and the natural spline's calibration come.
#pragma once

#include "monaca/curves.hpp"
#include "monaca/types.hpp"

#include "cubic.hpp"

#include <utility>
#include <vector>

namespace monaca {
namespace detail {

/// InputError naming `what`, the frame and the joint of the first non-finite position.
void check_finite(const Positions2D& p, const char* what);
/// SettingsError ("interval") for fewer than 2 frames or no joint; then check_finite.
void check_interval(const Positions2D& interval);
/// SettingsError ("frames") unless L is strictly increasing from 0 to N.
void check_frames(const std::vector<int>& L, int N);
/// `weights` itself, after SettingsError ("weights") for a wrong size or a negative or
/// non-finite weight; empty stays empty (every W_j = 1).
std::vector<double> checked_weights(const Positions2D& interval, const std::vector<double>& weights);
/// k_h: fastest_frame(interval) for `fastest` < 0, else `fastest` checked against [0, N]
/// (0 reads as 1: frame 0's speed is frame 1's).
int checked_fastest(const Positions2D& interval, int fastest);
/// The segment containing step k_h: L_s < k_h ≤ L_{s+1}.
int segment_of(const std::vector<int>& L, int kh);

/// D from per-joint segment lengths (lengths[j·m + s]) and weights W (empty = all 1), as
/// segment_distances documents it (joints left out when W_j = 0 or their total ≤ 1e-12).
std::vector<double> distances_from_lengths(const std::vector<double>& lengths, const std::vector<double>& W,
                                           int joints, int segments);

/// Per joint, the first joint whose whole trajectory is the same to the bit (itself when
/// none): BVH zero-offset joints (CMU's 31 joints are 21 distinct trajectories) share one
/// curve, so the solver's tables and the exact D compute each trajectory once.
std::vector<int> first_identical_joint(const Positions2D& p);

/// The curves of one interval's joints through chosen frames (Algorithm 1's "purified"
/// curves, paper §5.1). Holds its work space, so the count's many rebuilds allocate nothing.
class JointCurves {
public:
    /// `identical`: first_identical_joint(interval) when the caller has it (empty: computed
    /// when first needed).
    JointCurves(const Positions2D& interval, CurveType curve, std::vector<int> identical = {})
        : p_(interval), curve_(curve), first_(std::move(identical)) {}

    CurveType curve() const { return curve_; }
    int joints() const { return p_.num_joints; }
    /// ℓ_j(s) of every joint with W_j > 0 (others 0), lengths[j·m + s], m = frames − 1.
    void lengths(const std::vector<int>& frames, const std::vector<double>& W, std::vector<double>& out);
    /// D of `frames` (segment_distances without its checks).
    std::vector<double> distances(const std::vector<int>& frames, const std::vector<double>& W);
    /// The curves sampled at every frame 0..N (rebuild_trajectories without its checks).
    void rebuild(const std::vector<int>& frames, Positions2D& out);
    /// The natural cubic spline's second derivatives of joint j at the knots `frames`.
    void second_derivatives(const std::vector<int>& frames, int joint, std::vector<Vec2>& M);

private:
    void build(const std::vector<int>& frames, int joint);

    const Positions2D& p_;
    CurveType curve_;
    std::vector<double> knots_;
    std::vector<Vec2> points_;
    std::vector<Cubic<Vec2>> cubics_;
    CubicScratch<Vec2> scratch_;
    std::vector<int> first_;     // first_identical_joint(p_), when lengths() first needs it
    std::vector<int> computed_;  // per first joint: the joint whose lengths were computed
    // The last lengths() call: its frames, weights and result.
    std::vector<int> last_frames_;
    std::vector<double> last_weights_, last_lengths_;
};

}  // namespace detail
}  // namespace monaca
