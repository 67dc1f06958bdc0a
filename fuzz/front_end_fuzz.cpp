// Fuzzes the whole front end — lex, parse, check, evaluate — with small limits, so that every
// input ends quickly; any crash, sanitizer report, hang or blow-up is a bug. The formatter
// too: an accepted input, formatted, is accepted and evaluates to the same scene, and the
// formatted text formats to itself. And the fast path for literal blocks gives what the
// general path gives, the arithmetic compiled into programs what the tree walk gives, and loops
// run on two threads what one thread gives.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_limits.h"
#include "lang/formatter.h"
#include "lang/load_scene.h"
#include "scene/dump.h"

namespace {

// Traps unless formatting `source` (accepted, evaluating to `dump`) keeps its meaning.
void CheckFormatting(const std::string& text, const std::string& dump,
                     const lancer::lang::Limits& limits) {
  const lancer::lang::FormatResult formatted = lancer::lang::FormatScene(text, limits);
  if (!formatted.ok) __builtin_trap();  // an accepted file has no syntax error
  const lancer::lang::SourceFile source("fuzz.scn", formatted.text);
  const lancer::lang::LoadResult result = lancer::lang::LoadScene(source, limits);
  if (!result.scene) __builtin_trap();
  if (lancer::scene::DumpScene(*result.scene) != dump) __builtin_trap();
  const lancer::lang::FormatResult again = lancer::lang::FormatScene(formatted.text, limits);
  if (!again.ok || again.text != formatted.text) __builtin_trap();
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const lancer::lang::Limits limits = lancer::fuzz::SmallLimits();
  const lancer::lang::SourceFile source("fuzz.scn",
                                        std::string(reinterpret_cast<const char*>(data), size));
  const lancer::lang::LoadResult result = lancer::lang::LoadScene(source, limits);
  // Printing is part of the contract too: every span must be printable.
  const std::string text = lancer::lang::RenderText(source, result.diagnostics, /*color=*/true);
  // Another way of loading gives the same diagnostics and the same scene, or it traps.
  const auto expect_same = [&](const lancer::lang::LoadOptions& options) {
    const lancer::lang::LoadResult other = lancer::lang::LoadScene(source, limits, options);
    if (lancer::lang::RenderText(source, other.diagnostics, /*color=*/true) != text ||
        other.scene.has_value() != result.scene.has_value() ||
        (result.scene &&
         lancer::scene::DumpScene(*other.scene) != lancer::scene::DumpScene(*result.scene))) {
      __builtin_trap();
    }
  };
  // Without the fast path for literal 'put' blocks (lang/flat_put.h).
  lancer::lang::LoadOptions general;
  general.flat_fast_path = false;
  expect_same(general);
  // Every expression evaluated by walking its tree (no lang/number_program.h programs).
  lancer::lang::LoadOptions walked;
  walked.number_programs = false;
  expect_same(walked);
  // Reading the blocks ahead on a second thread, in chunks of a few lines.
  lancer::lang::LoadOptions ahead;
  ahead.threads = 2;
  ahead.scan_ahead_from = 0;
  ahead.scan_ahead_chunk = static_cast<std::uint32_t>(size % 97 + 1);
  expect_same(ahead);
  // Loops on two threads from 2 iterations on (lang/interpreter_parallel.cpp), the second
  // thread recording a few objects at most.
  lancer::lang::LoadOptions loops;
  loops.threads = 2;
  loops.parallel_loops_from = 2;
  loops.parallel_loop_record_bytes = size % 1024 + 1;
  expect_same(loops);
  std::string json;
  bool first = true;
  lancer::lang::AppendJson(source, result.diagnostics, json, first);
  if (result.scene) {
    CheckFormatting(std::string(source.text()), lancer::scene::DumpScene(*result.scene), limits);
  } else {
    // Whatever formats, formats to itself.
    const lancer::lang::FormatResult formatted = lancer::lang::FormatScene(source.text(), limits);
    if (formatted.ok && lancer::lang::FormatScene(formatted.text, limits).text != formatted.text)
      __builtin_trap();
  }
  return 0;
}
