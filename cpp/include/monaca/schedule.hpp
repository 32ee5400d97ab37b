// The schedule: the result of a conversion that hosts consume (spec §3.7, §6) — which
// source pose is drawn at which output frame for how long, in which role, interval and cut.
#pragma once

#include "monaca/types.hpp"
#include "monaca/view.hpp"

#include <optional>
#include <string>
#include <vector>

namespace monaca {

enum class DrawingRole { Key, Inbetween, Obake };
const char* to_string(DrawingRole role);

/// One drawing on the output timeline. Frames: `source_frame` at the working rate,
/// `out_frame` at fps_out; the drawing is shown on out_frame .. out_frame + hold − 1.
struct Drawing {
    int source_frame = 0;
    int out_frame = 0;
    int hold = 1;
    DrawingRole role = DrawingRole::Key;
    int interval = 0;
    int cut = 0;
    bool operator==(const Drawing& o) const {
        return source_frame == o.source_frame && out_frame == o.out_frame && hold == o.hold &&
               role == o.role && interval == o.interval && cut == o.cut;
    }
};

/// One key interval [start, end] (source frames of two consecutive key poses).
struct IntervalSchedule {
    int start = 0;
    int end = 0;
    int koma = 3;
    std::vector<int> inbetweens;           // source frames, strictly increasing, inside (start, end)
    bool fast = false;
    std::optional<FrameRange> omitted;     // the omitted span of a fast interval, source frames
    std::vector<int> obake;                // source frames of ghost drawings, inside `omitted`
    std::string spacing = "tsume";         // "tsume" | "even" (or a baseline's name)
    std::string curve = "natural_cubic";
    std::string hold = "start";
    bool count_capped = false;             // the automatic count was stopped by the koma slots
    // The in-betweens asked for (fixed, or the automatic count's choice) and why fewer were
    // placed ("none", "fewer", "budget", "free_allocation": partition.hpp's Relaxation).
    int requested = 0;
    std::string relaxation = "none";
};

struct Cut {
    int out_start = 0;  // first output frame
    int out_end = 0;    // one past the last output frame
    Camera camera;
};

struct ScheduleSource {
    std::string path;
    double fps = 120.0;       // working rate; every source frame number counts at this rate
    int num_frames = 0;       // at the working rate
    double height = 0.0;      // H
    double file_fps = 120.0;
    int file_frames = 0;
    int first_frame = 0;      // 1 when a synthetic T-pose frame 0 was excluded
};

/// A capture defect as the schedule reports it (spec §6 `defects`): kind "spike", "seam",
/// "tpose" or "frozen"; frames [first, last]; action "repaired", "split", "excluded" or
/// "held" (defects.hpp).
struct ScheduleDefect {
    std::string kind;
    FrameRange frames;
    std::string action;
    bool operator==(const ScheduleDefect& o) const {
        return kind == o.kind && frames == o.frames && action == o.action;
    }
};

struct Schedule {
    ScheduleSource source;
    double fps_out = 24.0;
    std::string method = "monaca";
    std::vector<int> keyposes;             // source frames
    // Per key pose: "valley", "extreme", "fixed" or "contact" (spec §6 `keyposes_kind`);
    // empty in files written before it existed.
    std::vector<std::string> keyposes_kind;
    // The takes the clip was converted as ([first, last] source frames, increasing); one
    // take for a clip without seams; empty in older files.
    std::vector<FrameRange> takes;
    std::vector<ScheduleDefect> defects;   // in frame order
    std::vector<IntervalSchedule> intervals;
    std::vector<Drawing> drawings;         // sorted by out_frame, tiling the output
    std::vector<Cut> cuts;
    // Every setting actually used: the JSON text of the file's "settings" object (kept as
    // text: a file of another version may name other settings; settings.hpp reads it).
    std::string settings_json = "{}";
    std::vector<std::string> notices;      // what the pipeline decided on its own (T-pose, caps)

    /// Output length in frames: the end of the last drawing.
    int num_out_frames() const;
    /// For every output frame, the index of the drawing shown.
    std::vector<int> drawing_per_out_frame() const;
    /// For every output frame, the source frame shown.
    std::vector<int> source_frame_per_out_frame() const;

    /// Checks the invariants of spec §6 and throws InputError naming the first broken one:
    /// drawings sorted and tiling [0, num_out_frames) exactly; every non-obake drawing on its
    /// interval's koma grid; source frames inside the source; in-betweens increasing inside
    /// their interval; the last drawing the last key held one koma; cuts tiling the output;
    /// one known kind per key pose (when given); takes increasing, disjoint, inside the
    /// source, each take's ends key poses; defects of known kinds and actions.
    void validate() const;
};

/// The schedule file's text (spec §6): {"format": "monaca.schedule", "version": 1, …}, two-space
/// indented, frame lists on one line, doubles in their shortest exact form.
std::string format_schedule(const Schedule& schedule);
/// Reads and validates a schedule file's text. Throws ParseError naming `source_name`, the
/// line and the field for malformed JSON or a missing or mistyped field, and for broken
/// invariants (Schedule::validate).
Schedule parse_schedule(const std::string& text, const std::string& source_name = "<string>");
void write_schedule(const Schedule& schedule, const std::string& path);  // atomic
Schedule read_schedule(const std::string& path);

/// The schedule's id: the SHA-256 (64 hex digits) of its file text, format_schedule — the
/// bytes write_schedule writes, so `sha256sum walk_24.json` prints it. Interchange files
/// (glTF extras, USD attributes) carry it to name the schedule they were made from.
std::string schedule_id(const Schedule& schedule);

}  // namespace monaca
