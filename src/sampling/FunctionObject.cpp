// FunctionObject: the common keys, the output folder and files, and row formatting.
#include "sampling/FunctionObject.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "core/error/RunErrors.hpp"

namespace pcisph {

namespace fs = std::filesystem;

const std::vector<std::string>& FunctionObject::commonKeys()
{
    static const std::vector<std::string> keys{"type",          "libs",      "enabled", "writeControl",
                                               "writeInterval", "timeStart", "timeEnd"};
    return keys;
}

FunctionObject::FunctionObject(const std::string& name, const Dictionary& dict, const fs::path& caseDir,
                               const std::string& startTimeName)
    : name_(name), enabled_(dict.getOrDefault<bool>("enabled", true)),
      control_(dict, std::strtod(startTimeName.c_str(), nullptr)),
      dir_(caseDir / "postProcessing" / name / startTimeName)
{
    // OpenFOAM names the library to load; everything here is built in, but the key is
    // valid so that dictionaries written for OpenFOAM read unchanged.
    if (dict.found("libs")) (void)dict.get<std::vector<std::string>>("libs");
}

std::ofstream& FunctionObject::file(const std::string& fileName)
{
    auto it = files_.find(fileName);
    if (it != files_.end()) return *it->second;
    std::error_code ec;
    fs::create_directories(dir_, ec);
    const fs::path path = dir_ / fileName;
    auto os = std::make_unique<std::ofstream>(path, std::ios::out | std::ios::trunc);
    if (ec || !*os) throw WriteError(path, ec ? ec.value() : errno);
    writeHeader(fileName, *os);
    os->flush();
    return *files_.emplace(fileName, std::move(os)).first->second;
}

void FunctionObject::endRow(std::ostream& os)
{
    os << '\n';
    os.flush();
    if (!os) throw WriteError(dir_, errno, "a row of function object '" + name_ + "'");
}

void FunctionObject::evaluateStages(const ParticleSampler& sampler, double time, bool row)
{
    std::vector<PartialValues> values(static_cast<std::size_t>(stages()));
    for (int s = 0; s < stages(); ++s) sampleStage(s, sampler, values, values[std::size_t(s)]);
    complete(values, time, row);
}

void writeTimeValue(std::ostream& os, double t)
{
    std::ostringstream s;
    s << std::setprecision(10) << t;
    os << std::setw(14) << s.str();
}

void writeScalar(std::ostream& os, double v)
{
    std::ostringstream s;
    if (std::isnan(v)) s << "nan";
    else s << std::setprecision(8) << v + 0.0; // no "-0"
    os << std::setw(15) << s.str();
}

void writeVector(std::ostream& os, Vec3 v)
{
    os << " (";
    for (int a = 0; a < 3; ++a) {
        if (a) os << ' ';
        if (std::isnan(v[a])) os << "nan";
        else os << std::setprecision(8) << v[a] + 0.0; // no "-0"
    }
    os << ')';
}

} // namespace pcisph
