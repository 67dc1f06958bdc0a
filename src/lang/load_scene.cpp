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

// A correct scene that will draw nothing, or only by its ambient light.
void WarnAboutTheWholeScene(const scene::Scene& scene, DiagnosticSink& sink) {
  if (scene.ObjectCount() == 0) {
    sink.Warning(DiagnosticKind::EmptyScene, {0, 0},
                 "the scene puts no object: the picture will be empty");
  } else if (scene.lights.empty()) {
    sink.Warning(DiagnosticKind::NoLight, {0, 0},
                 "the scene has objects but no light: only the ambient light will show them "
                 "(add 'put light … end')");
  }
}

bool IsLimit(DiagnosticKind kind) {
  return kind == DiagnosticKind::TooManySteps || kind == DiagnosticKind::TooManyObjects ||
         kind == DiagnosticKind::RecursionTooDeep;
}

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
  std::vector<Diagnostic> failures;
  bool stopped = false;  // a limit was reached: nothing more runs
  const auto keep = [&] {
    scratch.GiveBlocksTo(kept);
    kept_constants.push_back(std::move(scratch_constants));
    scratch_constants = std::make_unique<ConstantPool>();
  };
  // Every statement that checked cleanly runs, whatever errors other statements have: its
  // run-time errors are reported in the same run. Only a limit stops the rest.
  const auto run = [&](const Stmt& statement) {
    if (stopped) return;
    if (std::optional<Diagnostic> failure = interpreter.Run(statement)) {
      stopped = IsLimit(failure->kind);
      failures.push_back(std::move(*failure));
    }
  };
  // Runs the statements that waited, in order, once nothing they call is unknown.
  const auto run_waiting = [&] {
    for (const Stmt* statement : waiting) run(*statement);
    waiting.clear();
  };

  parser.SetArena(&scratch);
  TopLevel item;
  for (;;) {
    const std::size_t errors_before = sink.error_count();
    if (!parser.Next(item)) break;
    if (item.procedure) {
      checker.CheckProcedure(item.procedure, *scratch_constants);
      item.procedure->faulty =
          item.procedure->broken || sink.error_count() != errors_before || checker.tainted();
      keep();
      // Its definition may have been what the waiting statements called.
      if (!checker.has_forward_calls()) run_waiting();
      continue;
    }
    const std::size_t forward_calls = checker.forward_calls_seen();
    checker.CheckTopLevel(item.statement, *scratch_constants);
    const bool clean = sink.error_count() == errors_before && !checker.tainted();
    // Statements run in order: once one waits, all that follow wait too.
    if (clean && !checker.has_forward_calls() && waiting.empty()) {
      run(*item.statement);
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
  run_waiting();
  for (Diagnostic& failure : failures) {
    Diagnostic& reported = sink.Error(failure.kind, failure.span, std::move(failure.message));
    reported.notes = std::move(failure.notes);
  }
  for (Diagnostic& warning : interpreter.TakeWarnings()) {
    sink.Warning(warning.kind, warning.span, std::move(warning.message));
  }
  if (sink.error_count() == 0) WarnAboutTheWholeScene(scene, sink);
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
