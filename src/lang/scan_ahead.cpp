#include "lang/scan_ahead.h"

#include <emmintrin.h>
#include <sys/mman.h>

#include <algorithm>
#include <chrono>
#include <cstring>

namespace lancer::lang {
namespace {

// A boundary is searched for this far past where it is wanted, no farther.
constexpr std::uint32_t kSearchBytes = 16 << 10;
// Chunks the thread has been given and the parser has not yet reached, at most.
constexpr int kAhead = 3;
constexpr int kPending = -2;  // Stretch::chunk of a chunk whose end is not known yet

// Whether `value` stopped being `old` within ~20 us (a chunk takes ~100 us to read).
template <class T>
bool SpinWhile(const std::atomic<T>& value, T old) {
  for (int spins = 0; spins < 512; ++spins) {
    if (value.load(std::memory_order_acquire) != old) return true;
    _mm_pause();
  }
  return value.load(std::memory_order_acquire) != old;
}

// Waits until `value` is no longer `old`: spinning first, for up to ~2 ms, since a wake-up
// from sleep takes ~0.5 ms on a virtual machine while the other side is most often a few
// blocks from done; then asleep.
template <class T>
void WaitWhile(const std::atomic<T>& value, T old) {
  using Clock = std::chrono::steady_clock;
  const auto changed = [&] { return value.load(std::memory_order_acquire) != old; };
  const Clock::time_point until = Clock::now() + std::chrono::milliseconds(2);
  for (int spins = 1; !changed(); ++spins) {
    _mm_pause();
    if (spins % 64 == 0 && Clock::now() >= until) break;
  }
  while (!changed()) value.wait(old, std::memory_order_acquire);
}

}  // namespace

ScanAhead::ScanAhead(std::string_view text, const Interner& interner, const Limits& limits,
                     std::uint32_t chunk_bytes, Mode mode)
    : text_(text), interner_(interner), limits_(limits), chunk_bytes_(chunk_bytes), mode_(mode) {}

ScanAhead::~ScanAhead() {
  Park();
  if (!thread_.joinable()) return;
  quit_.store(true, std::memory_order_relaxed);
  queued_.fetch_add(1, std::memory_order_release);
  queued_.notify_one();
  thread_.join();
}

bool ScanAhead::NextBoundary(std::uint32_t offset, std::uint32_t& key, ObjectKind& kind) const {
  const char* const data = text_.data();
  const std::uint32_t size = static_cast<std::uint32_t>(text_.size());
  const std::uint32_t limit = offset + kSearchBytes < size ? offset + kSearchBytes : size;
  while (offset < limit) {
    const void* newline = std::memchr(data + offset, '\n', limit - offset);
    if (newline == nullptr) return false;
    const auto line = static_cast<std::uint32_t>(static_cast<const char*>(newline) - data) + 1;
    offset = line;
    if (size - line < 4 || std::memcmp(data + line, "put", 3) != 0) continue;
    Span put, keyword;
    TokenKind keyword_kind;
    if (ReadPutKeyword(text_, line, limits_.max_identifier_length, put, keyword, keyword_kind) &&
        put.begin == line && FlatPutKind(keyword_kind, kind)) {
      key = keyword.end;
      return true;
    }
  }
  return false;
}

void ScanAhead::Release(Chunk& chunk) {
  if (chunk.abandoned) {
    WaitWhile(chunk.state, std::uint32_t{kReading});
    chunk.abandoned = false;
  }
  chunk.state.store(kFree, std::memory_order_release);
}

void ScanAhead::Plan() {
  const auto queued_ahead = [&] {
    int count = 0;
    for (std::size_t i = 1; i < plan_.size(); ++i) count += plan_[i].chunk >= 0;
    return count;
  };
  while (planning_ && queued_ahead() < kAhead) {
    Stretch next;
    if (!NextBoundary(planned_to_, next.key, next.kind)) {
      // The last stretch runs to the end: read here.
      planning_ = false;
      if (plan_.back().chunk == kPending) plan_.back().chunk = -1;
      break;
    }
    planned_to_ = next.key + chunk_bytes_;
    next.chunk = pattern_++ % kEvery == 0 ? -1 : kPending;
    Stretch& last = plan_.back();
    if (last.chunk == kPending) {
      // Its end is known now: the thread may read it.
      const int slot = static_cast<int>(given_ % kChunks);
      Chunk& chunk = chunks_[slot];
      if (chunk.abandoned) Release(chunk);
      chunk.key = last.key;
      chunk.kind = last.kind;
      chunk.stop = next.key;
      chunk.next = 0;
      chunk.state.store(kQueued, std::memory_order_release);
      last.chunk = slot;
      ++given_;
      if (!thread_.joinable()) thread_ = std::thread([this] { Run(); });
      queued_.store(given_, std::memory_order_release);
      queued_.notify_one();
    }
    plan_.push_back(next);
  }
}

void ScanAhead::Park() {
  if (plan_.empty()) return;
  stop_.store(true, std::memory_order_relaxed);
  for (const Stretch& stretch : plan_) {
    if (stretch.chunk < 0) continue;
    Chunk& chunk = chunks_[stretch.chunk];
    // Not begun: the thread will pass it by. Begun: it ends soon (it reads stop_).
    std::uint32_t queued = kQueued;
    if (!chunk.state.compare_exchange_strong(queued, kTaken, std::memory_order_acq_rel))
      WaitWhile(chunk.state, std::uint32_t{kReading});
    chunk.state.store(kFree, std::memory_order_release);
  }
  for (Chunk& chunk : chunks_)
    if (chunk.abandoned) Release(chunk);
  plan_.clear();
  planning_ = false;
  stop_.store(false, std::memory_order_relaxed);
}

bool ScanAhead::Take(std::uint32_t from, ObjectKind kind, FlatPut& out) {
  for (;;) {
    if (plan_.empty()) {
      // A new plan from here: this stretch is read here, then two by the thread, and so on.
      plan_.push_back({from, kind, -1});
      planned_to_ = from + chunk_bytes_;
      pattern_ = 1;
      planning_ = true;
      Plan();
    }
    if (plan_.size() > 1 && from == plan_[1].key) {
      // The blocks so far led to the next stretch's first.
      if (plan_.front().chunk >= 0) Release(chunks_[plan_.front().chunk]);
      plan_.pop_front();
      Plan();
      continue;
    }
    Stretch& stretch = plan_.front();
    if (stretch.chunk == kPending) stretch.chunk = -1;
    if (stretch.chunk < 0) {
      if (plan_.size() > 1 && from > plan_[1].key) {
        // Past the boundary without meeting it: the plan is wrong from here.
        Park();
        continue;
      }
      out.built = nullptr;
      const bool ok = ScanFlatPut(text_, from, kind, interner_, limits_, out);
      if (!ok) {
        Park();
        return false;
      }
      CountSphere(out.kind);
      return true;
    }
    Chunk& chunk = chunks_[stretch.chunk];
    std::uint32_t queued = kQueued;
    if (mode_ == Mode::kWaitForThread) {
      WaitWhile(chunk.state, std::uint32_t{kQueued});
      WaitWhile(chunk.state, std::uint32_t{kReading});
    } else if (chunk.state.compare_exchange_strong(queued, kTaken, std::memory_order_acq_rel)) {
      // The thread is behind: this chunk is read here (the thread will pass it by).
      chunk.state.store(kFree, std::memory_order_release);
      stretch.chunk = -1;
      continue;
    }
    if (!SpinWhile(chunk.state, std::uint32_t{kReading})) {
      // The thread is slow at it: read here, and let the thread finish it on its own.
      chunk.abandoned = true;
      stretch.chunk = -1;
      continue;
    }
    if (chunk.next == chunk.records.size() || chunk.records[chunk.next].from != from) {
      // Not the block the thread read next: drop the plan, read from here.
      Park();
      continue;
    }
    const Record& record = chunk.records[chunk.next++];
    if (!record.ok) {
      Park();
      return false;
    }
    ++taken_from_thread_;
    out.kind = record.kind;
    out.count = record.count;
    out.end = record.end;
    out.built = &chunk.objects[chunk.next - 1];
    CountSphere(out.kind);
    return true;
  }
}

void ScanAhead::Read(Chunk& chunk, FlatPut& work) {
  chunk.records.clear();
  chunk.objects.clear();
  std::uint32_t from = chunk.key;
  ObjectKind kind = chunk.kind;
  while (!stop_.load(std::memory_order_relaxed)) {
    Record record;
    record.from = from;
    record.ok = ScanFlatPut(text_, from, kind, interner_, limits_, work);
    if (record.ok) {
      record.kind = work.kind;
      record.count = static_cast<std::uint8_t>(work.count);
      record.end = work.end;
      chunk.objects.push_back(BuildObject(work.kind, {work.properties, work.count}));
    }
    chunk.records.push_back(record);
    if (!record.ok) return;
    Span put, keyword;
    TokenKind keyword_kind;
    if (!ReadPutKeyword(text_, work.end, limits_.max_identifier_length, put, keyword,
                        keyword_kind) ||
        !FlatPutKind(keyword_kind, kind))
      return;
    from = keyword.end;
    if (from >= chunk.stop) return;
  }
}

void ScanAhead::PrefaultAhead(void* begin, std::size_t bytes, std::size_t bytes_per_sphere) {
  prefault_begin_ = static_cast<char*>(begin);
  prefault_bytes_ = bytes;
  bytes_per_sphere_ = bytes_per_sphere;
}

bool ScanAhead::Prefault() {
  if (prefault_begin_ == nullptr) return false;
  const std::uint64_t spheres = spheres_taken_.load(std::memory_order_relaxed);
  const std::size_t wanted =
      std::min(prefault_bytes_, spheres * bytes_per_sphere_ + kPrefaultAhead);
  if (prefaulted_ >= wanted) return false;
  constexpr std::size_t kStep = std::size_t{2} << 20;  // a huge page, as the region is in
  const std::size_t step = std::min(kStep, prefault_bytes_ - prefaulted_);
  if (::madvise(prefault_begin_ + prefaulted_, step, MADV_POPULATE_WRITE) != 0) {
    prefault_begin_ = nullptr;  // an older kernel (before 5.14), or the region is gone
    return false;
  }
  prefaulted_ += step;
  return true;
}

void ScanAhead::Run() {
  FlatPut work;  // its own memo of accepted values (FlatPut::accepted)
  std::uint64_t done = 0;
  for (;;) {
    while (queued_.load(std::memory_order_acquire) == done && Prefault()) {
    }
    WaitWhile(queued_, done);
    if (quit_.load(std::memory_order_relaxed)) return;
    const std::uint64_t queued = queued_.load(std::memory_order_acquire);
    for (; done < queued; ++done) {
      Chunk& chunk = chunks_[done % kChunks];
      std::uint32_t expected = kQueued;
      // Taken by the parser already (or by Park): passed by.
      if (!chunk.state.compare_exchange_strong(expected, kReading, std::memory_order_acq_rel))
        continue;
      Read(chunk, work);
      chunk.state.store(kDone, std::memory_order_release);
      chunk.state.notify_one();
    }
  }
}

}  // namespace lancer::lang
