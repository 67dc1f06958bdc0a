#pragma once

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "lang/diagnostic.h"
#include "lang/limits.h"
#include "lang/source.h"
#include "scene/scene.h"

namespace lancer::lang {

// What a load takes besides the file and the limits.
struct LoadOptions {
  // Folders searched for an included file after the including file's own (-I, in order).
  std::vector<std::string> include_folders;
  // The standard library's folder; empty: StandardLibraryFolder() (lang/includes.h).
  std::string standard_library;
  bool find_standard_library = true;
  // --set name=value: replaces the value of the top-level 'let name' (checked against its type).
  std::vector<std::pair<std::string, std::string>> overrides;
  // The value of the predefined 'flottant' `clock` (the animation's time, docs/language.md).
  double clock = 0;
  // Top-level 'put's of literal blocks go straight into the scene (lang/flat_put.h); off,
  // every statement is parsed, checked and run (the tests and benchmarks compare the two).
  bool flat_fast_path = true;
  // Arithmetic compiled into programs as it is checked (lang/number_program.h); off, every
  // expression is evaluated by walking its tree (the tests and benchmarks compare the two).
  bool number_programs = true;
  // Threads of the load: from 2, a second reads literal 'put' blocks ahead of the parser
  // (lang/scan_ahead.h), in chunks of about scan_ahead_chunk bytes, in files of at least
  // scan_ahead_from bytes (below ~10 MB starting the thread costs more than it saves, on the
  // 2-core machine of docs/performance.md). 0: HardwareThreads().
  int threads = 0;
  // From 2 threads, a top-level 'for' loop that only computes and places objects, and takes at
  // least this many steps (its iterations times its body's statements, inner loops with
  // constant bounds counted whole), runs its second half on the second thread
  // (lang/interpreter_parallel.cpp); 0: never.
  std::uint64_t parallel_loops_from = 8192;
  // What that thread records before it leaves the rest of the loop to the first (about 10^6
  // spheres in 64 MiB).
  std::size_t parallel_loop_record_bytes = std::size_t{64} << 20;
  // The first thread, done with its half, stops the second at the end of the iteration it is
  // in and runs the rest itself (after placing what was recorded), rather than wait: the
  // second core may be the slower one (on a shared machine, by the minute). Off, it waits, and
  // the second thread's share depends on nothing but the loop (the tests that check the share).
  bool parallel_loop_takeover = true;
  std::size_t scan_ahead_from = std::size_t{16} << 20;
  std::uint32_t scan_ahead_chunk = 48 << 10;
};

struct LoadResult {
  std::optional<scene::Scene> scene;    // present exactly when there is no error
  std::vector<Diagnostic> diagnostics;  // errors and warnings, ordered by position
  // Every file of the load with the offset of its spans: the scene file first, at 0, then each
  // included file once (owned by `included`). Print the diagnostics with these.
  std::vector<SourceRange> files;
  std::vector<std::unique_ptr<SourceFile>> included;
  // Top-level loops whose later iterations ran on a second thread (LoadOptions::
  // parallel_loops_from), and how many of their iterations that thread ran.
  std::uint64_t parallel_loops = 0;
  std::uint64_t second_thread_iterations = 0;
};

// The front end, and the only place that writes the order of its stages: lex and parse one
// top-level item at a time, check it, and run it as soon as nothing it needs is still
// unknown (so a large flat scene never holds its whole syntax tree). Calls to procedures
// defined further down wait for the end of the file. Nothing of a file with errors runs
// after its first error, and no scene comes out of it.
// `include` reads other files at the top level, as if their text stood there, once each.
LoadResult LoadScene(const SourceFile& source, const Limits& limits,
                     const LoadOptions& options = {});

}  // namespace lancer::lang
