// How one key interval's in-betweens are chosen (private): MoNACA's solver with its
// fast-motion techniques (paper §5.1–5.3) or one of the baselines of §7 (spec §4). The
// in-betweens stage decides each interval's slots, count and fast flag the same way for
// every method — the baselines share MoNACA's key poses, counts and timing, only which
// frames are drawn differs — and then asks the interval's method for the frames.
#pragma once

#include "monaca/fast_motion.hpp"
#include "monaca/partition.hpp"
#include "monaca/schedule.hpp"
#include "monaca/settings.hpp"
#include "monaca/types.hpp"

#include <vector>

namespace monaca::detail {

/// What the serial part of the in-between stage decided for one interval, in interval order
/// (with the notices that go with it).
struct IntervalJob {
    InbetweenSettings inbetweens;
    FastMotionSettings fast_motion;
    bool fast = false;
    int max_count = 0;
    int reserved = 0;  // slots kept for a fast interval's obake
};

/// One interval as a method sees it: frames a..b of `trajectory` (local 0..N, each through
/// the interval's own camera), its joint weights W_j and fastest frame k_h.
struct IntervalProblem {
    const Positions2D& trajectory;
    int start = 0, end = 0;
    const IntervalJob& job;
    const std::vector<double>& weights;
    int fastest = 1;
    const Positions& world;  ///< every working frame (Morishima and Roberts measure in 3D)
};

/// Where a method writes its choice: the schedule's interval (its start, end, koma, curve
/// and hold are set), the measured result and, for a fast interval, the fast-motion result.
struct IntervalSolution {
    IntervalSchedule& schedule;
    InbetweenResult& inbetweens;
    FastMotionResult& fast_motion;
    bool not_fast = false;  ///< fast, but no span reached the omission share (§5.3 F1–F3)
};

class InbetweenMethod {
public:
    virtual ~InbetweenMethod() = default;
    /// Whether an interval is tested for fast motion at all (MoNACA only; an interval's
    /// override `fast` applies to every method).
    virtual bool detects_fast() const { return false; }
    /// The hold placement when the interval names none: DS places each drawing at the slot
    /// of its source time, which is what uniform downsampling looks like.
    virtual HoldPlacement hold(HoldPlacement chosen) const { return chosen; }
    /// Runs on worker threads: reads only `problem`, writes only `solution`.
    virtual void solve(const IntervalProblem& problem, IntervalSolution& solution) const = 0;
};

/// The one instance of each method (stateless).
const InbetweenMethod& inbetween_method(Method method);

}  // namespace monaca::detail
