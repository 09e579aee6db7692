// StlShape: a closed STL surface through VTK (reader, closedness check, outward normals,
// implicit signed distance, volume).
#include "geometry/Shape.hpp"

#include <filesystem>
#include <stdexcept>

#include <vtkCleanPolyData.h>
#include <vtkFeatureEdges.h>
#include <vtkImplicitPolyDataDistance.h>
#include <vtkMassProperties.h>
#include <vtkNew.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>
#include <vtkTriangleFilter.h>

namespace pcisph {

struct StlShape::Impl
{
    vtkSmartPointer<vtkPolyData> surface;
    vtkNew<vtkImplicitPolyDataDistance> distance;
};

StlShape::StlShape(const std::string& file) : Shape(3), impl_(std::make_unique<Impl>())
{
    if (!std::filesystem::is_regular_file(file)) throw std::invalid_argument("cannot read STL file '" + file + "'");
    vtkNew<vtkSTLReader> reader;
    reader->SetFileName(file.c_str());
    reader->Update();
    // STL stores every triangle with its own vertices: merge them so that edges are shared.
    vtkNew<vtkCleanPolyData> clean;
    clean->SetInputConnection(reader->GetOutputPort());
    clean->PointMergingOn();
    clean->SetTolerance(0.0);
    vtkNew<vtkTriangleFilter> triangles;
    triangles->SetInputConnection(clean->GetOutputPort());
    triangles->Update();
    vtkPolyData* tri = triangles->GetOutput();
    if (tri->GetNumberOfCells() == 0) throw std::invalid_argument("STL file '" + file + "' holds no triangles");

    // A closed surface has no boundary edges (used by one triangle) and no non-manifold
    // edges (used by more than two).
    vtkNew<vtkFeatureEdges> edges;
    edges->SetInputData(tri);
    edges->BoundaryEdgesOn();
    edges->NonManifoldEdgesOn();
    edges->FeatureEdgesOff();
    edges->ManifoldEdgesOff();
    edges->Update();
    const vtkIdType open = edges->GetOutput()->GetNumberOfCells();
    if (open > 0)
        throw std::invalid_argument("STL surface '" + file + "' is not closed: " + std::to_string(open) +
                                    " open or non-manifold edges (every edge must belong to "
                                    "exactly two triangles)");

    // Orient the normals outward so that the implicit distance is negative inside.
    vtkNew<vtkPolyDataNormals> normals;
    normals->SetInputData(tri);
    normals->ConsistencyOn();
    normals->AutoOrientNormalsOn();
    normals->SplittingOff();
    normals->ComputeCellNormalsOn();
    normals->Update();
    impl_->surface = normals->GetOutput();
    impl_->distance->SetInput(impl_->surface);

    double b[6];
    impl_->surface->GetBounds(b);
    bounds_ = {{b[0], b[2], b[4]}, {b[1], b[3], b[5]}};
    vtkNew<vtkMassProperties> mass;
    mass->SetInputData(impl_->surface);
    mass->Update();
    volume_ = mass->GetVolume();
}

StlShape::~StlShape() = default;

double StlShape::signedDistance(const Vec3& p) const
{
    double x[3] = {p.x, p.y, p.z};
    return impl_->distance->EvaluateFunction(x);
}

Vec3 StlShape::closestPoint(const Vec3& p) const
{
    double x[3] = {p.x, p.y, p.z}, c[3];
    impl_->distance->EvaluateFunctionAndGetClosestPoint(x, c);
    return {c[0], c[1], c[2]};
}

} // namespace pcisph
