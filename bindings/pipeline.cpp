// The whole conversion and the settings table. Settings cross as JSON text (one parser,
// one validator: parse_settings); results come back as the schedule's JSON text, the
// two motions, and the intermediate analysis as plain Python values and arrays.
#include "bindings.hpp"

#include "monaca/pipeline.hpp"

namespace py = pybind11;
using namespace monaca;

namespace {

py::dict info_dict(const SettingInfo& i) {
    py::dict d;
    d["name"] = i.name;
    d["type"] = i.type;
    d["default"] = std::visit([](const auto& v) { return py::cast(v); }, i.default_value);
    d["min"] = i.min;
    d["max"] = i.max;
    d["choices"] = i.choices;
    d["help"] = i.help;
    d["unit"] = i.unit;
    d["section"] = i.section;
    return d;
}

py::dict analysis_dict(Analysis& an) {
    py::dict d;
    d["height"] = an.height;
    d["roles"] = an.roles;
    d["keyposes"] = an.keyposes.keyposes;
    d["automatic_keyposes"] = an.keyposes.automatic;
    d["fixed_keyposes"] = an.keyposes.fixed;
    d["first_usable_frame"] = an.keyposes.first_usable_frame;
    d["speed"] = an.keyposes.speed;
    d["filtered_speed"] = an.keyposes.filtered_speed;
    py::list cands;
    for (const KeyposeCandidate& c : an.keyposes.candidates) {
        py::dict cd;
        cd["frame"] = c.frame;
        cd["strength"] = c.strength;
        cd["relative_strength"] = c.relative_strength;
        cd["rank"] = c.rank;
        cd["selected"] = c.selected;
        cands.append(cd);
    }
    d["candidates"] = cands;
    py::list contacts;
    for (const FootContacts& f : an.contacts) contacts.append(monaca_py::ranges(f.spans));
    d["contacts"] = contacts;
    d["projected"] = monaca_py::to_numpy(std::move(an.projected), 2);
    d["interval_ends"] = monaca_py::to_numpy(std::move(an.interval_ends), 2);
    d["fast"] = an.fast;
    py::list kinds;
    for (KeyKind k : an.keypose_kinds) kinds.append(std::string(to_string(k)));
    d["keyposes_kind"] = kinds;
    py::list extremes;
    for (const Extreme& e : an.extremes) extremes.append(monaca_py::extreme_dict(e));
    d["extremes"] = extremes;
    py::list defects;
    for (const Defect& x : an.defects.defects) defects.append(monaca_py::defect_dict(x));
    d["defects"] = defects;
    d["takes"] = monaca_py::ranges(an.defects.takes);
    d["spikes"] = monaca_py::ranges(an.defects.spikes);
    d["holds"] = monaca_py::ranges(an.defects.holds);
    d["held"] = an.held;
    py::list ibs;
    for (const InbetweenResult& r : an.inbetweens) {
        py::dict rd;
        rd["frames"] = r.frames;
        rd["distances"] = r.distances;
        rd["fastest_frame"] = r.fastest_frame;
        rd["fastest_segment"] = r.fastest_segment;
        rd["count"] = r.count;
        rd["still"] = r.still;
        rd["c1"] = r.c1;
        rd["c2"] = r.c2;
        rd["requested"] = r.requested;
        rd["relaxation"] = to_string(r.relaxation);
        rd["adjacent_ratio"] = r.adjacent_ratio;
        rd["ratio_ok"] = r.ratio_ok;
        rd["stepped_error"] = r.stepped_error;
        rd["passes"] = r.passes;
        rd["margin"] = r.margin;
        rd["grid"] = r.grid;
        rd["band"] = r.band;
        rd["dtw_error"] = r.dtw_error;
        rd["cap_hit"] = r.cap_hit;
        ibs.append(rd);
    }
    d["inbetweens"] = ibs;
    py::list fms;
    for (const FastMotionResult& f : an.fast_motion) {
        if (f.frames.empty()) {
            fms.append(py::none());
            continue;
        }
        py::dict fd;
        fd["frames"] = f.frames;
        fd["distances"] = f.distances;
        fd["omitted"] = py::make_tuple(f.omitted.first, f.omitted.last);
        fd["omitted_segment"] = f.omitted_segment;
        fd["omitted_share"] = f.omitted_share;
        fd["count"] = f.count;
        fd["requested"] = f.requested;
        fd["relaxation"] = to_string(f.relaxation);
        fd["conditions"] = f.conditions;
        fd["passes"] = f.passes;
        fd["margin"] = f.margin;
        fd["obake"] = f.obake;
        fms.append(fd);
    }
    d["fast_motion"] = fms;
    d["weights"] = an.weights;
    py::list twists;
    for (const DrawingEdit& e : an.pose_edit.drawings) twists.append(py::make_tuple(e.twist_original, e.twist));
    d["twists"] = twists;
    d["unreachable"] = an.pose_edit.unreachable;
    py::dict stages;
    for (const StageTime& t : an.stages) stages[py::str(t.stage)] = t.seconds;
    d["stage_seconds"] = stages;
    return d;
}

}  // namespace

void bind_pipeline(py::module_& m) {
    m.def("setting_infos", []() -> monaca_py::DictList {
        py::list out;
        for (const SettingInfo& i : setting_infos()) out.append(info_dict(i));
        return out;
    });
    m.def("normalize_settings", [](const std::string& text) {
        return format_settings(parse_settings(text, "settings"));
    }, py::arg("settings_json"), "Validates settings JSON; returns every setting with its value.");
    m.def("convert", [](const py::object& motion_obj, const std::string& settings_json, const std::string& source_path,
                        int threads) -> monaca_py::AnyDict {
        if (!py::isinstance<Motion>(motion_obj))
            throw py::type_error("convert: motion must be a monaca.Motion, got " +
                                 std::string(py::str(py::type::of(motion_obj).attr("__name__"))));
        const Motion& motion = motion_obj.cast<const Motion&>();
        ConversionResult r;
        {
            py::gil_scoped_release release;
            const Settings s = parse_settings(settings_json, "settings");
            r = convert(motion, s, source_path, threads);
        }
        py::dict out;
        out["schedule"] = format_schedule(r.schedule);
        out["motion"] = std::move(r.motion);
        out["drawings"] = std::move(r.drawings);
        // The working motion: the caller's own object when it already was at the working rate.
        if (r.analysis.working_is_input)
            out["working"] = motion_obj;
        else
            out["working"] = std::move(r.analysis.working);
        out["analysis"] = analysis_dict(r.analysis);
        return out;
    }, py::arg("motion"), py::arg("settings_json") = "{}", py::arg("source_path") = "", py::arg("threads") = 0);
}
