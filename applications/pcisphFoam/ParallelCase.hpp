// ParallelCase: pcisphFoam -parallel, one rank of `mpirun -np N pcisphFoam -parallel`. Rank 0
// reads the start particles and scatters them over the subdomains of
// system/decomposeParDict; every rank takes the serial solver's steps on its subdomain
// (ParallelSolver); rank 0 writes the time directories and runs the function objects on the
// particles gathered there, and is the only one that logs.
#pragma once

#include <chrono>
#include <stdexcept>

#include "core/args/ArgList.hpp"
#include "parallel/Communicator.hpp"

namespace pcisph {

/// Thrown on the ranks other than the one that found an error in the input: that one
/// reports it, the others end quietly with exit code 1.
class ErrorOnAnotherRank : public std::runtime_error
{
public:
    ErrorOnAnotherRank() : std::runtime_error("an error on another rank") {}
};

/// The run of one rank; its log goes to std::cout on rank 0.
int runParallelCase(const ArgList& args, Communicator& comm, std::chrono::steady_clock::time_point started);

} // namespace pcisph
