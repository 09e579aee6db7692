"""A particles.vtu read through VTK's own XML reader, as numpy arrays."""

import numpy


class ParticleFileError(Exception):
    pass


class Particles:
    """points (n x 3), U (n x 3), p, rho, type; time, dp, dimension from the field data."""

    def __init__(self, points, U, p, rho, kind, time, dp, dimension):
        self.points, self.U, self.p, self.rho, self.type = points, U, p, rho, kind
        self.time, self.dp, self.dimension = time, dp, dimension

    def field(self, name):
        """Per particle scalar of `name`: U is its magnitude."""
        if name == "U":
            return numpy.sqrt(numpy.einsum("ij,ij->i", self.U, self.U, dtype=numpy.float64)).astype(numpy.float32)
        return {"p": self.p, "rho": self.rho, "type": self.type.astype(numpy.float32)}[name]


def read(path, fields=("U", "p", "rho")):
    """The particles of `path`; of p and rho only those in `fields` (the others zeros)."""
    from vtkmodules.vtkCommonCore import vtkCommand
    from vtkmodules.vtkIOXML import vtkXMLUnstructuredGridReader
    from vtkmodules.util.numpy_support import vtk_to_numpy

    errors = []
    reader = vtkXMLUnstructuredGridReader()
    reader.AddObserver(vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))
    reader.GetExecutive().AddObserver(vtkCommand.ErrorEvent, lambda obj, event: errors.append(event))
    reader.SetFileName(str(path))
    reader.UpdateInformation()
    # Only the arrays the picture needs are inflated (id never is); the others read as zeros.
    selection = reader.GetPointDataArraySelection()
    for name in ("p", "rho", "id"):
        if name not in fields:
            selection.DisableArray(name)
    reader.Update()
    grid = reader.GetOutput()
    if errors or grid is None or grid.GetPoints() is None:
        raise ParticleFileError("%s: VTK's reader could not read it as a particles.vtu" % path)
    pd, fd = grid.GetPointData(), grid.GetFieldData()
    n = grid.GetNumberOfPoints()

    def array(name, components):
        if name not in ("U", "type") and name not in fields:
            return numpy.zeros(n, dtype=numpy.float32)
        a = pd.GetArray(name)
        if a is None or a.GetNumberOfComponents() != components or a.GetNumberOfTuples() != n:
            raise ParticleFileError("%s: no point array '%s' of %d component(s) and %d values"
                                    % (path, name, components, n))
        return vtk_to_numpy(a)

    def scalar(name, default):
        a = fd.GetAbstractArray(name)
        return a.GetTuple1(0) if a is not None and a.GetNumberOfTuples() > 0 else default

    points = vtk_to_numpy(grid.GetPoints().GetData()).astype(numpy.float32, copy=False)
    return Particles(points, array("U", 3), array("p", 1), array("rho", 1), array("type", 1),
                     scalar("TimeValue", 0.0), scalar("dp", 0.0), int(scalar("dimension", 3)))
