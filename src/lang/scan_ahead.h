#pragma once

#include <atomic>
#include <cstdint>
#include <deque>
#include <string_view>
#include <thread>
#include <vector>

#include "lang/flat_put.h"

// The loader's second core, for long runs of literal 'put' blocks (lang/flat_put.h): the text
// ahead of the parser is cut into chunks at lines that start with 'put', and a thread reads
// two chunks of every three and builds their objects, while the parser reads the third and
// builds its objects itself, and places every object. On the 10^6 grid (most lines read by
// the pattern of the one before, FlatPut::pattern) one of three kept the two cores about as
// busy; one of four, six and eight left the parser waiting for the thread. The answers are
// ScanFlatPut's, taken in the order of the text: a chunk read by the thread is used only if the
// blocks before it, one after the other, lead exactly to its first block; else it is dropped and
// the parser reads on itself. The scene and the diagnostics are the same whether or not the thread
// runs.
namespace lancer::lang {

class ScanAhead {
 public:
  // The thread starts at the first chunk it is given. `text`, `interner` and `limits` must
  // outlive this; `chunk_bytes` is about how much text a chunk holds.
  // kAdaptive: the parser reads a chunk itself when the thread has not begun it or is slow
  // at it. kWaitForThread (tests): the parser waits for every chunk given to the thread.
  enum class Mode { kAdaptive, kWaitForThread };
  ScanAhead(std::string_view text, const Interner& interner, const Limits& limits,
            std::uint32_t chunk_bytes = kChunkBytes, Mode mode = Mode::kAdaptive);
  ~ScanAhead();
  ScanAhead(const ScanAhead&) = delete;
  ScanAhead& operator=(const ScanAhead&) = delete;

  // ScanFlatPut(text, from, kind, interner, limits, out)'s answer, and on true its kind,
  // count of properties and end in `out`: read here (`out.built` null, the properties in
  // `out.properties`), or taken from the thread's chunk with the object it built of them
  // (`out.built`, valid until the next Take; `out.properties` is not filled).
  bool Take(std::uint32_t from, ObjectKind kind, FlatPut& out);
  // Stops the thread and drops what it read ahead: from here on the interner may change (the
  // lexer reads names into it), which the thread must not see. Take starts it again.
  void Park();

  // How many of the blocks taken the thread had read.
  std::uint64_t taken_from_thread() const { return taken_from_thread_; }

  // Memory the parser fills as it takes sphere blocks, `bytes_per_sphere` each from `begin`
  // (the scene's spheres, reserved ahead): whenever the thread has no chunk to read, it faults
  // the next pages in (MADV_POPULATE_WRITE), at most kPrefaultAhead bytes ahead of the parser,
  // so that the parser does not stop at each page's first touch (a 2 MiB page is zeroed in
  // 0.15-4 ms on a virtual machine). Nothing is written: should the region be freed meanwhile
  // (more spheres than reserved), faulting it in is harmless, and it stops at `bytes`. Before
  // the first Take; `begin` on a page boundary.
  void PrefaultAhead(void* begin, std::size_t bytes, std::size_t bytes_per_sphere);
  static constexpr std::size_t kPrefaultAhead = std::size_t{2} << 20;

  static constexpr std::uint32_t kChunkBytes = 48 << 10;
  // One stretch of every kEvery is read by the parser.
  static constexpr std::uint32_t kEvery = 3;

 private:
  // A block the thread read: where it starts, ScanFlatPut's answer and what it read (the
  // object it built of its properties in the chunk's `objects`).
  struct Record {
    std::uint32_t from = 0, end = 0;
    ObjectKind kind = ObjectKind::kSphere;
    std::uint8_t count = 0;
    bool ok = false;
  };
  // A chunk is queued by the parser, then read by the thread (kReading, kDone) or, if the
  // parser comes to it before the thread has begun it, read by the parser (kTaken). Nor does
  // the parser wait long for one the thread is reading: past a few microseconds (the thread
  // may have lost its core) it reads the chunk itself and leaves it to the thread to finish.
  enum State : std::uint32_t { kFree, kQueued, kReading, kDone, kTaken };
  // A chunk for the thread: the blocks from `key` (the `from` of its first) on, until the
  // one that `stop` is the `from` of (the next chunk's first), or a block that is not flat.
  struct Chunk {
    std::uint32_t key = 0, stop = 0;
    ObjectKind kind = ObjectKind::kSphere;
    std::vector<Record> records;
    std::vector<Object> objects;  // each ok record's object, built by the thread, in order
    std::size_t next = 0;         // the parser's place in `records`
    // The parser read it itself while the thread was at it: free once the thread is done.
    bool abandoned = false;
    std::atomic<std::uint32_t> state{kFree};
  };
  static constexpr int kChunks = 6;  // given to the thread at most at once
  // A stretch of the text in the plan: read here, or by the thread as chunk `chunk`.
  struct Stretch {
    std::uint32_t key = 0;  // the `from` of its first block
    ObjectKind kind = ObjectKind::kSphere;
    int chunk = -1;  // -1: read here
  };

  // Where the next chunk starts, at a line beginning with 'put' from `offset` on: its block's
  // `from` and kind; false when there is none near.
  bool NextBoundary(std::uint32_t offset, std::uint32_t& key, ObjectKind& kind) const;
  // Marks a chunk free, once the thread is done with it if it was abandoned.
  void Release(Chunk& chunk);
  // Extends the plan after its last stretch and gives the thread its chunks.
  void Plan();
  // Reads a chunk's blocks (the thread).
  void Read(Chunk& chunk, FlatPut& work);
  void CountSphere(ObjectKind kind) {
    // The parser alone writes it: a load and a store, no atomic read-modify-write.
    if (kind == ObjectKind::kSphere)
      spheres_taken_.store(spheres_taken_.load(std::memory_order_relaxed) + 1,
                           std::memory_order_relaxed);
  }
  // Faults in the next step of the region of PrefaultAhead (the thread); false when it is
  // done as far as the parser has come.
  bool Prefault();
  void Run();

  const std::string_view text_;
  const Interner& interner_;
  const Limits& limits_;
  const std::uint32_t chunk_bytes_;
  const Mode mode_;
  std::deque<Stretch> plan_;      // from the one the parser is in
  std::uint32_t planned_to_ = 0;  // where the search for the next boundary starts
  bool planning_ = false;         // the plan is on (false: no boundary ahead, read here)
  Chunk chunks_[kChunks];
  std::uint64_t given_ = 0;    // chunks given to the thread so far (it reads them in order)
  std::uint32_t pattern_ = 0;  // stretches planned: one of every kEvery is read here
  std::uint64_t taken_from_thread_ = 0;
  char* prefault_begin_ = nullptr;
  std::size_t prefault_bytes_ = 0, bytes_per_sphere_ = 0;
  std::size_t prefaulted_ = 0;  // the thread's
  // Sphere blocks taken: counted by the parser, read by the thread.
  alignas(64) std::atomic<std::uint64_t> spheres_taken_{0};
  alignas(64) std::atomic<std::uint64_t> queued_{0};  // chunks given, as the thread sees it
  std::atomic<bool> stop_{false};
  std::atomic<bool> quit_{false};
  std::thread thread_;
};

}  // namespace lancer::lang
