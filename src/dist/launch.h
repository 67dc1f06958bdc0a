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

// What rank 0 says when started with several ranks by a binary built without MPI (`why`
// empty), or when its MPI module cannot be loaded (`why` says why).
std::string WithoutMpiMessage(int size, const std::string& why = "");

}  // namespace lancer::dist
