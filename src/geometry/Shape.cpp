// Shape: signed distances and closest points of the analytic shapes (box, sphere, cylinder,
// polygon and its extrusion).
#include "geometry/Shape.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace pcisph {

namespace {
constexpr double pi = 3.14159265358979323846;
}

double extrusionDistance(double d2, double t, double lo, double hi, bool& useSectionPoint, double& closestT)
{
    const double d1 = std::max(lo - t, t - hi);
    if (d2 > 0) {
        useSectionPoint = true;
        closestT = std::clamp(t, lo, hi);
        return d1 > 0 ? std::hypot(d2, d1) : d2;
    }
    if (d1 > 0) {
        useSectionPoint = false;
        closestT = std::clamp(t, lo, hi);
        return d1;
    }
    if (d2 >= d1) { // inside, nearer the lateral surface
        useSectionPoint = true;
        closestT = t;
        return d2;
    }
    useSectionPoint = false; // inside, nearer a cap
    closestT = (t - lo < hi - t) ? lo : hi;
    return d1;
}

// ---- box ---------------------------------------------------------------------------------

BoxShape::BoxShape(Vec3 min, Vec3 max, int dimension) : Shape(dimension), min_(min), max_(max)
{
    if (dimension == 2) min_.z = max_.z = 0;
    for (int a = 0; a < dimension; ++a)
        if (!(max_[a] > min_[a])) throw std::invalid_argument("box max must be above min on every axis");
}

double BoxShape::signedDistance(const Vec3& p) const
{
    double outside = 0, inside = -std::numeric_limits<double>::max();
    for (int a = 0; a < dimension_; ++a) {
        const double d = std::max(min_[a] - p[a], p[a] - max_[a]);
        if (d > 0) outside += d * d;
        inside = std::max(inside, d);
    }
    return outside > 0 ? std::sqrt(outside) : inside;
}

Vec3 BoxShape::closestPoint(const Vec3& p) const
{
    Vec3 q = flat(p);
    bool isInside = true;
    for (int a = 0; a < dimension_; ++a)
        if (q[a] < min_[a] || q[a] > max_[a]) isInside = false;
    if (!isInside) {
        for (int a = 0; a < dimension_; ++a) q[a] = std::clamp(q[a], min_[a], max_[a]);
        return q;
    }
    // Inside: move to the nearest face.
    int bestAxis = 0;
    double best = std::numeric_limits<double>::max(), target = 0;
    for (int a = 0; a < dimension_; ++a) {
        if (q[a] - min_[a] < best) best = q[a] - min_[a], bestAxis = a, target = min_[a];
        if (max_[a] - q[a] < best) best = max_[a] - q[a], bestAxis = a, target = max_[a];
    }
    q[bestAxis] = target;
    return q;
}

double BoxShape::volume() const
{
    double v = 1;
    for (int a = 0; a < dimension_; ++a) v *= max_[a] - min_[a];
    return v;
}

// ---- sphere ------------------------------------------------------------------------------

SphereShape::SphereShape(Vec3 centre, double radius, int dimension)
    : Shape(dimension), centre_(flat(centre)), radius_(radius)
{
    if (!(radius > 0)) throw std::invalid_argument("sphere radius must be positive");
}

double SphereShape::signedDistance(const Vec3& p) const { return norm(flat(p) - centre_) - radius_; }

Vec3 SphereShape::closestPoint(const Vec3& p) const
{
    Vec3 r = flat(p) - centre_;
    const double len = norm(r);
    if (len == 0) r = {1, 0, 0};
    else r = r / len;
    return centre_ + radius_ * r;
}

Bounds SphereShape::bounds() const
{
    const Vec3 rr = flat({radius_, radius_, radius_});
    return {centre_ - rr, centre_ + rr};
}

double SphereShape::volume() const
{
    return dimension_ == 2 ? pi * radius_ * radius_ : 4.0 / 3.0 * pi * radius_ * radius_ * radius_;
}

// ---- cylinder ----------------------------------------------------------------------------

CylinderShape::CylinderShape(Vec3 point1, Vec3 point2, double radius, int dimension)
    : Shape(dimension), p1_(point1), radius_(radius)
{
    if (!(radius > 0)) throw std::invalid_argument("cylinder radius must be positive");
    if (dimension == 2) {
        const Vec3 a = flat(point1), b = flat(point2);
        if (norm(b - a) == 0) {
            // Axis along z: the slice is a circle.
            circle2D_ = true;
            p1_ = a;
            axis_ = {0, 0, 1};
            length_ = 0;
            return;
        }
        if (point1.z != point2.z)
            throw std::invalid_argument("in 2D a cylinder's axis must lie in the x-y plane or run along z");
        point1 = a;
        point2 = b;
        p1_ = a;
    }
    const Vec3 d = point2 - point1;
    length_ = norm(d);
    if (!(length_ > 0)) throw std::invalid_argument("cylinder axis end points must differ");
    axis_ = d / length_;
}

double CylinderShape::signedDistance(const Vec3& p) const
{
    const Vec3 r = flat(p) - p1_;
    if (circle2D_) return norm(r) - radius_;
    const double t = dot(r, axis_);
    const double rho = norm(r - t * axis_);
    bool useSection;
    double ct;
    return extrusionDistance(rho - radius_, t, 0, length_, useSection, ct);
}

Vec3 CylinderShape::closestPoint(const Vec3& p) const
{
    const Vec3 r = flat(p) - p1_;
    const double t = circle2D_ ? 0 : dot(r, axis_);
    Vec3 radial = r - t * axis_;
    const double rho = norm(radial);
    Vec3 dir;
    if (rho > 0) dir = radial / rho;
    else {
        // On the axis: any direction normal to it (in the plane in 2D).
        dir = std::abs(axis_.x) < 0.9 ? cross(axis_, Vec3{1, 0, 0}) : cross(axis_, Vec3{0, 1, 0});
        if (dimension_ == 2 && !circle2D_) dir = cross(axis_, Vec3{0, 0, 1});
        dir = dir / norm(dir);
    }
    if (circle2D_) return p1_ + radius_ * dir;
    bool useSection;
    double ct;
    extrusionDistance(rho - radius_, t, 0, length_, useSection, ct);
    return p1_ + ct * axis_ + (useSection ? radius_ * dir : radial);
}

Bounds CylinderShape::bounds() const
{
    if (circle2D_) return SphereShape(p1_, radius_, 2).bounds();
    const Vec3 p2 = p1_ + length_ * axis_;
    Bounds b;
    for (int a = 0; a < 3; ++a) {
        // Extent of the cap disc along axis a: radius * sqrt(1 - axis_a^2).
        const double e = radius_ * std::sqrt(std::max(0.0, 1 - axis_[a] * axis_[a]));
        b.min[a] = std::min(p1_[a], p2[a]) - e;
        b.max[a] = std::max(p1_[a], p2[a]) + e;
    }
    if (dimension_ == 2) b.min.z = b.max.z = 0;
    return b;
}

double CylinderShape::volume() const
{
    if (circle2D_) return pi * radius_ * radius_;
    return dimension_ == 2 ? 2 * radius_ * length_ : pi * radius_ * radius_ * length_;
}

// ---- polygon -----------------------------------------------------------------------------

PolygonShape::PolygonShape(std::vector<Point2> vertices, int dimension, int axis, double lo, double hi)
    : Shape(dimension), v_(std::move(vertices)), axis_(dimension == 2 ? 2 : axis), lo_(lo), hi_(hi)
{
    if (axis_ < 0 || axis_ > 2) throw std::invalid_argument("polygon axis must be x, y or z");
    u_ = axis_ == 0 ? 1 : 0;
    w_ = axis_ == 2 ? 1 : 2;
    if (v_.size() < 3) throw std::invalid_argument("a polygon needs at least 3 vertices");
    if (!(area() > 0)) throw std::invalid_argument("polygon has zero area");
    if (dimension == 3 && !(hi_ > lo_))
        throw std::invalid_argument("polygon extrusion needs extent (lo hi) with hi > lo");
}

double PolygonShape::area() const
{
    double a = 0;
    for (std::size_t i = 0, n = v_.size(); i < n; ++i) {
        const Point2& p = v_[i];
        const Point2& q = v_[(i + 1) % n];
        a += p[0] * q[1] - q[0] * p[1];
    }
    return std::abs(a) / 2;
}

PolygonShape::Point2 PolygonShape::toPlane(const Vec3& p) const { return {p[u_], p[w_]}; }

Vec3 PolygonShape::fromPlane(Point2 q, double t) const
{
    Vec3 p;
    p[u_] = q[0];
    p[w_] = q[1];
    p[axis_] = dimension_ == 2 ? 0 : t;
    return p;
}

double PolygonShape::planeDistance(Point2 q, Point2& nearest) const
{
    double best = std::numeric_limits<double>::max();
    bool in = false;
    for (std::size_t i = 0, n = v_.size(); i < n; ++i) {
        const Point2& a = v_[i];
        const Point2& b = v_[(i + 1) % n];
        const double ex = b[0] - a[0], ey = b[1] - a[1];
        const double len2 = ex * ex + ey * ey;
        double s = len2 > 0 ? ((q[0] - a[0]) * ex + (q[1] - a[1]) * ey) / len2 : 0;
        s = std::clamp(s, 0.0, 1.0);
        const Point2 c{a[0] + s * ex, a[1] + s * ey};
        const double d2 = (q[0] - c[0]) * (q[0] - c[0]) + (q[1] - c[1]) * (q[1] - c[1]);
        if (d2 < best) best = d2, nearest = c;
        // Crossing number for the sign.
        if ((a[1] > q[1]) != (b[1] > q[1])) {
            const double x = a[0] + (q[1] - a[1]) * ex / ey;
            if (q[0] < x) in = !in;
        }
    }
    const double d = std::sqrt(best);
    return in ? -d : d;
}

double PolygonShape::signedDistance(const Vec3& p) const
{
    Point2 c;
    const double d2 = planeDistance(toPlane(p), c);
    if (dimension_ == 2) return d2;
    bool useSection;
    double ct;
    return extrusionDistance(d2, p[axis_], lo_, hi_, useSection, ct);
}

Vec3 PolygonShape::closestPoint(const Vec3& p) const
{
    const Point2 q = toPlane(p);
    Point2 c;
    const double d2 = planeDistance(q, c);
    if (dimension_ == 2) return fromPlane(c, 0);
    bool useSection;
    double ct;
    extrusionDistance(d2, p[axis_], lo_, hi_, useSection, ct);
    return fromPlane(useSection ? c : q, ct);
}

Bounds PolygonShape::bounds() const
{
    Point2 lo = v_[0], hi = v_[0];
    for (const auto& v : v_)
        for (int k = 0; k < 2; ++k) lo[k] = std::min(lo[k], v[k]), hi[k] = std::max(hi[k], v[k]);
    return {fromPlane(lo, lo_), fromPlane(hi, hi_)};
}

double PolygonShape::volume() const { return dimension_ == 2 ? area() : area() * (hi_ - lo_); }

} // namespace pcisph
