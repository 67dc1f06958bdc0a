#pragma once

#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "base/timer.h"
#include "dist/job.h"
#include "dist/work.h"

namespace lancer::dist {

// What rank 0 does around the rendering, the same alone or with other ranks: drops the
// frames already done, checks the scene, assembles and writes the frames as their units
// come back, reports, assembles the video. Deliver and FrameFailed may be called from two
// threads at once.
class Coordinator {
 public:
  explicit Coordinator(const Job& job);
  ~Coordinator();

  // Before any rendering: skips the frames already written (--resume), finds ffmpeg
  // (--video), reads the scene and checks it at the clock of the first frame to render.
  // Returns the outcome to end with right away, or nothing to go on.
  std::optional<Outcome> Prepare();
  // Cuts the frames left into units for `workers` ranks.
  void Start(int workers);

  const Job& job() const { return job_; }
  const std::vector<Frame>& pending() const { return pending_; }
  const lang::SourceFile& source() const { return *source_; }
  FrameCache& cache() { return *cache_; }  // rank 0's own worker's, holding the first frame
  WorkQueue& queue() { return *queue_; }
  bool failed() const { return outcome() != Outcome::kOk; }
  Outcome outcome() const;

  // A unit came back: its pixels go into its frame, which is written once complete. False
  // when the job has failed (said): nothing more should be handed out.
  bool Deliver(const Unit& unit, const std::uint8_t* pixels, std::uint64_t rays);
  // The unit's frame has errors at its clock: shows them (those given, or by loading the
  // frame here) and stops the job.
  void FrameFailed(const Unit& unit, const lang::LoadResult* loaded);
  // Reports a lost rank and stops the job.
  void RankLost(const std::string& message);
  // After the work: the summary and the video. `ranks` for the summary line.
  Outcome Finish(int ranks);

 private:
  void Fail(Outcome outcome, const std::string& message);
  bool Write(const Frame& frame, const render::Image& image);

  const Job& job_;
  std::vector<Frame> pending_;
  std::string ffmpeg_;
  std::optional<lang::SourceFile> source_;
  std::unique_ptr<FrameCache> cache_;
  std::unique_ptr<WorkQueue> queue_;
  mutable std::mutex mutex_;  // the outcome, the counters, the output streams
  Outcome outcome_ = Outcome::kOk;
  std::uint64_t rays_ = 0;
  int written_ = 0;
  int kept_ = 0;
  Stopwatch watch_;
};

}  // namespace lancer::dist
