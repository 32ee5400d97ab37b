// Key pose selection (spec §3.1, paper §4.1).
#include "monaca/keyposes.hpp"

#include "monaca/error.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <map>
#include <numeric>
#include <set>
#include <sstream>
#include <string>

namespace monaca {

void KeyposeSettings::validate() const {
    detail::check_rows(*this);
    tpose.validate();
}

std::vector<int> local_minima(const std::vector<double>& s, int lo, int hi, double tolerance) {
    std::vector<int> out;
    if (lo < 0 || hi >= static_cast<int>(s.size()) || hi - lo < 2) return out;
    int k = lo + 1;
    while (k < hi) {  // every step advances k by at least one
        // The run of frames equal (within tolerance) to s[k]; compared with its first value
        // so a slow drift is not taken for a plateau.
        int b = k;
        while (b + 1 <= hi && std::abs(s[static_cast<std::size_t>(b + 1)] -
                                       s[static_cast<std::size_t>(k)]) <= tolerance)
            ++b;
        if (b < hi) {
            const double v = s[static_cast<std::size_t>(k)];
            const bool left_higher = s[static_cast<std::size_t>(k - 1)] > v + tolerance;
            const bool right_higher = s[static_cast<std::size_t>(b + 1)] > v + tolerance;
            if (left_higher && right_higher) out.push_back(k + (b - k) / 2);
        }
        k = b + 1;
    }
    return out;
}

double valley_depth(const std::vector<double>& s, int k, int lo, int hi, int window,
                    double tolerance) {
    const int a = std::max(lo, k - window), b = std::min(hi, k + window);
    const double v = s[static_cast<std::size_t>(k)];
    // Each side rises to its highest point before the signal drops below s(k) again (or the
    // window ends): the col on that side. Values within the tolerance of s(k) are the same
    // plateau, so a plateau centre is not cut off by rounding noise next to it.
    const double floor = v - tolerance;
    double left = v, right = v;
    for (int i = k - 1; i >= a && s[static_cast<std::size_t>(i)] >= floor; --i)
        left = std::max(left, s[static_cast<std::size_t>(i)]);
    for (int i = k + 1; i <= b && s[static_cast<std::size_t>(i)] >= floor; ++i)
        right = std::max(right, s[static_cast<std::size_t>(i)]);
    return std::min(left, right) - v;
}

KeyposeResult select_keyposes(const Positions& positions, double fps,
                              const KeyposeSettings& settings, const std::vector<int>& fixed) {
    settings.validate();
    return select_keyposes_from_speed(speed_distribution(positions, fps), fps, settings, fixed);
}

KeyposeResult select_keyposes_from_speed(const std::vector<double>& speed_in, double fps,
                                         const KeyposeSettings& settings,
                                         const std::vector<int>& fixed_in) {
    settings.validate();
    if (!(std::isfinite(fps) && fps > 0.0)) {
        std::ostringstream os;
        os << "fps: value " << fps << " must be positive and finite";
        throw InputError(os.str());
    }
    for (std::size_t i = 0; i < speed_in.size(); ++i)
        if (!std::isfinite(speed_in[i]))
            throw InputError("speed: non-finite value at frame " + std::to_string(i));

    KeyposeResult r;
    const int F = static_cast<int>(speed_in.size());
    r.window_frames = std::max(1, static_cast<int>(std::lround(settings.window * fps)));
    // ceil with a little slack so that 0.25 s at 120 fps is 30 frames, not 31.
    r.min_separation_frames =
        std::max(1, static_cast<int>(std::ceil(settings.min_separation * fps - 1e-9)));
    if (F == 0) {
        if (!fixed_in.empty())
            throw SettingsError("keyposes.fixed", "the clip has no frames");
        return r;
    }

    r.tpose = detect_tpose_frame(speed_in, settings.tpose);
    const int lo = r.tpose.first_usable_frame, hi = F - 1;
    r.first_usable_frame = lo;

    // S as if the clip began at `lo`: S(lo) := S(lo + 1) is d_j(lo) := d_j(lo + 1), since
    // S(k) depends on frame k's displacements only.
    r.speed = speed_in;
    if (lo > 0)
        for (int k = 0; k <= lo; ++k)
            r.speed[static_cast<std::size_t>(k)] = speed_in[static_cast<std::size_t>(lo + 1)];

    const std::vector<double> usable(r.speed.begin() + lo, r.speed.end());
    const std::vector<double> filtered =
        gaussian_lowpass(usable, settings.filter_sigma, fps, settings.filter_edge);
    r.filtered_speed.assign(static_cast<std::size_t>(F), filtered.front());
    std::copy(filtered.begin(), filtered.end(), r.filtered_speed.begin() + lo);
    // The reference of the relative depth is a robust range (issue 16): the range of the
    // low-passed S after S is clipped at its 99th percentile, so that a few glitch frames
    // (whose low-passed bump would be the clip's top speed) cannot set it. On the shared
    // takes it is 0.97–1.0 of the plain range (max − min of the low-passed S), and every
    // clip keeps its key poses.
    {
        std::vector<double> clipped = usable;
        const double cap = percentile(usable, kSpeedRangePercentile);
        for (double& v : clipped) v = std::min(v, cap);
        const std::vector<double> fc = gaussian_lowpass(clipped, settings.filter_sigma, fps, settings.filter_edge);
        const auto mm = std::minmax_element(fc.begin(), fc.end());
        r.speed_range = *mm.second - *mm.first;
        if (!(r.speed_range > 0.0)) {  // S still on 99% of the frames: the plain range
            const auto pm = std::minmax_element(filtered.begin(), filtered.end());
            r.speed_range = *pm.second - *pm.first;
        }
    }
    const std::vector<double>& fs = r.filtered_speed;

    // Fixed keys: sorted, unique, inside the usable frames.
    r.fixed = fixed_in;
    std::sort(r.fixed.begin(), r.fixed.end());
    r.fixed.erase(std::unique(r.fixed.begin(), r.fixed.end()), r.fixed.end());
    for (int f : r.fixed) {
        if (f < 0 || f > hi) {
            std::ostringstream os;
            os << "frame " << f << " is outside the clip [0, " << hi << "]";
            throw SettingsError("keyposes.fixed", os.str());
        }
        if (f < lo) {
            std::ostringstream os;
            os << "frame " << f << " is the synthetic T-pose frame excluded by the guard "
               << "(disable keyposes.tpose_guard to use it)";
            throw SettingsError("keyposes.fixed", os.str());
        }
    }

    // Candidates. Values within 1e-9 of the speed range are equal: the filter's rounding
    // would otherwise split an exactly still stretch into spurious minima.
    const double tol = 1e-9 * r.speed_range;
    std::vector<int> minima = r.speed_range > 0.0 ? local_minima(fs, lo, hi, tol)
                                                  : std::vector<int>{};
    for (int k : minima) {
        if (std::binary_search(r.fixed.begin(), r.fixed.end(), k)) continue;
        // Shrink the window so it stops before the nearest fixed key on each side (paper
        // §4.1: lower priority near user keys).
        int a = lo, b = hi;
        auto it = std::lower_bound(r.fixed.begin(), r.fixed.end(), k);
        if (it != r.fixed.end()) b = std::min(b, *it - 1);
        if (it != r.fixed.begin()) a = std::max(a, *(it - 1) + 1);
        KeyposeCandidate c;
        c.frame = k;
        c.strength = std::max(0.0, valley_depth(fs, k, a, b, r.window_frames, tol));
        c.relative_strength = std::min(1.0, c.strength / r.speed_range);
        r.candidates.push_back(c);
    }

    // Rank once by strength (ties: earlier frame first, so the order is deterministic), then
    // accept greedily when separated from every key accepted so far. Only ever adding makes
    // the selection for N a prefix of this order (the superset property).
    std::vector<std::size_t> order(r.candidates.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
        return r.candidates[x].strength > r.candidates[y].strength;
    });
    std::set<int> taken(r.fixed.begin(), r.fixed.end());
    taken.insert(lo);
    taken.insert(hi);
    const int sep = r.min_separation_frames;
    int next_rank = 0;
    std::vector<std::size_t> accepted;
    for (std::size_t idx : order) {
        const int k = r.candidates[idx].frame;
        auto it = taken.lower_bound(k);  // taken always holds lo and hi, so both sides exist
        const bool far_right = it == taken.end() || *it - k >= sep;
        const bool far_left = it == taken.begin() || k - *std::prev(it) >= sep;
        if (far_left && far_right) {
            r.candidates[idx].rank = next_rank++;
            taken.insert(k);
            accepted.push_back(idx);
        }
    }

    std::size_t n = accepted.size();
    if (settings.count >= 0) {
        n = std::min(n, static_cast<std::size_t>(settings.count));
    } else {
        // Ranked candidates come in non-increasing strength, so the threshold cuts a prefix.
        n = 0;
        while (n < accepted.size() &&
               r.candidates[accepted[n]].relative_strength >= settings.depth_threshold)
            ++n;
    }
    for (std::size_t i = 0; i < n; ++i) {
        r.candidates[accepted[i]].selected = true;
        r.automatic.push_back(r.candidates[accepted[i]].frame);
    }
    r.automatic_count = static_cast<int>(n);

    std::set<int> keys(r.fixed.begin(), r.fixed.end());
    keys.insert(lo);
    keys.insert(hi);
    keys.insert(r.automatic.begin(), r.automatic.end());
    r.keyposes.assign(keys.begin(), keys.end());
    return r;
}

const char* to_string(KeyKind kind) {
    switch (kind) {
        case KeyKind::Valley: return "valley";
        case KeyKind::Extreme: return "extreme";
        case KeyKind::Fixed: return "fixed";
        case KeyKind::Contact: return "contact";
    }
    return "?";
}

KeyKind key_kind_from_string(const std::string& name, const char* parameter) {
    for (KeyKind k : {KeyKind::Valley, KeyKind::Extreme, KeyKind::Fixed, KeyKind::Contact})
        if (name == to_string(k)) return k;
    throw SettingsError(parameter, "unknown key pose kind '" + name + "'; expected valley, extreme, fixed or contact");
}

MergedKeyposes merge_keyposes(const std::vector<KeySource>& sources, int min_separation,
                              const std::vector<FrameRange>& takes, const std::vector<FrameRange>& holds) {
    std::map<int, KeyKind> keys;
    for (const KeySource& k : sources)
        if (k.kind == KeyKind::Fixed) keys.emplace(k.frame, KeyKind::Fixed);
    // Both lists are increasing and disjoint: the one range that can hold a frame is the last
    // one starting at or before it.
    auto in = [](const std::vector<FrameRange>& v, int f, bool strict) {
        auto it = std::upper_bound(v.begin(), v.end(), f, [](int x, const FrameRange& r) { return x < r.first; });
        if (it == v.begin()) return false;
        const FrameRange& r = *std::prev(it);
        return strict ? f > r.first && f < r.last : r.contains(f);
    };
    std::vector<FrameRange> hs = holds, ts = takes;
    std::sort(hs.begin(), hs.end(), [](const FrameRange& a, const FrameRange& b) { return a.first < b.first; });
    std::sort(ts.begin(), ts.end(), [](const FrameRange& a, const FrameRange& b) { return a.first < b.first; });
    const int sep = std::max(1, min_separation);
    for (const KeySource& k : sources) {
        if (k.kind == KeyKind::Fixed || keys.count(k.frame)) continue;
        if (!ts.empty() && !in(ts, k.frame, false)) continue;
        if (in(hs, k.frame, true)) continue;
        auto it = keys.lower_bound(k.frame);
        if (it != keys.end() && it->first - k.frame < sep) continue;
        if (it != keys.begin() && k.frame - std::prev(it)->first < sep) continue;
        keys.emplace(k.frame, k.kind);
    }
    MergedKeyposes out;
    for (const auto& [f, kind] : keys) {
        out.keyposes.push_back(f);
        out.kinds.push_back(kind);
    }
    return out;
}

}  // namespace monaca
