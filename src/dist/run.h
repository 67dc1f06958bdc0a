#pragma once

#include "dist/coordinator.h"
#include "dist/launch.h"

namespace lancer::dist {

// Rank 0's own worker: takes units from the coordinator's queue until there are none left
// (or the job failed), renders them with this process's threads and delivers them.
// `partial_progress`: report progress inside each unit too (when it works alone).
void RunLocalWorker(Coordinator& coordinator, bool partial_progress);

}  // namespace lancer::dist
