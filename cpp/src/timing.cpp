#include "monaca/timing.hpp"

#include "monaca/error.hpp"

#include <algorithm>
#include <cmath>

namespace monaca {

const char* to_string(HoldPlacement hold) {
    switch (hold) {
        case HoldPlacement::Start: return "start";
        case HoldPlacement::End: return "end";
        case HoldPlacement::Split: return "split";
        case HoldPlacement::SourceTime: return "source_time";
    }
    return "?";
}

HoldPlacement hold_placement_from_string(const std::string& name, const char* parameter) {
    for (HoldPlacement h : {HoldPlacement::Start, HoldPlacement::End, HoldPlacement::Split, HoldPlacement::SourceTime})
        if (name == to_string(h)) return h;
    throw SettingsError(parameter, "unknown hold placement '" + name + "'; expected start, end, split or source_time");
}

std::vector<int> key_out_frames(const std::vector<int>& keys, const std::vector<int>& komas, double fps_in,
                                double fps_out) {
    if (keys.empty()) return {};
    if (komas.size() + 1 != keys.size())
        throw SettingsError("timing.koma", "needs one koma per key interval");
    const double r = fps_out / fps_in;
    std::vector<int> out(keys.size());
    // The output starts at the first key (a clip whose synthetic T-pose frame 0 was dropped
    // starts at its frame 1), so output frame 0 is the first drawing.
    out[0] = 0;
    for (std::size_t i = 1; i < keys.size(); ++i) {
        const int k = komas[i - 1];
        require_range("timing.koma", k, 1, 4);
        const double raw = (keys[i] - keys[0]) * r;
        const long m = std::max(1L, std::lround((raw - out[i - 1]) / k));
        out[i] = out[i - 1] + static_cast<int>(m) * k;
    }
    return out;
}

std::vector<int> interval_slots(const std::vector<int>& key_out, const std::vector<int>& komas) {
    std::vector<int> s;
    for (std::size_t i = 0; i + 1 < key_out.size(); ++i) s.push_back((key_out[i + 1] - key_out[i]) / komas[i]);
    return s;
}

std::vector<Drawing> lay_out(const std::vector<IntervalTiming>& intervals, double fps_in, double fps_out) {
    if (intervals.empty()) throw SettingsError("timing", "a schedule needs at least one key interval");
    require_range("timing.fps_out", fps_out, 1.0, 1000.0);
    std::vector<int> keys, komas;
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        const IntervalTiming& iv = intervals[i];
        if (i == 0) keys.push_back(iv.start);
        else if (iv.start != intervals[i - 1].end)
            throw SettingsError("timing.intervals", "interval " + std::to_string(i) + " does not start where interval " +
                                                        std::to_string(i - 1) + " ends");
        if (iv.end <= iv.start)
            throw SettingsError("timing.intervals", "interval " + std::to_string(i) + " has end <= start");
        keys.push_back(iv.end);
        komas.push_back(iv.koma);
    }
    const std::vector<int> out = key_out_frames(keys, komas, fps_in, fps_out);
    const std::vector<int> slots = interval_slots(out, komas);

    std::vector<Drawing> drawings;
    for (std::size_t i = 0; i < intervals.size(); ++i) {
        const IntervalTiming& iv = intervals[i];
        const int k = iv.koma, s = slots[i], o = out[i];
        const int obake_hold = iv.obake_hold == 0 ? k : iv.obake_hold;
        require_range("timing.obake_hold", obake_hold, 1, k);
        const bool full_obake = obake_hold == k;

        struct Item { int source; DrawingRole role; };
        std::vector<Item> items{{iv.start, DrawingRole::Key}};
        {
            std::size_t a = 0, b = 0;
            while (a < iv.inbetweens.size() || b < iv.obake.size()) {
                const bool take_ib = b >= iv.obake.size() || (a < iv.inbetweens.size() && iv.inbetweens[a] < iv.obake[b]);
                const int f = take_ib ? iv.inbetweens[a++] : iv.obake[b++];
                if (f <= iv.start || f >= iv.end)
                    throw SettingsError("timing.intervals", "interval " + std::to_string(i) + ": drawing at source frame " +
                                                                std::to_string(f) + " is not inside (" +
                                                                std::to_string(iv.start) + ", " + std::to_string(iv.end) + ")");
                if (items.size() > 1 && f <= items.back().source)
                    throw SettingsError("timing.intervals", "interval " + std::to_string(i) +
                                                                ": in-between and obake frames must be distinct and increasing");
                items.push_back({f, take_ib ? DrawingRole::Inbetween : DrawingRole::Obake});
            }
        }
        // Items that take a slot of their own; a sub-koma obake squeezes into the one before it.
        std::vector<int> slot_items;
        for (std::size_t j = 0; j < items.size(); ++j)
            if (items[j].role != DrawingRole::Obake || full_obake) slot_items.push_back(static_cast<int>(j));
        const int d = static_cast<int>(slot_items.size());
        if (d > s)
            throw SettingsError("timing.intervals",
                                "interval " + std::to_string(i) + " (source frames " + std::to_string(iv.start) + "-" +
                                    std::to_string(iv.end) + ") needs " + std::to_string(d) + " slots of " +
                                    std::to_string(k) + " frames for its key and drawings but has " + std::to_string(s));
        const int extra = s - d;
        // Slots the start key keeps beyond its own, whatever the placement (an extreme's hold).
        const int key_extra = std::clamp(iv.key_slots - 1, 0, extra);
        std::vector<int> first_slot(static_cast<std::size_t>(d));
        int end_copy_slots = 0;
        switch (iv.hold) {
            case HoldPlacement::Start:
                for (int j = 0; j < d; ++j) first_slot[static_cast<std::size_t>(j)] = j == 0 ? 0 : j + extra;
                break;
            case HoldPlacement::End:
                for (int j = 0; j < d; ++j) first_slot[static_cast<std::size_t>(j)] = j == 0 ? 0 : j + key_extra;
                end_copy_slots = extra - key_extra;
                break;
            case HoldPlacement::Split: {
                const int lead = std::max(key_extra, (extra + 1) / 2);
                for (int j = 0; j < d; ++j) first_slot[static_cast<std::size_t>(j)] = j == 0 ? 0 : j + lead;
                end_copy_slots = extra - lead;
                break;
            }
            case HoldPlacement::SourceTime: {
                int prev = key_extra;
                for (int j = 1; j < d; ++j) {
                    const int src = items[static_cast<std::size_t>(slot_items[static_cast<std::size_t>(j)])].source;
                    const double t = static_cast<double>(src - iv.start) / (iv.end - iv.start) * s;
                    int slot = static_cast<int>(std::lround(t));
                    slot = std::clamp(slot, prev + 1, s - (d - j));
                    first_slot[static_cast<std::size_t>(j)] = prev = slot;
                }
                break;
            }
        }
        const int used_end = s - end_copy_slots;
        for (int j = 0; j < d; ++j) {
            const int a = first_slot[static_cast<std::size_t>(j)];
            const int b = j + 1 < d ? first_slot[static_cast<std::size_t>(j + 1)] : used_end;
            const Item& it = items[static_cast<std::size_t>(slot_items[static_cast<std::size_t>(j)])];
            drawings.push_back({it.source, o + a * k, (b - a) * k, it.role, static_cast<int>(i), 0});
            // Sub-koma obake that follow this item in source order take their frames from its end.
            const int next_item = j + 1 < d ? slot_items[static_cast<std::size_t>(j + 1)] : static_cast<int>(items.size());
            const int run = next_item - slot_items[static_cast<std::size_t>(j)] - 1;
            if (run > 0) {
                Drawing& host = drawings.back();
                if (host.hold - run * obake_hold < 1)
                    throw SettingsError("timing.obake_hold",
                                        "interval " + std::to_string(i) + ": " + std::to_string(run) + " obake of " +
                                            std::to_string(obake_hold) + " frames do not fit in the " +
                                            std::to_string(host.hold) + "-frame drawing before them");
                host.hold -= run * obake_hold;
                int at = host.out_frame + host.hold;
                for (int r = 1; r <= run; ++r) {
                    const Item& ob = items[static_cast<std::size_t>(slot_items[static_cast<std::size_t>(j)] + r)];
                    drawings.push_back({ob.source, at, obake_hold, DrawingRole::Obake, static_cast<int>(i), 0});
                    at += obake_hold;
                }
            }
        }
        if (end_copy_slots > 0)
            // The end key drawn early and held: the pose of the next interval's first drawing.
            drawings.push_back({iv.end, o + used_end * k, end_copy_slots * k, DrawingRole::Key, static_cast<int>(i), 0});
    }
    const IntervalTiming& last = intervals.back();
    drawings.push_back({last.end, out.back(), last.koma, DrawingRole::Key, static_cast<int>(intervals.size() - 1), 0});
    return drawings;
}

}  // namespace monaca
