// writeParticles: particles.vtu through VTK's XML UnstructuredGrid writer (one VTK_VERTEX per
// particle, appended raw binary, zlib on several threads), replaced atomically.
#include "io/ParticleFile.hpp"

#include <cerrno>
#include <cstdint>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkErrorCode.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt32Array.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "core/AtomicFile.hpp"
#include "core/error/RunErrors.hpp"
#include "io/ParallelZLibCompressor.hpp"
#include "io/VtkMessageCapture.hpp"

namespace fs = std::filesystem;

namespace pcisph {

namespace {

template <class Array> vtkSmartPointer<Array> wrap(const char* name, const void* data, vtkIdType n, int components)
{
    auto a = vtkSmartPointer<Array>::New();
    a->SetName(name);
    a->SetNumberOfComponents(components);
    // save=1: VTK must not free the particle set's memory; the array only lives during Write().
    a->SetArray(const_cast<typename Array::ValueType*>(static_cast<const typename Array::ValueType*>(data)),
                n * components, 1);
    return a;
}

template <class Array> vtkSmartPointer<Array> scalarField(const char* name, typename Array::ValueType v)
{
    auto a = vtkSmartPointer<Array>::New();
    a->SetName(name);
    a->SetNumberOfTuples(1);
    a->SetValue(0, v);
    return a;
}

/// The system's errno behind a VTK writer's error code (VTK passes errno through below its
/// own codes); 0 when there is none.
int systemErrorOf(unsigned long code)
{
    if (code == vtkErrorCode::OutOfDiskSpaceError) return ENOSPC;
    if (code > 0 && code < vtkErrorCode::FirstVTKErrorCode) return int(code);
    return 0;
}

void replaceAll(std::string& s, const std::string& from, const std::string& to)
{
    if (from.empty()) return;
    for (std::size_t at = s.find(from); at != std::string::npos; at = s.find(from, at + to.size()))
        s.replace(at, from.size(), to);
}

} // namespace

void writeParticles(const fs::path& file, const ParticleSet& particles, int compressionThreads, const fs::path& shownAs)
{
    const vtkIdType n = vtkIdType(particles.size());
    for (auto* v :
         {&particles.y, &particles.z, &particles.ux, &particles.uy, &particles.uz, &particles.p, &particles.rho})
        if (vtkIdType(v->size()) != n)
            throw std::logic_error("writeParticles: arrays of unequal length for " + file.string());
    if (vtkIdType(particles.type.size()) != n || vtkIdType(particles.id.size()) != n)
        throw std::logic_error("writeParticles: arrays of unequal length for " + file.string());

    const fs::path& shown = shownAs.empty() ? file : shownAs;
    std::unique_ptr<AtomicFile> made;
    try {
        made = std::make_unique<AtomicFile>(file);
    } catch (const WriteError& e) {
        throw WriteError(shown, e.errorNumber(), "cannot create the folder " + shown.parent_path().string());
    }
    AtomicFile& atomic = *made;

    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();

    // Points and U interleaved (VTK's layout); the scalar arrays are wrapped without a copy.
    auto xyz = vtkSmartPointer<vtkFloatArray>::New();
    xyz->SetNumberOfComponents(3);
    xyz->SetNumberOfTuples(n);
    auto u = vtkSmartPointer<vtkFloatArray>::New();
    u->SetName("U");
    u->SetNumberOfComponents(3);
    u->SetNumberOfTuples(n);
    {
        float* px = xyz->GetPointer(0);
        float* pu = u->GetPointer(0);
        for (vtkIdType i = 0; i < n; ++i) {
            px[3 * i] = particles.x[i];
            px[3 * i + 1] = particles.y[i];
            px[3 * i + 2] = particles.z[i];
            pu[3 * i] = particles.ux[i];
            pu[3 * i + 1] = particles.uy[i];
            pu[3 * i + 2] = particles.uz[i];
        }
    }
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetData(xyz);
    grid->SetPoints(points);

    // One VTK_VERTEX per particle: connectivity 0..n-1, offsets 0..n, in 32 bits when the
    // count allows (half the memory to fill and to compress).
    auto cells = vtkSmartPointer<vtkCellArray>::New();
    auto fillCells = [&](auto offsets, auto connectivity) {
        offsets->SetNumberOfValues(n + 1);
        connectivity->SetNumberOfValues(n);
        auto* o = offsets->GetPointer(0);
        auto* c = connectivity->GetPointer(0);
        for (vtkIdType i = 0; i < n; ++i) o[i] = c[i] = decltype(+*c)(i);
        o[n] = decltype(+*o)(n);
        cells->SetData(offsets, connectivity);
    };
    const bool small = n < vtkIdType(std::numeric_limits<std::int32_t>::max());
    if (small) fillCells(vtkSmartPointer<vtkTypeInt32Array>::New(), vtkSmartPointer<vtkTypeInt32Array>::New());
    else fillCells(vtkSmartPointer<vtkIdTypeArray>::New(), vtkSmartPointer<vtkIdTypeArray>::New());
    grid->SetCells(VTK_VERTEX, cells);

    vtkPointData* pd = grid->GetPointData();
    pd->AddArray(u);
    pd->AddArray(wrap<vtkFloatArray>("p", particles.p.data(), n, 1));
    pd->AddArray(wrap<vtkFloatArray>("rho", particles.rho.data(), n, 1));
    pd->AddArray(wrap<vtkIntArray>("type", particles.type.data(), n, 1));
    static_assert(sizeof(vtkTypeInt64Array::ValueType) == sizeof(std::int64_t));
    pd->AddArray(wrap<vtkTypeInt64Array>("id", particles.id.data(), n, 1));
    if (particles.hasRegions()) pd->AddArray(wrap<vtkIntArray>("region", particles.region.data(), n, 1));

    vtkFieldData* fd = grid->GetFieldData();
    fd->AddArray(scalarField<vtkDoubleArray>("TimeValue", particles.time));
    fd->AddArray(scalarField<vtkDoubleArray>("dp", particles.dp));
    fd->AddArray(scalarField<vtkDoubleArray>("h", particles.h));
    fd->AddArray(scalarField<vtkIntArray>("dimension", particles.dimension));
    // The region names: one value "region:<name>" each, holding the name's index.
    if (particles.hasRegions())
        for (std::size_t r = 0; r < particles.regionNames.size(); ++r)
            fd->AddArray(scalarField<vtkIntArray>(("region:" + particles.regionNames[r]).c_str(), int(r)));

    io::VtkMessageCapture capture;
    auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    writer->SetInputData(grid);
    writer->SetFileName(atomic.temporary().c_str());
    writer->SetDataModeToAppended();
    writer->EncodeAppendedDataOff(); // raw binary, not base64
    auto compressor = io::makeParallelZLibCompressor(io::compressionThreadsFor(compressionThreads));
    // Level 1: about as small as the default for particle data and several times faster.
    compressor->SetCompressionLevel(1);
    writer->SetCompressor(compressor);
    writer->SetHeaderTypeToUInt64(); // blocks of more than 4 GB stay addressable
    // zlib allocates and clears its state for every block: 4 MB blocks instead of VTK's
    // 32 kB make that 128 times rarer, and a block holds 16 chunks of 256 kB for the
    // compressor's threads.
    writer->SetBlockSize(std::size_t(4) << 20);
    if (small) writer->SetIdTypeToInt32();
    const int ok = writer->Write();
    if (!ok || writer->GetErrorCode() != vtkErrorCode::NoError) {
        const unsigned long code = writer->GetErrorCode();
        std::string detail = capture.messages();
        if (!shownAs.empty()) replaceAll(detail, file.parent_path().string(), shownAs.parent_path().string());
        const int errorNumber = systemErrorOf(code);
        if (detail.empty() && errorNumber == 0)
            detail = std::string("VTK reports ") + vtkErrorCode::GetStringFromErrorCode(code);
        throw WriteError(shown, errorNumber, detail);
    }
    atomic.commit();
}

} // namespace pcisph
