// Each stage's settings struct as a Python class (monaca.KeyposeSettings, …) whose fields are
// the rows of cpp/src/settings.def for that struct (issue 19: a new setting is one row and
// its struct member, nothing in Python): each field's type, its help, range and unit as the
// property's docstring, keyword construction that names a misspelt or mistyped field,
// validate() (the struct's own, itself generated from the rows), to_dict(), replace(),
// ==, repr and pickling. The stubs (_core.pyi) are generated from these classes.
#include "bindings.hpp"

#include "monaca/contacts.hpp"
#include "monaca/defects.hpp"
#include "monaca/extremes.hpp"
#include "monaca/fast_motion.hpp"
#include "monaca/keyposes.hpp"
#include "monaca/partition.hpp"
#include "monaca/pose_edit.hpp"
#include "monaca/settings.hpp"
#include "monaca/cuts.hpp"
#include "monaca/view.hpp"

#include <functional>
#include <memory>
#include <sstream>

namespace py = pybind11;
using namespace monaca;

namespace {

template <class Outer>
struct Field {
    std::string name;    // the Python attribute
    std::string dotted;  // the setting's name in the table ("keyposes.window")
    std::string type;    // its Python type, for the signature
    std::function<py::object(const Outer&)> get;
    std::function<void(Outer&, const py::handle&)> set;
};

template <class Outer>
struct Fields {
    std::string prefix;  // of an unknown keyword's name in its error ("keyposes.")
    std::string what;    // "is not a setting of <what>"
    std::vector<Field<Outer>> list;

    const Field<Outer>* find(const std::string& name) const {
        for (const Field<Outer>& f : list)
            if (f.name == name) return &f;
        return nullptr;
    }
    void assign(Outer& o, const py::kwargs& changes) const {
        for (auto item : changes) {
            const std::string key = py::str(item.first);
            const Field<Outer>* f = find(key);
            if (f == nullptr) {
                std::string names;
                for (const Field<Outer>& g : list) names += (names.empty() ? "" : ", ") + g.name;
                throw SettingsError(prefix + key, "is not a setting of " + what + " (expected one of " + names + ")");
            }
            f->set(o, item.second);
        }
    }
    py::dict to_dict(const Outer& o) const {
        py::dict d;
        for (const Field<Outer>& f : list) d[py::str(f.name)] = f.get(o);
        return d;
    }
};

/// A Python value for a field of type T, or a SettingsError naming the setting: a bool is
/// not taken for a number (True would silently be 1), nor a number for a bool.
template <class T>
T field_value(const py::handle& v, const std::string& dotted, const char* expected) {
    const bool is_bool = py::isinstance<py::bool_>(v) || py::str(py::type::of(v).attr("__name__")).cast<std::string>() == "bool_";
    if constexpr (std::is_same_v<T, bool>) {
        if (is_bool) return v.cast<bool>();
    } else if (!is_bool) {
        try {
            if constexpr (std::is_integral_v<T>) {
                if (!py::isinstance<py::float_>(v)) return v.cast<T>();
            } else {
                return v.cast<T>();
            }
        } catch (const py::cast_error&) {
        }
    }
    throw SettingsError(dotted, std::string("expected ") + expected + ", got " +
                                    py::str(py::type::of(v).attr("__name__")).cast<std::string>() + " " +
                                    py::repr(v).cast<std::string>());
}

std::string short_name(const std::string& dotted) { return dotted.substr(dotted.rfind('.') + 1); }

std::string range_text(double lo, double hi, const char* unit) {
    std::ostringstream o;
    o << "Range [" << lo << ", " << hi << "]" << (*unit ? std::string(" ") + unit : std::string()) << ".";
    return o.str();
}

template <class Outer, class T, class Member>
void add_number(py::class_<Outer>& c, Fields<Outer>& fields, std::string name, const char* dotted, Member member,
                const std::string& doc) {
    const char* expected = std::is_same_v<T, bool> ? "True or False" : std::is_integral_v<T> ? "an integer" : "a number";
    const char* type = std::is_same_v<T, bool> ? "bool" : std::is_integral_v<T> ? "int" : "float";
    Field<Outer> f{name, dotted, type,
                   [member](const Outer& o) { return py::cast(member(o)); },
                   [member, d = std::string(dotted), expected](Outer& o, const py::handle& v) {
                       member(o) = field_value<T>(v, d, expected);
                   }};
    c.def_property(
        name.c_str(), [member](const Outer& o) -> T { return member(o); },
        [set = f.set](Outer& o, const py::object& v) { set(o, v); }, doc.c_str());
    fields.list.push_back(std::move(f));
}

template <class Outer, class E, class Member>
void add_choice(py::class_<Outer>& c, Fields<Outer>& fields, std::string name, const char* dotted, Member member,
                std::vector<E> values, const std::string& help) {
    std::string names;
    for (E e : values) names += (names.empty() ? "" : ", ") + std::string("'") + to_string(e) + "'";
    auto set = [member, d = std::string(dotted), values, names](Outer& o, const py::handle& v) {
        if (!py::isinstance<py::str>(v))
            throw SettingsError(d, "expected one of " + names + ", got " + py::repr(v).cast<std::string>());
        const std::string s = v.cast<std::string>();
        for (E e : values)
            if (s == to_string(e)) {
                member(o) = e;
                return;
            }
        throw SettingsError(d, "unknown value '" + s + "'; expected one of " + names);
    };
    Field<Outer> f{name, dotted, "str",
                   [member](const Outer& o) { return py::cast(std::string(to_string(member(o)))); },
                   set};
    c.def_property(
        name.c_str(), [member](const Outer& o) { return std::string(to_string(member(o))); },
        [set](Outer& o, const py::object& v) { set(o, v); }, (help + " One of " + names + ".").c_str());
    fields.list.push_back(std::move(f));
}

#define MONACA_UNPAREN(...) __VA_ARGS__

/// The fields of the rows settings.def declares for Struct, reached from an Outer through
/// `access` (the struct itself, or a member struct flattened into it). A field's name is
/// the member's, or with `row_names` the setting's last name part (a flattened struct's
/// "keyposes.tpose_guard" instead of its member "enabled").
template <class Struct, class Outer, class Access>
void add_rows(py::class_<Outer>& c, Fields<Outer>& fields, Access access, bool row_names) {
#define MONACA_NUMBER(name, S, in_struct, doc)                                                           \
    if constexpr (std::is_same_v<Struct, monaca::S>)                                                         \
        add_number<Outer, decltype(std::declval<monaca::S&>().in_struct)>(                                    \
            c, fields, row_names ? short_name(name) : std::string(#in_struct), name,                          \
            [access](auto& o) -> auto& { return access(o).in_struct; }, doc);
#define MONACA_FLOAT(name, S, in_settings, in_struct, lo, hi, unit, section, help) \
    MONACA_NUMBER(name, S, in_struct, std::string(help) + ". " + range_text(lo, hi, unit) + " (" + section + ")")
#define MONACA_INT MONACA_FLOAT
#define MONACA_BOOL(name, S, in_settings, in_struct, section, help) \
    MONACA_NUMBER(name, S, in_struct, std::string(help) + ". (" + section + ")")
#define MONACA_CHOICE(name, S, in_settings, in_struct, values, section, help)                                  \
    if constexpr (std::is_same_v<Struct, monaca::S>) {                                                          \
        using namespace monaca;                                                                                  \
        add_choice(c, fields, row_names ? short_name(name) : std::string(#in_struct), name,                     \
                   [access](auto& o) -> auto& { return access(o).in_struct; }, std::vector{MONACA_UNPAREN values}, \
                   std::string(help) + ". (" + section + ")");                                                   \
    }
#include "../cpp/src/settings.def"
#undef MONACA_CHOICE
#undef MONACA_BOOL
#undef MONACA_INT
#undef MONACA_FLOAT
#undef MONACA_NUMBER
}

struct Own {
    template <class Outer>
    Outer& operator()(Outer& o) const { return o; }
};

/// Binds Outer with the rows of `Struct`s; `flatten` adds the rows of member structs.
template <class Outer>
class StageSettings {
public:
    StageSettings(py::module_& m, const char* name, std::string prefix, std::string what, const char* doc)
        : cls_(m, name, doc), fields_(std::make_shared<Fields<Outer>>()) {
        fields_->prefix = std::move(prefix);
        fields_->what = std::move(what);
        add_rows<Outer>(cls_, *fields_, Own{}, false);
    }

    template <class Member, class Access>
    StageSettings& flatten(Access access) {
        add_rows<Member>(cls_, *fields_, access, true);
        return *this;
    }

    /// The constructor (keyword-only, its signature written out for the stubs), validate,
    /// to_dict, replace, ==, repr, copy and pickling, over the fields added so far.
    void finish() {
        auto fields = fields_;
        const Outer defaults{};
        const std::string cls_name = py::str(cls_.attr("__name__"));
        std::string keywords, changes;
        for (const Field<Outer>& f : fields->list) {
            keywords += ", " + f.name + ": " + f.type + " = " + py::repr(f.get(defaults)).template cast<std::string>();
            changes += ", " + f.name + ": " + f.type + " = ...";
        }
        const std::string init_doc =
            "__init__(self, *" + keywords + ") -> None\n\nEvery field by keyword; the others keep their defaults. A name "
            "that is no field, or a value of the wrong type, raises SettingsError naming it; ranges are checked by "
            "validate().";
        const std::string replace_doc = "replace(self, *" + changes + ") -> " + cls_name +
                                        "\n\nA copy with the given fields changed (as dataclasses.replace); the "
                                        "fields not given keep this instance's values.";
        {
            py::options options;  // the signatures written out above, for the stubs
            options.disable_function_signatures();
            cls_.def(py::init([fields](const py::kwargs& kw) {
                         Outer o{};
                         fields->assign(o, kw);
                         return o;
                     }),
                     init_doc.c_str());
            cls_.def(
                "replace",
                [fields](const Outer& o, const py::kwargs& kw) {
                    Outer copy = o;
                    fields->assign(copy, kw);
                    return copy;
                },
                replace_doc.c_str());
            cls_.def(
                "__eq__",
                [fields](const Outer& a, const py::object& b) -> py::object {
                    if (!py::isinstance<Outer>(b)) return py::reinterpret_borrow<py::object>(Py_NotImplemented);
                    return py::bool_(fields->to_dict(a).equal(fields->to_dict(b.cast<const Outer&>())));
                },
                py::is_operator(), "__eq__(self, other: object) -> bool\n\nEqual when every field is.");
        }
        cls_.def("validate", [](const Outer& o) { o.validate(); },
                 "Raises SettingsError naming the first setting outside its range, and the range.")
            .def("to_dict", [fields](const Outer& o) { return monaca_py::AnyDict(fields->to_dict(o)); },
                 "The fields by name (choices as their names).")
            .def_static(
                "field_names",
                [fields] {
                    std::vector<std::string> names;
                    for (const Field<Outer>& f : fields->list) names.push_back(f.name);
                    return names;
                },
                "The fields' names, in the settings table's order.")
            .def_static(
                "setting_name",
                [fields](const std::string& field) {
                    const Field<Outer>* f = fields->find(field);
                    if (f == nullptr) throw SettingsError(fields->prefix + field, "is not a setting of " + fields->what);
                    return f->dotted;
                },
                py::arg("field"), "The setting's name in the table, monaca.Settings and the JSON (\"keyposes.window\").")
            .def("__repr__",
                 [fields, cls_name](const Outer& o) {
                     std::string s = cls_name + "(";
                     for (const Field<Outer>& f : fields->list)
                         s += (&f == &fields->list.front() ? "" : ", ") + f.name + "=" +
                              py::repr(f.get(o)).template cast<std::string>();
                     return s + ")";
                 })
            .def("__copy__", [](const Outer& o) { return o; })
            .def("__deepcopy__", [](const Outer& o, const monaca_py::AnyDict&) { return o; }, py::arg("memo"))
            .def(py::pickle([fields](const Outer& o) { return monaca_py::AnyDict(fields->to_dict(o)); },
                            [fields](const monaca_py::AnyDict& d) {
                                Outer o{};
                                fields->assign(o, py::kwargs(d));
                                return o;
                            }));
    }

private:
    py::class_<Outer> cls_;
    std::shared_ptr<Fields<Outer>> fields_;
};

}  // namespace

void bind_stage_settings(py::module_& m) {
    {
        StageSettings<KeyposeSettings> s(m, "KeyposeSettings", "keyposes.", "keyposes",
                                         "Settings of key pose selection (keyposes.*, paper §4.1); times in seconds.");
        s.flatten<TposeGuardSettings>([](auto& k) -> auto& { return k.tpose; });
        s.finish();
    }
    StageSettings<ExtremeSettings>(m, "ExtremeSettings", "extremes.", "the extremes",
                                   "Settings of the extremes (keyposes.extremes, keyposes.extreme_prominence, …); "
                                   "prominences in character heights H, times in seconds.")
        .finish();
    StageSettings<DefectSettings>(m, "DefectSettings", "defects.", "defects",
                                  "Settings of the capture-defect detection (defects.*).")
        .finish();
    StageSettings<ContactSettings>(m, "ContactSettings", "contacts.", "contacts",
                                   "Settings of foot contact detection (contacts.*); distances in character heights "
                                   "H, times in seconds.")
        .finish();
    StageSettings<ViewSettings>(m, "ViewSettings", "view.", "view", "Settings of the automatic camera (view.*).")
        .finish();
    StageSettings<CutSettings>(m, "CutSettings", "cuts.", "cuts", "Settings of the cut planner (cuts.*).").finish();
    StageSettings<InbetweenSettings>(m, "InbetweenSettings", "inbetweens.", "inbetweens",
                                     "Settings of the in-between stage (inbetweens.*, paper §5.1-5.3).")
        .finish();
    StageSettings<FastMotionSettings>(m, "FastMotionSettings", "fast.", "fast",
                                      "Settings of the fast-motion techniques (fast.*, paper §5.3).")
        .finish();
    StageSettings<TimingSettings>(m, "TimingSettings", "timing.", "timing",
                                  "Settings of the koma timing (timing.*, spec §3.7): the output rate, the koma "
                                  "per drawing and the holds.")
        .finish();
    StageSettings<PoseEditSettings>(m, "PoseEditSettings", "pose_edit.", "pose_edit",
                                    "Settings of pose editing (pose_edit.*, paper §5.4), each switchable per "
                                    "interval with monaca.pose_edit.PoseEditOverride.")
        .finish();
}
