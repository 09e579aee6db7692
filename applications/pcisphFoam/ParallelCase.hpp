// ParallelCase: pcisphFoam -parallel, one rank of `mpirun -np N pcisphFoam -parallel`. Rank 0
// reads the start particles and scatters them over the subdomains of
// system/decomposeParDict; every rank takes the serial solver's steps on its subdomain
// (ParallelSolver); at a write time every rank writes the piece of its own particles and
// rank 0 completes the time directory (TimeWriter's parallel writes); rank 0 runs the
// function objects on the particles gathered there, and is the only one that logs.
#pragma once

#include <chrono>

#include "core/args/ArgList.hpp"
#include "core/error/RunErrors.hpp"
#include "parallel/Communicator.hpp"

namespace pcisph {

/// The run of one rank; its log goes to std::cout on rank 0.
int runParallelCase(const ArgList& args, Communicator& comm, std::chrono::steady_clock::time_point started);

} // namespace pcisph
