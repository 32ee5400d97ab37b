// Foot contacts (spec §3.1, paper §6 (B)).
#include "monaca/contacts.hpp"

#include "monaca/error.hpp"
#include "monaca/speed.hpp"
#include "settings_rows.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace monaca {

void ContactSettings::validate() const { detail::check_rows(*this); }

std::vector<FrameRange> contact_spans(const std::vector<bool>& in_contact, int max_gap_frames,
                                      int min_frames) {
    std::vector<FrameRange> runs;
    const int n = static_cast<int>(in_contact.size());
    for (int k = 0; k < n;) {
        if (!in_contact[static_cast<std::size_t>(k)]) { ++k; continue; }
        int e = k;
        while (e + 1 < n && in_contact[static_cast<std::size_t>(e + 1)]) ++e;
        runs.push_back({k, e});
        k = e + 1;
    }
    std::vector<FrameRange> merged;
    for (const FrameRange& r : runs) {
        // gap = frames strictly between the two runs
        if (!merged.empty() && r.first - merged.back().last - 1 <= max_gap_frames)
            merged.back().last = r.last;
        else
            merged.push_back(r);
    }
    std::vector<FrameRange> out;
    for (const FrameRange& r : merged)
        if (r.length() >= min_frames) out.push_back(r);
    return out;
}

std::vector<FootContacts> foot_contacts(const Positions& positions, double fps, double height,
                                        const std::vector<int>& feet,
                                        const ContactSettings& settings,
                                        int first_usable_frame) {
    settings.validate();
    if (!(std::isfinite(fps) && fps > 0.0)) {
        std::ostringstream os;
        os << "fps: value " << fps << " must be positive and finite";
        throw InputError(os.str());
    }
    if (!(std::isfinite(height) && height > 0.0)) {
        std::ostringstream os;
        os << "value " << height << " must be a positive character height";
        throw SettingsError("contacts.height", os.str());
    }
    const int F = positions.num_frames, J = positions.num_joints;
    for (int j : feet)
        if (j < 0 || j >= J) {
            std::ostringstream os;
            os << "joint index " << j << " is outside [0, " << J - 1 << "]";
            throw SettingsError("contacts.feet", os.str());
        }
    if (F > 0) require_range("contacts.first_usable_frame", first_usable_frame, 0, F - 1);
    else require_range("contacts.first_usable_frame", first_usable_frame, 0, 0);

    const int lo = first_usable_frame;
    const int max_gap = static_cast<int>(std::floor(settings.max_gap * fps + 1e-9));
    const int min_len = std::max(1, static_cast<int>(std::ceil(settings.min_duration * fps - 1e-9)));
    std::vector<FootContacts> out;
    for (int j : feet) {
        FootContacts fc;
        fc.joint = j;
        fc.speed.assign(static_cast<std::size_t>(F), 0.0);
        if (F - lo >= 1) {
            const int n = F - lo;
            std::vector<double> v(static_cast<std::size_t>(n), 0.0), y(static_cast<std::size_t>(n));
            for (int k = 0; k < n; ++k) {
                const Vec3& p = positions.at(lo + k, j);
                if (!(std::isfinite(p.x) && std::isfinite(p.y) && std::isfinite(p.z))) {
                    std::ostringstream os;
                    os << "positions: non-finite value at frame " << lo + k << ", joint " << j;
                    throw InputError(os.str());
                }
                y[static_cast<std::size_t>(k)] = p.y;
                if (k > 0)
                    v[static_cast<std::size_t>(k)] =
                        glm::length(p - positions.at(lo + k - 1, j)) * fps / height;
            }
            if (n >= 2) v[0] = v[1];  // d(0) := d(1), as for S (spec §3.1)
            v = gaussian_lowpass(v, settings.filter_sigma, fps, EdgeMode::Reflect);
            fc.ground_level = percentile(y, settings.low_percentile);
            const double ceiling = fc.ground_level + settings.height_tolerance * height;
            std::vector<bool> flags(static_cast<std::size_t>(F), false);
            for (int k = 0; k < n; ++k) {
                fc.speed[static_cast<std::size_t>(lo + k)] = v[static_cast<std::size_t>(k)];
                flags[static_cast<std::size_t>(lo + k)] =
                    v[static_cast<std::size_t>(k)] < settings.speed_threshold &&
                    (settings.height_tolerance >= 1.0 || y[static_cast<std::size_t>(k)] <= ceiling);
            }
            for (int k = 0; k < lo; ++k) fc.speed[static_cast<std::size_t>(k)] = v.front();
            fc.spans = contact_spans(flags, max_gap, min_len);
        }
        out.push_back(std::move(fc));
    }
    return out;
}

}  // namespace monaca
