// Cuts across viewpoints (paper §5.5, Algorithm 3; spec §3.3): one camera per run of key
// intervals, cameras kept on one side of the imaginary line, adjacent cameras at least 30°
// apart, every cut at least τ seconds long. One cut with one camera is the degenerate case.
#pragma once

#include "monaca/roles.hpp"
#include "monaca/types.hpp"
#include "monaca/view.hpp"

#include <vector>

namespace monaca {

/// Settings of the cut planner (spec §3.3).
struct CutSettings {
    /// Cuts on/off. Off: one cut over the whole clip whose view is Eq. (1) over the clip.
    bool enabled = true;
    /// Adjacent cuts whose views differ by less than this many degrees are merged: a smaller
    /// change of camera angle reads as a jump cut, not a new shot (§5.5, after [33]).
    /// Range [0, 180]; 0 merges only identical views.
    double min_angle_deg = 30.0;
    /// τ, the shortest a cut may be on screen, in seconds (§5.5; the paper gives no value).
    /// Decision: 1 s — key intervals of a typical capture are 0.3–1 s, so a cut holds at
    /// least one to three of them, and an anime action cut is rarely shorter. Range [0, 3600];
    /// 0 keeps every cut the angle rule leaves.
    double min_duration = 1.0;

    /// Throws SettingsError naming "cuts.min_angle_deg" or "cuts.min_duration" and the range.
    void validate() const;
};

/// The imaginary line (§5.5): the character's dominant line of sight, a vertical plane
/// through the root along the mean face direction. Cameras stay on the `camera_side` of it.
struct ImaginaryLine {
    Vec3 direction{0.0, 0.0, 1.0};    // unit horizontal: normalized mean of the face directions
    Vec3 camera_side{1.0, 0.0, 0.0};  // unit horizontal normal of the plane, toward the cameras
};

/// The imaginary line of a clip. `direction` = normalized Σ_k f_k (the first frame's f when
/// the face directions cancel out, e.g. a clip of whole turns). The side: the per-frame
/// optimal views V(k, k) = candidates[k] vote, each by its signed distance from the plane
/// weighted as in Eq. (1), a_k · S_3D(k) (a_k alone when the clip is still):
/// side = sign Σ_k a_k S_k (candidate_k · s), s = Y × direction (the character's left); a tie
/// takes the character's left. Throws as optimal_view for bad speed.
ImaginaryLine imaginary_line(const ViewAnalysis& analysis, const std::vector<double>& speed);

/// A view on the wrong side of the line mirrored across its plane (spec: "mirrored across
/// it"): v − 2 (v · s) s. Mirroring keeps the view's front/back component, so a view that
/// showed the face front still does. A view on the plane or on the camera side is returned
/// unchanged.
Vec3 keep_camera_side(const Vec3& view, const ImaginaryLine& line);

/// One cut as planned on the source frames: a run of key intervals shown by one camera.
/// (Named apart from the schedule's `Cut`, which is the same cut on the output frames.)
struct PlannedCut {
    /// Source frames shown: from the cut's first key to the frame before the next cut's
    /// first key (the last cut: to the clip's last frame). The cuts tile [0, F − 1].
    FrameRange frames;
    /// The key intervals covered, as indices into the interval list [k_i, k_{i+1}].
    FrameRange intervals;
    /// Unit horizontal direction from the character toward the camera.
    Vec3 view{0.0, 0.0, 1.0};
    Camera camera;
    /// Duration on screen in seconds, frames.length() / fps.
    double duration = 0.0;
};

struct CutPlan {
    std::vector<PlannedCut> cuts;
    ImaginaryLine line;
};

/// Angle between two views in degrees, in [0, 180].
double view_angle_deg(const Vec3& a, const Vec3& b);

/// Algorithm 3 (§5.5) on an analysed clip.
///
/// Key intervals: [k_i, k_{i+1}] for the sorted key pose frames `keyposes`, with frames 0
/// and F − 1 added when missing so that the cuts cover the clip. Each interval's view is
/// Eq. (1) over [k_i, k_{i+1}] (inclusive, as the paper's VIEWPOINT(L[i], L[i+1])), kept on
/// the camera side of the imaginary line. Then, until neither rule applies:
///   1. while two adjacent views differ by < min_angle_deg, the pair with the smallest
///      difference merges (among exactly equal differences, as identical poses give, the
///      pair showing fewer frames, then the earliest: merges stay balanced) and its view is
///      recomputed by Eq. (1) over the merged range;
///   2. while a cut is shorter than τ (min_duration), the shortest (the earliest of equals)
///      merges with its shorter neighbour (the following one on a tie) and its view is
///      recomputed.
/// Deviation from the paper's pseudo-code (decision): there the two loops run once each, so
/// a merge for length can leave two adjacent views closer than 30°; here rule 1 is applied
/// again after every merge of rule 2, which guarantees both rules at the end. Every merge
/// removes a cut, so there are at most (intervals − 1) merges.
/// When one cut remains (or `settings.enabled` is false) its view is Eq. (1) over the whole
/// clip, not mirrored: the imaginary line only keeps cameras consistent with each other.
/// Each cut's camera is fit_camera over the frames it shows.
///
/// Cost: O(F log F) for the per-interval views; the pair (the cut) each rule picks comes from
/// a heap, O(log K) per merge instead of a scan of all K; a merge costs about
/// O(smaller side · log F) plus a branch and bound over the merged range's candidates
/// (RangeView), so that one cut absorbing its neighbours one at a time is no longer
/// O(K · F). Measured on the longest shared clip concatenated to 100k / 200k / 400k frames
/// (593 / 1185 / 2372 keys, all merging into one cut), the views analysed: 54 / 130 / 271 ms,
/// against 89 / 355 / 1591 ms with the former re-merge and re-sweep of the whole range at
/// every merge. The cuts and cameras are those of the straightforward loops
/// (tests/cpp/test_cuts.cpp keeps them as the reference).
///
/// Throws SettingsError for bad settings, fps <= 0, a non-positive height or key frames that
/// are not strictly increasing inside [0, F − 1] ("keyposes"); InputError for bad speed.
CutPlan plan_cuts(const Positions& world, const RoleMap& roles, const ViewAnalysis& analysis,
                  const std::vector<double>& speed, const std::vector<int>& keyposes, double fps,
                  double height, const CutSettings& settings = {},
                  const ViewSettings& view_settings = {});

/// As above, analysing the clip first (analyse_views with the given face directions, or
/// the default ones when empty).
CutPlan plan_cuts(const Positions& world, const RoleMap& roles, const std::vector<double>& speed,
                  const std::vector<int>& keyposes, double fps, double height,
                  const CutSettings& settings = {}, const ViewSettings& view_settings = {},
                  const std::vector<Vec3>& face_directions = {});

/// The plan for a camera given by the caller (a host camera, spec §3.2): one cut over the
/// whole clip with the camera used as is; `view` is its horizontal direction from the target
/// toward the camera (+Z for a camera straight above or below). `line` is left at its
/// default (no other camera to stay consistent with). Throws SettingsError for a bad camera,
/// fps or keyposes.
CutPlan single_camera_plan(const Camera& camera, int num_frames,
                           const std::vector<int>& keyposes, double fps);

/// One cut of a host's own cut plan ("cuts.plan", paper §6 (D): the artist picks the shots):
/// its camera, used as is, from the key pose nearest `first_frame` (a working-rate source
/// frame; of two equally near keys the earlier) to the next host cut's key pose. A cut
/// changes camera only at a key pose, as the automatic cuts do (Algorithm 3 cuts between
/// key intervals), so a host's frame is moved to the nearest one.
struct HostCut {
    int first_frame = 0;
    Camera camera;
};

/// The key interval each host cut starts at: its nearest key pose's, the first cut's 0
/// whatever its frame (it also shows the frames before). `plan` is not empty, its frames
/// strictly increasing; `keyposes` strictly increasing, at least two. Throws
/// SettingsError("cuts.plan[c]") when cut c's nearest key is an earlier cut's or the clip's
/// last (it would show nothing), naming the frames and the key.
std::vector<int> host_cut_starts(const std::vector<HostCut>& plan, const std::vector<int>& keyposes);

/// The plan for cameras given by the caller: key interval i (of `keyposes` as plan_cuts
/// reads them, frames 0 and F − 1 added when missing) shown by
/// cameras[camera_of_interval[i]] as is, each run of intervals with one camera one cut;
/// single_camera_plan is the case of one camera. `line` is left at its default. Throws
/// SettingsError for a bad camera, fps or keyposes, or a camera index per interval that is
/// missing or out of range.
CutPlan fixed_camera_plan(const std::vector<Camera>& cameras, const std::vector<int>& camera_of_interval,
                          int num_frames, const std::vector<int>& keyposes, double fps);

}  // namespace monaca
