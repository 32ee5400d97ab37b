// The three baselines the paper compares MoNACA against (spec §4; paper §2.2, §2.3, §7.1):
// uniform downsampling (DS), Morishima et al. 2007 [15, 16] and Roberts et al. 2018
// "Salient Poses" [9]. The paper runs every method with MoNACA's key poses and the same
// in-between counts, so each baseline here chooses the n in-betweens of ONE key interval
// [first, last] with both keys fixed; Roberts' method is also callable on a whole clip
// with a keyframe count, as its released code is, so it can be checked against that code.
//
// Frame numbers in and out are absolute frames of the array passed in (not local to the
// interval, unlike partition.hpp): a caller passes the whole clip and the interval's keys.
#pragma once

#include "monaca/types.hpp"

#include <cstddef>
#include <string>
#include <vector>

namespace monaca {

/// A read-only frames × joints × dim array of per-frame points, frame-major and C-ordered:
/// coordinate c of joint j at frame f is data[(f · num_joints + j) · dim + c]. This is the
/// layout of Positions (dim 3), Positions2D (dim 2) and of a C-contiguous numpy (F, J, dim)
/// array, so every baseline runs on 3D world positions or on a camera projection alike.
struct PoseView {
    const double* data = nullptr;
    int num_frames = 0;
    int num_joints = 0;
    int dim = 0;

    /// Doubles per frame (J · dim).
    int frame_size() const { return num_joints * dim; }
    const double* frame(int f) const {
        return data + static_cast<std::size_t>(f) * static_cast<std::size_t>(frame_size());
    }
};
/// Views over the library's position arrays (no copy; the array must outlive the view).
PoseView pose_view(const Positions& positions);
PoseView pose_view(const Positions2D& positions);

/// A baseline's choice for one interval (or a whole clip).
struct BaselineSelection {
    /// Chosen frames, both ends included, strictly increasing: first, the in-betweens, last.
    std::vector<int> frames;
    /// The optimized quantity of `frames`: Morishima's sum of pose distances (maximized), or
    /// Roberts' error (minimized; see RobertsOptions), evaluated directly on the input.
    double objective = 0.0;
    /// The in-betweens alone (frames without the two ends).
    std::vector<int> inbetweens() const {
        return frames.size() < 2 ? std::vector<int>{}
                                 : std::vector<int>(frames.begin() + 1, frames.end() - 1);
    }
};

// ---------------------------------------------------------------------------------------
// DS: uniform downsampling.

/// The `count` in-betweens of [first, last] spread evenly by time: in-between i (1..count)
/// is the frame nearest first + i·(last − first)/(count + 1), halves rounded up. They are
/// distinct and strictly inside, and consecutive gaps (ends included) differ by at most one
/// frame. Only the in-betweens are returned (not the two ends). O(count).
/// Throws SettingsError for first < 0, last ≤ first ("last"), or count outside
/// [0, last − first − 1] ("count").
std::vector<int> downsample_frames(int first, int last, int count);

// ---------------------------------------------------------------------------------------
// Morishima et al. 2007 (MoCaToon) [15], [16].
//
// Reading (decision). MoNACA's paper §2.3 describes [15, 16] as choosing, by dynamic
// programming, the in-between poses that maximize the sum of the distances between
// consecutive chosen poses (the keys included), to avoid the stutter of slow parts; the pose
// distance itself is not spelled out there. Decision: the distance of poses a and b is the
// sum over joints of the Euclidean distance of the joint's points,
//     d(a, b) = Σ_j |x_j(a) − x_j(b)|,
// in whatever space the caller passes (3D world positions for MoCaToon, which works on the
// captured poses without a camera; or a 2D projection). [16]'s eased interpolation of long
// intervals is an output-timing device, not part of the selection, and is not done here.

/// Frames allowed in one Morishima call (last − first + 1): the programme costs
/// O(L²·J·dim + n·L·(L − n)) time and O(n·(L − n)) memory, so longer windows are refused.
constexpr int kMorishimaMaxFrames = 8192;

/// d(a, b) above. Throws SettingsError ("a", "b") for frames outside the array.
double morishima_pose_distance(const PoseView& poses, int a, int b);

/// Σ d over consecutive frames of `frames` (any length ≥ 1; 0 for one frame).
double morishima_objective(const PoseView& poses, const std::vector<int>& frames);

/// The `count` in-betweens of [first, last] maximizing Σ d(L_s, L_{s+1}) over the
/// count + 1 segments (L_0 = first, L_{count+1} = last), by exact dynamic programming:
///   V(1, e) = d(first, e),  V(m, e) = max_{k<e} V(m−1, k) + d(k, e),
/// answer V(count + 1, last). The distances are computed one column (fixed e) at a time,
/// so no L×L table is kept. On ties the smallest k wins (the earliest frames).
/// Throws SettingsError ("first", "last", "count", "poses") for a bad range or count
/// (count ≤ last − first − 1), an empty pose array, or more than kMorishimaMaxFrames frames;
/// InputError naming the frame and joint of a non-finite value inside [first, last].
BaselineSelection morishima_inbetweens(const PoseView& poses, int first, int last, int count);

// ---------------------------------------------------------------------------------------
// Roberts et al. 2018, "Salient Poses" [9], as the released code does it.
//
// Sources read (richard-roberts' code, stored in the adamjrbaker/SalientPosesMaya mirror and
// richard-roberts/KeyframeSelection):
// - The point of frame f is (f, x_0, y_0, z_0, x_1, …): the frame NUMBER itself, not
//   normalized, then the world xyz of every joint (SalientPosesMaya scripts/salient_api.py,
//   get_animation_data: `anim_data += [float(i)]` then worldMatrix[12:15] per object;
//   src/AnalysisNode.cpp getAnim: `anim[frameIndex * nD] = 1.0f * (start + frameIndex)`,
//   nDimensions = 1 + 3·joints; KeyframeSelection src/animation/frame.py as_point:
//   `[self.time] + thing.as_point()`, with integer times read from the CSV).
// - err(i, j) = the largest distance of a point k, i < k < j, from the infinite LINE through
//   points i and j — the projection ratio is not clamped to [0, 1], so it is not a segment
//   distance (src/kernel.cl perpendicular_distance and max_distance_to_polyline;
//   src/ErrorTable.cpp indexAndErrorViaMaxPerpDistToLine; KeyframeSelection
//   src/analysis/error_table_library.py max_point_to_line_distance). err = 0 when j = i + 1.
//   A zero-length chord (their 999999999 sentinel) cannot occur: the frame coordinates of
//   i and j differ.
// - The selection minimizes the MAXIMUM segment error (src/Selector.cpp Selector::next and
//   errorForSelection; KeyframeSelection src/selection/salient.py find_best_selection):
//     E(2 keys, e) = err(first, e),  E(m, e) = min_{k<e} max(E(m−1, k), err(k, e)),
//   with k ascending and a strict "<", so on ties the smallest k wins — kept here.
// The sum-of-squared-errors variant (option): err_sse(i, j) = Σ_{i<k<j} dist(k, line ij)²
// and E(m, e) = min_k E(m−1, k) + err_sse(k, e): the total squared reconstruction error of
// the chords (what the spec calls the SSE variant; their ErrorTable::usingCurveBasedError,
// a sampled cubic fit, is a different error and is not reproduced).
// The released C++/OpenCL code computes in float32, the Python reference in float64; this
// one computes in float64.

/// Which error the Roberts baseline minimizes.
enum class RobertsError {
    /// Minimax of the largest point-to-line distance per segment (the released code).
    MaxLineDistance,
    /// Minimum of the total squared point-to-line distance (the SSE variant).
    SumSquaredLineDistance,
};
/// "max", "sse": the names the bindings and settings use.
const char* to_string(RobertsError error);
/// The inverse of to_string; throws SettingsError naming `parameter` for an unknown name.
RobertsError roberts_error_from_string(const std::string& name,
                                       const char* parameter = "roberts.error");

/// How the Roberts baseline builds its error table (the selection is the same either way;
/// tests compare them).
enum class RobertsTable {
    /// Only the spans the programme can use, every point-to-line distance in O(1) from a Gram
    /// matrix (roberts_error_table): O(L²·J·dim + L³). The default, what the pipeline runs.
    Gram,
    /// As the released code (ErrorTable.cpp, kernel.cl; error_table_library.py): err(i, j)
    /// for every pair of the window, each point by point (roberts_segment_error):
    /// O(L³·J·dim), the cost the paper's §7 times ("2 ポーズ間の近似コストを全フレーム数 L に
    /// 対して算出するため O(L³)"). For comparing run times with the method as published.
    Direct,
};
/// "gram", "direct".
const char* to_string(RobertsTable table);
/// The inverse of to_string; throws SettingsError naming `parameter` for an unknown name.
RobertsTable roberts_table_from_string(const std::string& name, const char* parameter = "roberts.table");

struct RobertsOptions {
    RobertsError error = RobertsError::MaxLineDistance;
    RobertsTable table = RobertsTable::Gram;
    /// The frame coordinate of a point is time_scale · frame. 1 = the released code: the
    /// raw frame number, added to positions in the file's units (so how much time counts
    /// depends on the unit and the frame rate, as in their code). Range [1e-6, 1e6].
    double time_scale = 1.0;
    /// Throws SettingsError naming "roberts.time_scale", "roberts.error" or "roberts.table".
    void validate() const;
};

/// Frames allowed in one Roberts call (last − first + 1): its error table costs O(L³) time
/// and one L×L table of doubles (128 MiB at this limit), so longer windows are refused.
constexpr int kRobertsMaxFrames = 4096;

/// err(i, j) (or err_sse) computed directly, point by point, as the reference does: O((j−i)·J·dim).
/// For any i < j; 0 when j = i + 1. Throws SettingsError ("i", "j") for frames outside the
/// array or j ≤ i.
double roberts_segment_error(const PoseView& points, int i, int j,
                             const RobertsOptions& options = {});

/// The error of a whole selection: max over consecutive pairs of err (MaxLineDistance) or
/// the sum of err_sse (SumSquaredLineDistance); `frames` strictly increasing, ≥ 2 of them.
/// This is the "Roberts chord error" of any schedule. Throws SettingsError ("frames").
double roberts_selection_error(const PoseView& points, const std::vector<int>& frames,
                               const RobertsOptions& options = {});

/// The error table of [first, last] as the dynamic programme uses it: element
/// (i − first)·L + (j − first) is err(i, j) (or err_sse) for first ≤ i < j ≤ last, and 0 on
/// and below the diagonal (L = last − first + 1). Computed in O(L²·J·dim + L³): a Gram
/// matrix of the mean-centred joint coordinates gives every point-to-line distance in O(1),
///   dist(k, line ij)² = |u_k|² − (u_k·u_j)²/|u_j|²,  u_p = point_p − point_i,
/// with the frame coordinate's part of each product added exactly. It agrees with
/// roberts_segment_error to about 1e-16 · Σ|x − mean|² in the squared distance (tests compare
/// them). With options.table Direct, every entry is roberts_segment_error's (O(L³·J·dim)).
/// Throws like roberts_inbetweens.
std::vector<double> roberts_error_table(const PoseView& points, int first, int last,
                                        const RobertsOptions& options = {});

/// The `count` in-betweens of [first, last] minimizing the selection error (see above) with
/// both ends fixed: what the pipeline uses per key interval. O(L²·J·dim + L³ + count·L²)
/// (options.table Gram; Direct: O(L³·J·dim + count·L²)).
/// `objective` is roberts_selection_error of the result (direct evaluation).
/// Throws SettingsError ("first", "last", "count", "points") for a bad range or count
/// (count ≤ last − first − 1), an empty array or more than kRobertsMaxFrames frames, and for
/// bad options; InputError naming the frame and joint of a non-finite value.
BaselineSelection roberts_inbetweens(const PoseView& points, int first, int last, int count,
                                     const RobertsOptions& options = {});

/// Roberts on a whole clip with `num_keyframes` keyframes (first and last frame included),
/// as the released code is called: roberts_inbetweens(points, 0, F − 1, num_keyframes − 2).
/// Throws SettingsError ("num_keyframes") outside [2, F].
BaselineSelection roberts_keyframes(const PoseView& points, int num_keyframes,
                                    const RobertsOptions& options = {});

}  // namespace monaca
