// Pose editing and two-bone IK (spec §3.6). Arrays and plain dicts in and out; the
// algorithms are in cpp/src/pose_edit.cpp and ik.cpp. Settings cross as the classes of
// stage_settings.cpp; a per-interval override as a dict whose unknown key is an error naming
// it. Quaternions are (x, y, z, w).
#include "bindings.hpp"
#include "settings_dict.hpp"

#include "monaca/ik.hpp"
#include "monaca/pose_edit.hpp"

#include <string>
#include <vector>

namespace py = pybind11;
using namespace monaca;
using monaca_py::CArray;

namespace {

using monaca_py::copy_of;
using monaca_py::reject_rest;
using monaca_py::take;

template <class T>
void take_optional(py::dict& d, const char* key, std::optional<T>& field, const std::string& prefix) {
    if (d.contains(key) && d[key].is_none()) {
        PyDict_DelItemString(d.ptr(), key);
        return;
    }
    T v{};
    if (take(d, key, v, prefix)) field = v;
}

PoseEditOverride override_from(const py::dict& in, std::size_t k) {
    py::dict d = copy_of(in);
    PoseEditOverride o;
    const std::string p = "pose_edit.per_interval[" + std::to_string(k) + "].";
    if (!take(d, "interval", o.interval, p))
        throw SettingsError(p + "interval", "is required");
    take_optional(d, "twist_threshold_deg", o.twist_threshold_deg, p);
    take_optional(d, "max_deviation_deg", o.max_deviation_deg, p);
    take_optional(d, "twist_omission", o.twist_omission, p);
    take_optional(d, "hand_pinning", o.hand_pinning, p);
    take_optional(d, "foot_pinning", o.foot_pinning, p);
    reject_rest(d, p, "a per-interval override");
    return o;
}

Vec3 vec3_from(const py::handle& obj, const char* what) {
    CArray a = CArray::ensure(obj);
    if (!a || a.ndim() != 1 || a.shape(0) != 3) throw SettingsError(what, "expected 3 numbers");
    return Vec3(a.data()[0], a.data()[1], a.data()[2]);
}

monaca_py::Array<double, 3> vec3_array(const Vec3& v) {
    py::array_t<double> out(3);
    for (int i = 0; i < 3; ++i) out.mutable_data()[i] = v[i];
    return out;
}

monaca_py::Array<double, 4> quat_array(const Quat& q) {
    py::array_t<double> out(4);
    double* w = out.mutable_data();
    w[0] = q.x;
    w[1] = q.y;
    w[2] = q.z;
    w[3] = q.w;
    return out;
}

py::array_t<double> doubles(const std::vector<double>& v) {
    return py::array_t<double>(static_cast<py::ssize_t>(v.size()), v.data());
}

monaca_py::AnyDict plan_dict(const TwistPlan& p) {
    monaca_py::AnyDict d;
    d["kind"] = std::string(to_string(p.kind));
    d["twist"] = doubles(p.twist);
    d["changing"] = p.changing;
    d["smallest_change"] = p.smallest_change;
    d["changes"] = p.changes;
    d["below_threshold"] = p.below_threshold;
    d["deviation_bound"] = p.deviation_bound;
    d["largest_deviation"] = p.largest_deviation;
    d["above_deviation_bound"] = p.above_deviation_bound;
    return d;
}

std::vector<FrameRange> spans_from(const py::handle& obj, const std::string& what) {
    std::vector<FrameRange> out;
    std::size_t k = 0;
    for (const py::handle& item : obj) {
        try {
            const auto pair = item.cast<std::pair<int, int>>();
            out.push_back({pair.first, pair.second});
        } catch (const py::cast_error&) {
            throw SettingsError(what + "[" + std::to_string(k) + "]",
                                "expected a (first, last) pair of frame numbers");
        }
        ++k;
    }
    return out;
}

}  // namespace

void bind_pose_edit(py::module_& m) {
    m.def("limb_names", [] {
        std::vector<std::string> v;
        for (int l = 0; l < kNumLimbs; ++l) v.emplace_back(to_string(static_cast<Limb>(l)));
        return v;
    });

    m.def(
        "torso_twist",
        [](const monaca_py::PositionsArg& positions, const RoleMap& roles) {
            Positions p = monaca_py::frames_joints_from_numpy<Positions>(positions, 3, "positions");
            std::vector<double> t;
            {
                py::gil_scoped_release release;
                t = torso_twist(p, roles);
            }
            return doubles(t);
        },
        py::arg("positions"), py::arg("roles"));

    m.def(
        "plan_interval_twist",
        [](const std::vector<double>& twist, double threshold, double max_deviation) {
            return plan_dict(plan_interval_twist(twist, threshold, max_deviation));
        },
        py::arg("twist"), py::arg("threshold_deg"), py::arg("max_deviation_deg") = 0.0);

    m.def(
        "two_bone_ik",
        [](const monaca_py::Vec3Arg& root, const monaca_py::Vec3Arg& mid, const monaca_py::Vec3Arg& end,
           const monaca_py::Vec3Arg& target, const monaca_py::Vec3Arg& pole) {
            TwoBoneIkInput in{vec3_from(root, "root"), vec3_from(mid, "mid"), vec3_from(end, "end"),
                              vec3_from(target, "target"), vec3_from(pole, "pole")};
            const TwoBoneIkResult r = two_bone_ik(in);
            monaca_py::AnyDict d;
            d["mid"] = vec3_array(r.mid);
            d["end"] = vec3_array(r.end);
            d["upper_delta"] = quat_array(r.upper_delta);
            d["lower_delta"] = quat_array(r.lower_delta);
            d["reached"] = r.reached;
            d["pole_fallback"] = r.pole_fallback;
            d["reach_error"] = r.reach_error;
            return d;
        },
        py::arg("root"), py::arg("mid"), py::arg("end"), py::arg("target"), py::arg("pole"));

    m.def(
        "edit_drawings",
        [](const Motion& motion, const RoleMap& roles,
           const std::vector<std::tuple<int, int, bool>>& drawings,
           const py::typing::List<monaca_py::SpanList>& contacts,
           const PoseEditSettings& s, const monaca_py::DictList& per_interval, double fps) {
            std::vector<DrawingRef> refs;
            refs.reserve(drawings.size());
            for (const auto& t : drawings) refs.push_back({std::get<0>(t), std::get<1>(t), std::get<2>(t)});
            if (contacts.size() != 2)
                throw SettingsError("foot_contacts", "expected two span lists (left foot, right foot)");
            std::array<std::vector<FrameRange>, 2> spans{spans_from(contacts[0], "foot_contacts[0]"),
                                                         spans_from(contacts[1], "foot_contacts[1]")};
            std::vector<PoseEditOverride> overrides;
            for (std::size_t k = 0; k < per_interval.size(); ++k)
                overrides.push_back(override_from(per_interval[k].cast<py::dict>(), k));
            PoseEditResult r;
            {
                py::gil_scoped_release release;
                r = edit_drawings(motion, roles, refs, spans, s, overrides, fps);
            }
            const py::ssize_t N = static_cast<py::ssize_t>(r.drawings.size()), L = kNumLimbs;
            py::array_t<double> tw0(N), tw(N), yaw(N), err({N, L}), target({N, L, py::ssize_t(3)});
            py::array_t<bool> pinned({N, L}), contact({N, L}), reached({N, L}), fallback({N, L});
            for (py::ssize_t i = 0; i < N; ++i) {
                const DrawingEdit& e = r.drawings[static_cast<std::size_t>(i)];
                tw0.mutable_at(i) = e.twist_original;
                tw.mutable_at(i) = e.twist;
                yaw.mutable_at(i) = e.yaw_correction;
                for (py::ssize_t l = 0; l < L; ++l) {
                    const LimbEdit& le = e.limbs[static_cast<std::size_t>(l)];
                    pinned.mutable_at(i, l) = le.pinned;
                    contact.mutable_at(i, l) = le.contact;
                    reached.mutable_at(i, l) = le.reached;
                    fallback.mutable_at(i, l) = le.pole_fallback;
                    err.mutable_at(i, l) = le.error;
                    for (py::ssize_t a = 0; a < 3; ++a) target.mutable_at(i, l, a) = le.target[static_cast<int>(a)];
                }
            }
            py::list intervals;
            for (const IntervalEdit& ie : r.intervals) {
                monaca_py::AnyDict d;
                d["interval"] = ie.interval;
                d["first_drawing"] = ie.first_drawing;
                d["last_drawing"] = ie.last_drawing;
                d["settings"] = ie.settings;
                d["plan"] = plan_dict(ie.plan);
                d["forced"] = ie.forced;
                intervals.append(d);
            }
            monaca_py::AnyDict out;
            out["motion"] = std::move(r.motion);
            out["twist_original"] = tw0;
            out["twist"] = tw;
            out["yaw_correction"] = yaw;
            out["pinned"] = pinned;
            out["contact"] = contact;
            out["reached"] = reached;
            out["pole_fallback"] = fallback;
            out["target"] = target;
            out["error"] = err;
            out["intervals"] = intervals;
            out["forced_intervals"] = r.forced_intervals;
            out["unreachable"] = r.unreachable;
            return out;
        },
        py::arg("motion"), py::arg("roles"), py::arg("drawings"), py::arg("foot_contacts"),
        py::arg("settings"), py::arg("per_interval"), py::arg("fps"));
}
