// Limb extremes and root apexes (spec §3.1, issue 20).
#include "monaca/extremes.hpp"

#include "monaca/error.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <numeric>
#include <set>
#include <sstream>

namespace monaca {

void ExtremeSettings::validate() const { detail::check_rows(*this); }

std::vector<int> local_maxima(const std::vector<double>& x, int lo, int hi) {
    std::vector<int> out;
    if (lo < 0 || hi >= static_cast<int>(x.size()) || hi - lo < 2) return out;
    auto at = [&](int i) { return x[static_cast<std::size_t>(i)]; };
    int i = lo + 1;
    while (i < hi) {
        if (at(i - 1) < at(i)) {
            int ahead = i + 1;
            while (ahead < hi && at(ahead) == at(i)) ++ahead;
            if (at(ahead) < at(i)) {
                out.push_back((i + ahead - 1) / 2);
                i = ahead;
            }
        }
        ++i;
    }
    return out;
}

std::vector<double> peak_prominences(const std::vector<double>& x, const std::vector<int>& peaks, int lo, int hi) {
    std::vector<double> out(peaks.size(), 0.0);
    if (peaks.empty()) return out;
    if (lo < 0 || hi >= static_cast<int>(x.size()) || hi < lo)
        throw SettingsError("extremes.range", "outside the signal");
    const int n = hi - lo + 1;
    // left_min[i]: the lowest value on (previous strictly higher sample, i]; right_min the
    // same to the right. One monotone stack per side: each sample is pushed and popped once.
    std::vector<double> left_min(static_cast<std::size_t>(n)), right_min(static_cast<std::size_t>(n));
    auto at = [&](int i) { return x[static_cast<std::size_t>(lo + i)]; };
    std::vector<std::pair<int, double>> stack;
    for (int i = 0; i < n; ++i) {
        double m = at(i);
        while (!stack.empty() && at(stack.back().first) <= at(i)) {
            m = std::min(m, stack.back().second);
            stack.pop_back();
        }
        stack.emplace_back(i, m);
        left_min[static_cast<std::size_t>(i)] = m;
    }
    stack.clear();
    for (int i = n - 1; i >= 0; --i) {
        double m = at(i);
        while (!stack.empty() && at(stack.back().first) <= at(i)) {
            m = std::min(m, stack.back().second);
            stack.pop_back();
        }
        stack.emplace_back(i, m);
        right_min[static_cast<std::size_t>(i)] = m;
    }
    for (std::size_t p = 0; p < peaks.size(); ++p) {
        const int i = peaks[p] - lo;
        if (i < 0 || i >= n) throw SettingsError("extremes.peaks", "a peak is outside the range");
        out[p] = at(i) - std::max(left_min[static_cast<std::size_t>(i)], right_min[static_cast<std::size_t>(i)]);
    }
    return out;
}

namespace {

// Whether f is at least `sep` frames from every frame of `taken` (a sorted set): O(log n).
bool separated(const std::set<int>& taken, int f, int sep) {
    auto it = taken.lower_bound(f);
    if (it != taken.end() && *it - f < sep) return false;
    if (it != taken.begin() && f - *std::prev(it) < sep) return false;
    return true;
}

void check(const Positions& world, double fps, double height, int joint, FrameRange range, const char* what) {
    if (!(std::isfinite(fps) && fps > 0.0)) throw InputError("extremes: fps must be positive and finite");
    if (!(std::isfinite(height) && height > 0.0)) throw SettingsError("extremes.height", "must be positive");
    if (joint < 0 || joint >= world.num_joints) throw SettingsError(what, "joint " + std::to_string(joint) + " is not in the skeleton");
    if (range.first < 0 || range.last >= world.num_frames || range.last < range.first) {
        std::ostringstream os;
        os << "frames [" << range.first << ", " << range.last << "] are outside the clip [0, " << world.num_frames - 1 << "]";
        throw SettingsError("extremes.range", os.str());
    }
}

// Peaks of `x` over `range` with prominence ≥ min_prominence (in x's units), thinned greedily
// by prominence to `sep` frames.
std::vector<Extreme> peaks_of(const std::vector<double>& x, FrameRange range, double min_prominence, int sep, int joint,
                              bool apex, double height) {
    const std::vector<int> maxima = local_maxima(x, range.first, range.last);
    const std::vector<double> prom = peak_prominences(x, maxima, range.first, range.last);
    std::vector<std::size_t> order;
    for (std::size_t i = 0; i < maxima.size(); ++i)
        if (prom[i] >= min_prominence) order.push_back(i);
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return prom[a] > prom[b]; });
    std::vector<Extreme> kept;
    std::set<int> taken;
    for (std::size_t i : order) {
        const int f = maxima[i];
        if (!separated(taken, f, sep)) continue;
        taken.insert(f);
        Extreme e;
        e.frame = f;
        e.joint = joint;
        e.apex = apex;
        e.prominence = prom[i] / height;
        e.value = x[static_cast<std::size_t>(f)] / height;
        kept.push_back(e);
    }
    std::sort(kept.begin(), kept.end(), [](const Extreme& a, const Extreme& b) { return a.frame < b.frame; });
    return kept;
}

}  // namespace

std::vector<Extreme> limb_extremes(const Positions& world, double fps, double height, const std::vector<int>& limbs,
                                   int hips, FrameRange range, const ExtremeSettings& settings) {
    settings.validate();
    check(world, fps, height, hips, range, "extremes.hips");
    const int sep = static_cast<int>(std::ceil(settings.separation * fps - 1e-9));
    std::vector<Extreme> out;
    std::vector<double> dist(static_cast<std::size_t>(world.num_frames), 0.0);
    for (int limb : limbs) {
        check(world, fps, height, limb, range, "extremes.limbs");
        for (int f = range.first; f <= range.last; ++f)
            dist[static_cast<std::size_t>(f)] = glm::length(world.at(f, limb) - world.at(f, hips));
        std::vector<Extreme> e = peaks_of(dist, range, settings.prominence * height, sep, limb, false, height);
        out.insert(out.end(), e.begin(), e.end());
    }
    std::stable_sort(out.begin(), out.end(), [](const Extreme& a, const Extreme& b) { return a.frame < b.frame; });
    return out;
}

std::vector<Extreme> root_apexes(const Positions& world, double fps, double height, int hips, FrameRange range,
                                 const std::vector<FootContacts>& contacts, const ExtremeSettings& settings) {
    settings.validate();
    check(world, fps, height, hips, range, "extremes.hips");
    const int sep = static_cast<int>(std::ceil(settings.separation * fps - 1e-9));
    std::vector<double> y(static_cast<std::size_t>(world.num_frames), 0.0);
    for (int f = range.first; f <= range.last; ++f) y[static_cast<std::size_t>(f)] = world.at(f, hips).y;
    std::vector<Extreme> all = peaks_of(y, range, settings.apex_prominence * height, 0, hips, true, height);
    // In flight: no foot in contact at the apex.
    std::vector<Extreme> flight;
    for (const Extreme& e : all) {
        bool down = false;
        for (const FootContacts& c : contacts) {
            // Spans are increasing and disjoint: the last one starting at or before the frame.
            auto it = std::upper_bound(c.spans.begin(), c.spans.end(), e.frame,
                                       [](int f, const FrameRange& s) { return f < s.first; });
            if (it != c.spans.begin() && std::prev(it)->contains(e.frame)) down = true;
        }
        if (!down) flight.push_back(e);
    }
    // Thinned after the flight test, so that a grounded bump does not hide a flight apex.
    std::vector<std::size_t> order(flight.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return flight[a].prominence > flight[b].prominence; });
    std::vector<Extreme> kept;
    std::set<int> taken;
    for (std::size_t i : order) {
        if (!separated(taken, flight[i].frame, sep)) continue;
        taken.insert(flight[i].frame);
        kept.push_back(flight[i]);
    }
    std::sort(kept.begin(), kept.end(), [](const Extreme& a, const Extreme& b) { return a.frame < b.frame; });
    return kept;
}

std::vector<Extreme> group_extremes(const Positions& world, int hips, const std::vector<Extreme>& extremes,
                                    int min_separation, double height, const ExtremeSettings& settings) {
    std::vector<Extreme> out;
    const auto signal = [&](const Extreme& e, int f) {
        return (e.apex ? world.at(f, hips).y : glm::length(world.at(f, e.joint) - world.at(f, hips))) / height;
    };
    const auto relative = [&](const Extreme& e) {
        return e.prominence / (e.apex ? settings.apex_prominence : settings.prominence);
    };
    std::size_t i = 0;
    while (i < extremes.size()) {
        std::size_t j = i + 1;
        while (j < extremes.size() && extremes[j].frame - extremes[j - 1].frame < min_separation) ++j;
        if (j == i + 1) {
            out.push_back(extremes[i]);
        } else {
            int best = extremes[i].frame;
            double best_score = -1e300;
            for (int f = extremes[i].frame; f <= extremes[j - 1].frame; ++f) {
                double score = 0.0;
                for (std::size_t k = i; k < j; ++k) {
                    const Extreme& e = extremes[k];
                    score += (signal(e, f) - (e.value - e.prominence)) / e.prominence;
                }
                if (score > best_score) {
                    best_score = score;
                    best = f;
                }
            }
            std::size_t lead = i;
            for (std::size_t k = i + 1; k < j; ++k)
                if (relative(extremes[k]) > relative(extremes[lead])) lead = k;
            Extreme g = extremes[lead];
            g.frame = best;
            g.value = signal(g, best);
            out.push_back(g);
        }
        i = j;
    }
    return out;
}

}  // namespace monaca
