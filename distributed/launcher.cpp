#include "distributed/launcher.h"

#include <cstdlib>

namespace utx::distributed {

bool launched_with_several_ranks() {
  // Open MPI's mpirun, PMI launchers (MPICH's hydra) and a Slurm job step (srun); not SLURM_NTASKS,
  // which a batch script's own shell sees as well.
  for (const char* name : {"OMPI_COMM_WORLD_SIZE", "PMI_SIZE", "SLURM_STEP_NUM_TASKS"}) {
    const char* value = std::getenv(name);
    if (value != nullptr && std::atoi(value) > 1) return true;
  }
  return false;
}

}  // namespace utx::distributed
