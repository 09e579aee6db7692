// writeParticles: exact round trip, blocks deflated on several threads, the layout of the
// file, atomic replacement, failed writes naming the path.
#define BOOST_TEST_MODULE io_ParticleWriter
#include <boost/test/unit_test.hpp>

#include "ParticleFileTestUtil.hpp"

BOOST_AUTO_TEST_SUITE(vtu)

BOOST_AUTO_TEST_CASE(roundTripKeepsEveryArrayAndFieldExactly)
{
    const fs::path dir = scratch("roundTrip");
    const ParticleSet written = sample(1000);
    writeParticles(dir / "0.125" / "particles.vtu", written); // creates the folder
    const ParticleSet read = readParticles(dir / "0.125" / "particles.vtu");
    checkEqual(written, read);
    BOOST_TEST(read.type[1] == 5);
    BOOST_TEST(read.id[999] == 999LL * 4000000000LL + 7);
}

BOOST_AUTO_TEST_CASE(regionsRoundTripWithTheirNames)
{
    const fs::path dir = scratch("regions");
    ParticleSet written = sample(10);
    BOOST_TEST(!written.hasRegions());
    writeParticles(dir / "none.vtu", written);
    BOOST_TEST(readParticles(dir / "none.vtu").region.empty()); // optional: absent stays absent
    written.regionNames = {"water", "tank", "obstacle"};
    for (std::size_t i = 0; i < written.size(); ++i) written.region.push_back(std::int32_t(i % 3));
    writeParticles(dir / "regions.vtu", written);
    const ParticleSet read = readParticles(dir / "regions.vtu");
    checkEqual(written, read);
    BOOST_TEST(read.regionNames == written.regionNames, boost::test_tools::per_element());
    BOOST_TEST(read.region == written.region, boost::test_tools::per_element());
    // A region index beyond the names is an error naming the file.
    written.region[4] = 3;
    written.regionNames.push_back("x");
    writeParticles(dir / "bad.vtu", written);
    spit(dir / "bad2.vtu", [&] {
        std::string t = slurp(dir / "bad.vtu");
        const std::size_t at = t.find("Name=\"region:x\"");
        BOOST_REQUIRE(at != std::string::npos);
        t.replace(at, 15, "Name=\"regionXYx\"");
        return t;
    }());
    requireInputError([&] { readParticles(dir / "bad2.vtu"); }, {"bad2.vtu", "has region 3, expected 0 to 2"});
}

BOOST_AUTO_TEST_CASE(blocksDeflatedOnSeveralThreadsReadBackExactly)
{
    // 500,000 particles: the points and U span two 4 MB blocks, p and rho one of 2 MB; each
    // block is deflated in four chunks on four threads and joined into one zlib stream.
    const fs::path dir = scratch("threads");
    const ParticleSet written = sample(500000);
    writeParticles(dir / "one.vtu", written, 1);
    writeParticles(dir / "four.vtu", written, 4);
    checkEqual(written, readParticles(dir / "four.vtu"));
    // VTK's own reader inflates the joined streams too (rewritten uncompressed by VTK and
    // read back by ours).
    rewriteWithVtk(dir / "four.vtu", dir / "vtk.vtu",
                   Layout{"appended raw", vtkXMLWriter::Appended, false, false, true, 1 << 15});
    checkEqual(written, readParticles(dir / "vtk.vtu"));
    // Not the single-threaded stream, and hardly larger: each chunk starts with the 32 kB
    // before it as its dictionary.
    const auto one = fs::file_size(dir / "one.vtu"), four = fs::file_size(dir / "four.vtu");
    BOOST_TEST_MESSAGE("1 thread " << one << " bytes, 4 threads " << four);
    BOOST_TEST(slurp(dir / "one.vtu") != slurp(dir / "four.vtu"));
    BOOST_TEST(double(four) < 1.01 * double(one));
}

BOOST_AUTO_TEST_CASE(fileIsAppendedRawCompressedWithVertexCells)
{
    const fs::path dir = scratch("format");
    writeParticles(dir / "particles.vtu", sample(200));
    const std::string text = slurp(dir / "particles.vtu");
    BOOST_TEST(text.find("type=\"UnstructuredGrid\"") != std::string::npos);
    BOOST_TEST(text.find("compressor=\"vtkZLibDataCompressor\"") != std::string::npos);
    BOOST_TEST(text.find("<AppendedData encoding=\"raw\">") != std::string::npos);
    BOOST_TEST(text.find("format=\"appended\"") != std::string::npos);
    for (const char* array :
         {"Name=\"U\" NumberOfComponents=\"3\"", "type=\"Float32\" Name=\"p\"", "type=\"Float32\" Name=\"rho\"",
          "type=\"Int32\" Name=\"type\"", "type=\"Int64\" Name=\"id\"", "Name=\"TimeValue\"", "Name=\"dp\"",
          "Name=\"h\"", "Name=\"dimension\""})
        BOOST_TEST(text.find(array) != std::string::npos, "no " << array);
    // Compressed: well below the 200 * (12 + 12 + 4 + 4 + 4 + 8) bytes of raw point data
    // plus the cells; the ids and cells compress to almost nothing.
    BOOST_TEST(text.size() < 200u * 44u);
}

BOOST_AUTO_TEST_CASE(emptySetRoundTrips)
{
    const fs::path dir = scratch("empty");
    ParticleSet s;
    s.time = 2.5;
    s.dp = 0.02;
    s.h = 0.023;
    s.dimension = 3;
    writeParticles(dir / "particles.vtu", s);
    checkEqual(s, readParticles(dir / "particles.vtu"));
}

BOOST_AUTO_TEST_CASE(writeReplacesAtomicallyAndLeavesNoTemporary)
{
    const fs::path dir = scratch("atomic");
    writeParticles(dir / "particles.vtu", sample(10, 1.0));
    writeParticles(dir / "particles.vtu", sample(20, 2.0));
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    BOOST_TEST(names == std::vector<std::string>{"particles.vtu"}, boost::test_tools::per_element());
    const ParticleSet s = readParticles(dir / "particles.vtu");
    BOOST_TEST(s.size() == 20u);
    BOOST_TEST(s.time == 2.0);
}

BOOST_AUTO_TEST_CASE(failedWriteThrowsNamingThePathAndKeepsTheOldFile)
{
    const fs::path dir = scratch("failedWrite");
    const fs::path file = dir / "particles.vtu";
    writeParticles(file, sample(10, 1.0));
    const std::string before = slurp(file);

    // The temporary name is taken by a folder: the writer cannot create its file (we run
    // as root, so permissions cannot make the folder unwritable).
    const fs::path blocker = dir / (".particles.vtu.tmp" + std::to_string(::getpid()));
    fs::create_directory(blocker);
    std::string message;
    BOOST_CHECK_THROW(
        try { writeParticles(file, sample(20, 2.0)); } catch (const std::runtime_error& e) {
            message = e.what();
            throw;
        },
        std::runtime_error);
    BOOST_TEST(message.find(file.string()) != std::string::npos, message);
    BOOST_TEST(message.find("Error opening output file") != std::string::npos, message); // VTK's reason
    BOOST_TEST(slurp(file) == before);
    BOOST_TEST(fs::is_directory(blocker));
    const std::string noise = stderrOf([&] { writeParticles(file, sample(20, 2.0)); });
    BOOST_TEST(noise.empty(), "VTK printed: " << noise);

    // A folder that cannot be created: its parent is a regular file.
    spit(dir / "plainFile", "x");
    const fs::path impossible = dir / "plainFile" / "0.1" / "particles.vtu";
    message.clear();
    BOOST_CHECK_THROW(
        try { writeParticles(impossible, sample(5)); } catch (const std::runtime_error& e) {
            message = e.what();
            throw;
        },
        std::runtime_error);
    BOOST_TEST(message.find((dir / "plainFile" / "0.1").string()) != std::string::npos, message);
    BOOST_TEST(slurp(dir / "plainFile") == "x");
}

BOOST_AUTO_TEST_SUITE_END()
