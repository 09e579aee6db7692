// The 2D validation report (tutorials/damBreak2D/validation/report) on synthetic front.dat
// files: the table it writes, its interpolation, the tolerance exit status, restarts and
// runs that end too early.
#define BOOST_TEST_MODULE validationReport
#include <boost/test/unit_test.hpp>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <vector>

namespace fs = std::filesystem;

namespace {

struct Row
{
    double tAbs, tRel, htExp, htMon, htPaper, srExp, srMon, srPaper;
};
// seed-table1.csv
const std::vector<Row> table{{1.134, 0.71, 0.90, 0.90, 0.89, 1.33, 1.56, 1.49},
                             {2.220, 1.39, 0.76, 0.75, 0.74, 2.25, 2.50, 2.34},
                             {3.354, 2.10, 0.57, 0.56, 0.55, 3.22, 3.75, 3.28},
                             {5.111, 3.20, 0.32, 0.37, 0.35, 4.80, 5.00, 4.76}};

struct Case
{
    fs::path dir;
    Case()
    {
        std::random_device rd;
        dir = fs::temp_directory_path() / ("pcisph-report-" + std::to_string(rd()));
        fs::create_directories(dir);
    }
    ~Case() { fs::remove_all(dir); }

    void writeFront(const std::string& start, const std::vector<std::array<double, 3>>& rows) const
    {
        const fs::path f = dir / "postProcessing" / "surgeFront" / start / "front.dat";
        fs::create_directories(f.parent_path());
        std::ofstream os(f);
        os << "# Surge front of the main fluid body and column height at the wall, m\n# Time front columnHeight\n";
        os.precision(10);
        for (const auto& r : rows) os << r[0] << ' ' << r[1] << ' ' << r[2] << '\n';
    }
    int report(const std::string& options = "") const
    {
        const std::string cmd = "/usr/bin/python3 " + std::string(PCISPH_SOURCE_DIR) +
                                "/tutorials/damBreak2D/validation/report -case " + dir.string() + " " + options +
                                " > " + (dir / "log").string() + " 2>&1";
        const int rc = std::system(cmd.c_str());
        return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
    }
    std::string read(const std::string& name) const
    {
        std::ifstream in(dir / name);
        return std::string(std::istreambuf_iterator<char>(in), {});
    }
};

std::string fixed(double v, int digits)
{
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
    return buf;
}

/// The markdown row the report must write for a table row and our values.
std::string expectedRow(const Row& r, double ours, bool ht)
{
    const double exp = ht ? r.htExp : r.srExp, mon = ht ? r.htMon : r.srMon, paper = ht ? r.htPaper : r.srPaper;
    const double err = std::abs(ours - exp);
    auto yes = [](bool b) { return b ? std::string("yes") : std::string("**no**"); };
    return "| " + fixed(r.tAbs, 3) + " | " + fixed(r.tRel, 2) + " | " + fixed(exp, 2) + " | " + fixed(mon, 2) + " | " +
           fixed(paper, 2) + " | " + fixed(ours, 3) + " | " + yes(err <= std::abs(paper - exp) + 1e-9) + " | " +
           yes(err <= std::abs(mon - exp) + 1e-9) + " |";
}

} // namespace

BOOST_AUTO_TEST_CASE(ours_equal_to_the_experiment_passes_every_row)
{
    Case c;
    std::vector<std::array<double, 3>> rows{{0, 25, 25}};
    for (const Row& r : table) rows.push_back({r.tAbs, 25 * r.srExp, 25 * r.htExp});
    rows.push_back({6, 130, 7});
    c.writeFront("0", rows);
    BOOST_TEST(c.report() == 0, c.read("log"));
    const std::string md = c.read("validation.md");
    for (const Row& r : table) {
        BOOST_TEST(md.find(expectedRow(r, r.htExp, true)) != std::string::npos, expectedRow(r, r.htExp, true));
        BOOST_TEST(md.find(expectedRow(r, r.srExp, false)) != std::string::npos);
    }
    BOOST_TEST(md.find("8 of 8 values; not worse than Monaghan: 8 of 8") != std::string::npos, md);
    BOOST_TEST(md.find("tolerance 0.1: passed") != std::string::npos);
    BOOST_TEST(fs::file_size(c.dir / "validation.png") > 10000u);
}

BOOST_AUTO_TEST_CASE(values_are_also_judged_at_the_tables_two_decimals)
{
    Case c;
    // HT at t_rel 0.71 is 0.904 against the experiment's and Monaghan's 0.90: worse than
    // Monaghan at full precision, the same at the table's two decimals. SR at t_rel 1.39 is
    // 2.356 against the paper's 2.34 (experiment 2.25): not closer either way (2.36).
    std::vector<std::array<double, 3>> rows{{0, 25, 25}};
    for (const Row& r : table)
        rows.push_back({r.tAbs, 25 * (r.tAbs == 2.220 ? 2.356 : r.srExp), 25 * (r.tAbs == 1.134 ? 0.904 : r.htExp)});
    rows.push_back({6, 130, 7});
    c.writeFront("0", rows);
    BOOST_TEST(c.report("-tolerance 10") == 0, c.read("log"));
    const std::string md = c.read("validation.md");
    BOOST_TEST(md.find("7 of 8 values; not worse than Monaghan: 7 of 8") != std::string::npos, md);
    BOOST_TEST(md.find("they are no target") != std::string::npos);
    BOOST_TEST(md.find("At the table's two decimals (ours rounded as its values are): closer than the paper in 7 of 8, "
                       "not worse than Monaghan in 8 of 8.") != std::string::npos,
               md);
}

BOOST_AUTO_TEST_CASE(values_are_interpolated_in_time_and_judged_against_the_paper)
{
    Case c;
    // A front that runs at 10 m/s and a column that sinks at 3 m/s from t = 0.5 s.
    std::vector<std::array<double, 3>> rows;
    for (double t = 0; t <= 6.001; t += 0.7) rows.push_back({t, 25 + 7 * t + 0.4 * t * t, 25 - 3.6 * t + 0.2 * t * t});
    c.writeFront("0", rows);
    const int rc = c.report("-tolerance 10");
    BOOST_TEST(rc == 0, c.read("log"));
    const std::string md = c.read("validation.md");
    for (const Row& r : table) {
        // linear interpolation between the rows around t_abs
        std::size_t k = 0;
        while (rows[k + 1][0] < r.tAbs) ++k;
        const double w = (r.tAbs - rows[k][0]) / (rows[k + 1][0] - rows[k][0]);
        const double sr = (rows[k][1] + w * (rows[k + 1][1] - rows[k][1])) / 25;
        const double ht = (rows[k][2] + w * (rows[k + 1][2] - rows[k][2])) / 25;
        BOOST_TEST(md.find(expectedRow(r, ht, true)) != std::string::npos, expectedRow(r, ht, true) << "\n" << md);
        BOOST_TEST(md.find(expectedRow(r, sr, false)) != std::string::npos, expectedRow(r, sr, false));
    }
}

BOOST_AUTO_TEST_CASE(a_value_off_by_more_than_the_tolerance_fails)
{
    Case c;
    std::vector<std::array<double, 3>> rows{{0, 25, 25}};
    for (const Row& r : table) rows.push_back({r.tAbs, 25 * (r.srExp + (r.tAbs == 2.220 ? 0.15 : 0.02)), 25 * r.htExp});
    rows.push_back({6, 130, 7});
    c.writeFront("0", rows);
    BOOST_TEST(c.report("-tolerance 0.1") == 1, c.read("log"));
    const std::string md = c.read("validation.md");
    BOOST_TEST(md.find("**failed**") != std::string::npos);
    BOOST_TEST(md.find("SR at t_abs = 2.22 s: ours 2.400, experiment 2.25") != std::string::npos, md);
    // the rows within the tolerance are in the table as they are
    BOOST_TEST(md.find(expectedRow(table[0], table[0].srExp + 0.02, false)) != std::string::npos);
    BOOST_TEST(md.find(expectedRow(table[1], table[1].srExp + 0.15, false)) != std::string::npos);
    // a looser tolerance passes the same run
    BOOST_TEST(c.report("-tolerance 0.2") == 0);
}

BOOST_AUTO_TEST_CASE(a_restart_replaces_the_rows_from_its_start)
{
    Case c;
    c.writeFront("0", {{0, 25, 25}, {1, 30, 24}, {2, 40, 20}, {3, 50, 15}, {6, 80, 5}});
    c.writeFront("2", {{2, 60, 20}, {3, 70, 15}, {6, 100, 5}});
    BOOST_TEST(c.report("-tolerance 100") == 0, c.read("log"));
    // no tolerance: said so, never as a huge number that "passed"
    BOOST_TEST(c.report("-tolerance none") == 0, c.read("log"));
    const std::string none = c.read("validation.md");
    BOOST_TEST(none.find("no tolerance set") != std::string::npos, none);
    BOOST_TEST(none.find("passed") == std::string::npos, none);
    const std::string md = c.read("validation.md");
    // at t = 2.22 s: between (2, 60) and (3, 70) of the restart, not (2, 40) and (3, 50)
    BOOST_TEST(md.find(expectedRow(table[1], (60 + 10 * 0.22) / 25, false)) != std::string::npos, md);
}

BOOST_AUTO_TEST_CASE(a_run_that_ends_early_is_bad_input)
{
    Case c;
    c.writeFront("0", {{0, 25, 25}, {1, 30, 24}, {4, 60, 10}});
    BOOST_TEST(c.report() == 2);
    BOOST_TEST(c.read("log").find("Table 1 needs t = 5.111") != std::string::npos, c.read("log"));
    BOOST_TEST(!fs::exists(c.dir / "validation.md"));
    fs::remove_all(c.dir / "postProcessing");
    BOOST_TEST(c.report() == 2);
    BOOST_TEST(c.read("log").find("surgeFront") != std::string::npos, c.read("log"));
}

BOOST_AUTO_TEST_CASE(the_experiments_time_uncertainty_can_be_allowed_for)
{
    // Ours equals the experiment 0.05 t_rel late: off at t_abs, exact within t_rel +- 0.1.
    Case c;
    const double late = 0.05 * std::sqrt(25 / 9.81);
    std::vector<std::array<double, 3>> rows{{0, 25, 25}};
    for (const Row& r : table) rows.push_back({r.tAbs + late, 25 * r.srExp, 25 * r.htExp});
    rows.push_back({6, 130, 7});
    c.writeFront("0", rows);
    BOOST_TEST(c.report("-tolerance 0.03") == 1, c.read("log"));
    BOOST_TEST(c.report("-tolerance 0.03 -timeUncertainty 0.1") == 0, c.read("log"));
    const std::string md = c.read("validation.md");
    BOOST_TEST(md.find("SR ours within t_rel +- 0.1 |") != std::string::npos, md);
    // the window's best value is the experiment's own
    BOOST_TEST(md.find(" 1.330 |\n") != std::string::npos, md);
    BOOST_TEST(md.find("within t_rel +- 0.1; tolerance 0.03 (to the value within the time uncertainty): passed") !=
                   std::string::npos,
               md);
}
