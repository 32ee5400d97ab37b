#include "monaca/curves.hpp"

#include "monaca/error.hpp"

#include "cubic.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

namespace monaca {

const char* to_string(CurveType type) {
    switch (type) {
        case CurveType::NaturalCubic: return "natural_cubic";
        case CurveType::CatmullRom: return "catmull_rom";
        case CurveType::Linear: return "linear";
    }
    return "unknown";
}

CurveType curve_type_from_string(const std::string& name, const char* parameter) {
    for (CurveType type : {CurveType::NaturalCubic, CurveType::CatmullRom, CurveType::Linear})
        if (name == to_string(type)) return type;
    throw SettingsError(parameter, "unknown curve type '" + name +
                                       "'; expected natural_cubic, catmull_rom or linear");
}

namespace {

template <int D>
bool is_finite(const glm::vec<D, double>& p) {
    for (int k = 0; k < D; ++k)
        if (!std::isfinite(p[k])) return false;
    return true;
}

template <int D>
std::string point_text(const glm::vec<D, double>& p) {
    std::ostringstream os;
    os << "(";
    for (int k = 0; k < D; ++k) os << (k ? ", " : "") << p[k];
    os << ")";
    return os.str();
}

}  // namespace

template <int D>
Curve<D>::Curve(CurveType type, std::vector<double> knots, std::vector<Point> points)
    : type_(type), knots_(std::move(knots)), points_(std::move(points)) {
    if (points_.empty()) throw SettingsError("points", "at least one point is required");
    if (knots_.size() != points_.size())
        throw SettingsError("knots", "expected one knot per point (" +
                                         std::to_string(points_.size()) + "), got " +
                                         std::to_string(knots_.size()));
    for (std::size_t i = 0; i < knots_.size(); ++i) {
        if (!std::isfinite(knots_[i]))
            throw SettingsError("knots", "knot " + std::to_string(i) + " is not finite");
        if (i > 0 && !(knots_[i] > knots_[i - 1])) {
            std::ostringstream os;
            os << "knots must be strictly increasing, but knot " << i << " (" << knots_[i]
               << ") follows " << knots_[i - 1];
            throw SettingsError("knots", os.str());
        }
        if (!is_finite(points_[i]))
            throw InputError("points: point " + std::to_string(i) + " is not finite " +
                             point_text(points_[i]));
    }

    // One construction for every curve of the project (cubic.hpp): the in-between kernel's
    // D and rebuilt trajectories are these curves to the last bit.
    std::vector<detail::Cubic<Point>> cubics;
    detail::CubicScratch<Point> scratch;
    detail::build_cubics(type_, knots_.data(), points_.data(), static_cast<int>(points_.size()), cubics, scratch);
    segments_.reserve(cubics.size());
    for (const detail::Cubic<Point>& c : cubics) segments_.push_back({c.c0, c.c1, c.c2, c.c3});
}

template <int D>
int Curve<D>::segment_of(double t) const {
    const auto it = std::upper_bound(knots_.begin(), knots_.end(), t);
    const int i = static_cast<int>(it - knots_.begin()) - 1;
    return std::clamp(i, 0, num_segments() - 1);
}

template <int D>
typename Curve<D>::Point Curve<D>::evaluate(double t, int order) const {
    require_range("t", t, t_min(), t_max());
    require_range("order", order, 0, 2);
    if (segments_.empty()) return order == 0 ? points_.front() : Point(0.0);
    const int i = segment_of(t);
    const Cubic& c = segments_[static_cast<std::size_t>(i)];
    const double h = knots_[static_cast<std::size_t>(i) + 1] - knots_[i];
    const double s = (t - knots_[i]) / h;
    switch (order) {
        case 0: return c.c0 + s * (c.c1 + s * (c.c2 + s * c.c3));
        case 1: return (c.c1 + s * (2.0 * c.c2 + 3.0 * s * c.c3)) / h;
        default: return (2.0 * c.c2 + 6.0 * s * c.c3) / (h * h);
    }
}

template <int D>
double Curve<D>::speed(double t) const {
    return glm::length(evaluate(t, 1));
}

template <int D>
double Curve<D>::curvature(double t) const {
    const Point v = evaluate(t, 1), a = evaluate(t, 2);
    double cross;
    if constexpr (D == 2) {
        cross = std::abs(v.x * a.y - v.y * a.x);
    } else {
        cross = glm::length(glm::cross(v, a));
    }
    const double speed = glm::length(v);
    const double cube = speed * speed * speed;
    return cube > 0.0 ? cross / cube : 0.0;
}

template <int D>
std::vector<typename Curve<D>::Point> Curve<D>::sample(const std::vector<double>& ts,
                                                       int order) const {
    std::vector<Point> out;
    out.reserve(ts.size());
    for (double t : ts) out.push_back(evaluate(t, order));
    return out;
}

template <int D>
double Curve<D>::integrate_speed(int segment, double s0, double s1) const {
    return detail::cubic_length(segments_[static_cast<std::size_t>(segment)], s0, s1);
}

template <int D>
double Curve<D>::segment_length(int i) const {
    if (i < 0 || i >= num_segments())
        throw SettingsError("segment", "index " + std::to_string(i) +
                                           " is outside the allowed range [0, " +
                                           std::to_string(num_segments() - 1) + "]");
    return integrate_speed(i, 0.0, 1.0);
}

template <int D>
std::vector<double> Curve<D>::segment_lengths() const {
    std::vector<double> out(segments_.size());
    for (int i = 0; i < num_segments(); ++i)
        out[static_cast<std::size_t>(i)] = segment_length(i);
    return out;
}

template <int D>
double Curve<D>::arc_length(double a, double b) const {
    require_range("a", a, t_min(), t_max());
    require_range("b", b, a, t_max());
    if (segments_.empty() || b == a) return 0.0;
    auto local = [&](int i, double t) {
        return (t - knots_[i]) / (knots_[static_cast<std::size_t>(i) + 1] - knots_[i]);
    };
    const int ia = segment_of(a), ib = segment_of(b);
    if (ia == ib) return integrate_speed(ia, local(ia, a), local(ia, b));
    double sum = integrate_speed(ia, local(ia, a), 1.0);
    for (int i = ia + 1; i < ib; ++i) sum += integrate_speed(i, 0.0, 1.0);
    return sum + integrate_speed(ib, 0.0, local(ib, b));
}

template class Curve<2>;
template class Curve<3>;

}  // namespace monaca
