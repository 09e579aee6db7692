// MpiCommunicator: the Communicator of MPI_COMM_WORLD. MpiSession starts MPI for a program's
// lifetime (MPI_Init_thread, funneled: only the thread that made it talks to the ranks) and
// ends it (MPI_Finalize), so that an exception on one rank does not leave MPI running.
// The only file of the project, with its source, that names MPI.
#pragma once

#include <memory>

#include "parallel/Communicator.hpp"

namespace pcisph {

class MpiSession
{
public:
    MpiSession(int* argc, char*** argv);
    ~MpiSession();
    MpiSession(const MpiSession&) = delete;
    MpiSession& operator=(const MpiSession&) = delete;

    /// The communicator of all ranks (MPI_COMM_WORLD).
    Communicator& world() { return *world_; }

    /// Ends every rank at once, with `code` (MPI_Abort): for an error found on one rank
    /// that the others cannot know of.
    [[noreturn]] static void abortAll(int code);

private:
    std::unique_ptr<Communicator> world_;
};

} // namespace pcisph
