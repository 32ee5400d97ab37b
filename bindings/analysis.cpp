// Speed distribution, key poses and foot contacts (spec §3.1). Arrays in, arrays out; the
// algorithms are in cpp/src/speed.cpp, keyposes.cpp and contacts.cpp. Settings cross as the
// classes of stage_settings.cpp.
#include "bindings.hpp"
#include "repr.hpp"

#include "monaca/contacts.hpp"
#include "monaca/keyposes.hpp"
#include "monaca/speed.hpp"

#include <string>
#include <vector>

namespace py = pybind11;
using namespace monaca;
using monaca_py::CArray;

namespace {

std::vector<double> doubles_1d(const py::handle& obj, const char* what) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError(what, "expected an array of float64");
    if (arr.ndim() != 1)
        throw SettingsError(what, "expected a 1-D array, got ndim " + std::to_string(arr.ndim()));
    return std::vector<double>(arr.data(), arr.data() + arr.size());
}

monaca_py::Array<double, 0> to_array(const std::vector<double>& v) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

monaca_py::Array<int, 0> to_array(const std::vector<int>& v) {
    return py::array_t<int>(static_cast<py::ssize_t>(v.size()), v.data());
}

/// (F, J, 3) or (F, J, 2) positions; returns the dimension.
int positions_dim(const py::handle& obj) {
    CArray arr = CArray::ensure(obj);
    if (!arr) throw SettingsError("positions", "expected an array of float64");
    if (arr.ndim() != 3 || (arr.shape(2) != 3 && arr.shape(2) != 2))
        throw SettingsError("positions", "expected shape (frames, joints, 3) or (frames, joints, 2)");
    return static_cast<int>(arr.shape(2));
}

EdgeMode edge_from_string(const std::string& s, const char* what) {
    if (s == "reflect") return EdgeMode::Reflect;
    if (s == "nearest") return EdgeMode::Nearest;
    throw SettingsError(what, "unknown edge mode '" + s + "'; expected 'reflect' or 'nearest'");
}

monaca_py::AnyDict tpose_dict(const TposeCheck& c) {
    monaca_py::AnyDict d;
    d["first_usable_frame"] = c.first_usable_frame;
    d["spike"] = c.spike;
    d["reference"] = c.reference;
    d["rest_max"] = c.rest_max;
    d["rest_p99"] = c.rest_p99;
    d["ratio"] = c.ratio;
    return d;
}

monaca_py::AnyDict keypose_result(const KeyposeResult& r) {
    monaca_py::AnyDict d;
    d["keyposes"] = to_array(r.keyposes);
    d["automatic"] = to_array(r.automatic);
    d["fixed"] = to_array(r.fixed);
    std::vector<int> frame, rank;
    std::vector<double> strength, relative;
    std::vector<int> selected;
    for (const KeyposeCandidate& c : r.candidates) {
        frame.push_back(c.frame);
        rank.push_back(c.rank);
        strength.push_back(c.strength);
        relative.push_back(c.relative_strength);
        selected.push_back(c.selected ? 1 : 0);
    }
    monaca_py::AnyDict c;
    c["frame"] = to_array(frame);
    c["strength"] = to_array(strength);
    c["relative_strength"] = to_array(relative);
    c["rank"] = to_array(rank);
    c["selected"] = to_array(selected);
    d["candidates"] = c;
    d["speed"] = to_array(r.speed);
    d["filtered_speed"] = to_array(r.filtered_speed);
    d["speed_range"] = r.speed_range;
    d["first_usable_frame"] = r.first_usable_frame;
    d["tpose"] = tpose_dict(r.tpose);
    d["automatic_count"] = r.automatic_count;
    d["window_frames"] = r.window_frames;
    d["min_separation_frames"] = r.min_separation_frames;
    return d;
}

}  // namespace

void bind_analysis(py::module_& m) {
    py::class_<KeyposeCandidate>(m, "KeyposeCandidate", "A speed valley considered as a key pose (keyposes.hpp).")
        .def_readonly("frame", &KeyposeCandidate::frame)
        .def_readonly("strength", &KeyposeCandidate::strength)
        .def_readonly("relative_strength", &KeyposeCandidate::relative_strength)
        .def_readonly("rank", &KeyposeCandidate::rank)
        .def_readonly("selected", &KeyposeCandidate::selected)
        .def("__repr__", monaca_py::fields_repr({"frame", "strength", "relative_strength", "rank", "selected"}));
    m.def(
        "joint_displacements",
        [](const monaca_py::Positions2Dor3DArg& positions) -> monaca_py::Array<double, 0, 0> {
            JointScalars d;
            if (positions_dim(positions) == 3) {
                const auto arg = monaca_py::frames_joints_arg<Positions>(positions, 3, "positions");
                const Positions& p = arg.get();
                py::gil_scoped_release release;
                d = joint_displacements(p);
            } else {
                const auto arg = monaca_py::frames_joints_arg<Positions2D>(positions, 2, "positions");
                const Positions2D& p = arg.get();
                py::gil_scoped_release release;
                d = joint_displacements(p);
            }
            py::array_t<double> out({static_cast<py::ssize_t>(d.num_frames),
                                     static_cast<py::ssize_t>(d.num_joints)});
            std::copy(d.data.begin(), d.data.end(), out.mutable_data());
            return out;
        },
        py::arg("positions"), "(F, J, 3|2) positions -> (F, J) displacements d_j(k).");

    m.def(
        "speed_distribution",
        [](const monaca_py::Positions2Dor3DArg& positions, double fps) {
            std::vector<double> s;
            if (positions_dim(positions) == 3) {
                const auto arg = monaca_py::frames_joints_arg<Positions>(positions, 3, "positions");
                const Positions& p = arg.get();
                py::gil_scoped_release release;
                s = speed_distribution(p, fps);
            } else {
                const auto arg = monaca_py::frames_joints_arg<Positions2D>(positions, 2, "positions");
                const Positions2D& p = arg.get();
                py::gil_scoped_release release;
                s = speed_distribution(p, fps);
            }
            return to_array(s);
        },
        py::arg("positions"), py::arg("fps"), "(F, J, 3|2) positions -> (F,) speed S(k).");

    m.def(
        "gaussian_lowpass",
        [](const monaca_py::FramesArg& signal, double sigma, double fps, const std::string& edge) {
            const std::vector<double> x = doubles_1d(signal, "signal");
            const EdgeMode e = edge_from_string(edge, "edge");
            std::vector<double> y;
            {
                py::gil_scoped_release release;
                y = gaussian_lowpass(x, sigma, fps, e);
            }
            return to_array(y);
        },
        py::arg("signal"), py::arg("sigma"), py::arg("fps"), py::arg("edge") = "reflect");

    m.def(
        "detect_tpose_frame",
        [](const monaca_py::FramesArg& speed, bool enabled, double ratio) {
            TposeGuardSettings s;
            s.enabled = enabled;
            s.ratio = ratio;
            return tpose_dict(detect_tpose_frame(doubles_1d(speed, "speed"), s));
        },
        py::arg("speed"), py::arg("enabled") = true, py::arg("ratio") = TposeGuardSettings{}.ratio);

    m.def(
        "select_keyposes",
        [](const monaca_py::PositionsArg& positions, double fps, const KeyposeSettings& s,
           const std::vector<int>& fixed) {
            const auto arg = monaca_py::frames_joints_arg<Positions>(positions, 3, "positions");
            const Positions& p = arg.get();
            KeyposeResult r;
            {
                py::gil_scoped_release release;
                r = select_keyposes(p, fps, s, fixed);
            }
            return keypose_result(r);
        },
        py::arg("positions"), py::arg("fps"), py::arg("settings") = KeyposeSettings{},
        py::arg("fixed") = std::vector<int>{});

    m.def(
        "select_keyposes_from_speed",
        [](const monaca_py::FramesArg& speed, double fps, const KeyposeSettings& s,
           const std::vector<int>& fixed) {
            const std::vector<double> v = doubles_1d(speed, "speed");
            KeyposeResult r;
            {
                py::gil_scoped_release release;
                r = select_keyposes_from_speed(v, fps, s, fixed);
            }
            return keypose_result(r);
        },
        py::arg("speed"), py::arg("fps"), py::arg("settings") = KeyposeSettings{},
        py::arg("fixed") = std::vector<int>{});

    m.def(
        "foot_contacts",
        [](const monaca_py::PositionsArg& positions, double fps, double height, const std::vector<int>& feet,
           const ContactSettings& s, int first_usable_frame) {
            const auto arg = monaca_py::frames_joints_arg<Positions>(positions, 3, "positions");
            const Positions& p = arg.get();
            std::vector<FootContacts> r;
            {
                py::gil_scoped_release release;
                r = foot_contacts(p, fps, height, feet, s, first_usable_frame);
            }
            monaca_py::DictList out;
            for (const FootContacts& c : r) {
                monaca_py::AnyDict d;
                d["joint"] = c.joint;
                monaca_py::SpanList spans;
                for (const FrameRange& f : c.spans) spans.append(py::make_tuple(f.first, f.last));
                d["spans"] = spans;
                d["ground_level"] = c.ground_level;
                d["speed"] = to_array(c.speed);
                out.append(d);
            }
            return out;
        },
        py::arg("positions"), py::arg("fps"), py::arg("height"), py::arg("feet"),
        py::arg("settings") = ContactSettings{}, py::arg("first_usable_frame") = 0);

    m.def(
        "contact_spans",
        [](const std::vector<bool>& flags, int max_gap_frames, int min_frames) {
            monaca_py::SpanList spans;
            for (const FrameRange& f : contact_spans(flags, max_gap_frames, min_frames))
                spans.append(py::make_tuple(f.first, f.last));
            return spans;
        },
        py::arg("in_contact"), py::arg("max_gap_frames"), py::arg("min_frames"));
}
