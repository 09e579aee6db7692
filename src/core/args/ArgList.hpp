// ArgList: OpenFOAM-style command lines (-case DIR, -help, -latestTime, -time 0.1:0.5 ...)
// through Boost.Program_options, and the banner every application prints.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <boost/program_options.hpp>

namespace pcisph {

class ArgList
{
public:
    /// `name` is the application's name, `synopsis` one line of what it does, `usage` a
    /// block of examples printed by -help.
    ArgList(std::string name, std::string synopsis, std::string usage = "");

    /// Options of the application, added before parse().
    void addBoolOption(const std::string& name, const std::string& help);
    void addOption(const std::string& name, const std::string& argName, const std::string& help,
                   const std::string& deflt = "");
    /// The standard time selection options -time RANGES, -latestTime, -noZero.
    void addTimeSelectionOptions();

    /// Parses argv. -help prints usage and returns false (exit 0); a bad option throws
    /// InputError naming it. -case DIR is always accepted (default ".").
    bool parse(int argc, char** argv);

    bool found(const std::string& name) const;
    std::string get(const std::string& name) const;
    std::string getOrDefault(const std::string& name, const std::string& deflt) const;
    double getDouble(const std::string& name) const;
    long getLong(const std::string& name) const;
    const std::filesystem::path& caseDir() const { return caseDir_; }
    const std::string& name() const { return name_; }

    /// Selects times among `available` (oldest first) by -time/-latestTime/-noZero;
    /// all of them when none is given.
    std::vector<std::string> selectTimes(const std::vector<std::string>& available) const;

    /// Prints the banner (version, build, backend(s) built, host, date, case).
    void printBanner(std::ostream& os) const;

private:
    std::string name_, synopsis_, usage_;
    boost::program_options::options_description options_;
    boost::program_options::variables_map vm_;
    std::filesystem::path caseDir_ = ".";
    std::vector<std::string> boolOptions_;
};

/// Runs body() and turns InputError and other exceptions into one message on stderr and a
/// non-zero exit: the shape of every application's main.
int runApplication(const std::string& name, const std::function<int()>& body);

} // namespace pcisph
