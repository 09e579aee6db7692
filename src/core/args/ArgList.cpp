// ArgList: OpenFOAM-style single-dash command lines through Boost.Program_options, time
// selection (-time 0.1:0.5,0.7, -latestTime, -noZero), the banner and the shape of main.
#include "core/args/ArgList.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <ctime>
#include <iomanip>
#include <iostream>
#include <limits>
#include <new>
#include <sstream>

#include <unistd.h>

#include "core/error/InputError.hpp"

namespace po = boost::program_options;
namespace fs = std::filesystem;

namespace pcisph {

namespace {

const char* const positionalKey = "__arguments";

/// Levenshtein distance, for "did you mean" hints.
std::size_t editDistance(const std::string& a, const std::string& b)
{
    std::vector<std::size_t> row(b.size() + 1);
    for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
    for (std::size_t i = 1; i <= a.size(); ++i) {
        std::size_t diagonal = row[0];
        row[0] = i;
        for (std::size_t j = 1; j <= b.size(); ++j) {
            const std::size_t up = row[j];
            const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                              std::tolower(static_cast<unsigned char>(b[j - 1]));
            row[j] = std::min({row[j] + 1, row[j - 1] + 1, diagonal + (same ? 0 : 1)});
            diagonal = up;
        }
    }
    return row[b.size()];
}

std::string trim(const std::string& s)
{
    const auto b = s.find_first_not_of(" \t");
    if (b == std::string::npos) return {};
    return s.substr(b, s.find_last_not_of(" \t") - b + 1);
}

/// A whole string as a number, or false.
bool parseDouble(const std::string& text, double& value)
{
    const std::string t = trim(text);
    if (t.empty()) return false;
    char* end = nullptr;
    errno = 0;
    value = std::strtod(t.c_str(), &end);
    return end == t.c_str() + t.size() && errno != ERANGE && std::isfinite(value);
}

bool sameTime(double a, double b) { return std::abs(a - b) <= 1e-9 * std::max({std::abs(a), std::abs(b), 1e-300}); }

std::string buildType()
{
#if defined(PCISPH_BUILD_TYPE)
    return PCISPH_BUILD_TYPE;
#elif defined(NDEBUG) && defined(__OPTIMIZE__)
    return "Release";
#elif defined(__OPTIMIZE__)
    return "optimised, with assertions";
#else
    return "Debug";
#endif
}

std::string compiler()
{
#if defined(__clang__)
    return "clang " + std::to_string(__clang_major__) + "." + std::to_string(__clang_minor__);
#elif defined(__GNUC__)
    return "g++ " + std::to_string(__GNUC__) + "." + std::to_string(__GNUC_MINOR__);
#else
    return "unknown compiler";
#endif
}

} // namespace

ArgList::ArgList(std::string name, std::string synopsis, std::string usage)
    : name_(std::move(name)), synopsis_(std::move(synopsis)), usage_(std::move(usage))
{
    addOption("case", "dir", "the case directory", ".");
    addBoolOption("help", "print this usage and exit");
}

void ArgList::addOptionInfo(OptionInfo info)
{
    if (this->info(info.name)) throw std::logic_error("ArgList: option -" + info.name + " added twice to " + name_);
    infos_.push_back(std::move(info));
}

const ArgList::OptionInfo* ArgList::info(const std::string& name) const
{
    for (const auto& i : infos_)
        if (i.name == name) return &i;
    return nullptr;
}

void ArgList::addBoolOption(const std::string& name, const std::string& help)
{
    addOptionInfo({name, "", help, ""});
    options_.add_options()(name.c_str(), help.c_str());
    boolOptions_.push_back(name);
}

void ArgList::addOption(const std::string& name, const std::string& argName, const std::string& help,
                        const std::string& deflt)
{
    addOptionInfo({name, argName, help, deflt});
    // The default is ours, not Boost's: found() must mean "given on the command line".
    options_.add_options()(name.c_str(), po::value<std::string>(), help.c_str());
}

void ArgList::addTimeSelectionOptions()
{
    addOption("time", "ranges", "select times, e.g. '0.1:0.5,0.7' (':0.5' and '0.5:' are open)");
    addBoolOption("latestTime", "select the latest time");
    addBoolOption("noZero", "exclude the 0 directory from the selection");
}

void ArgList::addArgument(const std::string& argName, const std::string& help)
{
    argumentInfos_.emplace_back(argName, help);
}

void ArgList::unknownOption(const std::string& option, const std::string& hint) const
{
    const auto first = option.find_first_not_of('-');
    const std::string bare = first == std::string::npos ? option : option.substr(first);
    std::string best;
    std::size_t bestDistance = 3; // a suggestion only when it is a likely typo
    for (const auto& i : infos_) {
        const std::size_t d = editDistance(bare, i.name);
        if (d < bestDistance) bestDistance = d, best = i.name;
    }
    throw InputError("unknown option '" + option + "' for " + name_ +
                     (best.empty() ? "" : "; did you mean '-" + best + "'?") + "; " + hint);
}

bool ArgList::parse(int argc, char** argv)
{
    commandLine_ = name_;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        const bool quote = a.empty() || a.find_first_of(" \t'\"$;&|<>*?") != std::string::npos;
        commandLine_ += quote ? " '" + a + "'" : " " + a;
    }

    po::options_description all;
    all.add(options_);
    all.add_options()(positionalKey, po::value<std::vector<std::string>>());
    po::positional_options_description positional;
    positional.add(positionalKey, -1);

    // OpenFOAM's style: one dash before a whole word, no abbreviations, no short options.
    const int style = po::command_line_style::allow_long | po::command_line_style::allow_long_disguise |
                      po::command_line_style::long_allow_next | po::command_line_style::long_allow_adjacent;
    const std::string hint = "run '" + name_ + " -help' for the usage";
    try {
        po::variables_map vm;
        po::store(po::command_line_parser(argc, argv).options(all).positional(positional).style(style).run(), vm);
        po::notify(vm);
        vm_ = std::move(vm);
    } catch (const po::unknown_option& e) {
        unknownOption(e.get_option_name(), hint);
    } catch (const po::error& e) {
        // e.g. "the required argument for option '--case' is missing": name it as typed here.
        std::string what = e.what();
        for (std::string::size_type at; (at = what.find("'--")) != std::string::npos;) what.erase(at + 1, 1);
        throw InputError("bad command line for " + name_ + ": " + what + "; " + hint);
    }

    if (found("help")) {
        printUsage(std::cout);
        return false;
    }

    arguments_.clear();
    if (vm_.count(positionalKey)) arguments_ = vm_[positionalKey].as<std::vector<std::string>>();
    // Boost hands a dash-word that is no option on as a positional argument: it is a typo.
    for (const auto& a : arguments_) {
        double number = 0;
        if (a.size() > 1 && a[0] == '-' && !parseDouble(a, number)) unknownOption(a, hint);
    }
    if (arguments_.size() != argumentInfos_.size()) {
        std::string expected;
        for (const auto& a : argumentInfos_) expected += " " + a.first;
        if (arguments_.size() > argumentInfos_.size())
            throw InputError("unexpected argument '" + arguments_[argumentInfos_.size()] + "' for " + name_ +
                             (expected.empty() ? " (it takes options only)" : " (expected" + expected + ")") + "; " +
                             hint);
        throw InputError(name_ + " expects" + expected + "; missing " + argumentInfos_[arguments_.size()].first + "; " +
                         hint);
    }

    caseDir_ = get("case");
    std::error_code ec;
    if (!fs::is_directory(caseDir_, ec))
        throw InputError("case directory '" + caseDir_.string() + "' does not exist (option -case)");
    return true;
}

bool ArgList::found(const std::string& name) const { return vm_.count(name) > 0 && !vm_[name].defaulted(); }

std::string ArgList::get(const std::string& name) const
{
    const OptionInfo* i = info(name);
    if (!i) throw std::logic_error("ArgList: " + name_ + " has no option -" + name);
    if (std::find(boolOptions_.begin(), boolOptions_.end(), name) != boolOptions_.end())
        return found(name) ? "true" : "false";
    if (found(name)) return vm_[name].as<std::string>();
    if (!i->deflt.empty()) return i->deflt;
    throw InputError(name_ + " needs option -" + name + " <" + i->argName + ">");
}

std::string ArgList::getOrDefault(const std::string& name, const std::string& deflt) const
{
    return found(name) ? get(name) : deflt;
}

double ArgList::getDouble(const std::string& name) const
{
    const std::string text = get(name);
    double v = 0;
    if (!parseDouble(text, v))
        throw InputError("option -" + name + " of " + name_ + " expects a number, got '" + text + "'");
    return v;
}

long ArgList::getLong(const std::string& name) const
{
    const std::string text = trim(get(name));
    char* end = nullptr;
    errno = 0;
    const long v = std::strtol(text.c_str(), &end, 10);
    if (text.empty() || end != text.c_str() + text.size() || errno == ERANGE)
        throw InputError("option -" + name + " of " + name_ + " expects an integer, got '" + text + "'");
    return v;
}

std::vector<std::string> ArgList::selectTimes(const std::vector<std::string>& available) const
{
    struct Candidate
    {
        std::string name;
        double value;
        bool selected = false;
    };
    std::vector<Candidate> times;
    for (const auto& name : available) {
        double v = 0;
        if (!parseDouble(name, v)) continue; // not a time directory
        if (found("noZero") && v == 0) continue;
        times.push_back({name, v});
    }

    const bool byTime = found("time");
    const bool latest = found("latestTime");
    if (!byTime && !latest) {
        for (auto& t : times) t.selected = true;
    }
    if (byTime) {
        const std::string spec = get("time");
        std::istringstream items(spec);
        std::string item;
        bool any = false;
        while (std::getline(items, item, ',')) {
            item = trim(item);
            if (item.empty()) continue;
            any = true;
            const auto colon = item.find(':');
            auto bad = [&] {
                throw InputError("option -time of " + name_ + ": '" + item +
                                 "' is not a time or a range (expected e.g. '0.1:0.5,0.7', ':0.5', '0.5:')");
            };
            if (colon != std::string::npos) {
                const std::string loText = trim(item.substr(0, colon)), hiText = trim(item.substr(colon + 1));
                double lo = -std::numeric_limits<double>::infinity(), hi = std::numeric_limits<double>::infinity();
                if ((!loText.empty() && !parseDouble(loText, lo)) || (!hiText.empty() && !parseDouble(hiText, hi)) ||
                    hiText.find(':') != std::string::npos)
                    bad();
                for (auto& t : times)
                    if ((t.value >= lo || sameTime(t.value, lo)) && (t.value <= hi || sameTime(t.value, hi)))
                        t.selected = true;
            } else {
                double v = 0;
                if (!parseDouble(item, v)) bad();
                // As OpenFOAM: a single time selects the closest time present.
                std::size_t best = times.size();
                for (std::size_t k = 0; k < times.size(); ++k)
                    if (best == times.size() || std::abs(times[k].value - v) < std::abs(times[best].value - v))
                        best = k;
                if (best < times.size()) times[best].selected = true;
            }
        }
        if (!any) throw InputError("option -time of " + name_ + " is empty (expected e.g. '0.1:0.5,0.7')");
    }
    if (latest && !times.empty()) times.back().selected = true;

    std::vector<std::string> out;
    for (const auto& t : times)
        if (t.selected) out.push_back(t.name);
    return out;
}

void ArgList::printUsage(std::ostream& os) const
{
    os << "\nUsage: " << name_ << " [OPTIONS]";
    for (const auto& a : argumentInfos_) os << ' ' << a.first;
    os << "\n\n" << synopsis_ << "\n";
    if (!argumentInfos_.empty()) {
        os << "\nArguments:\n";
        for (const auto& a : argumentInfos_)
            os << "  " << std::left << std::setw(22) << a.first << ' ' << a.second << '\n';
    }
    os << "\nOptions:\n";
    std::vector<const OptionInfo*> sorted;
    for (const auto& i : infos_) sorted.push_back(&i);
    std::sort(sorted.begin(), sorted.end(), [](auto* a, auto* b) { return a->name < b->name; });
    for (const OptionInfo* i : sorted) {
        std::string left = "-" + i->name + (i->argName.empty() ? "" : " <" + i->argName + ">");
        os << "  " << std::left << std::setw(22) << left << ' ' << i->help;
        if (!i->deflt.empty()) os << " (default: " << i->deflt << ")";
        os << '\n';
    }
    if (!usage_.empty()) {
        os << '\n' << usage_;
        if (usage_.back() != '\n') os << '\n';
    }
    os << "\nUsing pcisphFoam " << PCISPH_VERSION << "\n";
}

void ArgList::printBanner(std::ostream& os) const
{
    char host[256] = "unknown";
    ::gethostname(host, sizeof host - 1);
    const std::time_t now = std::time(nullptr);
    std::tm local{};
    ::localtime_r(&now, &local);
    char date[32], clock[32];
    std::strftime(date, sizeof date, "%b %d %Y", &local);
    std::strftime(clock, sizeof clock, "%H:%M:%S", &local);
    std::string backends = "cpu (OpenMP)";
#if defined(PCISPH_HAVE_CUDA)
    backends += ", cuda";
#endif
    std::error_code ec;
    fs::path caseAbs = fs::weakly_canonical(fs::absolute(caseDir_), ec);
    if (ec) caseAbs = fs::absolute(caseDir_);

    const std::string rule(77, '-');
    os << "/*" << rule << "*\\\n"
       << "  pcisphFoam " << PCISPH_VERSION << ": PCISPH particle solver for free-surface flow\n"
       << "  " << name_ << ": " << synopsis_ << "\n"
       << "\\*" << rule << "*/\n"
       << "Build    : " << PCISPH_VERSION << " (" << buildType() << ", " << compiler() << ")\n"
       << "Backends : " << backends << "\n"
       << "Exec     : " << (commandLine_.empty() ? name_ : commandLine_) << "\n"
       << "Date     : " << date << "\n"
       << "Time     : " << clock << "\n"
       << "Host     : " << host << "\n"
       << "PID      : " << ::getpid() << "\n"
       << "Case     : " << caseAbs.string() << "\n"
       << "// * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * * //\n"
       << std::flush;
}

int runApplication(const std::string& name, const std::function<int()>& body)
{
    auto report = [&](const std::string& what) {
        std::cout << std::flush; // the log so far comes first
        std::cerr << "\n--> " << name << ": " << what << "\n" << std::endl;
        return 1;
    };
    try {
        return body();
    } catch (const InputError& e) {
        return report(e.what());
    } catch (const std::bad_alloc&) {
        return report("out of memory");
    } catch (const std::exception& e) {
        return report(e.what());
    } catch (...) {
        return report("unknown error");
    }
}

} // namespace pcisph
