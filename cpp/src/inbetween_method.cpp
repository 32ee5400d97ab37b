#include "inbetween_method.hpp"

#include "monaca/baselines.hpp"
#include "monaca/inbetween_count.hpp"

#include "placement.hpp"

namespace monaca::detail {
namespace {

class MonacaMethod final : public InbetweenMethod {
public:
    bool detects_fast() const override { return true; }
    void solve(const IntervalProblem& p, IntervalSolution& out) const override {
        const IntervalJob& job = p.job;
        const int a = p.start;
        IntervalSchedule& iv = out.schedule;
        if (job.fast) {
            const InbetweenCount c = count_inbetweens(p.trajectory, job.max_count, job.inbetweens, p.weights, p.fastest);
            // The result's measures from the solve itself (its exact D and stepped cost), as
            // measure_inbetweens would compute them again.
            InbetweenResult r;
            FastMotionResult fm =
                fast_motion(p.trajectory, c.count, job.fast_motion, job.inbetweens, p.weights, p.fastest, &r);
            iv.count_capped = c.cap_hit && job.inbetweens.count < 0;
            if (fm.applied) {
                iv.spacing = to_string(job.inbetweens.spacing);
                iv.fast = true;
                for (std::size_t k = 1; k + 1 < fm.frames.size(); ++k) iv.inbetweens.push_back(a + fm.frames[k]);
                iv.omitted = FrameRange{a + fm.omitted.first, a + fm.omitted.last};
                for (int f : fm.obake) iv.obake.push_back(a + f);
                iv.requested = fm.requested;
                iv.relaxation = to_string(fm.relaxation);
                if (r.frames.empty())  // a still interval
                    r = measure_inbetweens(p.trajectory, fm.frames, job.inbetweens, p.weights, p.fastest);
                r.dtw_error = c.dtw_error;
                r.cap_hit = c.cap_hit;
                r.requested = fm.requested;
                r.relaxation = fm.relaxation;
                out.inbetweens = std::move(r);
                out.fast_motion = std::move(fm);
                return;
            }
            out.not_fast = true;
        }
        // A fast interval the fast rule could not place keeps no slot for an obake.
        const int slots = job.max_count + (job.fast ? job.reserved : 0);
        InbetweenResult r = choose_inbetweens(p.trajectory, slots, job.inbetweens, p.weights, p.fastest);
        iv.count_capped = r.cap_hit && job.inbetweens.count < 0;
        iv.spacing = to_string(job.inbetweens.spacing);
        for (int f : r.inbetweens()) iv.inbetweens.push_back(a + f);
        iv.requested = r.requested;
        iv.relaxation = to_string(r.relaxation);
        out.inbetweens = std::move(r);
    }
};

// Baselines (spec §4) take MoNACA's count (§5.2's DTW count), the same key poses and
// timing; only which frames differ.
class BaselineMethod : public InbetweenMethod {
public:
    void solve(const IntervalProblem& p, IntervalSolution& out) const override {
        const IntervalJob& job = p.job;
        const int a = p.start, b = p.end;
        IntervalSchedule& iv = out.schedule;
        const InbetweenCount c = count_inbetweens(p.trajectory, job.max_count, job.inbetweens, p.weights, p.fastest);
        iv.count_capped = c.cap_hit && job.inbetweens.count < 0;
        iv.inbetweens = frames(p.world, a, b, c.count);
        iv.spacing = name();
        iv.requested = c.count;
        std::vector<int> local{0};
        for (int f : iv.inbetweens) local.push_back(f - a);
        local.push_back(b - a);
        InbetweenResult r = measure_inbetweens(p.trajectory, local, job.inbetweens, p.weights, p.fastest);
        r.dtw_error = c.dtw_error;
        r.cap_hit = c.cap_hit;
        out.inbetweens = std::move(r);
    }

protected:
    /// The spacing name the schedule records.
    virtual const char* name() const = 0;
    /// `count` in-betweens strictly inside (first, last), working frames.
    virtual std::vector<int> frames(const Positions& world, int first, int last, int count) const = 0;
};

class DsMethod final : public BaselineMethod {
public:
    HoldPlacement hold(HoldPlacement) const override { return HoldPlacement::SourceTime; }

protected:
    const char* name() const override { return "ds"; }
    std::vector<int> frames(const Positions&, int first, int last, int count) const override {
        return downsample_frames(first, last, count);
    }
};

// Morishima and Roberts measure poses in 3D world space, as their papers do.
class MorishimaMethod final : public BaselineMethod {
protected:
    const char* name() const override { return "morishima"; }
    std::vector<int> frames(const Positions& world, int first, int last, int count) const override {
        return morishima_inbetweens(pose_view(world), first, last, count).inbetweens();
    }
};

class RobertsMethod final : public BaselineMethod {
protected:
    const char* name() const override { return "roberts"; }
    std::vector<int> frames(const Positions& world, int first, int last, int count) const override {
        return roberts_inbetweens(pose_view(world), first, last, count, RobertsOptions{}).inbetweens();
    }
};

}  // namespace

const InbetweenMethod& inbetween_method(Method method) {
    static const MonacaMethod monaca;
    static const DsMethod ds;
    static const MorishimaMethod morishima;
    static const RobertsMethod roberts;
    switch (method) {
        case Method::Ds: return ds;
        case Method::Morishima: return morishima;
        case Method::Roberts: return roberts;
        case Method::Monaca: break;
    }
    return monaca;
}

}  // namespace monaca::detail
