#include "dist/run.h"

#include <cstdio>

#include "base/modules.h"

namespace lancer::dist {

void RunLocalWorker(Coordinator& coordinator, bool partial_progress) {
  const Job& job = coordinator.job();
  std::vector<std::uint8_t> pixels;
  while (std::optional<Unit> unit = coordinator.queue().Take()) {
    const Frame& frame = coordinator.pending()[unit->frame];
    if (!coordinator.cache().Prepare(unit->frame, frame.clock)) {
      coordinator.FrameFailed(*unit, &coordinator.cache().loaded());
      return;
    }
    pixels.resize(unit->rect.bytes());
    std::function<void(double)> progress;
    if (partial_progress && job.progress) {
      const double done = coordinator.queue().finished(), total = coordinator.queue().units();
      progress = [&job, done, total](double fraction) { job.progress((done + fraction) / total); };
    }
    const std::uint64_t rays = coordinator.cache().Render(unit->rect, pixels.data(), progress);
    if (!coordinator.Deliver(*unit, pixels.data(), rays)) return;
  }
}

Outcome RunJob(const Job& job) {
  const Launch launch = DetectLaunch();
  if (launch.size > 1) {
    // Over the ranks by the module lancer-mpi.so (modules/mpi_module.cpp), which links MPI.
    std::string why;
    if (BuiltWithMpi()) {
      using Entry = int (*)(const Job*, const Launch*);
      // Global: Open MPI's own plug-ins look up its symbols.
      if (void* entry = base::ModuleEntry("lancer-mpi.so", "lancer_run_on_ranks", why, true))
        return static_cast<Outcome>(reinterpret_cast<Entry>(entry)(&job, &launch));
    }
    // Without MPI every rank would render the whole job: rank 0 does, alone.
    if (launch.rank != 0) return Outcome::kOk;
    std::fprintf(stderr, "%s\n", WithoutMpiMessage(launch.size, why).c_str());
  }
  Coordinator coordinator(job);
  if (std::optional<Outcome> early = coordinator.Prepare()) return *early;
  coordinator.Start(1);
  RunLocalWorker(coordinator, /*partial_progress=*/true);
  return coordinator.Finish(1);
}

}  // namespace lancer::dist
