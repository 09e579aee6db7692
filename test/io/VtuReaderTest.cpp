// readParticles: every kind of bad file an InputError naming the file and what was expected,
// every layout VTK and meshio write read exactly, reads on several threads at once.
#define BOOST_TEST_MODULE io_VtuReader
#include <boost/test/unit_test.hpp>

#include "ParticleFileTestUtil.hpp"

BOOST_AUTO_TEST_SUITE(vtu)

BOOST_AUTO_TEST_CASE(missingFileIsAnInputError)
{
    const fs::path dir = scratch("missing");
    requireInputError([&] { readParticles(dir / "0.5" / "particles.vtu"); },
                      {(dir / "0.5" / "particles.vtu").string(), "missing particle file"});
    fs::create_directory(dir / "isAFolder.vtu");
    requireInputError([&] { readParticles(dir / "isAFolder.vtu"); }, {"isAFolder.vtu", "not a regular file"});
}

BOOST_AUTO_TEST_CASE(garbageAndForeignFilesAreInputErrors)
{
    const fs::path dir = scratch("garbage");
    std::string bytes;
    for (int i = 0; i < 4096; ++i) bytes += char((i * 7919) % 251);
    spit(dir / "garbage.vtu", bytes);
    requireInputError([&] { readParticles(dir / "garbage.vtu"); }, {"garbage.vtu", "not a VTK XML file"});
    spit(dir / "empty.vtu", "");
    requireInputError([&] { readParticles(dir / "empty.vtu"); }, {"empty.vtu", "empty"});
    spit(dir / "poly.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"PolyData\" version=\"1.0\">\n</VTKFile>\n");
    requireInputError([&] { readParticles(dir / "poly.vtu"); }, {"poly.vtu", "UnstructuredGrid"});
}

BOOST_AUTO_TEST_CASE(truncatedAndCorruptedFilesAreInputErrorsWithoutVtkNoise)
{
    const fs::path dir = scratch("truncated");
    writeParticles(dir / "good.vtu", sample(5000));
    const std::string good = slurp(dir / "good.vtu");
    for (double fraction : {0.1, 0.5, 0.9, 0.999}) {
        spit(dir / "cut.vtu", good.substr(0, std::size_t(double(good.size()) * fraction)));
        requireInputError([&] { readParticles(dir / "cut.vtu"); }, {"cut.vtu", "truncated"});
    }
    // Same length and a proper ending, but the compressed blocks are scrambled.
    std::string scrambled = good;
    const std::size_t start = good.find("<AppendedData encoding=\"raw\">") + 40;
    for (std::size_t i = start; i < good.size() - 200; i += 3) scrambled[i] = char(scrambled[i] ^ 0x5a);
    spit(dir / "scrambled.vtu", scrambled);
    requireInputError([&] { readParticles(dir / "scrambled.vtu"); }, {"scrambled.vtu", "unreadable particle file"});
    // VTK's own messages are kept off the terminal: the InputError is the one message.
    const std::string noise = stderrOf([&] { readParticles(dir / "scrambled.vtu"); });
    BOOST_TEST(noise.empty(), "VTK printed: " << noise);
}

BOOST_AUTO_TEST_CASE(missingOrWrongArraysAreInputErrors)
{
    const fs::path dir = scratch("arrays");
    writeFlawed(dir / "ok.vtu", Flaw::none);
    BOOST_TEST(readParticles(dir / "ok.vtu").size() == 4u);
    writeFlawed(dir / "noRho.vtu", Flaw::noRho);
    requireInputError([&] { readParticles(dir / "noRho.vtu"); },
                      {"noRho.vtu", "missing point-data array 'rho'", "Float32"});
    writeFlawed(dir / "p64.vtu", Flaw::pFloat64);
    requireInputError([&] { readParticles(dir / "p64.vtu"); }, {"p64.vtu", "'p' is Float64, expected Float32"});
    writeFlawed(dir / "u2.vtu", Flaw::uTwoComponents);
    requireInputError([&] { readParticles(dir / "u2.vtu"); }, {"u2.vtu", "'U' has 2 components, expected 3"});
    writeFlawed(dir / "id32.vtu", Flaw::idInt32);
    requireInputError([&] { readParticles(dir / "id32.vtu"); }, {"id32.vtu", "'id' is Int32, expected Int64"});
    writeFlawed(dir / "noTime.vtu", Flaw::noTimeValue);
    requireInputError([&] { readParticles(dir / "noTime.vtu"); },
                      {"noTime.vtu", "missing field-data value 'TimeValue'"});
    writeFlawed(dir / "pts64.vtu", Flaw::pointsFloat64);
    requireInputError([&] { readParticles(dir / "pts64.vtu"); }, {"pts64.vtu", "Points are Float64, expected Float32"});
}

BOOST_AUTO_TEST_CASE(everyLayoutOfVtksWriterReadsExactly)
{
    // ParaView's and VTK's other ways of saving the same particles: appended raw or base64,
    // inline base64, ascii; zlib or none; 32- or 64-bit headers; one block or many (the last
    // one partial or full).
    const fs::path dir = scratch("layouts");
    const ParticleSet written = sample(1000);
    writeParticles(dir / "ours.vtu", written);
    const Layout layouts[] = {
        {"appended raw zlib UInt32", vtkXMLWriter::Appended, false, true, false, 32768},
        {"appended base64 zlib UInt64", vtkXMLWriter::Appended, true, true, true, 32768},
        {"appended base64 zlib UInt32", vtkXMLWriter::Appended, true, true, false, 1000},
        {"appended raw uncompressed UInt64", vtkXMLWriter::Appended, false, false, true, 32768},
        {"appended base64 uncompressed UInt32", vtkXMLWriter::Appended, true, false, false, 32768},
        {"inline binary zlib UInt64", vtkXMLWriter::Binary, false, true, true, 32768},
        {"inline binary zlib small blocks", vtkXMLWriter::Binary, false, true, false, 1024},
        {"inline binary uncompressed UInt32", vtkXMLWriter::Binary, false, false, false, 32768},
        {"ascii", vtkXMLWriter::Ascii, false, false, true, 32768},
        {"appended raw zlib, blocks of 4000 bytes (the last full)", vtkXMLWriter::Appended, false, true, true, 4000},
    };
    for (const Layout& layout : layouts) {
        BOOST_TEST_CONTEXT(layout.what)
        {
            rewriteWithVtk(dir / "ours.vtu", dir / "theirs.vtu", layout);
            checkEqual(written, readParticles(dir / "theirs.vtu"));
        }
    }
}

BOOST_AUTO_TEST_CASE(readingAMillionParticlesIsFast)
{
    const fs::path dir = scratch("million");
    ParticleSet s = sample(1000000);
    writeParticles(dir / "particles.vtu", s);
    const auto t0 = std::chrono::steady_clock::now();
    const ParticleSet back = readParticles(dir / "particles.vtu");
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    BOOST_TEST_MESSAGE("read 1M particles in " << seconds << " s");
    BOOST_TEST(back.size() == s.size());
    BOOST_TEST(back.id == s.id, boost::test_tools::per_element());
    BOOST_TEST(seconds < 2.0); // about 0.2 s on one core; generous for a loaded machine
}

BOOST_AUTO_TEST_CASE(corruptedBlockHeadersAreInputErrorsNamingTheArray)
{
    const fs::path dir = scratch("blockHeaders");
    writeParticles(dir / "good.vtu", sample(3000));
    const std::string good = slurp(dir / "good.vtu");
    const std::size_t p = dataOf(good, "p");
    const fs::path bad = dir / "bad.vtu";
    struct Case
    {
        const char* what;
        std::string text;
        std::vector<std::string> parts;
    };
    const std::vector<Case> cases = {
        {"a block count larger than the file",
         withWord(good, p, 0, std::uint64_t(1) << 40),
         {"point-data array 'p'", "blocks, more than the file holds"}},
        {"a block size of 0", withWord(good, p, 1, 0), {"point-data array 'p'", "block size of 0"}},
        {"a last block larger than the array",
         withWord(good, p, 2, std::uint64_t(1) << 33),
         {"point-data array 'p'", "larger than the block size"}},
        {"a wrong total size",
         withWord(good, p, 2, 11999),
         {"point-data array 'p'", "expected 12000 bytes (3000 values)"}},
        {"a compressed size past the end",
         withWord(good, p, 3, std::uint64_t(0x7800000000)),
         {"point-data array 'p'", "runs past the end of the file"}},
        {"a compressed size too small for its block",
         withWord(good, p, 3, 1),
         {"point-data array 'p'", "cannot inflate to 12000 bytes"}},
        {"a compressed size one short",
         withWord(good, p, 3, std::uint64_t(good[p + 24] & 0xff) - 1),
         {"point-data array 'p'", "does not inflate"}},
    };
    for (const Case& c : cases) {
        BOOST_TEST_CONTEXT(c.what)
        {
            spit(bad, c.text);
            auto parts = c.parts;
            parts.push_back(bad.string());
            parts.push_back("unreadable particle file");
            requireInputError([&] { readParticles(bad); }, parts);
        }
    }
    // The compressed bytes themselves damaged: zlib's check fails.
    std::string damaged = good;
    for (std::size_t k = p + 40; k < p + 48; ++k) damaged[k] = char(damaged[k] ^ 0x55);
    spit(bad, damaged);
    requireInputError([&] { readParticles(bad); }, {"point-data array 'p'", "does not inflate", "corrupted zlib data"});
    const std::string noise = stderrOf([&] { readParticles(bad); });
    BOOST_TEST(noise.empty(), "printed: " << noise);
    // The data of an array pointed past the end, or before its '_' marker.
    const std::string past = "offset=\"" + std::to_string(good.size()) + "\"";
    const std::size_t at = good.find("offset=\"", good.find("Name=\"rho\""));
    std::string moved = good;
    moved.replace(at, good.find('"', at + 8) + 1 - at, past);
    spit(bad, moved);
    requireInputError([&] { readParticles(bad); }, {"point-data array 'rho'", "past the end of the appended data"});
    std::string noMarker = good;
    noMarker[good.find('_', good.find("<AppendedData"))] = 'x';
    spit(bad, noMarker);
    requireInputError([&] { readParticles(bad); }, {"does not start with '_'"});
}

BOOST_AUTO_TEST_CASE(uncompressedDataOfTheWrongSizeIsAnInputError)
{
    const fs::path dir = scratch("uncompressed");
    writeParticles(dir / "ours.vtu", sample(100));
    rewriteWithVtk(dir / "ours.vtu", dir / "plain.vtu", {"raw", vtkXMLWriter::Appended, false, false, true, 32768});
    const std::string good = slurp(dir / "plain.vtu");
    BOOST_REQUIRE(readParticles(dir / "plain.vtu").size() == 100u);
    const std::size_t id = dataOf(good, "id");
    spit(dir / "bad.vtu", withWord(good, id, 0, 792));
    requireInputError([&] { readParticles(dir / "bad.vtu"); },
                      {"point-data array 'id'", "gives 792 bytes, expected 800 bytes (100 values)"});
    spit(dir / "bad.vtu", withWord(good, id, 0, std::uint64_t(1) << 50));
    requireInputError([&] { readParticles(dir / "bad.vtu"); }, {"point-data array 'id'", "expected 800 bytes"});
}

BOOST_AUTO_TEST_CASE(unsupportedEncodingsAreInputErrorsSayingWhatIsSupported)
{
    const fs::path dir = scratch("encodings");
    writeParticles(dir / "good.vtu", sample(10));
    const std::string good = slurp(dir / "good.vtu");
    const auto replaced = [&](const std::string& from, const std::string& to) {
        std::string t = good;
        const std::size_t at = t.find(from);
        BOOST_REQUIRE(at != std::string::npos);
        return t.replace(at, from.size(), to);
    };
    struct Case
    {
        const char* what;
        std::string text;
        std::vector<std::string> parts;
    };
    const std::vector<Case> cases = {
        {"LZ4",
         replaced("vtkZLibDataCompressor", "vtkLZ4DataCompressor"),
         {"compressor=\"vtkLZ4DataCompressor\" is not supported", "vtkZLibDataCompressor or none"}},
        {"big-endian", replaced("LittleEndian", "BigEndian"), {"BigEndian\" is not supported", "LittleEndian"}},
        {"a header type",
         replaced("header_type=\"UInt64\"", "header_type=\"UInt16\""),
         {"UInt16\" is not supported", "UInt32 or UInt64"}},
        {"an appended encoding",
         replaced("encoding=\"raw\"", "encoding=\"hex\""),
         {"\"hex\" is not supported", "raw or base64"}},
        {"a data format",
         replaced("Name=\"p\" format=\"appended\"", "Name=\"p\" format=\"hex\""),
         {"point-data array 'p'", "format=\"hex\" is not supported", "ascii, binary or appended"}},
        {"a DTD", replaced("<VTKFile", "<!DOCTYPE VTKFile []>\n<VTKFile"), {"DOCTYPE", "not supported"}},
        {"an entity", replaced("Name=\"p\"", "Name=\"&p;\""), {"unsupported entity"}},
        {"two pieces",
         replaced("</Piece>", "</Piece><Piece NumberOfPoints=\"0\" NumberOfCells=\"0\"></Piece>"),
         {"expected one <Piece>", "found 2"}},
        {"unbalanced elements",
         replaced("</PointData>", "</Points>"),
         {"malformed XML", "</Points> closes <PointData>"}},
        {"a negative count",
         replaced("NumberOfPoints=\"10\"", "NumberOfPoints=\"-10\""),
         {"NumberOfPoints=\"-10\"", "expected a whole number"}},
        {"two arrays of one name", replaced("Name=\"rho\"", "Name=\"p\""), {"two point-data arrays named 'p'"}},
    };
    for (const Case& c : cases) {
        BOOST_TEST_CONTEXT(c.what)
        {
            spit(dir / "bad.vtu", c.text);
            auto parts = c.parts;
            parts.push_back((dir / "bad.vtu").string());
            requireInputError([&] { readParticles(dir / "bad.vtu"); }, parts);
        }
    }
    std::string deep = "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">";
    for (int i = 0; i < 100000; ++i) deep += "<a>";
    spit(dir / "deep.vtu", deep + "\n</VTKFile>\n");
    requireInputError([&] { readParticles(dir / "deep.vtu"); }, {"deep.vtu", "nested too deeply"});
}

BOOST_AUTO_TEST_CASE(inlineAndAsciiArraysOfTheWrongShapeAreInputErrors)
{
    const fs::path dir = scratch("inline");
    writeParticles(dir / "ours.vtu", sample(4));
    rewriteWithVtk(dir / "ours.vtu", dir / "ascii.vtu", {"ascii", vtkXMLWriter::Ascii, false, false, true, 32768});
    rewriteWithVtk(dir / "ours.vtu", dir / "binary.vtu", {"binary", vtkXMLWriter::Binary, false, true, true, 32768});
    const std::string ascii = slurp(dir / "ascii.vtu");
    const std::string binary = slurp(dir / "binary.vtu");
    // The text of the DataArray `name` replaced by `data`.
    const auto withData = [](std::string text, const std::string& name, const std::string& data) {
        const std::size_t tag = text.find("Name=\"" + name + "\"");
        BOOST_REQUIRE(tag != std::string::npos);
        const std::size_t begin = text.find('>', tag) + 1;
        const std::size_t end = text.find("</DataArray>", begin);
        return text.replace(begin, end - begin, data);
    };
    struct Case
    {
        const char* what;
        std::string text;
        std::vector<std::string> parts;
    };
    const std::vector<Case> cases = {
        {"ascii: too few", withData(ascii, "p", "1 2 3"), {"point-data array 'p'", "has 3 values, expected 4"}},
        {"ascii: too many", withData(ascii, "p", "1 2 3 4 5"), {"point-data array 'p'", "has 5 values, expected 4"}},
        {"ascii: not a number", withData(ascii, "rho", "1 2 x 4"), {"point-data array 'rho'", "'x' is not a number"}},
        {"ascii: Int32 out of range",
         withData(ascii, "type", "0 1 4294967296 0"),
         {"point-data array 'type'", "not a number of its type"}},
        {"ascii: a fraction in an integer", withData(ascii, "id", "0 1 2.5 3"), {"point-data array 'id'", "'2.5'"}},
        {"ascii: offsets not one vertex each",
         withData(ascii, "offsets", "1 2 4 5"),
         {"cell 2 ends at offset 4, expected 3"}},
        {"ascii: a cell that is not a vertex", withData(ascii, "types", "1 1 3 1"), {"cell 2 is not a VTK_VERTEX"}},
        {"binary: not base64", withData(binary, "p", "!!!!"), {"point-data array 'p'", "block header"}},
        {"binary: data cut short",
         withData(binary, "U", "AQAAAAAAAAAAgAAAAAAAADAAAAAAAAAA"),
         {"'U'", "unreadable particle file"}},
    };
    for (const Case& c : cases) {
        BOOST_TEST_CONTEXT(c.what)
        {
            spit(dir / "bad.vtu", c.text);
            auto parts = c.parts;
            parts.push_back((dir / "bad.vtu").string());
            requireInputError([&] { readParticles(dir / "bad.vtu"); }, parts);
        }
    }
}

BOOST_AUTO_TEST_CASE(meshioWrittenFilesRead)
{
    // Written by meshio 5.0.0 (inline base64, UInt32 headers, Int64 cells, the header and data
    // of an uncompressed array encoded together), with the FieldData that meshio does not
    // write added by hand.
    const fs::path dir = scratch("meshio");
    const std::pair<const char*, std::string> files[] = {{"zlib.vtu", R"vtu(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian" compressor="vtkZLibDataCompressor">
<!--This file was created by meshio v5.0.0 (FieldData added)-->
<UnstructuredGrid>
<FieldData>
<DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">0.25</DataArray>
<DataArray type="Float64" Name="dp" NumberOfTuples="1" format="ascii">0.01</DataArray>
<DataArray type="Float64" Name="h" NumberOfTuples="1" format="ascii">0.0115</DataArray>
<DataArray type="Int32" Name="dimension" NumberOfTuples="1" format="ascii">3</DataArray>
</FieldData>
<Piece NumberOfPoints="7" NumberOfCells="7">
<Points>
<DataArray type="Float32" Name="Points" NumberOfComponents="3" format="binary">
AQAAAACAAABUAAAANQAAAA==eJxjYEABdgwMDUDMsA9K2wNpIPsAkO0AZB/YBxUDYob9DAwKQHoBECvsh8oDscN+AL2uDUg=
</DataArray>
</Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="binary">
AQAAAACAAAA4AAAAGwAAAA==eJxjYIAARijNBKWZoTQLlGaF0mxQGgAB+AAW
</DataArray>
<DataArray type="Int64" Name="offsets" format="binary">
AQAAAACAAAA4AAAAGwAAAA==eJxjZIAAJijNDKVZoDQrlGaD0uxQGgAC2AAd
</DataArray>
<DataArray type="Int64" Name="types" format="binary">
AQAAAACAAAA4AAAADgAAAA==eJxjZIAARhJpAAEYAAg=
</DataArray>
</Cells>
<PointData>
<DataArray type="Float32" Name="U" NumberOfComponents="3" format="binary">
AQAAAACAAABUAAAAJAAAAA==eJxjYACBhn1AbA9k2CPYDUjsA0hsBgcEWwGJ7QBnAwCrxhEJ
</DataArray>
<DataArray type="Float32" Name="p" format="binary">
AQAAAACAAAAcAAAAHQAAAA==eJxjYACBE04MDB7ODAzTgPgEEP8CYjEXAD2aBRE=
</DataArray>
<DataArray type="Float32" Name="rho" format="binary">
AQAAAACAAAAcAAAAHQAAAA==eJxjYKhyYXAA4gYgPgDEDNVAPhA3VLsAAGTOB3Y=
</DataArray>
<DataArray type="Int32" Name="type" format="binary">
AQAAAACAAAAcAAAAEQAAAA==eJxjYGBgYGSAAHQaAABMAAQ=
</DataArray>
<DataArray type="Int64" Name="id" format="binary">
AQAAAACAAAA4AAAAIAAAAA==eJxjeMIdwsTAwMAIpZmgNDOUZoHSrFCaDUoDABB1CPk=
</DataArray>
</PointData>
</Piece>
</UnstructuredGrid>
</VTKFile>
)vtu"},
                                                         {"none.vtu", R"vtu(<?xml version="1.0"?>
<VTKFile type="UnstructuredGrid" version="0.1" byte_order="LittleEndian">
<!--This file was created by meshio v5.0.0 (FieldData added)-->
<UnstructuredGrid>
<FieldData>
<DataArray type="Float64" Name="TimeValue" NumberOfTuples="1" format="ascii">0.25</DataArray>
<DataArray type="Float64" Name="dp" NumberOfTuples="1" format="ascii">0.01</DataArray>
<DataArray type="Float64" Name="h" NumberOfTuples="1" format="ascii">0.0115</DataArray>
<DataArray type="Int32" Name="dimension" NumberOfTuples="1" format="ascii">3</DataArray>
</FieldData>
<Piece NumberOfPoints="7" NumberOfCells="7">
<Points>
<DataArray type="Float32" Name="Points" NumberOfComponents="3" format="binary">
VAAAAAAAAAAAAAAAAAAAAAAAAD4AAIA+AAAAvgAAgD4AAAA/AACAvgAAwD4AAEA/AADAvgAAAD8AAIA/AAAAvwAAID8AAKA/AAAgvwAAQD8AAMA/AABAvw==
</DataArray>
</Points>
<Cells>
<DataArray type="Int64" Name="connectivity" format="binary">
OAAAAAAAAAAAAAAAAQAAAAAAAAACAAAAAAAAAAMAAAAAAAAABAAAAAAAAAAFAAAAAAAAAAYAAAAAAAAA
</DataArray>
<DataArray type="Int64" Name="offsets" format="binary">
OAAAAAEAAAAAAAAAAgAAAAAAAAADAAAAAAAAAAQAAAAAAAAABQAAAAAAAAAGAAAAAAAAAAcAAAAAAAAA
</DataArray>
<DataArray type="Int64" Name="types" format="binary">
OAAAAAEAAAAAAAAAAQAAAAAAAAABAAAAAAAAAAEAAAAAAAAAAQAAAAAAAAABAAAAAAAAAAEAAAAAAAAA
</DataArray>
</Cells>
<PointData>
<DataArray type="Float32" Name="U" NumberOfComponents="3" format="binary">
VAAAAAAAAAAAAIC+AACAPwAAAD8AAIC+AACAPwAAgD8AAIC+AACAPwAAwD8AAIC+AACAPwAAAEAAAIC+AACAPwAAIEAAAIC+AACAPwAAQEAAAIC+AACAPw==
</DataArray>
<DataArray type="Float32" Name="p" format="binary">
HAAAAAAAAAAAAMhCAABIQwAAlkMAAMhDAAD6QwAAFkQ=
</DataArray>
<DataArray type="Float32" Name="rho" format="binary">
HAAAAAAAekQAQHpEAIB6RADAekQAAHtEAEB7RACAe0Q=
</DataArray>
<DataArray type="Int32" Name="type" format="binary">
HAAAAAAAAAABAAAAAAAAAAEAAAAAAAAAAQAAAAAAAAA=
</DataArray>
<DataArray type="Int64" Name="id" format="binary">
OAAAAADkC1QCAAAAAeQLVAIAAAAC5AtUAgAAAAPkC1QCAAAABOQLVAIAAAAF5AtUAgAAAAbkC1QCAAAA
</DataArray>
</PointData>
</Piece>
</UnstructuredGrid>
</VTKFile>
)vtu"}};
    for (const auto& [name, text] : files) {
        BOOST_TEST_CONTEXT(name)
        {
            spit(dir / name, text);
            const ParticleSet s = readParticles(dir / name);
            BOOST_REQUIRE(s.size() == 7u);
            for (std::size_t i = 0; i < 7; ++i) {
                BOOST_TEST(s.x[i] == float(double(i) / 8.0));
                BOOST_TEST(s.y[i] == float(2.0 * double(i) / 8.0));
                BOOST_TEST(s.z[i] == float(-double(i) / 8.0));
                BOOST_TEST(s.ux[i] == 0.5f * float(i));
                BOOST_TEST(s.uy[i] == -0.25f);
                BOOST_TEST(s.uz[i] == 1.0f);
                BOOST_TEST(s.p[i] == 100.0f * float(i));
                BOOST_TEST(s.rho[i] == 1000.0f + float(i));
                BOOST_TEST(s.type[i] == std::int32_t(i % 2));
                BOOST_TEST(s.id[i] == 10000000000LL + std::int64_t(i));
            }
            BOOST_TEST(s.time == 0.25);
            BOOST_TEST(s.dimension == 3);
        }
    }
}

BOOST_AUTO_TEST_CASE(unprintableBytesInAMessageDoNotHideTheFileName)
{
    // A NUL inside a value quoted in the message would end what() before the file's name.
    const fs::path dir = scratch("nul");
    writeParticles(dir / "ours.vtu", sample(4));
    rewriteWithVtk(dir / "ours.vtu", dir / "ascii.vtu", {"ascii", vtkXMLWriter::Ascii, false, false, true, 32768});
    std::string text = slurp(dir / "ascii.vtu");
    const std::size_t at = text.find('>', text.find("Name=\"rho\"")) + 1;
    text.insert(text.find_first_of("0123456789", at) + 1, std::string("\0\x01", 2));
    spit(dir / "bad.vtu", text);
    requireInputError([&] { readParticles(dir / "bad.vtu"); },
                      {"point-data array 'rho'", "??", (dir / "bad.vtu").string()});
    spit(dir / "particles.vtu.series", std::string("{\"files\": []\0}", 14));
    requireInputError([&] { ParticleSeries::read(dir); }, {"found '?'", (dir / "particles.vtu.series").string()});
}

BOOST_AUTO_TEST_CASE(concurrentReadsAndFailuresDoNotInterfere)
{
    // VTK's message window is one per process: good and bad reads on several threads at
    // once must each give their own answer (and not crash).
    const fs::path dir = scratch("threads");
    const ParticleSet written = sample(2000);
    writeParticles(dir / "good.vtu", written);
    spit(dir / "bad.vtu", "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\">\n<UnstructuredGrid><Piece "
                          "NumberOfPoints=\"3\" NumberOfCells=\"3\"></Piece></UnstructuredGrid>\n</VTKFile>\n");
    std::vector<int> good(4, 0), bad(4, 0);
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
        threads.emplace_back([&, t] {
            for (int k = 0; k < 5; ++k) {
                if (readParticles(dir / "good.vtu").id == written.id) ++good[t];
                try {
                    readParticles(dir / "bad.vtu");
                } catch (const InputError&) {
                    ++bad[t];
                }
            }
        });
    for (auto& th : threads) th.join();
    BOOST_TEST(good == std::vector<int>(4, 5), boost::test_tools::per_element());
    BOOST_TEST(bad == std::vector<int>(4, 5), boost::test_tools::per_element());
}

BOOST_AUTO_TEST_SUITE_END()
