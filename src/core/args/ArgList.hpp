// ArgList: OpenFOAM-style command lines (-case DIR, -help, -latestTime, -time 0.1:0.5 ...)
// through Boost.Program_options, and the banner every application prints.
#pragma once

#include <filesystem>
#include <functional>
#include <ostream>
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
    /// A positional argument, required and in order (e.g. sphDictionary's FILE).
    void addArgument(const std::string& argName, const std::string& help);

    /// Parses argv. -help prints usage and returns false (exit 0); a bad option throws
    /// InputError naming it. -case DIR is always accepted (default ".").
    bool parse(int argc, char** argv);

    bool found(const std::string& name) const;
    std::string get(const std::string& name) const;
    std::string getOrDefault(const std::string& name, const std::string& deflt) const;
    double getDouble(const std::string& name) const;
    long getLong(const std::string& name) const;
    /// The positional arguments, in the order of addArgument().
    const std::vector<std::string>& arguments() const { return arguments_; }
    /// The command line as given (for the banner's Exec line and logs).
    const std::string& commandLine() const { return commandLine_; }
    const std::filesystem::path& caseDir() const { return caseDir_; }
    const std::string& name() const { return name_; }

    /// Selects times among `available` (oldest first) by -time/-latestTime/-noZero;
    /// all of them when none is given.
    std::vector<std::string> selectTimes(const std::vector<std::string>& available) const;

    /// Prints the banner (version, build, backend(s) built, host, date, case).
    void printBanner(std::ostream& os) const;
    /// Prints the -help text: usage line, synopsis, options, examples.
    void printUsage(std::ostream& os) const;

private:
    struct OptionInfo
    {
        std::string name, argName, help, deflt;
    };
    void addOptionInfo(OptionInfo info);
    const OptionInfo* info(const std::string& name) const;
    [[noreturn]] void unknownOption(const std::string& option, const std::string& hint) const;

    std::string name_, synopsis_, usage_;
    boost::program_options::options_description options_;
    boost::program_options::variables_map vm_;
    std::filesystem::path caseDir_ = ".";
    std::vector<std::string> boolOptions_;
    std::vector<OptionInfo> infos_;                                  // in the order added, for -help
    std::vector<std::pair<std::string, std::string>> argumentInfos_; // name, help
    std::vector<std::string> arguments_;
    std::string commandLine_;
};

/// Runs body() and turns InputError and other exceptions into one message on stderr and a
/// non-zero exit: the shape of every application's main.
int runApplication(const std::string& name, const std::function<int()>& body);

} // namespace pcisph
