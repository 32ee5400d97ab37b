// The whole conversion as one call (spec §1): motion + settings -> schedule + converted
// motion. Game tools and the Python package call the same function; every stage it runs is
// also callable alone from its own header, and the stages as jobs over one context (run a
// prefix, change a stage's input, resume) are conversion.hpp's Conversion.
#pragma once

#include "monaca/contacts.hpp"
#include "monaca/cuts.hpp"
#include "monaca/defects.hpp"
#include "monaca/extremes.hpp"
#include "monaca/fast_motion.hpp"
#include "monaca/keyposes.hpp"
#include "monaca/motion.hpp"
#include "monaca/partition.hpp"
#include "monaca/pose_edit.hpp"
#include "monaca/roles.hpp"
#include "monaca/schedule.hpp"
#include "monaca/settings.hpp"

#include <string>
#include <vector>

namespace monaca {

/// One stage of a conversion and the wall time it took.
struct StageTime {
    std::string stage;
    double seconds = 0.0;
};

/// The intermediate results, for hosts that show them (speed graph, contacts, triangles).
struct Analysis {
    /// The source resampled to the working rate; empty when the source already is at that
    /// rate (working_is_input), which is then the working motion itself (not copied).
    Motion working;
    bool working_is_input = false;
    Positions world;                    ///< its world positions
    double height = 0.0;                ///< H
    RoleMap roles;
    /// Capture defects (defects.hpp): the takes, spikes (already repaired in `working` and
    /// `world`), seams, frozen spans. When spikes were repaired the working motion is a
    /// repaired copy even at the input's rate (working_is_input is then false).
    DefectReport defects;
    /// The valley key poses per take, joined: frames in clip numbering; `candidates` and
    /// `automatic` of every take (ranks count within a take); `speed` and `filtered_speed`
    /// over the clip (each take's first frame, and frames in no take, hold a neighbour's
    /// value); `speed_range` the largest of the takes'; `keyposes` the final key poses.
    KeyposeResult keyposes;
    std::vector<KeyKind> keypose_kinds;  ///< per key pose of keyposes.keyposes
    std::vector<Extreme> extremes;       ///< limb extremes and root apexes found (`selected`: a key)
    /// Per interval: drawn as one held key, with no in-betweens (a seam between takes, a
    /// frozen span).
    std::vector<bool> held;
    std::vector<FootContacts> contacts; ///< left, right
    CutPlan cut_plan;
    Positions2D projected;              ///< every frame through its cut's camera (units of H)
    /// Row i: interval i's end key through interval i's own camera (in `projected` that frame
    /// is the next interval's start, seen through the next cut's camera when a cut falls
    /// there). Interval i's trajectories are projected[a..b−1] followed by this row.
    Positions2D interval_ends;
    std::vector<InbetweenResult> inbetweens;  ///< per interval (MoNACA method)
    std::vector<bool> fast;                   ///< per interval
    std::vector<FastMotionResult> fast_motion;  ///< per interval (empty frames when not fast)
    std::vector<std::vector<double>> weights;   ///< per interval: Algorithm 1's joint weights W_j
    PoseEditResult pose_edit;                 ///< per drawing
    /// Wall time of each stage, in the order they ran ("working rate", "forward kinematics",
    /// "capture defects", "foot contacts", "key poses", "cameras and cuts", "projection",
    /// "in-betweens", "koma timing", "pose editing", "output motion"). A Conversion that
    /// re-ran a stage lists only the latest run of it and of the stages after it.
    std::vector<StageTime> stages;
};

struct ConversionResult {
    Schedule schedule;
    Motion motion;      ///< at fps_out: every output frame shows its drawing's (edited) pose
    Motion drawings;    ///< one frame per drawing, in schedule order
    Analysis analysis;
};

/// Runs every stage (conversion.hpp's Conversion, run once): working rate, T-pose guard, H, roles, capture defects (spikes repaired,
/// the clip split into takes at seams), key poses per take (valleys, extremes, fixed, contact,
/// merged), contacts, cameras and cuts per take, 2D projection, in-betweens (the solver or a
/// baseline), fast motion, koma timing, torso-twist omission and IK pinning.
///
/// Takes (decision, issue 16): one schedule and one output motion for the whole file. Each
/// take's key poses, cuts and fast-motion reference are its own (as if it were a clip of its
/// own); between two takes the seam is an interval from the last frame of one to the first
/// of the next, drawn as its start key held (no in-between, not fast), and the next take
/// begins a cut. The in-between stage already works per key interval, so nothing in it
/// changes; concatenating separately converted schedules instead would have to renumber
/// intervals, cuts and output frames, and a host would receive several motions.
///
/// Throws SettingsError, RoleError or InputError with a message naming what was wrong.
/// `source_path` only fills the schedule's source.path.
/// `threads`: how many threads run the stages whose items are independent — the key
/// intervals' in-betweens (the costly stage), FK, the pose triangles, the projection and
/// the pose edits: 0 = as many as the hardware has, 1 = the calling thread only,
/// at most kMaxThreads (SettingsError "threads" outside [0, kMaxThreads]). The result does not
/// depend on it, byte for byte; it is not a setting and is not written to the schedule.
ConversionResult convert(const Motion& motion, const Settings& settings = {},
                         const std::string& source_path = "", int threads = 0);

}  // namespace monaca
