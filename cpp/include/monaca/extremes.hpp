// Extremes as key poses (spec §3.1 "Extremes", issue 20). An animator's key drawings (genga)
// are not only the stops of the whole body (the speed valleys of paper §4.1) but also the
// extremes of a limb: a kick or a punch at full extension, a reach, the frame where a limb
// turns back — and the top of a jump. They often sit inside a speed hump, since the rest of
// the body keeps moving, so the valleys miss them.
//
// Decisions:
//   * A limb extreme is a local maximum of a hand's or a foot's (wrist's, ankle's) 3D
//     distance from the hips joint, with a topographic prominence of at least
//     `prominence` · H (scipy.signal.peak_prominences without a window: the drop to the
//     lower of the two bases), at least `separation` seconds from a more prominent extreme of
//     the same limb. The hips, not the chest, are the centre for hands and feet alike: a
//     punch or a reach extends the whole arm chain away from the pelvis as well, and one
//     centre keeps the four limbs comparable.
//   * A root apex is a local maximum of the hips' height with a prominence of at least
//     `apex_prominence` · H at a frame where neither foot is in contact: the top of a flight
//     phase (a jump, a leap, a run's stride), not the bob of a walk (a foot is always down).
// Both are searched per take (a seam is no valley between two peaks) and are linear in the
// frames.
#pragma once

#include "monaca/contacts.hpp"
#include "monaca/types.hpp"

#include <vector>

namespace monaca {

struct ExtremeSettings {
    /// Limb extremes and root apexes join the key poses ("keyposes.extremes").
    bool enabled = true;
    /// Prominence of a limb extreme in H ("keyposes.extreme_prominence"). Range [0.01, 10].
    /// Default 0.15 H: the punches of the shared punch take rise 0.15–0.2 H, a walk's hand
    /// and foot swings stay below 0.15 H (no extra key on the shared walks).
    double prominence = 0.15;
    /// Minimum time between two extremes of one limb, seconds ("keyposes.extreme_separation").
    /// Range [0, 10]. Default 0.3 s.
    double separation = 0.3;
    /// Prominence of a root apex in H ("keyposes.apex_prominence"). Range [0.001, 10].
    /// Default 0.03 H: the hips of the shared takes rise 0.05–0.12 H into a jump's top; the
    /// flight test keeps a walk's bob (0.02–0.03 H) out anyway.
    double apex_prominence = 0.03;
    /// Foot-contact starts (a foot landing) join the key poses as `contact` keys
    /// ("keyposes.contact_keys"). Default off: on a walk they double the keys (the valley
    /// keys already fall at the double supports).
    bool contact_keys = false;

    /// Throws SettingsError naming "keyposes.extreme_prominence", … and the range.
    void validate() const;
};

/// One extreme.
struct Extreme {
    int frame = 0;
    int joint = -1;          ///< the hand or foot joint; for a root apex the hips joint
    bool apex = false;       ///< a root apex (a jump's top) rather than a limb extreme
    double prominence = 0.0; ///< in H
    double value = 0.0;      ///< the distance from the hips (limb) or the hips' height, in H
    bool selected = false;   ///< whether it became a key pose (set by the key-pose merge)
};

/// Topographic prominences of the peaks `peaks` of `x` (each a local maximum) without a
/// window, as scipy.signal.peak_prominences(x, peaks): on each side, the lowest value before
/// the signal rises above the peak (or the range ends); prominence = peak − the higher of the
/// two. Searched within [lo, hi]. O(hi − lo + peaks) with two monotone stacks.
std::vector<double> peak_prominences(const std::vector<double>& x, const std::vector<int>& peaks, int lo, int hi);

/// Local maxima of `x` strictly inside [lo, hi], a plateau once at its centre (the lower
/// middle for an even length), as scipy.signal.find_peaks finds them.
std::vector<int> local_maxima(const std::vector<double>& x, int lo, int hi);

/// Limb extremes of frames [range.first, range.last] of world positions (F × J): for each
/// joint of `limbs`, the peaks of its distance from `hips` with prominence ≥
/// settings.prominence · height, thinned to `separation` per limb (the more prominent one
/// kept). Sorted by frame. Throws SettingsError for bad settings, joints or range.
std::vector<Extreme> limb_extremes(const Positions& world, double fps, double height, const std::vector<int>& limbs,
                                   int hips, FrameRange range, const ExtremeSettings& settings = {});

/// Root apexes of frames [range.first, range.last]: peaks of the hips' height (Y) with
/// prominence ≥ settings.apex_prominence · height at frames in no contact span of `contacts`,
/// thinned to `separation`. Sorted by frame.
std::vector<Extreme> root_apexes(const Positions& world, double fps, double height, int hips, FrameRange range,
                                 const std::vector<FootContacts>& contacts, const ExtremeSettings& settings = {});

/// Extremes of different limbs (and apexes) less than `min_separation` frames apart as one
/// key (decision): a two-handed slash brings both wrists to full extension 8 frames apart, a
/// leap's apex comes with the legs' extension. Consecutive extremes closer than the
/// separation form a group, and the group's key is the frame of its span where the members
/// are, summed, the most extended: Σ (x_e(f) − base_e) / prominence_e, with x_e the member's
/// signal (a limb's distance from the hips, or the hips' height), base_e its value minus its
/// prominence (1 at its own peak, 0 at the higher of its bases). The group keeps the largest
/// prominence relative to its setting; `joint` and `apex` are those of that member. A group
/// of one is left as it is. `extremes` sorted by frame; the result too. O(extremes + span).
std::vector<Extreme> group_extremes(const Positions& world, int hips, const std::vector<Extreme>& extremes,
                                    int min_separation, double height, const ExtremeSettings& settings = {});

}  // namespace monaca
