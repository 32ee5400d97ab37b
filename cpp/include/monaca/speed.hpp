// The speed distribution of a motion (spec §3.1, paper §4.1): per-joint displacement, the
// per-frame sigmoid joint weighting, the weighted speed S(k), its zero-phase Gaussian
// low-pass, and the guard against the synthetic T-pose first frame of the CMU conversions.
// Everything works on world (or projected) positions, so it does not depend on how the
// motion was read.
#pragma once

#include "monaca/types.hpp"

#include <vector>

namespace monaca {

/// A frames × joints table of scalars (displacements), same layout as Positions.
using JointScalars = FrameJointArray<double>;

/// d_j(k) = |x_j(k) − x_j(k−1)| for k ≥ 1 and d_j(0) := d_j(1) (spec §3.1); a single frame
/// gives zeros. Throws InputError naming the frame and joint of a non-finite position.
JointScalars joint_displacements(const Positions& positions);
/// The same on projected 2D positions (used for in-betweens, spec §3.4–3.5).
JointScalars joint_displacements(const Positions2D& positions);

/// S(k) = fps · Σ_j w_j d_j / Σ_j w_j with w_j = 1 / (1 + e^(−z_j)) and
/// z_j = (d_j − mean_j d) / (std_j d + ε), mean and (population) standard deviation taken
/// over the joints of frame k (spec §3.1): a weighted mean joint speed in units per second,
/// in which a frame where only one limb moves still registers (paper §4.1).
/// Decision: ε is relative, 1e-12 · mean_j d, so the weighting is the same in any unit;
/// when every joint moves the same distance (std = 0) all weights are ½ and S is the plain
/// mean speed. Throws InputError if fps is not positive and finite.
std::vector<double> weighted_speed(const JointScalars& displacements, double fps);

/// weighted_speed(joint_displacements(positions), fps).
std::vector<double> speed_distribution(const Positions& positions, double fps);
std::vector<double> speed_distribution(const Positions2D& positions, double fps);

/// How the Gaussian low-pass extends a signal past its ends.
enum class EdgeMode {
    Reflect,  ///< d c b a | a b c d | d c b a  (scipy.ndimage mode "reflect")
    Nearest,  ///< a a a a | a b c d | d d d d  (scipy.ndimage mode "nearest")
};
const char* to_string(EdgeMode mode);

/// Zero-phase Gaussian low-pass of a signal sampled at `fps` (spec §3.1 decision), with the
/// standard deviation `sigma` given in seconds (the user's "filter strength"); sigma = 0
/// returns the signal unchanged. The kernel is truncated at 4 σ: radius
/// r = floor(4 · σ · fps + 0.5) frames, weights exp(−i² / 2(σ·fps)²) normalised over
/// [−r, r] — the same kernel as scipy.ndimage.gaussian_filter1d(truncate=4), which the
/// Python tests use as oracle, for kernels longer than the signal too. O(F · min(r, F)).
/// Throws SettingsError("sigma") for a negative or non-finite sigma or one whose radius
/// exceeds 1e7 frames, and InputError for a bad fps.
std::vector<double> gaussian_lowpass(const std::vector<double>& signal, double sigma,
                                     double fps, EdgeMode edge = EdgeMode::Reflect);

/// Settings of the synthetic T-pose guard.
struct TposeGuardSettings {
    /// Off: frame 0 is always used.
    bool enabled = true;
    /// The spike S(1) must exceed `ratio` times the 95th percentile of S over frames 2..F−1
    /// (range [2, 1e6], default 10).
    double ratio = 10.0;

    void validate() const;  ///< throws SettingsError("keyposes.tpose_ratio")
};

/// What the guard measured, so callers can report it ("frame 0 excluded: synthetic T-pose,
/// speed spike 58× the clip's 95th percentile").
struct TposeCheck {
    int first_usable_frame = 0;  ///< 1 when frame 0 is a synthetic T-pose, else 0
    double spike = 0.0;          ///< S(1) (S(0) equals it by the d_j(0) := d_j(1) rule)
    double reference = 0.0;      ///< the 95th percentile of S over frames 2..F−1
    double rest_max = 0.0;       ///< the maximum of S over frames 2..F−1
    double rest_p99 = 0.0;       ///< the 99th percentile of S over frames 2..F−1
    double ratio = 0.0;          ///< spike / reference (infinity when reference is 0)
};

/// Detects the synthetic T-pose that the CMU MotionBuilder-friendly conversions put at
/// frame 0 (spec §3.1; ../shared/mocap/README.md): the jump from the T-pose to the first
/// captured pose happens within one frame, so S(1) is a spike far above anything the
/// captured motion reaches. Rule (decision): frame 0 is synthetic when
///     S(1) > ratio · P95(S[2..F−1])   and   S(1) > 2 · P99(S[2..F−1])   and   S(1) > 0,
/// with ratio = 10 by default. The 95th percentile rather than the median keeps a clip that
/// starts from rest and then moves fast from firing; the second condition keeps a genuine
/// fast start (a clip that begins mid-throw) from firing, since captured motion never
/// doubles its own top speed in its first frame. The 99th percentile, not the maximum
/// (issue 16): a glitch frame or a spliced take's seam later in the clip sets the maximum
/// (05_02 written twice into one file kept its T-pose frame 0). Measured on ../shared/mocap: on the three
/// CMU files with a T-pose (05_02, 05_13, 06_14) S(1) is 23–51× the percentile and 16–35×
/// the maximum of the rest; on the eight other clips it is at most 1.0× the percentile
/// (tests/python/test_analysis_mocap.py checks both sides). Clips with fewer than 4 frames are
/// never judged (too little to compare with) and return 0.
/// `speed` is S as computed by weighted_speed on the whole clip.
TposeCheck detect_tpose_frame(const std::vector<double>& speed,
                              const TposeGuardSettings& settings = {});

/// Linear-interpolated percentile (numpy's default method) of values, p in [0, 100].
/// Returns 0 for an empty input. Shared by the guard and the contact heights.
double percentile(std::vector<double> values, double p);

}  // namespace monaca
