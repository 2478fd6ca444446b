#pragma once
// Whether this process was started by an MPI launcher (mpirun, srun) as one of several ranks.

namespace utx::distributed {

// Read from the launcher's environment, before any MPI call; true for more than one rank.
bool launched_with_several_ranks();

}  // namespace utx::distributed
