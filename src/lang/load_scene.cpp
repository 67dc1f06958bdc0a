#include "lang/load_scene.h"

#include <memory>

#include "base/arena.h"
#include "base/big_stack.h"
#include "lang/checker.h"
#include "lang/interpreter.h"
#include "lang/parser.h"

namespace lancer::lang {
namespace {

// Stack reserved per procedure call in progress and per level of syntactic nesting: a
// generous bound on the interpreter's and the parser's frames (measured in a Release build:
// about 250 bytes per call). Should a build need more, the stages check StackLeft() and stop
// with an error rather than overflow.
constexpr std::size_t kStackPerCall = 1024 * kStackScale;
constexpr std::size_t kStackPerNesting = 2048 * kStackScale;
constexpr std::size_t kBaseStack = (std::size_t{16} << 20) * kStackScale;

void Load(const SourceFile& source, const Limits& limits, LoadResult& result) {
  DiagnosticSink sink;
  Interner interner;
  scene::Scene scene;
  // A flat file cannot put more than one sphere per ~64 bytes; reserving that much address
  // space spares the copies of a growing vector, and costs no memory until it is used.
  scene.spheres.reserve(std::min<std::size_t>(source.text().size() / 64, limits.max_objects));
  Parser parser(source.text(), interner, sink, limits);
  Checker checker(interner, sink);
  Interpreter interpreter(interner, limits, scene);
  checker.SetFunctionEvaluator([&interpreter](const CallExpr& call, Value& result) {
    return interpreter.EvaluateConstantCall(call, result);
  });

  // Items that ran are forgotten: their nodes live in `scratch`, reset after each. Items
  // that must wait (or that later checks point into) move to `kept`.
  Arena scratch, kept;
  auto scratch_constants = std::make_unique<ConstantPool>();
  std::vector<std::unique_ptr<ConstantPool>> kept_constants;
  std::vector<const Stmt*> waiting;
  std::optional<Diagnostic> failure;
  const auto keep = [&] {
    scratch.GiveBlocksTo(kept);
    kept_constants.push_back(std::move(scratch_constants));
    scratch_constants = std::make_unique<ConstantPool>();
  };

  // Runs the statements that waited, in order, once nothing they call is unknown.
  const auto run_waiting = [&] {
    for (const Stmt* statement : waiting) {
      if (failure) break;
      failure = interpreter.Run(*statement);
    }
    waiting.clear();
  };

  parser.SetArena(&scratch);
  TopLevel item;
  while (parser.Next(item)) {
    if (item.procedure) {
      checker.CheckProcedure(item.procedure, *scratch_constants);
      keep();
      // Its definition may have been what the waiting statements called.
      if (sink.error_count() == 0 && !failure && !checker.has_forward_calls()) run_waiting();
      continue;
    }
    const std::size_t forward_calls = checker.forward_calls_seen();
    checker.CheckTopLevel(item.statement, *scratch_constants);
    const bool clean = sink.error_count() == 0 && !failure;
    // Statements run in order: once one waits, all that follow wait too.
    if (clean && !checker.has_forward_calls() && waiting.empty()) {
      failure = interpreter.Run(*item.statement);
      scratch.Reset();
      scratch_constants->clear();
    } else if (clean) {
      waiting.push_back(item.statement);
      keep();
    } else if (checker.forward_calls_seen() != forward_calls) {
      keep();  // Finish() will look at its calls
    } else {
      scratch.Reset();
      scratch_constants->clear();
    }
  }
  checker.Finish();
  if (sink.error_count() == 0 && !failure) run_waiting();
  if (failure) {
    Diagnostic& reported = sink.Error(failure->kind, failure->span, failure->message);
    reported.notes = std::move(failure->notes);
  }
  if (sink.error_count() == 0) result.scene = std::move(scene);
  result.diagnostics = sink.TakeSorted();
}

}  // namespace

LoadResult LoadScene(const SourceFile& source, const Limits& limits) {
  LoadResult result;
  if (source.size() > limits.max_file_bytes || source.size() >= 0xFFFFFFFFu ||
      source.size() != source.text().size()) {
    result.diagnostics.push_back(
        {DiagnosticKind::FileTooLarge,
         Severity::Error,
         {0, 0},
         source.size_known()
             ? "the file is " + std::to_string(source.size()) + " bytes, more than the limit of " +
                   std::to_string(limits.max_file_bytes)
             : "the input has more than the limit of " + std::to_string(limits.max_file_bytes) +
                   " bytes (it was read no further)",
         {}});
    return result;
  }
  const std::size_t stack = kBaseStack + limits.max_recursion_depth * kStackPerCall +
                            limits.max_nesting * kStackPerNesting;
  if (!RunWithStack(stack, [&] { Load(source, limits, result); })) {
    result.diagnostics.push_back(
        {DiagnosticKind::RecursionTooDeep,
         Severity::Error,
         {0, 0},
         "cannot reserve a stack of " + std::to_string(stack >> 20) +
             " MiB for the recursion and nesting limits; lower --max-recursion",
         {}});
  }
  return result;
}

}  // namespace lancer::lang
