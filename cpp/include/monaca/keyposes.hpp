// Key pose ("genga") selection from the speed distribution (spec §3.1, paper §4.1, §6 (C)):
// candidates are the local minima of the low-passed speed, ranked once by the depth of their
// valley, and accepted greedily in that order when they keep a minimum separation from the
// keys already accepted. The first and last (usable) frames and the user's fixed keys are
// always keys.
//
// Because the ranking is computed once and the greedy only ever adds, the selection for N
// automatic keys is exactly the first N of one acceptance order: asking for one more key
// adds one and moves none, asking for one fewer removes the weakest and moves none, and more
// N always gives a superset of fewer N. `KeyposeCandidate::rank` exposes that order, so a UI
// slider on N needs no recomputation.
#pragma once

#include "monaca/speed.hpp"
#include "monaca/types.hpp"

#include <string>
#include <vector>

namespace monaca {

/// The percentile of S that the robust speed range clips at (KeyposeResult::speed_range).
/// 99 (decision): a clip of 1000 frames may hold 10 glitch frames before they reach it; on
/// the shared takes the robust range is 0.97–1.0 of the plain one.
constexpr double kSpeedRangePercentile = 99.0;

/// Settings of key pose selection. Times are in seconds so the same values work at any fps.
struct KeyposeSettings {
    /// σ of the zero-phase Gaussian low-pass of S (the user's "filter strength", paper §6 (C));
    /// 0 = no filter. Range [0, 2] s. Default 0.05 s (6 frames at 120 fps): removes the
    /// frame-to-frame capture jitter that would otherwise make every wiggle a candidate
    /// (05_02 has 19 candidates at 0.05 s, 33 at 0.03 s), while the shallow step dips of a
    /// walk survive (dataset-2_walk keeps its 10 step keys at 0.05 s, 5 are left at 0.08 s).
    double filter_sigma = 0.05;
    /// Half-width W of the time window in which a candidate's valley depth is measured
    /// (see valley_depth). Range [0.01, 10] s. Default 1.0 s: long enough to reach the peaks
    /// on both sides of a hold between two actions (the slash clip holds still for about
    /// 1 s between its cuts; with 0.5 s its deepest stop scored 0.06 instead of 0.70), and
    /// of a walk's double-support dip (steps 0.5–0.6 s apart).
    double window = 1.0;
    /// Minimum distance between an automatic key and every other key (first, last, fixed,
    /// other automatic ones), in seconds; at least one frame. Range [0, 10] s.
    /// Default 0.25 s: "two koma at fps_out" (spec §3.1) read as two drawings at the default
    /// 3-koma timing at 24 fps (2 × 3 / 24 s), so that every key interval has room on the
    /// koma grid for its key and at least one more drawing and none collapses when keys are
    /// snapped to the grid (spec §3.7). The literal reading, 2 frames at 24 fps, would let an
    /// interval shorter than one 3-koma hold through.
    double min_separation = 0.25;
    /// Number N of automatic key poses (besides first, last and fixed keys); −1 = automatic:
    /// every candidate whose relative strength is at least `depth_threshold`. Fewer are
    /// returned when the separation leaves fewer candidates. Range [−1, 1000000].
    int count = -1;
    /// For count = −1: the minimum relative strength, i.e. the valley depth divided by the
    /// robust range of the filtered speed over the usable frames (KeyposeResult::speed_range:
    /// S clipped at its 99th percentile, then low-passed; max − min). A valley that goes from
    /// the clip's top speed down to its lowest has relative strength 1. Range [0, 1].
    /// Default 0.03 (decision, see select_keyposes).
    double depth_threshold = 0.03;
    /// How the low-pass extends the speed past the clip's ends.
    EdgeMode filter_edge = EdgeMode::Reflect;
    /// The synthetic T-pose guard (speed.hpp).
    TposeGuardSettings tpose;

    /// Throws SettingsError naming the parameter ("keyposes.filter_sigma", …) and its range.
    void validate() const;
};

/// A local minimum of the filtered speed.
struct KeyposeCandidate {
    int frame = 0;
    /// Valley depth in speed units (units/s), with windows shrunk before fixed keys.
    double strength = 0.0;
    /// strength / (max − min of the filtered speed over the usable frames), in [0, 1].
    double relative_strength = 0.0;
    /// Position in the greedy acceptance order (0 = accepted first, the strongest), or −1
    /// when the candidate is never accepted because a stronger key is too close. The
    /// selection for N automatic keys is exactly the candidates with 0 ≤ rank < N.
    int rank = -1;
    /// Whether it is one of the returned key poses.
    bool selected = false;
};

struct KeyposeResult {
    /// Every key pose, strictly increasing: the first usable frame, the last frame, the fixed
    /// keys and the automatic ones.
    std::vector<int> keyposes;
    /// The automatic key poses in acceptance order (strongest first).
    std::vector<int> automatic;
    /// The fixed (user) key poses as used: sorted, duplicates removed.
    std::vector<int> fixed;
    /// Every candidate, in frame order.
    std::vector<KeyposeCandidate> candidates;
    /// S(k) of every frame. Frames before the first usable one hold the value of the first
    /// usable frame: S is computed as if the clip began there (d_j(first) := d_j(first+1)).
    std::vector<double> speed;
    /// The low-passed S, filtered over the usable frames only (so the T-pose spike does not
    /// bleed into it); frames before the first usable one hold its first value.
    std::vector<double> filtered_speed;
    /// The reference of relative_strength, a robust range (issue 16): max − min of the
    /// low-passed S after S is clipped at its kSpeedRangePercentile-th percentile over the
    /// usable frames, so that a glitch frame cannot set it (its low-passed bump would be the
    /// clip's top speed). The plain range of filtered_speed when the clipped one is 0.
    double speed_range = 0.0;
    /// 1 when frame 0 was excluded as a synthetic T-pose, else 0.
    int first_usable_frame = 0;
    /// What the T-pose guard measured, for the notice to the user.
    TposeCheck tpose;
    /// The number N of automatic keys that `count` (or the threshold rule) asked for and the
    /// separation allowed, i.e. automatic.size().
    int automatic_count = 0;
    /// The window half-width and the separation in frames, as used.
    int window_frames = 0;
    int min_separation_frames = 0;
};

/// Key poses of a clip from its world positions (F × J, any unit, Y up is not needed):
/// S = speed_distribution(positions, fps), then select_keyposes_from_speed.
///
/// Automatic count (count = −1, decision): every candidate whose valley depth is at least
/// 3% of the clip's (robust) speed range (speed_range), i.e. N is read off the
/// valley depths. The clip's range, not the speed around the valley, is the reference so
/// that the wiggles of a near-still stretch (deep next to their tiny neighbours, shallow
/// against the clip) stay out while the slow-downs of the motion get in. The value is set
/// by walks: whole-body speed only dips 5–10% at each double support, and a walk that
/// starts from standing (dataset-2_walk) has its step dips at 3.4–8% of its range. Measured
/// on the eleven shared clips (tests/python/test_analysis_mocap.py lists N per clip): one
/// key per step on the three walks (0.50–0.57 s apart), a key every 0.28–2 s on the dance,
/// throw, punch, slash and swordplay clips; the weakest selected candidate scores 0.033–0.22
/// and the strongest rejected one 0.000–0.029, so the margins are thin on two clips
/// (dataset-2_walk 0.034 / 0.026, 05_13 0.033 / 0.025): a start for the user's N, which
/// the paper expects to be tuned per clip (§6 (C)).
///
/// `fixed` are user key poses (any order, duplicates allowed): they are always keys, may be
/// closer than the separation, and a candidate whose window reaches one has that side of its
/// window shrunk to stop just before it, with its strength recomputed (paper §4.1), so it
/// loses priority near a user key. A candidate at a fixed key is dropped (it is a key).
/// Throws SettingsError ("keyposes.*") for invalid settings or a fixed key outside
/// [first usable frame, F − 1], InputError for bad positions or fps. F = 0 gives an empty
/// result.
KeyposeResult select_keyposes(const Positions& positions, double fps,
                              const KeyposeSettings& settings = {},
                              const std::vector<int>& fixed = {});

/// The same from a precomputed S (e.g. from projected positions, or for tests). The T-pose
/// guard runs on `speed` as given.
KeyposeResult select_keyposes_from_speed(const std::vector<double>& speed, double fps,
                                         const KeyposeSettings& settings = {},
                                         const std::vector<int>& fixed = {});

/// Local minima of `s` strictly inside [lo, hi] (frames lo and hi are keys anyway, so a
/// minimum at an end is not a candidate). A plateau — a run of values equal within
/// `tolerance` — whose neighbours on both sides are higher counts once, at its centre
/// (the lower middle frame for an even length). Linear in hi − lo.
std::vector<int> local_minima(const std::vector<double>& s, int lo, int hi, double tolerance);

/// Valley depth ("strength") of frame k, searched within a ±window frames around k and
/// within [lo, hi]: on each side, the highest value of s before s drops below s(k) again
/// (or the search ends), and strength = min(left, right) − s(k) — the topographic
/// prominence of the valley, as scipy.signal.peak_prominences(−s, wlen=2·window+1) gives.
/// Decision, refining the spec's reading min(max s on [k−W, k], max s on [k, k+W]) − s(k):
/// with that reading every minimum inside one valley scores the full depth of the valley
/// (on the shared slash clip a jitter minimum 12 frames from the real stop of a hold
/// scored 0.26 of the range, on the punch a second minimum 9 frames before the stop
/// scored 0.65), so N strongest would pick several keys in one hold. With the prominence
/// only the lowest point of a valley scores its full depth; a secondary minimum scores the
/// height of the bump that separates it from the lower one. The two readings agree on a
/// valley with one minimum. Values within `tolerance` below s(k) do not stop the search
/// (they belong to the plateau the candidate is the centre of, see local_minima).
double valley_depth(const std::vector<double>& s, int k, int lo, int hi, int window,
                    double tolerance = 0.0);

/// Where a key pose comes from (the schedule's `keyposes_kind`, spec §6).
enum class KeyKind {
    Valley,   ///< a valley of the speed distribution (paper §4.1)
    Extreme,  ///< a limb extreme or a root apex (extremes.hpp)
    Fixed,    ///< set, not found: the clip's and each take's first and last frames, the
              ///< user's fixed keys, the ends of a frozen span's hold
    Contact,  ///< a foot landing (ExtremeSettings::contact_keys)
};
const char* to_string(KeyKind kind);
KeyKind key_kind_from_string(const std::string& name, const char* parameter = "keyposes_kind");

/// One proposed key pose.
struct KeySource {
    int frame = 0;
    KeyKind kind = KeyKind::Valley;
};

struct MergedKeyposes {
    std::vector<int> keyposes;   ///< strictly increasing
    std::vector<KeyKind> kinds;  ///< per key pose
};

/// The key poses of a clip from their sources (spec §3.1, issue 20): `sources` in priority
/// order. A Fixed source is always a key; every other one is accepted when it is at least
/// `min_separation` frames from every key accepted before it, inside a take (`takes`; empty =
/// anywhere) and not strictly inside a hold (`holds`: [a, b] with keys at a and b and none
/// between). Two sources on one frame are one key, of the first one's kind. The pipeline's
/// order (decision): fixed keys, then extremes (most prominent first, relative to their
/// setting), then contact keys, then the valley keys in their acceptance order — so an
/// extreme closer than the separation to a valley replaces it: the extreme is the drawing an
/// animator keys, and the valley a few frames away is a stop the extreme already shows.
/// O(n log n).
MergedKeyposes merge_keyposes(const std::vector<KeySource>& sources, int min_separation,
                              const std::vector<FrameRange>& takes = {},
                              const std::vector<FrameRange>& holds = {});

}  // namespace monaca
