// ParallelSolver: a subdomain's step with migration, halo and the reductions over ranks.
#include "parallel/ParallelSolver.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <ostream>
#include <stdexcept>

#include "parallel/ParticlePacking.hpp"
#include "sph/HaloExchange.hpp"
#include "sph/SolverSetup.hpp"

namespace pcisph {

namespace {

ParticleSet emptyLike(const ParticleSet& ps)
{
    ParticleSet out;
    out.time = ps.time;
    out.dp = ps.dp;
    out.h = ps.h;
    out.dimension = ps.dimension;
    return out;
}

/// The particles of `ps` whose id is not a halo copy's.
ParticleSet ownedOf(const ParticleSet& ps)
{
    std::vector<std::size_t> keep;
    keep.reserve(ps.size());
    for (std::size_t i = 0; i < ps.size(); ++i)
        if (!isHaloId(ps.id[i])) keep.push_back(i);
    ParticleSet out = emptyLike(ps);
    unpackParticles(packParticles(ps, keep), out);
    return out;
}

bool inAny(const std::vector<Box>& regions, Vec3 x)
{
    for (const Box& b : regions)
        if (b.contains(x)) return true;
    return false;
}

} // namespace

ParallelSolver::ParallelSolver(Backend backend, const SphSettings& settings, const DecomposeSettings& decompose,
                               Communicator& comm, ParticleSet start, std::ostream* log)
    : backend_(backend), settings_(settings), decompose_(decompose), comm_(comm), log_(log), balance_(decompose),
      owned_(std::move(start)), grid_(makeCellGrid(settings_, ParticleSet()))
{
    key_.resize(owned_.size());
    for (std::size_t i = 0; i < key_.size(); ++i) key_[i] = std::int64_t(i); // the file's order
    decomposeAndMigrate();
    std::vector<std::int64_t> fluid{std::int64_t(owned_.count(ParticleType::fluid))};
    comm_.sum(fluid);
    totalFluid_ = std::size_t(fluid[0]);
    keepFluidOnEveryRank();
    setUp();
    countParticles();
}

ParallelSolver::~ParallelSolver() = default;

void ParallelSolver::decomposeAndMigrate()
{
    decomposition_ = Decomposition::build(decompose_, positionsOf(owned_, true), comm_);
    decomposition_.snapToCells(grid_);
    migrate(owned_, decomposition_, comm_, &key_);
}

void ParallelSolver::keepFluidOnEveryRank()
{
    const auto fluidOnRank = [this] { return comm_.min(double(owned_.count(ParticleType::fluid))); };
    if (fluidOnRank() > 0) return;
    // A subdomain the fluid has left: the bounds are found again from where it is.
    decomposeAndMigrate();
    if (log_) *log_ << "Balance  : a subdomain held no fluid: subdomain bounds moved\n";
    if (fluidOnRank() > 0) return;
    throw std::runtime_error("a subdomain holds no fluid even with bounds at the fluid's quantiles (" +
                             std::to_string(totalFluid_) + " fluid particles on " + std::to_string(comm_.size()) +
                             " ranks, cut on the faces of cells of 2h): decompose into fewer subdomains");
}

void ParallelSolver::rebalance()
{
    Decomposition next = Decomposition::build(decompose_, positionsOf(owned_, true), comm_);
    next.snapToCells(grid_);
    // The fluid per rank with the new bounds: taken only when they are more even (the cell
    // faces may allow no better split).
    std::vector<std::int64_t> counts(std::size_t(comm_.size()), 0);
    const bool d3 = owned_.dimension == 3;
    for (std::size_t i = 0; i < owned_.size(); ++i)
        if (owned_.isFluid(i))
            ++counts[std::size_t(next.rankOf(Vec3{owned_.x[i], owned_.y[i], d3 ? owned_.z[i] : 0.f}))];
    comm_.sum(counts);
    const double after = imbalanceOf(counts);
    if (!(after < balance_.imbalance())) return;
    decomposition_ = std::move(next);
    const std::size_t moved = comm_.max(double(migrate(owned_, decomposition_, comm_, &key_)));
    if (log_) {
        *log_ << balance_.logLine() << "; now";
        for (std::int64_t c : counts) *log_ << ' ' << c;
        *log_ << " (" << int(std::lround(100 * after)) << "% above the mean), up to " << moved
              << " particles moved from a rank\n";
    }
}

std::vector<std::pair<int, std::int64_t>> ParallelSolver::routesOf(const HaloPlan& plan) const
{
    std::vector<std::pair<int, std::int64_t>> routes;
    for (std::size_t r = 0; r < plan.sends().size(); ++r)
        for (std::size_t i : plan.sends()[r]) routes.emplace_back(int(r), owned_.id[i]);
    std::sort(routes.begin(), routes.end());
    return routes;
}

bool ParallelSolver::routesUnchanged()
{
    bool same = true;
    std::vector<std::pair<int, std::int64_t>> routes;
    routes.reserve(routes_.size());
    std::vector<int> near;
    const bool d3 = owned_.dimension == 3;
    for (std::size_t i = 0; i < owned_.size() && same; ++i) {
        const Vec3 x{owned_.x[i], owned_.y[i], d3 ? owned_.z[i] : 0.f};
        same = decomposition_.rankOf(x) == comm_.rank();
        decomposition_.ranksNear(x, haloRadius_, comm_.rank(), near);
        for (int r : near) routes.emplace_back(r, owned_.id[i]);
    }
    if (same) {
        std::sort(routes.begin(), routes.end());
        same = routes == routes_;
    }
    return comm_.max(same ? 0.0 : 1.0) == 0;
}

void ParallelSolver::setUp()
{
    local_.reset();
    refresh_.reset();
    // The support 2h, with a margin for the rounding of the distances the list compares.
    haloRadius_ = 2 * settings_.h() * (1 + 1e-4);
    std::vector<std::int64_t> haloKey;
    plan_ = HaloPlan(owned_, decomposition_, haloRadius_, comm_, halo_, &key_, &haloKey);
    routes_ = routesOf(plan_);
    ParticleSet both = owned_;
    ParticleSet copies = halo_;
    for (std::int64_t& id : copies.id) id = haloIdOf(id);
    both.append(copies);
    std::vector<std::int64_t> key = key_;
    key.insert(key.end(), haloKey.begin(), haloKey.end());
    std::vector<std::size_t> order(both.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::stable_sort(order.begin(), order.end(), [&key](std::size_t a, std::size_t b) { return key[a] < key[b]; });
    ParticleSet all = emptyLike(both);
    unpackParticles(packParticles(both, order), all);
    local_ = makeParticleSolver(backend_, settings_, all);
    local_->keepBoundaryForces(keepBoundaryForces_);
    local_->keepBoundaryForcesOf(wantedById_);
    refresh_ = std::make_unique<HaloRefresh>(plan_, owned_, halo_, comm_);
    local_->setHaloExchange(refresh_.get());
    local_->setPhaseTiming(phaseTiming_);
    setUpDone_ = true;
}

StepReport ParallelSolver::step(double dt)
{
    const auto t0 = std::chrono::steady_clock::now();
    comm_.resetWaitSeconds();
    if (!setUpDone_) {
        const auto s0 = std::chrono::steady_clock::now();
        const bool balanceDue = balance_.due(steps_, std::int64_t(owned_.count(ParticleType::fluid)), comm_);
        if (balanceDue || !routesUnchanged()) {
            migrate(owned_, decomposition_, comm_, &key_);
            if (balanceDue) rebalance();
            keepFluidOnEveryRank();
            setUp();
        }
        setUpTotal_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - s0).count();
    }
    // The cell each fluid particle sorts into in this step, as the solver finds it.
    std::unordered_map<std::int64_t, std::int64_t> cellOf;
    cellOf.reserve(owned_.size());
    const bool d3 = settings_.dimension == 3;
    for (std::size_t i = 0; i < owned_.size(); ++i)
        if (owned_.isFluid(i))
            cellOf.emplace(owned_.id[i],
                           std::int64_t(grid_.hash(grid_.coord(owned_.x[i], 0), grid_.coord(owned_.y[i], 1),
                                                   grid_.coord(d3 ? owned_.z[i] : 0.f, 2))));
    const auto s1 = std::chrono::steady_clock::now();
    StepReport r = local_->step(dt);
    solverTotal_ += std::chrono::duration<double>(std::chrono::steady_clock::now() - s1).count();
    collectOwned(cellOf);
    ++steps_;

    // The report of all ranks: maxima, "every rank" flags, sums of the owned particles
    // removed (a halo copy's removal is its owner's).
    ParticleSet left, inWalls;
    local_->removedInLastStep(left, inWalls);
    std::int64_t removedLeft = 0, removedInWalls = 0;
    for (std::int64_t id : left.id) removedLeft += !isHaloId(id);
    for (std::int64_t id : inWalls.id) removedInWalls += !isHaloId(id);
    std::vector<double> maxima{double(r.iterations),
                               r.maxDensityError,
                               r.startDensityError,
                               r.converged ? 0.0 : 1.0,
                               r.finite ? 0.0 : 1.0,
                               r.maxSpeed,
                               r.maxAcceleration,
                               double(r.neighbourListWidth),
                               r.neighbourListGrew ? 1.0 : 0.0,
                               double(r.maxNeighbours)};
    comm_.max(maxima);
    const double fluidHere = double(owned_.count(ParticleType::fluid));
    std::vector<double> sums{double(removedLeft + removedInWalls), double(removedInWalls), r.meanNeighbours * fluidHere,
                             fluidHere};
    comm_.sum(sums);
    r.iterations = int(maxima[0]);
    r.maxDensityError = maxima[1];
    r.startDensityError = maxima[2];
    r.converged = maxima[3] == 0;
    r.finite = maxima[4] == 0;
    r.maxSpeed = maxima[5];
    r.maxAcceleration = maxima[6];
    r.neighbourListWidth = int(maxima[7]);
    r.neighbourListGrew = maxima[8] != 0;
    r.maxNeighbours = int(maxima[9]);
    r.removedParticles = std::int64_t(sums[0]);
    r.removedInWalls = std::int64_t(sums[1]);
    r.meanNeighbours = sums[3] > 0 ? sums[2] / sums[3] : 0;
    countParticles();
    setUpDone_ = false;

    if (phaseTiming_) {
        const auto times = local_->phaseTimes();
        if (phaseTotals_.size() != times.size()) phaseTotals_.assign(times.begin(), times.end());
        else
            for (std::size_t k = 0; k < times.size(); ++k) phaseTotals_[k].second += times[k].second;
    }
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    waitTotal_ += comm_.waitSeconds();
    stepTotal_ += seconds;
    exchangeShare_ = comm_.max(seconds > 0 ? comm_.waitSeconds() / seconds : 0);
    return r;
}

void ParallelSolver::collectOwned(const std::unordered_map<std::int64_t, std::int64_t>& cellOf)
{
    std::unordered_map<std::int64_t, std::int64_t> boundaryKey;
    for (std::size_t i = 0; i < owned_.size(); ++i)
        if (!owned_.isFluid(i)) boundaryKey.emplace(owned_.id[i], key_[i]);
    ParticleSet all;
    local_->download(all);
    owned_ = ownedOf(all);
    // The solver's order of this step: by cell, then as it found them. Boundary particles
    // never move, nor change their order.
    key_.resize(owned_.size());
    for (std::size_t i = 0; i < owned_.size(); ++i) {
        if (owned_.isFluid(i)) {
            const auto c = cellOf.find(owned_.id[i]);
            key_[i] = (c != cellOf.end() ? c->second : 0) * (std::int64_t(1) << 24) + std::int64_t(i);
        } else {
            const auto k = boundaryKey.find(owned_.id[i]);
            key_[i] = k != boundaryKey.end() ? k->second : 0;
        }
    }
}

void ParallelSolver::countParticles()
{
    std::vector<std::int64_t> counts{std::int64_t(owned_.count(ParticleType::fluid)),
                                     std::int64_t(owned_.count(ParticleType::boundary))};
    comm_.sum(counts);
    totalFluid_ = std::size_t(counts[0]);
    totalBoundary_ = std::size_t(counts[1]);
    perRank_ = comm_.allGather(std::int64_t(owned_.size()));
}

void ParallelSolver::gatherOnMaster(const ParticleSet& ps, ParticleSet& out) const
{
    std::vector<std::size_t> all(ps.size());
    for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
    std::vector<std::vector<char>> send(std::size_t(comm_.size()));
    send[0] = packParticles(ps, all);
    const std::vector<std::vector<char>> received = comm_.exchange(send);
    out = emptyLike(ps);
    if (!comm_.master()) return;
    for (const std::vector<char>& r : received) unpackParticles(r, out);
}

void ParallelSolver::download(ParticleSet& out) const
{
    gatherOnMaster(owned_, out);
    logRanks();
}

void ParallelSolver::downloadOwned(ParticleSet& out) const
{
    out = owned_;
    logRanks();
}

void ParallelSolver::download(const ParticleRequest& request, ParticleSet& out) const
{
    if (request.everyParticle()) {
        gatherOnMaster(owned_, out);
        return;
    }
    std::vector<std::size_t> inside;
    for (std::size_t i = 0; i < owned_.size(); ++i)
        if (inAny(request.regions, owned_.position(i))) inside.push_back(i);
    ParticleSet mine = emptyLike(owned_);
    unpackParticles(packParticles(owned_, inside), mine);
    gatherOnMaster(mine, out);
}

void ParallelSolver::keepBoundaryForces(bool on)
{
    keepBoundaryForces_ = on;
    if (local_) local_->keepBoundaryForces(on);
}

void ParallelSolver::keepBoundaryForcesOf(std::vector<std::uint8_t> wantedById)
{
    wantedById_ = std::move(wantedById);
    if (local_) local_->keepBoundaryForcesOf(wantedById_);
}

void ParallelSolver::downloadBoundaryForces(BoundaryForces& out) const
{
    // This rank's own boundary particles (its halo copies, with negative ids, see only part
    // of their fluid), packed as id, position, pressure and viscous force; rank 0 gets all.
    BoundaryForces mine;
    local_->downloadBoundaryForces(mine);
    std::vector<char> bytes;
    auto put = [&](const auto& value) {
        const char* b = reinterpret_cast<const char*>(&value);
        bytes.insert(bytes.end(), b, b + sizeof(value));
    };
    for (std::size_t i = 0; i < mine.size(); ++i) {
        if (mine.id[i] < 0) continue;
        put(mine.id[i]);
        for (const Vec3* v : {&mine.position[i], &mine.pressure[i], &mine.viscous[i]})
            for (int a = 0; a < 3; ++a) put((*v)[a]);
    }
    std::vector<std::vector<char>> send(std::size_t(comm_.size()));
    send[0] = std::move(bytes);
    const std::vector<std::vector<char>> received = comm_.exchange(send);
    out = BoundaryForces{};
    if (!comm_.master()) return;
    for (const std::vector<char>& r : received) {
        std::size_t at = 0;
        auto get = [&](auto& value) {
            std::copy(r.begin() + std::ptrdiff_t(at), r.begin() + std::ptrdiff_t(at + sizeof(value)),
                      reinterpret_cast<char*>(&value));
            at += sizeof(value);
        };
        while (at < r.size()) {
            std::int64_t id = 0;
            get(id);
            out.id.push_back(id);
            for (std::vector<Vec3>* v : {&out.position, &out.pressure, &out.viscous}) {
                Vec3 x;
                for (int a = 0; a < 3; ++a) {
                    double c = 0;
                    get(c);
                    x[a] = c;
                }
                v->push_back(x);
            }
        }
    }
}

void ParallelSolver::evaluateBoundaryForces() { local_->evaluateBoundaryForces(); }

void ParallelSolver::removedInLastStep(ParticleSet& leftDomain, ParticleSet& enteredWalls) const
{
    ParticleSet left, inWalls;
    local_->removedInLastStep(left, inWalls);
    gatherOnMaster(ownedOf(left), leftDomain);
    gatherOnMaster(ownedOf(inWalls), enteredWalls);
}

std::string ParallelSolver::backendDescription() const
{
    return local_->backendDescription() + " on each of " + std::to_string(comm_.size()) + " ranks";
}

double ParallelSolver::stableDeltaT(double maxCo) const { return comm_.min(local_->stableDeltaT(maxCo)); }

void ParallelSolver::saveState()
{
    saved_ = owned_;
    savedKey_ = key_;
}

void ParallelSolver::restoreState()
{
    owned_ = saved_;
    key_ = savedKey_;
    // The saved particles are those of the step's start, on the subdomains of then.
    setUp();
    countParticles();
}

std::vector<BadParticle> ParallelSolver::badParticles(std::size_t maxCount) const
{
    std::vector<BadParticle> bad = local_->badParticles(std::size_t(-1));
    bad.erase(std::remove_if(bad.begin(), bad.end(), [](const BadParticle& b) { return isHaloId(b.id); }), bad.end());
    if (bad.size() > maxCount) bad.resize(maxCount);
    return bad;
}

void ParallelSolver::setPhaseTiming(bool on)
{
    phaseTiming_ = on;
    local_->setPhaseTiming(on);
}

std::vector<std::pair<std::string, double>> ParallelSolver::phaseTimes() const { return phaseTotals_; }

void ParallelSolver::resetPhaseTimes()
{
    phaseTotals_.clear();
    local_->resetPhaseTimes();
}

std::vector<double> ParallelSolver::exchangeSharePerRank() const { return sharePerRank(waitTotal_); }

std::vector<double> ParallelSolver::setUpSharePerRank() const { return sharePerRank(setUpTotal_); }

std::vector<double> ParallelSolver::solverStepSharePerRank() const { return sharePerRank(solverTotal_); }

std::vector<double> ParallelSolver::sharePerRank(double seconds) const
{
    std::vector<double> share(std::size_t(comm_.size()), 0.0);
    share[std::size_t(comm_.rank())] = stepTotal_ > 0 ? seconds / stepTotal_ : 0;
    comm_.sum(share);
    return share;
}

void ParallelSolver::resetExchangeShare()
{
    waitTotal_ = 0;
    stepTotal_ = 0;
    setUpTotal_ = 0;
    solverTotal_ = 0;
}

void ParallelSolver::logRanks() const
{
    if (!log_ || loggedRanksAt_ == steps_) return; // once a step: a write and a sampling may both ask
    loggedRanksAt_ = steps_;
    *log_ << "Ranks    : particles";
    for (std::int64_t n : perRank_) *log_ << ' ' << n;
    *log_ << "; the last step waited on exchanges " << int(std::lround(100 * exchangeShare_))
          << "% of its time (the most of any rank)\n";
}

} // namespace pcisph
