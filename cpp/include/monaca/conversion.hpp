// The conversion as stage jobs over one typed context (issue 19): what convert() runs, in
// the same order, but a host can stop after a stage, give a stage its own input (the
// user's key poses, a camera or a cut plan, contact spans: the paper's interface §6 (B)–(E)
// lets the artist correct each step before the next) and resume. convert() is exactly
// `Conversion c(motion, settings); c.run();`, so both give the same schedule and motions
// to the bit.
//
// Stages, in order (stable names; the wall-time entries of Analysis::stages each produces):
//   "analysis"    working rate, FK, H, roles, T-pose guard, capture defects and takes
//                 ("working rate", "forward kinematics", "capture defects")
//   "contacts"    foot contacts, or the user's spans (§6 (B))          ("foot contacts")
//   "keyposes"    valleys per take (§4.1), extremes, contact keys, fixed keys, merged;
//                 held intervals                                       ("key poses")
//   "cuts"        face direction, cameras and cuts per take (§4.2, §5.5), 2D projection
//                 ("cameras and cuts", "projection")
//   "inbetweens"  per interval: count, spacing (§5.1–5.3) or a baseline (§7), and the
//                 fast-motion techniques (§5.3's obake and omission)  ("in-betweens")
//   "timing"      koma timing (§3.7), cuts in output frames             ("koma timing")
//   "pose_edit"   torso-twist omission and IK pinning (§5.4)           ("pose editing")
//   "output"      the stepped motion at fps_out, the schedule's settings and checks
//                 ("output motion")
//
// Fast motion is not a stage of its own (decision): whether an interval is fast decides how
// many koma slots its in-betweens may take (its obake reserve slots), and when the omission
// rule finds no span to drop the interval falls back to the ordinary spacing solve — the
// two are one decision per interval, so they stay one stage.
//
// Caching (issue 19: "results are cached per stage, not by a hash of the whole motion"):
// each stage remembers the settings it read (their JSON text, format_settings of only those
// settings). Running a stage whose results exist and whose settings are unchanged does
// nothing; otherwise that stage and every later one are discarded and the stage runs
// again. The input motion never changes during a Conversion, and `threads` is not an input
// (the results do not depend on it).
#pragma once

#include "monaca/motion.hpp"
#include "monaca/pipeline.hpp"
#include "monaca/settings.hpp"

#include <array>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace monaca {

namespace detail {
struct ConversionState;
}

class Conversion {
public:
    /// The stage names in run order.
    static const std::vector<std::string>& stage_names();

    /// The motion is not copied (an hour of capture is 0.4 GB of rotations): this one holds
    /// a reference and `motion` must outlive the Conversion; the shared_ptr one shares it.
    /// Validates the settings (all of them, as convert() does before its first stage) and
    /// `threads`; throws InputError for a motion of fewer than two frames.
    Conversion(const Motion& motion, Settings settings = {}, std::string source_path = "", int threads = 0);
    Conversion(std::shared_ptr<const Motion> motion, Settings settings = {}, std::string source_path = "",
               int threads = 0);
    ~Conversion();
    Conversion(Conversion&&) noexcept;
    Conversion& operator=(Conversion&&) noexcept;
    Conversion(const Conversion&) = delete;
    Conversion& operator=(const Conversion&) = delete;

    /// Runs every stage not yet run (or whose settings changed).
    void run();
    /// Runs the stages up to and including `stage`. SettingsError("stage") for an unknown name.
    void run_until(const std::string& stage);
    /// The next stage to run ("" when every stage has run).
    std::string next_stage() const;
    /// Whether `stage`'s results are current.
    bool has_run(const std::string& stage) const;
    /// How many times `stage` has actually run (a cached stage is not counted again).
    int run_count(const std::string& stage) const;
    /// Discards `stage`'s results and every later stage's (their notices and wall times
    /// too); the next run runs them again. Earlier stages keep theirs.
    void discard(const std::string& stage);

    const Motion& input() const;
    const Settings& settings() const;
    int threads() const;

    // Changing a stage's input. Each validates first and leaves the Conversion unchanged
    // when it throws (SettingsError naming the setting). The change discards nothing by
    // itself: the next run re-runs the stages whose settings differ, and what follows them.

    /// Replaces every setting (validated as a whole).
    void set_settings(const Settings& settings);
    /// The user's own key poses (working-rate frames, "keyposes.frames"), replacing the
    /// automatic ones from the "keyposes" stage on, exactly as settings.keyposes_frames does
    /// in convert(). Empty = the automatic key poses again. Strictly increasing, inside the
    /// clip; once "analysis" has run, also outside the excluded T-pose frame and the seams.
    void set_keyposes(const std::vector<int>& frames);
    /// The user's camera ("camera", used as is for every cut, §6 (D)), from "cuts" on;
    /// nullopt = the automatic views and cuts again.
    void set_camera(const std::optional<Camera>& camera);
    /// The host's own cuts ("cuts.plan", §6 (D); cuts.hpp HostCut), from "cuts" on: each
    /// camera used as is from the key pose nearest its frame; empty = the automatic views and
    /// cuts again. Not with set_camera's camera. Whether each cut's key pose is distinct is
    /// checked when "cuts" runs (the key poses are known then).
    void set_cut_plan(const std::vector<HostCut>& plan);
    /// The user's foot contact spans (left, right; "contacts.spans", §6 (B)), from
    /// "contacts" on; nullopt = the detected spans again. Each span first <= last, inside
    /// the clip's working frames.
    void set_contact_spans(const std::optional<std::array<std::vector<FrameRange>, 2>>& spans);
    /// Not an input: results do not depend on it. SettingsError outside [0, kMaxThreads].
    void set_threads(int threads);

    /// The intermediate results of the stages run so far (later fields stay empty).
    const Analysis& analysis() const;
    /// The schedule as far as the stages run so far fill it; complete after "output".
    const Schedule& schedule() const;
    /// The output motion and the drawings (empty before "output").
    const Motion& motion() const;
    const Motion& drawings() const;
    /// The whole result, moved out; the Conversion then holds no results (every stage runs
    /// again on the next run). SettingsError("stage") when a stage has not run.
    ConversionResult take_result();

private:
    std::unique_ptr<detail::ConversionState> state_;  // empty only in a moved-from Conversion
};

}  // namespace monaca
