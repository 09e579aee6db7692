// particles.vtu.series: sorted entries, restarts and purges, the shape ParaView reads, bad
// files an InputError with the line.
#define BOOST_TEST_MODULE io_ParticleSeries
#include <boost/test/unit_test.hpp>

#include "ParticleFileTestUtil.hpp"

BOOST_AUTO_TEST_SUITE(series)

BOOST_AUTO_TEST_CASE(absentSeriesIsEmpty)
{
    BOOST_TEST(ParticleSeries::read(scratch("seriesAbsent")).entries().empty());
}

BOOST_AUTO_TEST_CASE(addKeepsTimesSortedAndReplaces)
{
    ParticleSeries s;
    s.add("0.1", 0.1);
    s.add("0", 0);
    s.add("0.05", 0.05);
    s.add("0.1", 0.1); // rewritten time: one entry
    BOOST_REQUIRE_EQUAL(s.entries().size(), 3u);
    BOOST_TEST(s.entries()[0].name == "0/particles.vtu");
    BOOST_TEST(s.entries()[1].name == "0.05/particles.vtu");
    BOOST_TEST(s.entries()[2].name == "0.1/particles.vtu");
    BOOST_TEST(s.entries()[2].time == 0.1);
}

BOOST_AUTO_TEST_CASE(dropAfterAndRemove)
{
    ParticleSeries s;
    for (int k = 0; k <= 5; ++k) s.add(std::to_string(k), k * 0.1);
    // A restart from the time directory "0.3": the entry of 0.1*3 = 0.30000000000000004 is
    // the start itself and stays; later ones go.
    s.dropAfter(0.3);
    BOOST_REQUIRE_EQUAL(s.entries().size(), 4u);
    BOOST_TEST(s.entries().back().name == "3/particles.vtu");
    s.remove("1");
    BOOST_REQUIRE_EQUAL(s.entries().size(), 3u);
    BOOST_TEST(s.entries()[1].name == "2/particles.vtu");
    s.remove("7"); // absent: nothing happens
    BOOST_TEST(s.entries().size() == 3u);
}

BOOST_AUTO_TEST_CASE(writeProducesTheParaViewShapeAndReadsBack)
{
    const fs::path dir = scratch("seriesWrite");
    ParticleSeries s;
    s.add("0", 0);
    s.add("0.05", 0.05);
    s.add("1e-05", 1e-5);
    s.write(dir);
    const std::string text = slurp(dir / "particles.vtu.series");
    BOOST_TEST(text == "{\n"
                       "  \"file-series-version\" : \"1.0\",\n"
                       "  \"files\" : [\n"
                       "    { \"name\" : \"0/particles.vtu\", \"time\" : 0 },\n"
                       "    { \"name\" : \"1e-05/particles.vtu\", \"time\" : 1e-05 },\n"
                       "    { \"name\" : \"0.05/particles.vtu\", \"time\" : 0.05 }\n"
                       "  ]\n"
                       "}\n");
    const ParticleSeries back = ParticleSeries::read(dir);
    BOOST_REQUIRE_EQUAL(back.entries().size(), 3u);
    for (std::size_t i = 0; i < 3; ++i) {
        BOOST_TEST(back.entries()[i].name == s.entries()[i].name);
        BOOST_TEST(back.entries()[i].time == s.entries()[i].time);
    }
    std::vector<std::string> names;
    for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
    BOOST_TEST(names == std::vector<std::string>{"particles.vtu.series"}, boost::test_tools::per_element());

    ParticleSeries().write(dir); // an empty series is still valid JSON
    BOOST_TEST(ParticleSeries::read(dir).entries().empty());
}

BOOST_AUTO_TEST_CASE(readsParaViewsCompactForm)
{
    const fs::path dir = scratch("seriesCompact");
    spit(
        dir / "particles.vtu.series",
        R"({"file-series-version":"1.0","files":[{"name":"0.2/particles.vtu","time":0.2},{"name":"0/particles.vtu","time":0}]})");
    const ParticleSeries s = ParticleSeries::read(dir);
    BOOST_REQUIRE_EQUAL(s.entries().size(), 2u);
    BOOST_TEST(s.entries()[0].name == "0/particles.vtu"); // sorted on reading
    BOOST_TEST(s.entries()[1].time == 0.2);
}

BOOST_AUTO_TEST_CASE(malformedSeriesIsAnInputErrorWithLine)
{
    const fs::path dir = scratch("seriesBad");
    const std::string file = (dir / "particles.vtu.series").string();
    spit(dir / "particles.vtu.series",
         "{\n  \"files\" : [\n    { \"name\" : \"0/particles.vtu\", \"time\" : }\n  ]\n}\n");
    requireInputError([&] { ParticleSeries::read(dir); }, {file + " line 3", "expected a JSON value"});
    spit(dir / "particles.vtu.series", "{\n  \"files\" : [\n    { \"name\" : 3, \"time\" : 0 }\n  ]\n}\n");
    requireInputError([&] { ParticleSeries::read(dir); }, {file + " line 3", "\"name\""});
    spit(dir / "particles.vtu.series", "[]");
    requireInputError([&] { ParticleSeries::read(dir); }, {file, "expected a JSON object"});
    spit(dir / "particles.vtu.series", "{\"files\": [");
    requireInputError([&] { ParticleSeries::read(dir); }, {file, "unexpected end"});
}

BOOST_AUTO_TEST_CASE(seriesWriteIntoImpossibleFolderThrows)
{
    const fs::path dir = scratch("seriesImpossible");
    spit(dir / "plainFile", "x");
    ParticleSeries s;
    s.add("0", 0);
    BOOST_CHECK_THROW(s.write(dir / "plainFile"), std::runtime_error);
    BOOST_TEST(slurp(dir / "plainFile") == "x");
}

BOOST_AUTO_TEST_SUITE_END()
