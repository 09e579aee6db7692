// The function objects probes, interfaceHeight and surgeFront, and FunctionObject::make.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <utility>

#include "sampling/ForcesFunctionObject.hpp"
#include "sampling/FunctionObject.hpp"
#include "sampling/TimeAverage.hpp"
#include "sph/ParticleSolver.hpp"

namespace pcisph {

namespace fs = std::filesystem;

namespace {

std::vector<std::string> withCommon(std::vector<std::string> keys)
{
    const auto& common = FunctionObject::commonKeys();
    keys.insert(keys.end(), common.begin(), common.end());
    return keys;
}

std::vector<Vec3> readPoints(const Dictionary& dict, const std::string& key)
{
    const auto points = dict.get<std::vector<Vec3>>(key);
    if (points.empty()) dict.error(key, "'" + key + "' lists no points; expected ((x y z) ...)");
    return points;
}

Vec3 readDirection(const Dictionary& dict, const std::string& key, Vec3 deflt)
{
    const Vec3 d = dict.getOrDefault<Vec3>(key, deflt);
    if (!(norm(d) > 0)) dict.error(key, "'" + key + "' must be a non-zero vector");
    return d / norm(d);
}

double readThreshold(const Dictionary& dict)
{
    return dict.getInRangeOrDefault<double>("dryThreshold", 1e-6, 1.0, 0.5);
}

std::string vectorText(Vec3 v)
{
    std::ostringstream os;
    os << std::setprecision(10) << Vec3{v.x + 0.0, v.y + 0.0, v.z + 0.0}; // no "-0"
    return os.str();
}

// ---- probes ------------------------------------------------------------------------------

/// Kernel-interpolated p, U, rho at points; one file per field (OpenFOAM's probes layout).
/// With `timeAverage T` each row is the time-weighted mean over the last T s of steps
/// (TimeAverage), so the steps within T before a row are read too.
class Probes : public FunctionObject
{
public:
    Probes(const std::string& name, const Dictionary& dict, const fs::path& caseDir, const std::string& startTimeName,
           const SampleContext& context)
        : FunctionObject(name, dict, caseDir, startTimeName),
          support_(2.001 * context.h), // the kernel support, with room for float rounding
          twoD_(context.dimension == 2), lastSampleTime_(std::strtod(startTimeName.c_str(), nullptr))
    {
        dict.checkKeywords(withCommon({"fields", "probeLocations", "dryThreshold", "timeAverage"}));
        fields_ = dict.get<std::vector<std::string>>("fields");
        if (fields_.empty()) dict.error("fields", "'fields' is empty; expected some of (p U rho)");
        for (const std::string& f : fields_)
            if (f != "p" && f != "U" && f != "rho")
                dict.error("fields", "probes cannot sample field '" + f + "'; expected p, U or rho");
        locations_ = readPoints(dict, "probeLocations");
        dryThreshold_ = readThreshold(dict);
        if (dict.found("timeAverage")) {
            const double window = dict.get<double>("timeAverage");
            if (!(window > 0) || !std::isfinite(window))
                dict.error("timeAverage", "timeAverage must be a positive time in seconds (the length of the mean)");
            average_ = std::make_unique<TimeAverage>(window);
        }
    }

    /// One stage: the sums of each probe (sumsPerProbe a probe).
    void sampleStage(int, const ParticleSampler& sampler, const std::vector<PartialValues>&,
                     PartialValues& out) override
    {
        out.sums.clear();
        out.sums.reserve(sumsPerProbe * locations_.size());
        for (const Vec3& x : locations_) {
            const PointSums s = sampler.pointSums(x);
            out.sums.insert(out.sums.end(), {s.kernelSum, s.p, s.rho, s.U.x, s.U.y, s.U.z, s.boundarySum});
        }
    }

    void complete(const std::vector<PartialValues>& combined, double time, bool row) override
    {
        std::vector<PointSample> samples;
        samples.reserve(locations_.size());
        for (std::size_t i = 0; i < locations_.size(); ++i) {
            const double* v = &combined[0].sums[sumsPerProbe * i];
            PointSums sums;
            sums.kernelSum = v[0];
            sums.p = v[1];
            sums.rho = v[2];
            sums.U = Vec3{v[3], v[4], v[5]};
            sums.boundarySum = v[6];
            samples.push_back(ParticleSampler::pointSample(sums, dryThreshold_));
        }
        if (!row) {
            if (!average_) return;
            // A step after a gap in the sampling (the first of a window) holds from the
            // window's start: the step before it lies before that start.
            add(samples, std::max(lastSampleTime_, control().windowStart(time, average_->window())), time);
            return;
        }
        if (average_) {
            // The row's own step: its interval reaches back to the step before, clipped to
            // the window.
            add(samples, std::max(lastSampleTime_, time - average_->window()), time);
            const std::vector<double> mean = average_->mean(time);
            for (std::size_t i = 0; i < samples.size(); ++i) {
                const double* m = &mean[valuesPerProbe * i];
                // Wet in no step of the window: NaN, as a dry probe's raw row.
                samples[i].p = m[1] > 0 ? m[0] : std::numeric_limits<double>::quiet_NaN();
                samples[i].rho = m[2];
                samples[i].U = Vec3{m[3], m[4], m[5]};
            }
        }
        for (const std::string& f : fields_) {
            std::ofstream& os = file(f);
            writeTimeValue(os, time);
            for (const PointSample& s : samples) {
                if (f == "p") writeScalar(os, s.p);
                else if (f == "rho") writeScalar(os, s.rho);
                else writeVector(os, s.U);
            }
            endRow(os);
        }
    }

    double sampleLead() const override { return average_ ? average_->window() : 0.0; }

    bool addRegion(std::vector<Box>& boxes) const override
    {
        constexpr double inf = std::numeric_limits<double>::infinity();
        const Vec3 r{support_, support_, support_};
        for (const Vec3& x : locations_) {
            Box b{x - r, x + r};
            if (twoD_) b.lo.z = -inf, b.hi.z = inf; // sampled at z = 0
            boxes.push_back(b);
        }
        return true;
    }

protected:
    void writeHeader(const std::string&, std::ostream& os) const override
    {
        if (average_)
            os << "# Time average: the mean over the last " << average_->window()
               << " s of steps, each weighted by its time step; p of a dry step 0\n";
        for (std::size_t i = 0; i < locations_.size(); ++i)
            os << "# Probe " << i << ' ' << vectorText(locations_[i]) << '\n';
        os << '#' << std::setw(13) << "Probe";
        for (std::size_t i = 0; i < locations_.size(); ++i) os << ' ' << std::setw(14) << i;
        os << '\n' << '#' << std::setw(13) << "Time" << '\n';
    }

private:
    /// Each probe's sums (PointSums): kernelSum, p, rho, U (3), boundarySum.
    static constexpr std::size_t sumsPerProbe = 7;
    /// Each probe's values in TimeAverage: p with a dry step's as 0 Pa (the air's gauge
    /// pressure, as a pressure sensor reads it), whether wet (1 or 0), then rho and the three
    /// components of U, NaN when dry (left out of their means).
    static constexpr std::size_t valuesPerProbe = 6;

    void add(const std::vector<PointSample>& samples, double t0, double time)
    {
        std::vector<double> values;
        values.reserve(valuesPerProbe * samples.size());
        for (const PointSample& s : samples)
            values.insert(values.end(), {s.wet ? s.p : 0.0, s.wet ? 1.0 : 0.0, s.rho, s.U.x, s.U.y, s.U.z});
        average_->add(t0, time, std::move(values));
        lastSampleTime_ = std::max(lastSampleTime_, time);
    }

    std::vector<std::string> fields_;
    std::vector<Vec3> locations_;
    double dryThreshold_ = 0.5;
    double support_;
    bool twoD_;
    std::unique_ptr<TimeAverage> average_; ///< null without timeAverage
    double lastSampleTime_;                ///< s, the latest step read (the start time before any)
};

// ---- interfaceHeight ---------------------------------------------------------------------

/// Free-surface height along lines through points (OpenFOAM's interfaceHeight): height.dat
/// with hB and hL per location, position.dat with the interface points.
class InterfaceHeightObject : public FunctionObject
{
public:
    InterfaceHeightObject(const std::string& name, const Dictionary& dict, const fs::path& caseDir,
                          const std::string& startTimeName, const SampleContext& context)
        : FunctionObject(name, dict, caseDir, startTimeName),
          support_(2.001 * context.h), // the kernel support, with room for float rounding
          twoD_(context.dimension == 2), dp_(context.dp), kernelSupport_(context.smoothingKernel().support()),
          cellVolume_(std::pow(context.dp, context.dimension))
    {
        dict.checkKeywords(withCommon({"locations", "direction"}));
        locations_ = readPoints(dict, "locations");
        const double g = norm(context.g);
        if (!dict.found("direction") && !(g > 0))
            dict.error("type", "gravity is zero: interfaceHeight needs 'direction (x y z)'");
        direction_ = readDirection(dict, "direction", g > 0 ? -context.g / g : Vec3{0, 0, 1});
    }

    /// Two stages: where each line runs (LineExtent, maxima), then the kernel sums at the
    /// points of its integral, which follow from where it runs on all the ranks.
    int stages() const override { return 2; }

    void sampleStage(int stage, const ParticleSampler& sampler, const std::vector<PartialValues>& combined,
                     PartialValues& out) override
    {
        out = PartialValues{};
        for (std::size_t i = 0; i < locations_.size(); ++i) {
            LineNeighbours near = sampler.lineNeighbours(inPlane(locations_[i]), direction_);
            if (stage == 0) {
                const LineExtent& e = near.extent;
                out.maxima.insert(out.maxima.end(), {e.wall, -e.lowest, e.top});
                continue;
            }
            std::vector<double> fluidW, boundaryW;
            sampler.lineSums(near, linePoints(combined[0], i), fluidW, boundaryW);
            out.sums.insert(out.sums.end(), fluidW.begin(), fluidW.end());
            out.sums.insert(out.sums.end(), boundaryW.begin(), boundaryW.end());
        }
    }

    void complete(const std::vector<PartialValues>& combined, double time, bool) override
    {
        std::vector<InterfaceHeight> heights;
        const double* sums = combined[1].sums.data();
        for (std::size_t i = 0; i < locations_.size(); ++i) {
            const LinePoints points = linePoints(combined[0], i);
            const std::size_t n = points.count();
            heights.push_back(ParticleSampler::interfaceFrom(inPlane(locations_[i]), direction_, points, sums, sums + n,
                                                             cellVolume_));
            sums += 2 * n;
        }
        writeRow(heights, time);
    }

    /// The same on one set of particles, each line's neighbours found once.
    void write(const ParticleSampler& sampler, double time) override
    {
        std::vector<InterfaceHeight> heights;
        for (const Vec3& x : locations_) heights.push_back(sampler.interfaceHeight(x, direction_));
        writeRow(heights, time);
    }

    bool addRegion(std::vector<Box>& boxes) const override
    {
        for (Vec3 x : locations_) boxes.push_back(ParticleSampler::columnBox(inPlane(x), direction_, support_));
        return true;
    }

protected:
    void writeHeader(const std::string& fileName, std::ostream& os) const override
    {
        if (fileName == "height.dat")
            os << "# Interface height above the boundary (hB) and above the location (hL), m\n";
        else os << "# Interface position on the line through each location, m\n";
        os << "# Direction " << vectorText(direction_) << '\n';
        for (std::size_t i = 0; i < locations_.size(); ++i)
            os << "# Location " << i << ' ' << vectorText(locations_[i]) << '\n';
        os << "# Time";
        for (std::size_t i = 0; i < locations_.size(); ++i) {
            if (fileName == "height.dat") os << " hB" << i << " hL" << i;
            else os << " p" << i;
        }
        os << '\n';
    }

private:
    void writeRow(const std::vector<InterfaceHeight>& heights, double time)
    {
        std::ofstream& h = file("height.dat");
        writeTimeValue(h, time);
        for (const InterfaceHeight& ih : heights) {
            writeScalar(h, ih.hB);
            writeScalar(h, ih.hL);
        }
        endRow(h);
        std::ofstream& p = file("position.dat");
        writeTimeValue(p, time);
        for (const InterfaceHeight& ih : heights) writeVector(p, ih.position);
        endRow(p);
    }

    Vec3 inPlane(Vec3 x) const
    {
        if (twoD_) x.z = 0;
        return x;
    }

    /// The points of location i's integral, from the combined extents of stage 0.
    LinePoints linePoints(const PartialValues& extents, std::size_t i) const
    {
        const double* m = &extents.maxima[3 * i];
        LineExtent e;
        e.wall = m[0];
        e.lowest = -m[1];
        e.top = m[2];
        return ParticleSampler::linePoints(e, dp_, kernelSupport_);
    }

    std::vector<Vec3> locations_;
    Vec3 direction_;
    double support_;
    bool twoD_;
    double dp_;            ///< m
    double kernelSupport_; ///< 2h, m
    double cellVolume_;    ///< dp^D, m^D
};

// ---- surgeFront --------------------------------------------------------------------------

/// Front position and column height of a 2D dam break: front.dat rows "t front columnHeight".
class SurgeFrontObject : public FunctionObject
{
public:
    SurgeFrontObject(const std::string& name, const Dictionary& dict, const fs::path& caseDir,
                     const std::string& startTimeName, const SampleContext& context)
        : FunctionObject(name, dict, caseDir, startTimeName)
    {
        dict.checkKeywords(withCommon({"direction", "origin", "linkDistance", "stripWidth"}));
        settings_.direction = readDirection(dict, "direction", {1, 0, 0});
        settings_.origin = dict.getOrDefault<Vec3>("origin", {0, 0, 0});
        settings_.linkDistance = dict.getOrDefault<double>("linkDistance", 2.0 * context.h);
        if (!(settings_.linkDistance > 0))
            dict.error("linkDistance", "linkDistance must be a positive length in metres");
        settings_.stripWidth = dict.getOrDefault<double>("stripWidth", 2.0 * context.h);
        if (!(settings_.stripWidth > 0)) dict.error("stripWidth", "stripWidth must be a positive length in metres");
    }

    /// No stages: the bodies of fluid are chains of particles closer than linkDistance, which
    /// run across the subdomains' faces; a parallel run gathers the fluid on rank 0.
    int stages() const override { return 0; }
    void sampleStage(int, const ParticleSampler&, const std::vector<PartialValues>&, PartialValues&) override
    {
        throw std::logic_error("surgeFront '" + name() + "' is not sampled in stages");
    }
    void complete(const std::vector<PartialValues>&, double, bool) override
    {
        throw std::logic_error("surgeFront '" + name() + "' is not sampled in stages");
    }

    void write(const ParticleSampler& sampler, double time) override
    {
        const SurgeFront s = sampler.surgeFront(settings_);
        std::ofstream& os = file("front.dat");
        writeTimeValue(os, time);
        writeScalar(os, s.front);
        writeScalar(os, s.columnHeight);
        endRow(os);
    }

    bool addRegion(std::vector<Box>&) const override { return false; } // the whole fluid

protected:
    void writeHeader(const std::string&, std::ostream& os) const override
    {
        os << "# Surge front of the main fluid body and column height at the wall, m\n"
           << "# direction " << vectorText(settings_.direction) << " origin " << vectorText(settings_.origin)
           << " linkDistance " << settings_.linkDistance << " stripWidth " << settings_.stripWidth << '\n'
           << "# Splashes farther than linkDistance from the main body are ignored\n"
           << "# Time front columnHeight\n";
    }

private:
    SurgeFrontSettings settings_;
};

} // namespace

std::unique_ptr<FunctionObject> FunctionObject::make(const std::string& name, const Dictionary& dict,
                                                     const fs::path& caseDir, const std::string& startTimeName,
                                                     const SampleContext& context)
{
    const std::string type = dict.get<std::string>("type");
    if (type == "probes") return std::make_unique<Probes>(name, dict, caseDir, startTimeName, context);
    if (type == "interfaceHeight")
        return std::make_unique<InterfaceHeightObject>(name, dict, caseDir, startTimeName, context);
    if (type == "surgeFront") return std::make_unique<SurgeFrontObject>(name, dict, caseDir, startTimeName, context);
    if (type == "forces") return std::make_unique<ForcesFunctionObject>(name, dict, caseDir, startTimeName, context);
    dict.error("type",
               "unknown function object type '" + type + "'; expected probes, interfaceHeight, surgeFront or forces");
}

} // namespace pcisph
