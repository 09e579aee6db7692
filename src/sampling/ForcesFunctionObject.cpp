// The forces function object: force and moment of the fluid on named boundary regions, in
// OpenFOAM's layout (force.dat and moment.dat: total, pressure and viscous).
#include "sampling/ForcesFunctionObject.hpp"

#include <iomanip>
#include <sstream>
#include <stdexcept>

namespace pcisph {

namespace fs = std::filesystem;

namespace {

/// OpenFOAM's vector: "(x y z)".
std::string vectorText(Vec3 v)
{
    std::ostringstream os;
    os << std::setprecision(8) << '(' << v.x + 0.0 << ' ' << v.y + 0.0 << ' ' << v.z + 0.0 << ')'; // no "-0"
    return os.str();
}

} // namespace

ForcesFunctionObject::ForcesFunctionObject(const std::string& name, const Dictionary& dict, const fs::path& caseDir,
                                           const std::string& startTimeName, const SampleContext& context)
    : FunctionObject(name, dict, caseDir, startTimeName)
{
    std::vector<std::string> keys{"patches", "CofR"};
    keys.insert(keys.end(), commonKeys().begin(), commonKeys().end());
    dict.checkKeywords(keys);
    const auto patches = dict.get<std::vector<std::string>>("patches");
    if (patches.empty()) dict.error("patches", "'patches' is empty; expected the names of boundary regions");
    const ParticleRegions* regions = context.regions.get();
    if (!regions || regions->empty())
        dict.error("patches", "the particle file has no regions (point-data array 'region'); run blockParticles "
                              "again to record them");
    inPatch_.assign(regions->names().size(), false);
    for (const std::string& p : patches) {
        const int r = regions->index(p);
        if (r < 0) {
            std::string list;
            for (const std::string& n : regions->names()) list += (list.empty() ? "" : ", ") + n;
            dict.error("patches", "no region '" + p + "' in the particle file; its regions are: " + list);
        }
        inPatch_[std::size_t(r)] = true;
    }
    patches_ = patches;
    regions_ = context.regions;
    CofR_ = dict.getOrDefault<Vec3>("CofR", Vec3{0, 0, 0});
}

bool ForcesFunctionObject::markBoundaryForceIds(std::vector<std::uint8_t>& wantedById) const
{
    const std::size_t n = regions_->idCount();
    if (wantedById.size() < n) wantedById.resize(n, 0);
    for (std::size_t id = 0; id < n; ++id) {
        const int r = regions_->regionOf(std::int64_t(id));
        if (r >= 0 && inPatch_[std::size_t(r)]) wantedById[id] = 1;
    }
    return true;
}

ForceAndMoment ForcesFunctionObject::integrate(const BoundaryForces& f) const
{
    ForceAndMoment s;
    for (std::size_t b = 0; b < f.size(); ++b) {
        const int r = regions_->regionOf(f.id[b]);
        if (r < 0 || !inPatch_[std::size_t(r)]) continue;
        const Vec3 arm = f.position[b] - CofR_;
        s.pressureForce = s.pressureForce + f.pressure[b];
        s.viscousForce = s.viscousForce + f.viscous[b];
        s.pressureMoment = s.pressureMoment + cross(arm, f.pressure[b]);
        s.viscousMoment = s.viscousMoment + cross(arm, f.viscous[b]);
    }
    return s;
}

void ForcesFunctionObject::sampleStage(int, const ParticleSampler&, const std::vector<PartialValues>&,
                                       PartialValues& out)
{
    if (!forces_) throw std::logic_error("forces '" + name() + "': no boundary forces were handed over");
    const ForceAndMoment s = integrate(*forces_);
    forces_.reset();
    out = PartialValues{};
    for (const Vec3& v : {s.pressureForce, s.viscousForce, s.pressureMoment, s.viscousMoment})
        out.sums.insert(out.sums.end(), {v.x, v.y, v.z});
}

void ForcesFunctionObject::complete(const std::vector<PartialValues>& combined, double time, bool)
{
    const double* v = combined[0].sums.data();
    ForceAndMoment s;
    for (Vec3* sum : {&s.pressureForce, &s.viscousForce, &s.pressureMoment, &s.viscousMoment}) {
        *sum = Vec3{v[0], v[1], v[2]};
        v += 3;
    }
    last_ = s;
    const auto row = [&](const std::string& file, Vec3 pressure, Vec3 viscous) {
        std::ofstream& os = this->file(file);
        writeTimeValue(os, time);
        os << '\t' << vectorText(pressure + viscous) << '\t' << vectorText(pressure) << '\t' << vectorText(viscous);
        endRow(os);
    };
    row("force.dat", s.pressureForce, s.viscousForce);
    row("moment.dat", s.pressureMoment, s.viscousMoment);
}

void ForcesFunctionObject::writeHeader(const std::string& fileName, std::ostream& os) const
{
    os << (fileName == "force.dat" ? "# Force" : "# Moment") << '\n';
    os << "# " << std::left << std::setw(20) << "CofR"
       << ": " << vectorText(CofR_) << '\n';
    os << "# " << std::setw(20) << "patches"
       << ":";
    for (const std::string& p : patches_) os << ' ' << p;
    os << std::right << "\n#\n";
    os << "# Time" << std::string(8, ' ') << "\t(total_x total_y total_z)\t(pressure_x pressure_y pressure_z)"
       << "\t(viscous_x viscous_y viscous_z)\n";
}

} // namespace pcisph
