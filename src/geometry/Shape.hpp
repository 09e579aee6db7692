// Shape: closed regions of space (box, polygon, cylinder, sphere, STL surface) with a signed
// distance and a closest surface point, the geometry behind blockParticles.
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "core/Vec3.hpp"

namespace pcisph {

/// An axis-aligned box [min, max], m.
struct Bounds
{
    Vec3 min, max;
};

/// A closed region. In 2D (dimension 2) a shape is a region of the x-y plane: z is ignored
/// by every query and every returned point has z = 0.
class Shape
{
public:
    virtual ~Shape() = default;

    /// Signed distance of p to the surface, m: negative inside, positive outside.
    virtual double signedDistance(const Vec3& p) const = 0;
    /// The point of the surface nearest to p, m.
    virtual Vec3 closestPoint(const Vec3& p) const = 0;
    /// Axis-aligned bounds of the region, m (z range 0..0 in 2D).
    virtual Bounds bounds() const = 0;
    /// Volume in 3D (m^3), area in 2D (m^2).
    virtual double volume() const = 0;
    /// The shape's keyword in blockParticlesDict ("box", "sphere", ...).
    virtual std::string typeName() const = 0;

    /// Whether p lies in the closed region grown by tol (m).
    bool contains(const Vec3& p, double tol) const { return signedDistance(p) <= tol; }
    int dimension() const { return dimension_; }

protected:
    explicit Shape(int dimension) : dimension_(dimension) {}
    /// p with z set to 0 in 2D.
    Vec3 flat(Vec3 p) const
    {
        if (dimension_ == 2) p.z = 0;
        return p;
    }
    int dimension_;
};

/// Box [min, max]; in 2D a rectangle (z ignored).
class BoxShape : public Shape
{
public:
    /// Throws std::invalid_argument when max is not above min on every used axis.
    BoxShape(Vec3 min, Vec3 max, int dimension);
    double signedDistance(const Vec3& p) const override;
    Vec3 closestPoint(const Vec3& p) const override;
    Bounds bounds() const override { return {min_, max_}; }
    double volume() const override;
    std::string typeName() const override { return "box"; }
    const Vec3& min() const { return min_; }
    const Vec3& max() const { return max_; }

private:
    Vec3 min_, max_;
};

/// Sphere of a centre and radius; in 2D a circle in the x-y plane.
class SphereShape : public Shape
{
public:
    SphereShape(Vec3 centre, double radius, int dimension);
    double signedDistance(const Vec3& p) const override;
    Vec3 closestPoint(const Vec3& p) const override;
    Bounds bounds() const override;
    double volume() const override;
    std::string typeName() const override { return "sphere"; }

private:
    Vec3 centre_;
    double radius_;
};

/// Solid cylinder between two axis end points (flat caps). In 2D its slice through the
/// x-y plane: a rectangle when the axis lies in the plane, a circle when the axis is along
/// z (end points with equal x and y).
class CylinderShape : public Shape
{
public:
    CylinderShape(Vec3 point1, Vec3 point2, double radius, int dimension);
    double signedDistance(const Vec3& p) const override;
    Vec3 closestPoint(const Vec3& p) const override;
    Bounds bounds() const override;
    double volume() const override;
    std::string typeName() const override { return "cylinder"; }

private:
    Vec3 p1_, axis_; // unit axis
    double length_, radius_;
    bool circle2D_ = false; // 2D, axis along z
};

/// Simple polygon (vertices in order, either orientation, not self-intersecting). In 2D the
/// vertices are (x y). In 3D the polygon lies in the plane normal to `axis` (0 x, 1 y, 2 z),
/// its vertices are the two other coordinates in increasing axis order (axis x: (y z),
/// axis y: (x z), axis z: (x y)), and it is extruded from `lo` to `hi` along the axis.
class PolygonShape : public Shape
{
public:
    using Point2 = std::array<double, 2>;
    /// Throws std::invalid_argument for fewer than 3 vertices, zero area or hi <= lo.
    PolygonShape(std::vector<Point2> vertices, int dimension, int axis = 2, double lo = 0, double hi = 0);
    double signedDistance(const Vec3& p) const override;
    Vec3 closestPoint(const Vec3& p) const override;
    Bounds bounds() const override;
    double volume() const override;
    std::string typeName() const override { return "polygon"; }
    /// Area of the polygon, m^2.
    double area() const;

private:
    /// Signed distance in the polygon's plane and the nearest edge point.
    double planeDistance(Point2 q, Point2& nearest) const;
    Point2 toPlane(const Vec3& p) const;
    Vec3 fromPlane(Point2 q, double t) const;

    std::vector<Point2> v_;
    int axis_, u_, w_; // extrusion axis and the two plane axes
    double lo_, hi_;
};

/// A closed triangulated surface read from an STL file (ASCII or binary) through VTK,
/// 3D only. The surface must be closed and manifold (every edge shared by exactly two
/// triangles); its normals are oriented outward before use.
class StlShape : public Shape
{
public:
    /// Reads `file`; throws std::invalid_argument naming the file when it cannot be read, is
    /// empty or is not closed (the message counts the open and non-manifold edges).
    explicit StlShape(const std::string& file);
    ~StlShape() override;
    double signedDistance(const Vec3& p) const override;
    Vec3 closestPoint(const Vec3& p) const override;
    Bounds bounds() const override { return bounds_; }
    double volume() const override { return volume_; }
    std::string typeName() const override { return "stl"; }

private:
    struct Impl;
    std::unique_ptr<Impl> impl_;
    Bounds bounds_;
    double volume_ = 0;
};

/// Signed distance of a point to an extrusion: a cross-section in which the point has
/// signed distance d2, swept over the axial interval [lo, hi], the point at axial
/// coordinate t. Sets `useSectionPoint` when the closest surface point has the section's
/// closest point as its cross-section coordinates (else the point's own), and `closestT`
/// to the closest point's axial coordinate.
double extrusionDistance(double d2, double t, double lo, double hi, bool& useSectionPoint, double& closestT);

} // namespace pcisph
