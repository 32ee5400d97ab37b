// The conversion as stage jobs (monaca::Conversion, issue 19): a host runs a prefix of the
// stages, reads the analysis so far, changes a stage's input and resumes. Settings and the
// camera cross as JSON text through parse_settings, as in _core.convert, so a value is
// checked and named in one place.
//
// Lifetimes: the Conversion refers to the caller's Motion (not copied), so the Python object
// holds a reference to it. `analysis` refers into the Conversion (reference_internal: it and
// every array viewing it keep the Conversion alive). A stage that runs again, or a discard,
// replaces the storage those views read, so while any of them is still referenced such a
// call is refused (MonacaError) rather than leaving numpy arrays over freed memory.
#include "bindings.hpp"

#include "monaca/conversion.hpp"
#include "monaca/schedule.hpp"

#include <array>
#include <atomic>
#include <memory>
#include <optional>
#include <string>
#include <typeinfo>
#include <utility>
#include <vector>

namespace py = pybind11;
using namespace monaca;

monaca_py::AnyDict result_dict(ConversionResult&& r, const py::object& motion_obj);  // pipeline.cpp
py::object schedule_object(Schedule&& schedule);                                    // schedule.cpp

namespace {

struct PyConversion {
    py::object motion;  // the monaca.Motion the Conversion refers to
    Conversion conversion;
    // Stages run with the GIL released; a second Python thread must not read or change the
    // state meanwhile.
    std::atomic<bool> busy{false};

    const Conversion& get() const {
        if (busy) throw Error("Conversion: a stage is running in another thread");
        return conversion;
    }
    Conversion& get() {
        if (busy) throw Error("Conversion: a stage is running in another thread");
        return conversion;
    }

    /// Whether a Python Analysis wrapping this conversion's analysis is alive (arrays and
    /// items taken from it keep it alive), found as pybind11 finds one to reuse.
    bool analysis_referenced() const {
        const py::detail::type_info* type = py::detail::get_type_info(typeid(Analysis));
        return type != nullptr && py::detail::get_object_handle(&conversion.analysis(), type);
    }

    /// Refuses `what` while an Analysis of this conversion (or an array viewing it) is alive.
    void require_no_views(const std::string& what) const {
        if (analysis_referenced())
            throw Error("Conversion." + what +
                        ": this conversion's analysis (or an array or item taken from it) is still referenced, "
                        "and the stages about to run replace what it shows; copy what you need "
                        "(numpy.array(...)) and drop the reference first");
    }

    /// Runs stages 0..`last` with the GIL released.
    void run_through(const std::string& last) {
        Conversion& c = get();
        const std::string target = last.empty() ? Conversion::stage_names().back() : last;
        if (c.has_run(target)) return;  // cached: nothing runs, nothing is replaced
        require_no_views(last.empty() ? "run" : "run_until");
        busy = true;
        try {
            py::gil_scoped_release release;
            if (last.empty())
                c.run();
            else
                c.run_until(last);
        } catch (...) {
            busy = false;
            throw;
        }
        busy = false;
    }
};

const Motion& motion_of(const py::object& motion_obj, const char* what) {
    if (!py::isinstance<Motion>(motion_obj))
        throw py::type_error(std::string(what) + ": motion must be a monaca.Motion, got " +
                             std::string(py::str(py::type::of(motion_obj).attr("__name__"))));
    return motion_obj.cast<const Motion&>();
}

}  // namespace

void bind_conversion(py::module_& m) {
    py::class_<PyConversion>(m, "Conversion",
                             "The conversion as stage jobs: run a prefix of the stages, change a stage's "
                             "input, resume (monaca::Conversion). Private: use monaca.Conversion.")
        .def(py::init([](const py::object& motion_obj, const std::string& settings_json, const std::string& source_path,
                         int threads) {
                 const Motion& motion = motion_of(motion_obj, "Conversion");
                 Settings s = parse_settings(settings_json, "settings");
                 return std::unique_ptr<PyConversion>(
                     new PyConversion{motion_obj, Conversion(motion, std::move(s), source_path, threads)});
             }),
             py::arg("motion"), py::arg("settings_json") = "{}", py::arg("source_path") = "", py::arg("threads") = 0)
        .def_static("stage_names", &Conversion::stage_names, "The stage names in run order.")
        .def("run", [](PyConversion& c) { c.run_through(""); }, "Runs every stage not yet run (or whose settings changed).")
        .def("run_until", [](PyConversion& c, const std::string& stage) {
            // Checked first so that a bad name is a SettingsError, not a refusal over views.
            (void)c.get().has_run(stage);
            c.run_through(stage);
        }, py::arg("stage"), "Runs the stages up to and including `stage`.")
        .def("next_stage", [](const PyConversion& c) { return c.get().next_stage(); })
        .def("has_run", [](const PyConversion& c, const std::string& stage) { return c.get().has_run(stage); },
             py::arg("stage"))
        .def("run_count", [](const PyConversion& c, const std::string& stage) { return c.get().run_count(stage); },
             py::arg("stage"))
        .def("discard", [](PyConversion& c, const std::string& stage) {
            (void)c.get().has_run(stage);
            c.require_no_views("discard");
            c.get().discard(stage);
        }, py::arg("stage"))
        .def_property_readonly("settings_json", [](const PyConversion& c) { return format_settings(c.get().settings()); })
        .def_property_readonly("threads", [](const PyConversion& c) { return c.get().threads(); })
        .def("set_settings", [](PyConversion& c, const std::string& settings_json) {
            c.get().set_settings(parse_settings(settings_json, "settings"));
        }, py::arg("settings_json"))
        .def("set_keyposes", [](PyConversion& c, const std::vector<int>& frames) { c.get().set_keyposes(frames); },
             py::arg("frames"))
        .def("set_camera", [](PyConversion& c, const std::string& camera_json) {
            // The camera as the settings carry it, so its fields are read and named as there.
            c.get().set_camera(parse_settings("{\"camera\": " + camera_json + "}", "settings").camera);
        }, py::arg("camera_json"), "The camera's JSON object, or 'null' for the automatic views again.")
        .def("set_cut_plan", [](PyConversion& c, const std::string& plan_json) {
            // The plan as the settings carry it ("cuts.plan"), so its fields are read and named as there.
            c.get().set_cut_plan(parse_settings("{\"cuts\": {\"plan\": " + plan_json + "}}", "settings").cut_plan);
        }, py::arg("plan_json"), "The plan's JSON list of {\"first_frame\", \"camera\"}; '[]' for the automatic cuts again.")
        .def("set_contact_spans", [](PyConversion& c,
                                     const std::optional<std::array<std::vector<std::pair<int, int>>, 2>>& spans) {
            std::optional<std::array<std::vector<FrameRange>, 2>> feet;
            if (spans) {
                feet.emplace();
                for (std::size_t f = 0; f < 2; ++f)
                    for (const auto& [first, last] : (*spans)[f]) (*feet)[f].push_back(FrameRange{first, last});
            }
            c.get().set_contact_spans(feet);
        }, py::arg("spans"), "(left, right) lists of inclusive (first, last) working frames, or None.")
        .def("set_threads", [](PyConversion& c, int threads) { c.get().set_threads(threads); }, py::arg("threads"))
        .def_property_readonly("analysis", [](const PyConversion& c) -> const Analysis& { return c.get().analysis(); },
                               py::return_value_policy::reference_internal,
           "The stages' results so far (later fields empty): refers into this conversion.")
        .def("cut_plan", [](const PyConversion& c) { return monaca_py::plan_dict(c.get().analysis().cut_plan); },
             "The cuts and cameras on the source frames as _core.plan_cuts gives them (empty before \"cuts\").")
        .def_property_readonly("schedule", [](const PyConversion& c) { return schedule_object(Schedule(c.get().schedule())); },
                               "The schedule as far as the stages run so far fill it (a copy).")
        .def("result", [](const PyConversion& c) {
            const Conversion& v = c.get();
            if (!v.has_run(Conversion::stage_names().back()))
                throw SettingsError("stage", "the conversion has not run to its end (next stage: '" + v.next_stage() + "')");
            // A copy: the conversion keeps its stages' results for the next change and run.
            ConversionResult r{v.schedule(), v.motion(), v.drawings(), v.analysis()};
            return result_dict(std::move(r), c.motion);
        }, "The whole result (a copy), as _core.convert returns it.")
        .def("take_result", [](PyConversion& c) {
            (void)c.get().has_run("output");
            c.require_no_views("take_result");
            return result_dict(c.get().take_result(), c.motion);
        }, "The whole result, moved out: every stage runs again on the next run.");
}
