// VtuSamples: small particle files for the fuzz corpus and the hostile-input tests: a
// particle set with known values, a hand-written ASCII particles.vtu whose parts a test can
// change one at a time, and byte-level helpers (truncate, read, write).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>

#include "core/particles/ParticleSet.hpp"

namespace pcisph::fuzz {

/// n particles on a line, every array set, in 2D or 3D.
inline ParticleSet sampleParticles(std::size_t n, int dimension)
{
    ParticleSet s;
    s.time = 0.25;
    s.dp = 0.01;
    s.h = 0.0115;
    s.dimension = dimension;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = double(i);
        s.push_back({0.01 * a, 0.02 * a, dimension == 3 ? -0.01 * a : 0.0}, {0.5 * a, -0.25, 1.0}, 100.0f * float(i),
                    1000.0f + float(i), i % 2 ? ParticleType::boundary : ParticleType::fluid,
                    10000000000LL + std::int64_t(i));
    }
    return s;
}

/// A valid particles.vtu of three 2D particles in VTK's ASCII format, written out by hand so
/// that each test can break exactly one thing in it with replace().
inline std::string asciiVtu()
{
    return R"(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="1.0" byte_order="LittleEndian" header_type="UInt64">
  <UnstructuredGrid>
    <FieldData>
      <DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">0.5</DataArray>
      <DataArray type="Float64" Name="dp" NumberOfTuples="1" format="ascii">0.01</DataArray>
      <DataArray type="Float64" Name="h" NumberOfTuples="1" format="ascii">0.0115</DataArray>
      <DataArray type="Int32" Name="dimension" NumberOfTuples="1" format="ascii">2</DataArray>
    </FieldData>
    <Piece NumberOfPoints="3" NumberOfCells="3">
      <PointData>
        <DataArray type="Float32" Name="U" NumberOfComponents="3" format="ascii">0 0 0 1 1 0 2 2 0</DataArray>
        <DataArray type="Float32" Name="p" format="ascii">0 10 20</DataArray>
        <DataArray type="Float32" Name="rho" format="ascii">1000 1001 1002</DataArray>
        <DataArray type="Int32" Name="type" format="ascii">0 1 0</DataArray>
        <DataArray type="Int64" Name="id" format="ascii">7 8 9</DataArray>
      </PointData>
      <Points>
        <DataArray type="Float32" Name="Points" NumberOfComponents="3" format="ascii">0 0 0 0.01 0 0 0.02 0 0</DataArray>
      </Points>
      <Cells>
        <DataArray type="Int64" Name="connectivity" format="ascii">0 1 2</DataArray>
        <DataArray type="Int64" Name="offsets" format="ascii">1 2 3</DataArray>
        <DataArray type="UInt8" Name="types" format="ascii">1 1 1</DataArray>
      </Cells>
    </Piece>
  </UnstructuredGrid>
</VTKFile>
)";
}

/// text with the one occurrence of `from` replaced by `to` (throws if `from` is not there,
/// so that a test never silently checks the unchanged file).
inline std::string replace(std::string text, const std::string& from, const std::string& to)
{
    const auto at = text.find(from);
    if (at == std::string::npos) throw std::logic_error("replace: '" + from + "' not in the text");
    return text.replace(at, from.size(), to);
}

inline std::string readBytes(const std::filesystem::path& file)
{
    std::ifstream in(file, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

inline void writeBytes(const std::filesystem::path& file, const std::string& bytes)
{
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), std::streamsize(bytes.size()));
    if (!out) throw std::runtime_error("cannot write " + file.string());
}

} // namespace pcisph::fuzz
