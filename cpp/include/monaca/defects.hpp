// Capture defects (spec §3.1 "Capture defects", issue 16): what real mocap libraries bring
// besides motion — single-frame glitches (a marker swap or a solver pop moves a joint or the
// root for a frame or two), takes spliced end to end (the root jumps back at the seam, often
// through a synthetic T-pose frame), frozen stretches (a dropped tracker repeats the last
// pose). Non-finite values are rejected where a motion is made (Motion's constructor names
// the frame and joint), so none reaches this stage.
//
// Everything works on the world positions at the working rate, so a 30 fps glitch, which
// resampling spreads over seven working frames, is found the same way as a 120 fps one.
//
// Jumps (decision). A joint's frame-to-frame displacement d_j(k) = |x_j(k) − x_j(k−1)| is a
// jump when it is far outside that joint's own distribution over the clip, and faster than
// any body part moves:
//     d_j(k) > median_j + jump_mads · 1.4826 · MAD_j    and    d_j(k) · fps > jump_speed · H.
// The median and the MAD (median absolute deviation, scaled to σ) are robust: the glitches
// themselves do not move them. The second condition is there because the MAD of a joint
// that rarely moves is tiny: on the eleven shared takes the robust z of real motion reaches
// 467 (a toe of the slash clip), while the fastest joint of any of them moves at 11.4 H/s (a
// foot in 05_13's jumps) and a glitch of 2 H moves at 240 H/s (60 H/s at 30 fps). Jump
// transitions less than spike_max_duration apart form one event [s, e] (transitions s..e;
// frames s..e−1 inside, frames s−1 and e its anchors). An event is
//   * a seam (the clip splits into takes there) when a frame inside it is a synthetic T-pose
//     (at least 60% of the joints at exactly zero rotation: the CMU conversions' added frame
//     has 77%, their captured frames at most 16%), or when it does not return and it moves
//     the root or at least half of the joints (a root jump or a pose discontinuity);
//   * a spike (repaired) when it returns — every joint's anchors are no farther apart than
//     jump_speed · H over the event's duration, i.e. the pose after it continues the pose
//     before it, and the joint that jumped farthest leaves the chord between its anchors
//     by at least the chord's length (out and back, not a limb passing through at speed) —
//     and it lasts at most spike_max_duration;
//   * nothing otherwise (a fast limb that does not come back is motion, not a defect).
// Transition 1 is left to the frame-0 T-pose guard (speed.hpp), which sees it first.
//
// Frozen spans: runs of at least frozen_min_duration in which no joint moves more than
// frozen_tolerance · H per frame (an exact copy of a pose moves nothing; the stillest frame
// of the shared takes moves a joint by 3e-5 H). A jump event right after such a span (the
// tracker catching up), or right before it, is part of the span, not a seam. The span is
// drawn as one held drawing: its first frame and the frame where the motion resumes become
// key poses with no in-between between them.
#pragma once

#include "monaca/motion.hpp"
#include "monaca/types.hpp"

#include <string>
#include <vector>

namespace monaca {

struct DefectSettings {
    /// Detect spike frames and repair them by interpolation ("defects.spikes").
    bool spikes = true;
    /// Detect seams and split the clip into takes there ("defects.seams").
    bool seams = true;
    /// Detect frozen spans and hold one drawing over each ("defects.frozen").
    bool frozen = true;
    /// A jump is above the joint's median displacement by this many robust standard
    /// deviations (1.4826 · MAD). Range [1, 1e6]. Default 10.
    double jump_mads = 10.0;
    /// … and faster than this, in character heights per second. Range [0.1, 1e6]. Default
    /// 20 H/s: above the 11.4 H/s of the fastest joint of the shared takes, below the 60 H/s
    /// of a 2 H glitch in a 30 fps file.
    double jump_speed = 20.0;
    /// The longest a spike lasts (and the largest gap between the jumps of one event),
    /// seconds. Range [0.005, 2]. Default 0.1 s: a one-frame glitch of a 30 fps file spreads
    /// over 67 ms at the working rate.
    double spike_max_duration = 0.1;
    /// The shortest frozen span, seconds. Range [0.01, 60]. Default 0.1 s (three frames of a
    /// 30 fps file).
    double frozen_min_duration = 0.1;
    /// A frame is frozen when no joint moves more than this, in H per working frame.
    /// Range [0, 0.01]. Default 1e-6 H.
    double frozen_tolerance = 1e-6;

    /// Throws SettingsError naming "defects.jump_mads", … and the range.
    void validate() const;
};

enum class DefectKind { Spike, Seam, Tpose, Frozen };
enum class DefectAction {
    Repaired,  ///< a spike: its frames interpolated from the frames around it
    Split,     ///< a seam: the takes on either side are converted as clips of their own
    Excluded,  ///< a synthetic T-pose frame (or a fragment too short to be a take): never drawn
    Held,      ///< a frozen span: one drawing held over it
};
const char* to_string(DefectKind kind);
const char* to_string(DefectAction action);
DefectKind defect_kind_from_string(const std::string& name, const char* parameter = "defects.kind");
DefectAction defect_action_from_string(const std::string& name, const char* parameter = "defects.action");

/// One detected defect. `frames`: a spike's interpolated frames; a seam's two anchors (the
/// last frame of the take before it, the first of the take after it); an excluded frame or
/// fragment; a frozen span's frames (the pose is the same on all of them).
struct Defect {
    DefectKind kind = DefectKind::Spike;
    FrameRange frames;
    DefectAction action = DefectAction::Repaired;
    int joint = -1;         ///< the joint that jumped farthest (spikes, seams), or −1
    double size = 0.0;      ///< that jump in H (spikes, seams); the span's length in s (frozen)
};

struct DefectReport {
    std::vector<Defect> defects;      ///< in frame order
    /// The takes: inclusive frame ranges, increasing, each of at least two frames; one take
    /// [first_frame, F − 1] for a clip without seams. Frames in no take are excluded.
    std::vector<FrameRange> takes;
    std::vector<FrameRange> spikes;   ///< the frames to repair (from the spike defects)
    /// Frozen spans as held intervals [first frame, frame the motion resumes at]: both are
    /// keys, nothing is drawn between them.
    std::vector<FrameRange> holds;
    /// Per joint, the jump threshold used (units per working frame), for hosts that show it.
    std::vector<double> jump_thresholds;
};

/// Detects the defects of a clip at the working rate (see the top of this header).
/// `motion` is the working motion (its rotations tell a synthetic T-pose), `world` its world
/// positions, `height` H. Frames before `first_frame` (a T-pose frame 0 the guard excluded)
/// are left out. Linear in frames × joints; O(F) extra memory. Throws SettingsError for bad
/// settings or a first frame outside the clip, InputError when the positions do not match
/// the motion or fps is not positive.
DefectReport detect_defects(const Motion& motion, const Positions& world, double height,
                            const DefectSettings& settings = {}, int first_frame = 0);

/// Repairs spike frames in place: every frame of each range [a, b] is interpolated between
/// the frames a − 1 and b + 1 (rotations slerped on the shorter arc, translations lerped)
/// and its world positions recomputed. Throws SettingsError for a range without a frame on
/// both sides.
void repair_spikes(Motion& motion, Positions& world, const std::vector<FrameRange>& spikes);

}  // namespace monaca
