// Hostile particle files: empty, truncated, corrupted and wrong-sized particles.vtu files and
// broken particles.vtu.series files give an InputError naming the file, never a crash (part
// of fuzz_HostileInput; the module and the dictionary cases are in HostileInputTest.cpp).
#include <boost/test/unit_test.hpp>

#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "HostileInput.hpp"
#include "VtuSamples.hpp"
#include "core/error/InputError.hpp"
#ifdef PCISPH_FUZZ_HAVE_IO
#include "io/ParticleFile.hpp"

namespace fs = std::filesystem;
using namespace pcisph;
using namespace pcisph::hostile;

BOOST_AUTO_TEST_SUITE(particleFiles)

BOOST_AUTO_TEST_CASE(handWrittenAsciiFileReads)
{
    // The base of the variants below must itself be valid.
    const fs::path file = scratch("vtuAscii") / "particles.vtu";
    fuzz::writeBytes(file, fuzz::asciiVtu());
    const ParticleSet s = readParticles(file);
    BOOST_TEST(s.size() == 3u);
    BOOST_TEST(s.id[2] == 9);
    BOOST_TEST(s.dimension == 2);
}

BOOST_AUTO_TEST_CASE(emptyMissingDirectoryAndGarbageAreInputErrors)
{
    const fs::path dir = scratch("vtuBasic");
    const fs::path empty = dir / "empty.vtu";
    fuzz::writeBytes(empty, "");
    requireInputErrorNaming(isolated([&] { readParticles(empty); }), empty.string());
    const fs::path missing = dir / "missing.vtu";
    requireInputErrorNaming(isolated([&] { readParticles(missing); }), missing.string());
    fs::create_directories(dir / "0" / "particles.vtu");
    requireInputErrorNaming(isolated([&] { readParticles(dir / "0" / "particles.vtu"); }),
                            (dir / "0" / "particles.vtu").string());
    std::string bytes;
    for (int i = 0; i < 8192; ++i) bytes += char((i * 2654435761u) >> 13);
    const fs::path garbage = dir / "garbage.vtu";
    fuzz::writeBytes(garbage, bytes);
    requireInputErrorNaming(isolated([&] { readParticles(garbage); }), garbage.string());
    // Garbage between a believable start and end.
    const fs::path framed = dir / "framed.vtu";
    fuzz::writeBytes(framed, "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"1.0\">\n" + bytes +
                                 "\n</VTKFile>\n");
    requireInputErrorNaming(isolated([&] { readParticles(framed); }), framed.string());
}

BOOST_AUTO_TEST_CASE(truncatedFilesAreInputErrors)
{
    const fs::path dir = scratch("vtuTruncated");
    const fs::path valid = dir / "valid.vtu";
    writeParticles(valid, fuzz::sampleParticles(200, 3));
    const std::string bytes = fuzz::readBytes(valid);
    const fs::path cut = dir / "cut.vtu";
    for (double fraction : {0.01, 0.1, 0.3, 0.5, 0.7, 0.9, 0.99}) {
        const std::string part = bytes.substr(0, std::size_t(fraction * double(bytes.size())));
        fuzz::writeBytes(cut, part);
        BOOST_TEST_MESSAGE("cut at " << part.size() << " of " << bytes.size() << " bytes");
        requireInputErrorNaming(isolated([&] { readParticles(cut); }), cut.string());
        // The end put back: the data blocks are short, the frame looks complete.
        fuzz::writeBytes(cut, part + "\n</AppendedData>\n</VTKFile>\n");
        requireInputErrorNaming(isolated([&] { readParticles(cut); }), cut.string());
    }
    for (std::size_t drop : {1u, 2u, 12u, 30u}) {
        fuzz::writeBytes(cut, bytes.substr(0, bytes.size() - drop));
        BOOST_TEST_MESSAGE("last " << drop << " bytes dropped");
        requireNoFailure(isolated([&] { readParticles(cut); }), cut.string());
    }
}

BOOST_AUTO_TEST_CASE(corruptedDataBlocksAreInputErrors)
{
    const fs::path dir = scratch("vtuCorrupted");
    const fs::path valid = dir / "valid.vtu";
    writeParticles(valid, fuzz::sampleParticles(50, 3));
    const std::string bytes = fuzz::readBytes(valid);
    const std::size_t data = bytes.find("<AppendedData");
    BOOST_REQUIRE(data != std::string::npos);
    const std::size_t start = bytes.find('_', data) + 1;
    const fs::path bad = dir / "bad.vtu";
    // Overwrite bytes of the binary section (block headers, then compressed data) one region
    // at a time with 0xff.
    for (std::size_t offset : {0u, 8u, 16u, 24u, 40u, 100u, 300u}) {
        if (start + offset + 8 >= bytes.size()) continue;
        std::string b = bytes;
        for (std::size_t k = 0; k < 8; ++k) b[start + offset + k] = char(0xff);
        fuzz::writeBytes(bad, b);
        BOOST_TEST_MESSAGE("0xff x 8 at data offset " << offset);
        // A header word VTK does not need (the size of a full block, with one block) may be
        // ignored; then the values must be the ones written (zlib checks the data itself).
        requireNoFailure(
            isolated(
                [&] {
                    const ParticleSet s = readParticles(bad);
                    const ParticleSet want = fuzz::sampleParticles(50, 3);
                    if (s.size() != want.size() || s.x != want.x || s.uz != want.uz || s.p != want.p ||
                        s.rho != want.rho || s.type != want.type || s.id != want.id || s.time != want.time ||
                        s.dp != want.dp || s.h != want.h || s.dimension != want.dimension)
                        throw std::runtime_error("a corrupted file read without an error, with other values");
                },
                30, 2048),
            bad.string());
    }
    // Words of the first block header (UInt64: block count, block size, last block size, then
    // the compressed sizes) that claim huge sizes: an error, without the memory they claim.
    struct Word
    {
        std::size_t index;
        std::uint64_t value;
        const char* what;
    };
    for (const Word& w :
         {Word{1, 0, "block size 0"}, Word{0, std::uint64_t(1) << 27, "block count 2^27"},
          Word{0, std::uint64_t(1) << 40, "block count 2^40"}, Word{2, std::uint64_t(1) << 33, "last block size 8 GB"},
          Word{3, std::uint64_t(0x7800000000), "compressed size 480 GB"}}) {
        std::string b = bytes;
        for (std::size_t k = 0; k < 8; ++k) b[start + 8 * w.index + k] = char((w.value >> (8 * k)) & 0xff);
        fuzz::writeBytes(bad, b);
        BOOST_TEST_MESSAGE(w.what);
        BOOST_TEST_CONTEXT(w.what)
        {
            const Outcome o = isolated([&] { readParticles(bad); }, 30, 2048);
            requireInputErrorNaming(o, bad.string());
            requireBoundedMemory(o, 256);
        }
    }
}

BOOST_AUTO_TEST_CASE(arraysOfTheWrongSizeOrTypeAreInputErrors)
{
    const fs::path file = scratch("vtuArrays") / "particles.vtu";
    const std::string ascii = fuzz::asciiVtu();
    struct Variant
    {
        const char* what;
        std::string from, to;
    };
    const std::vector<Variant> variants = {
        {"p too short", ">0 10 20<", ">0 10<"},
        {"p too long", ">0 10 20<", ">0 10 20 30<"},
        {"p not numbers", ">0 10 20<", ">0 ten 20<"},
        {"p as Float64", R"(type="Float32" Name="p")", R"(type="Float64" Name="p")"},
        {"p as String", R"(type="Float32" Name="p")", R"(type="String" Name="p")"},
        {"a field-data array of an unknown type", R"(type="Float64" Name="h")", R"(type="Bogus" Name="h")"},
        {"a field-data String", R"(type="Float64" Name="h")", R"(type="String" Name="h")"},
        {"a point-data array of an unknown type", R"(type="Float32" Name="p")", R"(type="Bogus" Name="p")"},
        {"id as Int32", R"(type="Int64" Name="id")", R"(type="Int32" Name="id")"},
        {"type as Float32", R"(type="Int32" Name="type")", R"(type="Float32" Name="type")"},
        {"U with two components", R"(Name="U" NumberOfComponents="3")", R"(Name="U" NumberOfComponents="2")"},
        {"U with zero components", R"(Name="U" NumberOfComponents="3")", R"(Name="U" NumberOfComponents="0")"},
        {"U with a negative count", R"(Name="U" NumberOfComponents="3")", R"(Name="U" NumberOfComponents="-3")"},
        {"rho missing", R"(Name="rho")", R"(Name="density")"},
        {"points as Float64", R"(type="Float32" Name="Points")", R"(type="Float64" Name="Points")"},
        {"points too short", ">0 0 0 0.01 0 0 0.02 0 0<", ">0 0 0 0.01<"},
        {"negative type", ">0 1 0<", ">0 -1 0<"},
        {"cell type not a vertex", ">1 1 1<", ">1 3 1<"},
        {"offsets past the connectivity", ">1 2 3<", ">1 2 300000<"},
        {"fewer cells than points", R"(NumberOfCells="3")", R"(NumberOfCells="2")"},
        {"more points than data", R"(NumberOfPoints="3")", R"(NumberOfPoints="4")"},
        {"a huge point count", R"(NumberOfPoints="3")", R"(NumberOfPoints="100000000000")"},
        {"a large point count", R"(NumberOfPoints="3")", R"(NumberOfPoints="50000000")"},
        {"a huge cell count", R"(NumberOfCells="3")", R"(NumberOfCells="100000000000")"},
        {"a negative point count", R"(NumberOfPoints="3")", R"(NumberOfPoints="-3")"},
        {"dimension 5", R"(Name="dimension" NumberOfTuples="1" format="ascii">2<)",
         R"(Name="dimension" NumberOfTuples="1" format="ascii">5<)"},
        {"dp not finite", R"(Name="dp" NumberOfTuples="1" format="ascii">0.01<)",
         R"(Name="dp" NumberOfTuples="1" format="ascii">nan<)"},
        {"TimeValue missing", R"(Name="TimeValue")", R"(Name="Time")"},
        {"two TimeValues", R"(Name="TimeValue" NumberOfTuples="1" format="ascii">0.5<)",
         R"(Name="TimeValue" NumberOfTuples="2" format="ascii">0.5 0.6<)"},
        {"a PolyData file", R"(type="UnstructuredGrid" version)", R"(type="PolyData" version)"},
        {"an unknown byte order", R"(byte_order="LittleEndian")", R"(byte_order="Middle")"},
        {"an unknown header type", R"(header_type="UInt64")", R"(header_type="UInt13")"},
        {"binary data that is not base64", R"(Name="p" format="ascii">0 10 20<)", R"(Name="p" format="binary">!!!!<)"},
        {"appended data that is absent", R"(Name="p" format="ascii">0 10 20<)",
         R"(Name="p" format="appended" offset="99999"><)"},
        {"an unknown compressor", R"(header_type="UInt64")",
         R"(header_type="UInt64" compressor="vtkNoSuchCompressor")"},
        {"unbalanced XML", "</PointData>", ""},
        {"an XML entity bomb", "<?xml version=\"1.0\"?>",
         "<?xml version=\"1.0\"?>\n<!DOCTYPE VTKFile [<!ENTITY a \"aaaaaaaaaa\"><!ENTITY b \"&a;&a;&a;&a;&a;&a;&a;&a;&a;&a;\">"
         "<!ENTITY c \"&b;&b;&b;&b;&b;&b;&b;&b;&b;&b;\"><!ENTITY d \"&c;&c;&c;&c;&c;&c;&c;&c;&c;&c;\">"
         "<!ENTITY e \"&d;&d;&d;&d;&d;&d;&d;&d;&d;&d;\"><!ENTITY f \"&e;&e;&e;&e;&e;&e;&e;&e;&e;&e;\">"
         "<!ENTITY g \"&f;&f;&f;&f;&f;&f;&f;&f;&f;&f;\"><!ENTITY h \"&g;&g;&g;&g;&g;&g;&g;&g;&g;&g;\">]>"},
    };
    for (const Variant& v : variants) {
        std::string text = fuzz::replace(ascii, v.from, v.to);
        if (std::string(v.what) == "an XML entity bomb")
            text = fuzz::replace(text, R"(Name="dp" NumberOfTuples="1" format="ascii">0.01<)",
                                 R"(Name="dp" NumberOfTuples="1" format="ascii">&h;<)");
        fuzz::writeBytes(file, text);
        BOOST_TEST_MESSAGE(v.what);
        BOOST_TEST_CONTEXT(v.what)
        {
            const Outcome o = isolated([&] { readParticles(file); }, 30, 2048);
            requireInputErrorNaming(o, file.string());
            requireBoundedMemory(o, 256);
        }
    }
}

BOOST_AUTO_TEST_CASE(keptParticleFileReproducersAreInputErrors)
{
    // The inputs that once made the fuzz target fail: an InputError naming the file, in bounded
    // time and memory.
    const fs::path dir = fs::path(PCISPH_SOURCE_DIR) / "test" / "fuzz" / "regressions" / "fuzzParticleFile";
    if (!fs::is_directory(dir)) return;
    const fs::path file = scratch("vtuKept") / "particles.vtu";
    for (const auto& entry : fs::directory_iterator(dir)) {
        fs::copy_file(entry.path(), file, fs::copy_options::overwrite_existing);
        BOOST_TEST_MESSAGE(entry.path().filename().string());
        BOOST_TEST_CONTEXT(entry.path().filename().string())
        {
            const Outcome o = isolated([&] { readParticles(file); }, 30, 2048);
            requireInputErrorNaming(o, file.string());
            requireBoundedMemory(o, 256);
        }
    }
}

BOOST_AUTO_TEST_CASE(oddButHarmlessFilesReadRightOrFailCleanly)
{
    // VTK may accept these; if the reader does, what it gives must be the file's values.
    const fs::path file = scratch("vtuOdd") / "particles.vtu";
    const std::string ascii = fuzz::asciiVtu();
    const auto check = [&](const ParticleSet& s) {
        if (s.size() != 3 || s.p[1] != 10.0f || s.rho[2] != 1002.0f || s.id[0] != 7)
            throw std::runtime_error("read without an error but with wrong values");
    };
    fuzz::writeBytes(file, fuzz::replace(ascii, ">0 1 2<", ">0 1 2000000000<"));
    BOOST_TEST_MESSAGE("connectivity out of range (particles do not use the cells)");
    requireNoFailure(isolated([&] { check(readParticles(file)); }), file.string());
    fuzz::writeBytes(file, fuzz::replace(ascii, R"(Name="p" format="ascii")", R"(Name="p" format="morse")"));
    BOOST_TEST_MESSAGE("an unknown format attribute");
    requireNoFailure(isolated([&] { check(readParticles(file)); }), file.string());
}

BOOST_AUTO_TEST_CASE(badSeriesFilesAreInputErrors)
{
    const fs::path dir = scratch("series");
    const fs::path file = dir / "particles.vtu.series";
    const std::string valid = R"({"file-series-version": "1.0", "files": [{"name": "0/particles.vtu", "time": 0}, )"
                              R"({"name": "0.05/particles.vtu", "time": 0.05}]})";
    struct Variant
    {
        const char* what;
        std::string text;
    };
    const std::vector<Variant> variants = {
        {"empty", ""},
        {"truncated", valid.substr(0, valid.size() / 2)},
        {"not JSON", "particles: 0/particles.vtu 0\n"},
        {"a bad \\u escape", R"({"files": [{"name": "\uzzzz", "time": 0}]})"},
        {"a short \\u escape", R"({"files": [{"name": "\u1)"},
        {"a time that is a string", R"({"files": [{"name": "0/particles.vtu", "time": "0"}]})"},
        {"a time out of range", R"({"files": [{"name": "0/particles.vtu", "time": 1e999}]})"},
        {"files not a list", R"({"files": {"name": "0/particles.vtu"}})"},
        {"100000 nested lists", std::string(100000, '[')},
        {"100000 nested objects",
         [] {
             std::string t;
             for (int i = 0; i < 100000; ++i) t += "{\"a\":";
             return t;
         }()},
    };
    for (const Variant& v : variants) {
        fuzz::writeBytes(file, v.text);
        BOOST_TEST_MESSAGE(v.what);
        BOOST_TEST_CONTEXT(v.what)
        {
            requireInputErrorNaming(isolated([&] { (void)ParticleSeries::read(dir); }), file.string());
        }
    }
    fs::remove(file);
    fs::create_directories(file);
    BOOST_TEST_MESSAGE("a directory");
    requireInputErrorNaming(isolated([&] { (void)ParticleSeries::read(dir); }), file.string());
}

BOOST_AUTO_TEST_CASE(keptSeriesReproducersAreInputErrors)
{
    const fs::path dir = fs::path(PCISPH_SOURCE_DIR) / "test" / "fuzz" / "regressions" / "fuzzParticleSeries";
    if (!fs::is_directory(dir)) return;
    const fs::path caseDir = scratch("seriesKept");
    for (const auto& entry : fs::directory_iterator(dir)) {
        fs::copy_file(entry.path(), caseDir / "particles.vtu.series", fs::copy_options::overwrite_existing);
        BOOST_TEST_MESSAGE(entry.path().filename().string());
        BOOST_TEST_CONTEXT(entry.path().filename().string())
        {
            requireInputErrorNaming(isolated([&] { (void)ParticleSeries::read(caseDir); }),
                                    (caseDir / "particles.vtu.series").string());
        }
    }
}

BOOST_AUTO_TEST_SUITE_END()
#endif
