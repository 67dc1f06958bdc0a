#pragma once

#include <string>

namespace lancer::dist {

// Where this process stands in a parallel launch, as the launcher's environment says
// (mpirun: OMPI_COMM_WORLD_*; MPICH, Intel MPI: PMI_*; PMIx: PMIX_RANK; srun: SLURM_*).
struct Launch {
  int rank = 0;
  int size = 1;  // 1 when not started by a launcher
};
Launch DetectLaunch();

// True when this binary was built with MPI (CMake option LANCER_MPI).
bool BuiltWithMpi();

// What rank 0 of a binary built without MPI says when started with several ranks.
std::string WithoutMpiMessage(int size);

}  // namespace lancer::dist
