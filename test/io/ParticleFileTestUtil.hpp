// What the particle-file tests share: scratch folders, sample sets, exact comparison, files
// spoiled in known ways and rewritten by VTK's own writer in its other layouts.
#pragma once

#include <boost/test/unit_test.hpp>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>
#include <thread>

#include <fcntl.h>
#include <unistd.h>

#include <vtkCellArray.h>
#include <vtkDoubleArray.h>
#include <vtkFieldData.h>
#include <vtkFloatArray.h>
#include <vtkIntArray.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkSmartPointer.h>
#include <vtkTypeInt64Array.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLUnstructuredGridReader.h>
#include <vtkXMLUnstructuredGridWriter.h>

#include "core/error/InputError.hpp"
#include "io/ParticleFile.hpp"

namespace fs = std::filesystem;
using namespace pcisph;

namespace particleFileTest {

/// A fresh, empty folder below the build tree for one test.
fs::path scratch(const std::string& name)
{
    fs::path dir = fs::path(PCISPH_BINARY_DIR) / "test" / "scratch" / "io" / name;
    fs::remove_all(dir);
    fs::create_directories(dir);
    return dir;
}

/// Particles whose values exercise signs, tiny and huge magnitudes and every array.
ParticleSet sample(std::size_t n, double time = 0.125)
{
    ParticleSet s;
    s.time = time;
    s.dp = 0.01;
    s.h = 0.0115;
    s.dimension = 2;
    for (std::size_t i = 0; i < n; ++i) {
        const double a = double(i);
        s.push_back({0.1 * a + 1e-7, -0.3 * a, 0}, {std::sin(a), -1.5e-30 * a, 3e30 - a}, float(1000.0 + 0.001 * a * a),
                    float(999.5 + 1e-3 * a), i % 3 ? ParticleType::fluid : ParticleType::boundary,
                    std::int64_t(i) * 4000000000LL + 7);
    }
    s.type[n > 1 ? 1 : 0] = 5; // a reserved role is kept as written
    return s;
}

void checkEqual(const ParticleSet& a, const ParticleSet& b)
{
    BOOST_TEST(a.time == b.time);
    BOOST_TEST(a.dp == b.dp);
    BOOST_TEST(a.h == b.h);
    BOOST_TEST(a.dimension == b.dimension);
    BOOST_REQUIRE_EQUAL(a.size(), b.size());
    // Exact equality, element by element: the file stores the very bits we hold.
    BOOST_TEST(a.x == b.x, boost::test_tools::per_element());
    BOOST_TEST(a.y == b.y, boost::test_tools::per_element());
    BOOST_TEST(a.z == b.z, boost::test_tools::per_element());
    BOOST_TEST(a.ux == b.ux, boost::test_tools::per_element());
    BOOST_TEST(a.uy == b.uy, boost::test_tools::per_element());
    BOOST_TEST(a.uz == b.uz, boost::test_tools::per_element());
    BOOST_TEST(a.p == b.p, boost::test_tools::per_element());
    BOOST_TEST(a.rho == b.rho, boost::test_tools::per_element());
    BOOST_TEST(a.type == b.type, boost::test_tools::per_element());
    BOOST_TEST(a.id == b.id, boost::test_tools::per_element());
}

std::string slurp(const fs::path& f)
{
    std::ifstream in(f, std::ios::binary);
    std::ostringstream s;
    s << in.rdbuf();
    return s.str();
}

void spit(const fs::path& f, const std::string& text)
{
    std::ofstream out(f, std::ios::binary | std::ios::trunc);
    out << text;
}

/// Whether `f` throws an InputError whose message holds every one of `parts`.
template <class F> void requireInputError(F f, std::vector<std::string> parts)
{
    try {
        f();
    } catch (const InputError& e) {
        const std::string what = e.what();
        for (const auto& part : parts)
            BOOST_TEST(what.find(part) != std::string::npos, "'" << what << "' lacks '" << part << "'");
        return;
    }
    BOOST_FAIL("no InputError thrown");
}

/// Runs f with stderr redirected to a file and returns what was printed there.
template <class F> std::string stderrOf(F f)
{
    std::fflush(stderr);
    const fs::path tmp = fs::path(PCISPH_BINARY_DIR) / "test" / "scratch" / "io" / "stderr.txt";
    const int saved = ::dup(2);
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    ::dup2(fd, 2);
    ::close(fd);
    try {
        f();
    } catch (...) {
    }
    std::fflush(stderr);
    ::dup2(saved, 2);
    ::close(saved);
    return slurp(tmp);
}

/// A VTU written with VTK directly, with one array changed, to check the reader's checks.
enum class Flaw { none, noRho, pFloat64, uTwoComponents, idInt32, noTimeValue, pointsFloat64 };
void writeFlawed(const fs::path& file, Flaw flaw)
{
    const vtkIdType n = 4;
    auto grid = vtkSmartPointer<vtkUnstructuredGrid>::New();
    auto points = vtkSmartPointer<vtkPoints>::New();
    points->SetDataType(flaw == Flaw::pointsFloat64 ? VTK_DOUBLE : VTK_FLOAT);
    for (vtkIdType i = 0; i < n; ++i) points->InsertNextPoint(double(i), 0, 0);
    grid->SetPoints(points);
    grid->Allocate(n);
    for (vtkIdType i = 0; i < n; ++i) grid->InsertNextCell(VTK_VERTEX, 1, &i);

    auto addFloat = [&](const char* name, int comps) {
        auto a = vtkSmartPointer<vtkFloatArray>::New();
        a->SetName(name);
        a->SetNumberOfComponents(comps);
        a->SetNumberOfTuples(n);
        a->Fill(1.0);
        grid->GetPointData()->AddArray(a);
    };
    addFloat("U", flaw == Flaw::uTwoComponents ? 2 : 3);
    if (flaw == Flaw::pFloat64) {
        auto a = vtkSmartPointer<vtkDoubleArray>::New();
        a->SetName("p");
        a->SetNumberOfTuples(n);
        a->Fill(1.0);
        grid->GetPointData()->AddArray(a);
    } else {
        addFloat("p", 1);
    }
    if (flaw != Flaw::noRho) addFloat("rho", 1);
    auto type = vtkSmartPointer<vtkIntArray>::New();
    type->SetName("type");
    type->SetNumberOfTuples(n);
    type->Fill(0);
    grid->GetPointData()->AddArray(type);
    if (flaw == Flaw::idInt32) {
        auto id = vtkSmartPointer<vtkIntArray>::New();
        id->SetName("id");
        id->SetNumberOfTuples(n);
        id->Fill(0);
        grid->GetPointData()->AddArray(id);
    } else {
        auto id = vtkSmartPointer<vtkTypeInt64Array>::New();
        id->SetName("id");
        id->SetNumberOfTuples(n);
        id->Fill(0);
        grid->GetPointData()->AddArray(id);
    }
    for (const char* name : {"TimeValue", "dp", "h", "dimension"}) {
        if (flaw == Flaw::noTimeValue && std::string(name) == "TimeValue") continue;
        auto a = vtkSmartPointer<vtkDoubleArray>::New();
        a->SetName(name);
        a->SetNumberOfTuples(1);
        a->SetValue(0, std::string(name) == "dimension" ? 3.0 : 0.5);
        grid->GetFieldData()->AddArray(a);
    }
    auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    writer->SetInputData(grid);
    writer->SetFileName(file.c_str());
    BOOST_REQUIRE(writer->Write() == 1);
}

/// How VTK's writer may lay out a particle file that ParaView writes: the data mode, the
/// compression, the header words, the block size.
struct Layout
{
    const char* what;
    int mode;            // vtkXMLWriter::Ascii, Binary or Appended
    bool encodeAppended; // base64 instead of raw appended data
    bool zlib;
    bool header64;
    std::size_t blockSize;
};

/// Reads `from` with VTK's reader (a valid file) and writes it again in `layout`, as ParaView
/// would save it.
void rewriteWithVtk(const fs::path& from, const fs::path& to, const Layout& layout)
{
    auto reader = vtkSmartPointer<vtkXMLUnstructuredGridReader>::New();
    reader->SetFileName(from.c_str());
    reader->Update();
    auto writer = vtkSmartPointer<vtkXMLUnstructuredGridWriter>::New();
    writer->SetInputData(reader->GetOutput());
    writer->SetFileName(to.c_str());
    writer->SetDataMode(layout.mode);
    writer->SetEncodeAppendedData(layout.encodeAppended);
    if (layout.zlib) writer->SetCompressorTypeToZLib();
    else writer->SetCompressorTypeToNone();
    if (layout.header64) writer->SetHeaderTypeToUInt64();
    else writer->SetHeaderTypeToUInt32();
    writer->SetBlockSize(layout.blockSize);
    BOOST_REQUIRE(writer->Write() == 1);
}

/// Where the binary data of the array `name` begins in a file of ours (raw appended): the
/// offset after AppendedData's '_' plus the array's offset attribute.
std::size_t dataOf(const std::string& text, const std::string& name)
{
    const std::size_t start = text.find('_', text.find("<AppendedData")) + 1;
    const std::size_t at = text.find("Name=\"" + name + "\"");
    BOOST_REQUIRE(at != std::string::npos);
    const std::size_t offset = text.find("offset=\"", at) + 8;
    return start + std::stoul(text.substr(offset, text.find('"', offset) - offset));
}

/// Overwrites the 64-bit header word `index` of the block header at `at`.
std::string withWord(std::string text, std::size_t at, std::size_t index, std::uint64_t value)
{
    for (std::size_t k = 0; k < 8; ++k) text[at + 8 * index + k] = char((value >> (8 * k)) & 0xff);
    return text;
}

} // namespace particleFileTest

using namespace particleFileTest;
