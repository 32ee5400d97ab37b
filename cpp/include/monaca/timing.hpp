// Timing on the koma grid (spec §3.7, paper §3 and §6): key poses mapped to output frames
// and snapped to each interval's koma grid, in-betweens one slot each, the spare slots
// spent holding a key, obake drawings squeezed in before the drawing that follows them.
#pragma once

#include "monaca/schedule.hpp"

#include <string>
#include <vector>

namespace monaca {

/// Where an interval's spare slots go (s slots, 1 key + n in-betweens drawn).
enum class HoldPlacement {
    Start,       ///< hold the start key longer (default): the motion leaves late and arrives on time
    End,         ///< reach the end key early and hold it (drawn again on the interval's last slots)
    Split,       ///< half the spare slots on each key (the start key gets the odd one)
    SourceTime,  ///< each drawing on the slot nearest its source time
};
const char* to_string(HoldPlacement hold);
HoldPlacement hold_placement_from_string(const std::string& name, const char* parameter = "timing.hold");

/// What timing needs of one interval.
struct IntervalTiming {
    int start = 0;                 // source frame of the start key
    int end = 0;                   // source frame of the end key
    int koma = 3;                  // 1..4
    HoldPlacement hold = HoldPlacement::Start;
    std::vector<int> inbetweens;   // source frames, increasing, inside (start, end)
    std::vector<int> obake;        // source frames, increasing, inside (start, end)
    int obake_hold = 0;            // frames an obake is shown; 0 = one koma; 1..koma
    /// The fewest slots the start key is held (1 = no minimum): an extreme key is held
    /// longer, as anime holds an impact frame (timing.extreme_hold). Slots the drawings need
    /// come first: the key gets min(key_slots, slots − other drawings).
    int key_slots = 1;
};

/// Output frame of each key: round(K · fps_out / fps_in), then snapped so that every
/// interval spans a whole, non-zero number of its koma (keys strictly increasing). The snap is
/// relative to the previous snapped key and the raw target, so rounding never accumulates:
/// each key stays within half a koma of its raw time unless a too-short interval forces one
/// koma.
std::vector<int> key_out_frames(const std::vector<int>& keys, const std::vector<int>& komas,
                                double fps_in, double fps_out);

/// Number of koma slots of each interval for the given key output frames.
std::vector<int> interval_slots(const std::vector<int>& key_out, const std::vector<int>& komas);

/// Lays the drawings on the grid. Throws SettingsError naming the interval when its drawings
/// (1 key + in-betweens + full-koma obake) need more slots than it has. Drawings' `cut` is 0.
std::vector<Drawing> lay_out(const std::vector<IntervalTiming>& intervals, double fps_in, double fps_out);

}  // namespace monaca
