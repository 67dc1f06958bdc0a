// The module lancer-mpi.so: the job over the ranks of an MPI launch, loaded by dist/run.cpp
// when lancer is started with several ranks (so that a single process never maps Open MPI's
// libraries). It links MPI and calls back into the binary (which exports its symbols) for
// the rest of dist/. Rank 0 serves the queue from its main thread and
// renders with a worker thread of its own; every other rank asks for units, renders them
// with its threads and sends the pixels back. Nothing waits by spinning: ranks share cores
// with the rendering, so every wait polls and sleeps (MPI's blocking calls would spin).
#include <mpi.h>
#include <stdlib.h>
#include <time.h>

#include <algorithm>
#include <cstdio>
#include <cstring>
#include <deque>
#include <thread>

#include "dist/run.h"

namespace lancer::dist {
namespace {

// Worker -> rank 0 (each but kTagBye is answered by one reply), then rank 0 -> worker.
enum Tag : int {
  kTagRequest = 1,  // empty: a unit, please
  kTagResult = 2,   // {unit id, rays} + the unit's pixels; also asks for the next unit
  kTagFailed = 3,   // {unit id}: its frame has errors at its clock
  kTagBye = 4,      // empty: this worker is done and expects nothing more
  kTagUnit = 10,    // {id, frame, clock bits, x0, y0, x1, y1}
  kTagDone = 11,    // empty: nothing left to hand out
  kTagStop = 12,    // {outcome}: the job failed, stop now
  kTagLater = 13,   // empty: no second unit near the end; ask again when the hand is empty
};

constexpr int kPipeline = 2;  // units a worker holds (one rendering, one waiting)
constexpr int kResultHeader = 2 * sizeof(std::int64_t);
constexpr int kShortestNap = 50, kLongestNap = 2000;  // microseconds

// Sleeps `micros`, then doubles it up to 2 ms: a rank that waits long wakes rarely (each
// wake-up costs the core's rendering thread), one that was just answered looks again soon.
void Nap(int& micros) {
  const timespec pause{0, micros * 1000L};
  nanosleep(&pause, nullptr);
  micros = std::min(2 * micros, kLongestNap);
}

std::string MpiError(int code) {
  char text[MPI_MAX_ERROR_STRING];
  int length = 0;
  MPI_Error_string(code, text, &length);
  return std::string(text, length);
}

// Waits for a request by polling; false (and `error` set) when MPI reports a failure.
bool Wait(MPI_Request& request, std::string& error) {
  for (int nap = kShortestNap;;) {
    int done = 0;
    const int code = MPI_Test(&request, &done, MPI_STATUS_IGNORE);
    if (code != MPI_SUCCESS) {
      error = MpiError(code);
      return false;
    }
    if (done) return true;
    Nap(nap);
  }
}

// Starts MPI (errors come back as codes: a lost rank is reported, not an abort with a core
// dump); the number of ranks.
int InitMpi() {
  int provided = 0, ranks = 1;
  MPI_Init_thread(nullptr, nullptr, MPI_THREAD_FUNNELED, &provided);
  MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
  MPI_Comm_size(MPI_COMM_WORLD, &ranks);
  return ranks;
}

// Rank 0: the outcome, then the scene's text, to every rank.
bool ShareScene(std::int64_t header[2], std::string& text, std::string& error) {
  MPI_Request request;
  if (MPI_Ibcast(header, 2, MPI_INT64_T, 0, MPI_COMM_WORLD, &request) != MPI_SUCCESS ||
      !Wait(request, error))
    return false;
  if (header[0] != 0) return true;
  text.resize(static_cast<std::size_t>(header[1]));
  for (std::size_t at = 0; at < text.size(); at += std::size_t{1} << 30) {
    const int count = static_cast<int>(std::min(text.size() - at, std::size_t{1} << 30));
    if (MPI_Ibcast(text.data() + at, count, MPI_CHAR, 0, MPI_COMM_WORLD, &request) != MPI_SUCCESS ||
        !Wait(request, error))
      return false;
  }
  return true;
}

// Rank 0's answer to a worker's message: the next unit, or done, or stop, or later. A worker
// holds two units (one rendering, one waiting) while the queue is long; near its end, one,
// so that no worker sits on a unit while another has nothing. `held` counts each worker's.
bool Reply(Coordinator& coordinator, int worker, std::vector<int>& held) {
  if (coordinator.failed()) {
    std::int64_t outcome = static_cast<std::int64_t>(coordinator.outcome());
    return MPI_Send(&outcome, 1, MPI_INT64_T, worker, kTagStop, MPI_COMM_WORLD) == MPI_SUCCESS;
  }
  const int workers = static_cast<int>(held.size());  // rank 0's own thread included
  if (held[worker] > 0 && coordinator.queue().remaining() < workers)
    return MPI_Send(nullptr, 0, MPI_BYTE, worker, kTagLater, MPI_COMM_WORLD) == MPI_SUCCESS;
  const std::optional<Unit> unit = coordinator.queue().Take();
  if (!unit) return MPI_Send(nullptr, 0, MPI_BYTE, worker, kTagDone, MPI_COMM_WORLD) == MPI_SUCCESS;
  std::int64_t message[7] = {unit->id,      unit->frame,  0, unit->rect.x0, unit->rect.y0,
                             unit->rect.x1, unit->rect.y1};
  const double clock = coordinator.pending()[unit->frame].clock;
  std::memcpy(&message[2], &clock, sizeof clock);
  ++held[worker];
  return MPI_Send(message, 7, MPI_INT64_T, worker, kTagUnit, MPI_COMM_WORLD) == MPI_SUCCESS;
}

// Rank 0's main thread: answers the workers until each has said goodbye.
void Serve(Coordinator& coordinator, int ranks) {
  int active = ranks - 1, nap = kShortestNap;
  std::vector<int> held(ranks, 0);
  std::vector<std::uint8_t> buffer;
  while (active > 0) {
    int flag = 0;
    MPI_Status status;
    int code = MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status);
    if (code == MPI_SUCCESS && !flag) {
      Nap(nap);
      continue;
    }
    nap = kShortestNap;
    int bytes = 0;
    if (code == MPI_SUCCESS) code = MPI_Get_count(&status, MPI_BYTE, &bytes);
    buffer.resize(static_cast<std::size_t>(std::max(bytes, 8)));
    const int worker = status.MPI_SOURCE;
    if (code == MPI_SUCCESS)
      code = MPI_Recv(buffer.data(), bytes, MPI_BYTE, worker, status.MPI_TAG, MPI_COMM_WORLD,
                      MPI_STATUS_IGNORE);
    if (code != MPI_SUCCESS) {
      coordinator.RankLost("lost a rank of the render (" + MpiError(code) + ")");
      return;
    }
    std::int64_t header[2] = {0, 0};
    std::memcpy(header, buffer.data(), std::min<std::size_t>(bytes, sizeof header));
    if (status.MPI_TAG == kTagBye) {
      --active;
      continue;
    }
    if (status.MPI_TAG == kTagResult || status.MPI_TAG == kTagFailed) --held[worker];
    if (status.MPI_TAG == kTagResult && !coordinator.failed()) {
      const Unit& unit = coordinator.queue().unit(static_cast<int>(header[0]));
      coordinator.Deliver(unit, buffer.data() + kResultHeader,
                          static_cast<std::uint64_t>(header[1]));
    } else if (status.MPI_TAG == kTagFailed) {
      coordinator.FrameFailed(coordinator.queue().unit(static_cast<int>(header[0])), nullptr);
    }
    if (!Reply(coordinator, worker, held)) {
      coordinator.RankLost("lost rank " + std::to_string(worker) + " of the render");
      return;
    }
  }
}

// MPI's start-up (a tenth of a second or more) overlaps rank 0's own rendering: the scene is
// loaded and the local worker started before MPI_Init, which only the main thread calls.
Outcome RunRankZero(const Job& job, int expected_ranks) {
  Coordinator coordinator(job);
  const std::optional<Outcome> early = coordinator.Prepare();
  std::thread local;
  if (!early) {
    coordinator.Start(expected_ranks);
    local =
        std::thread([&coordinator] { RunLocalWorker(coordinator, /*partial_progress=*/false); });
  }
  const int ranks = InitMpi();
  // {0 to go on, else the outcome; the text's length}
  std::int64_t header[2] = {early ? static_cast<std::int64_t>(*early) : 0, 0};
  std::string text;
  if (!early) {
    text = std::string(coordinator.source().text());
    header[1] = static_cast<std::int64_t>(text.size());
  }
  std::string error;
  if (!ShareScene(header, text, error)) {
    coordinator.RankLost("cannot send the scene to the other ranks: " + error);
    if (local.joinable()) local.join();
    return Outcome::kLostRank;
  }
  if (early) return *early;
  text = {};
  Serve(coordinator, ranks);
  local.join();
  return coordinator.Finish(ranks);
}

// A worker's side of the conversation: the replies it waits for and the results in flight.
class Worker {
 public:
  Worker(const Job& job, const lang::SourceFile& source)
      : cache_(source, job.limits, job.load, job.render, job.warnings_as_errors) {}

  // Renders units until rank 0 has none left; the outcome rank 0 asked to stop with, or
  // kOk; kLostRank when MPI failed (said on stderr).
  Outcome Run();

 private:
  bool Send(const void* data, int bytes, int tag);
  // Takes one reply (waiting for it when `wait`); false when none came or MPI failed.
  bool TakeReply(bool wait);
  bool Fail(const std::string& what);

  FrameCache cache_;
  std::deque<Unit> hand_;
  std::deque<double> clocks_;
  int outstanding_ = 0;  // messages sent that rank 0 has not answered yet
  bool stopped_ = false, broken_ = false;
  bool later_ = false;  // rank 0 said to ask again once the hand is empty
  Outcome stop_outcome_ = Outcome::kOk;
  // Results in flight: each buffer stays alive until its send completes.
  std::vector<std::uint8_t> results_[kPipeline];
  MPI_Request sends_[kPipeline] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL};
  int next_buffer_ = 0;
};

bool Worker::Fail(const std::string& what) {
  int rank = 0;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  std::fprintf(stderr, "lancer render: rank %d lost rank 0: %s\n", rank, what.c_str());
  broken_ = true;
  return false;
}

bool Worker::Send(const void* data, int bytes, int tag) {
  // Every message but the last answers to one reply; results leave without waiting.
  MPI_Request& request = sends_[next_buffer_];
  std::string error;
  if (request != MPI_REQUEST_NULL && !Wait(request, error)) return Fail(error);
  std::vector<std::uint8_t>& buffer = results_[next_buffer_];
  buffer.assign(static_cast<const std::uint8_t*>(data),
                static_cast<const std::uint8_t*>(data) + bytes);
  next_buffer_ = (next_buffer_ + 1) % kPipeline;
  if (MPI_Isend(buffer.data(), bytes, MPI_BYTE, 0, tag, MPI_COMM_WORLD, &request) != MPI_SUCCESS)
    return Fail("cannot send");
  if (tag != kTagBye) {
    ++outstanding_;
    later_ = false;  // a result, a failure or a request each ask for the next unit
  }
  return true;
}

bool Worker::TakeReply(bool wait) {
  for (int nap = kShortestNap;;) {
    int flag = 0;
    MPI_Status status;
    if (MPI_Iprobe(0, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &status) != MPI_SUCCESS)
      return Fail("cannot receive");
    if (flag) {
      std::int64_t message[7] = {static_cast<std::int64_t>(Outcome::kFailed)};
      if (MPI_Recv(message, 7, MPI_INT64_T, 0, status.MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE) !=
          MPI_SUCCESS)
        return Fail("cannot receive");
      --outstanding_;
      if (status.MPI_TAG == kTagLater) later_ = true;
      if (status.MPI_TAG == kTagStop) {
        stopped_ = true;
        stop_outcome_ = static_cast<Outcome>(message[0]);
      }
      if (status.MPI_TAG == kTagUnit) {
        hand_.push_back({static_cast<int>(message[0]),
                         static_cast<int>(message[1]),
                         {static_cast<int>(message[3]), static_cast<int>(message[4]),
                          static_cast<int>(message[5]), static_cast<int>(message[6])}});
        double clock;
        std::memcpy(&clock, &message[2], sizeof clock);
        clocks_.push_back(clock);
      }
      return true;
    }
    if (!wait) return false;
    Nap(nap);
  }
}

Outcome Worker::Run() {
  for (int i = 0; i < kPipeline; ++i) Send(nullptr, 0, kTagRequest);
  std::vector<std::uint8_t> result;
  while (!broken_ && !stopped_) {
    while (outstanding_ > 0 && TakeReply(false)) {
    }
    if (broken_ || stopped_) break;
    if (hand_.empty()) {
      if (outstanding_ == 0 && !later_) break;
      if (outstanding_ == 0) {
        later_ = false;
        Send(nullptr, 0, kTagRequest);
      }
      TakeReply(true);
      continue;
    }
    const Unit unit = hand_.front();
    const double clock = clocks_.front();
    hand_.pop_front();
    clocks_.pop_front();
    const std::int64_t id = unit.id;
    if (!cache_.Prepare(unit.frame, clock)) {
      Send(&id, sizeof id, kTagFailed);
      continue;
    }
    result.resize(kResultHeader + unit.rect.bytes());
    const std::int64_t rays =
        static_cast<std::int64_t>(cache_.Render(unit.rect, result.data() + kResultHeader, {}));
    std::memcpy(result.data(), &id, sizeof id);
    std::memcpy(result.data() + sizeof id, &rays, sizeof rays);
    Send(result.data(), static_cast<int>(result.size()), kTagResult);
  }
  if (broken_) return Outcome::kLostRank;
  // Take the answers still due, so that no message is left unmatched, then say goodbye.
  while (outstanding_ > 0 && !broken_) TakeReply(true);
  Send(nullptr, 0, kTagBye);
  std::string error;
  for (MPI_Request& request : sends_)
    if (request != MPI_REQUEST_NULL && !Wait(request, error)) return Outcome::kLostRank;
  if (broken_) return Outcome::kLostRank;
  return stopped_ ? stop_outcome_ : Outcome::kOk;
}

Outcome RunOtherRank(const Job& job) {
  InitMpi();
  std::int64_t header[2] = {0, 0};
  std::string text, error;
  if (!ShareScene(header, text, error)) return Outcome::kLostRank;
  if (header[0] != 0) return static_cast<Outcome>(header[0]);  // rank 0 said why
  const lang::SourceFile source(job.scene_path, std::move(text));
  Worker worker(job, source);
  return worker.Run();
}

Outcome RunOnRanksWithMpi(const Job& job, const Launch& launch) {
  // Open MPI's default point-to-point layer probes UCX first, which costs its start-up a
  // fifth of a second per rank; tiles are few and large, so its own ob1 layer (shared memory
  // on a node, TCP between nodes) loses nothing. A value set by the user is kept.
  setenv("OMPI_MCA_pml", "ob1", /*overwrite=*/0);
  const bool zero = launch.rank == 0;
  const Outcome outcome = zero ? RunRankZero(job, launch.size) : RunOtherRank(job);
  if (outcome != Outcome::kLostRank) MPI_Finalize();
  // The job's status is rank 0's: a worker that failed first would make mpirun cut rank 0
  // short before it has said why.
  return zero || outcome == Outcome::kLostRank ? outcome : Outcome::kOk;
}

}  // namespace
}  // namespace lancer::dist

extern "C" __attribute__((visibility("default"))) int lancer_run_on_ranks(
    const lancer::dist::Job* job, const lancer::dist::Launch* launch) {
  return static_cast<int>(lancer::dist::RunOnRanksWithMpi(*job, *launch));
}
