#include "lang/load_scene.h"

#include <algorithm>
#include <memory>

#include "base/arena.h"
#include "base/big_stack.h"
#include "base/huge_pages.h"
#include "base/parallel.h"
#include "lang/checker.h"
#include "lang/flat_put.h"
#include "lang/includes.h"
#include "lang/interpreter.h"
#include "lang/parser.h"
#include "lang/scan_ahead.h"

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

// One load: the stages, the arenas of the items that wait, and the files included so far.
class Loader {
 public:
  Loader(const SourceFile& source, const Limits& limits, const LoadOptions& options,
         LoadResult& result)
      : limits_(limits),
        options_(options),
        threads_(options.threads > 0 ? options.threads : HardwareThreads()),
        result_(result),
        checker_(interner_, sink_),
        interpreter_(interner_, limits, scene_) {
    // A flat file cannot put more than one sphere per ~64 bytes; reserving that much address
    // space spares the copies of a growing vector, and costs no memory until it is used. In
    // huge pages (a LargeVector): 10^6 spheres are 40 MB, 10,000 page faults in 4 KiB pages.
    scene_.spheres.reserve(std::min<std::size_t>(source.text().size() / 64, limits.max_objects));
    interpreter_.set_scene_file(source.name());
    // The second thread of a loop calls nothing: its stack is for nesting alone.
    interpreter_.set_parallel_loops(
        threads_, options.parallel_loops_from, kBaseStack + limits.max_nesting * kStackPerNesting,
        options.parallel_loop_record_bytes, options.parallel_loop_takeover);
    checker_.SetFunctionEvaluator([this](const CallExpr& call, Value& result) {
      return interpreter_.EvaluateConstantCall(call, result);
    });
    checker_.SetBlockEvaluator([this](const ObjectExpr& block, Value& result) {
      return interpreter_.EvaluateConstantBlock(block, result);
    });
    checker_.SetOverrides(options.overrides);
    // Programs live in the arena of the nodes they were compiled from (scratch_, whose blocks
    // go to kept_ with the items that wait).
    if (options.number_programs) checker_.SetArena(&scratch_);
    checker_.Predefine(interner_.Intern("clock"), Value::Float(options.clock));
    standard_library_ = options.standard_library;
    if (standard_library_.empty() && options.find_standard_library)
      standard_library_ = StandardLibraryFolder();
    parents_.push_back(0);
    included_at_.push_back({});
    open_files_.push_back(0);
    next_base_ = static_cast<std::uint64_t>(source.text().size()) + 1;
    FoundFile identity;
    if (IdentifyFile(source.name(), identity)) identities_.push_back({identity, 0});
  }

  void Run(const SourceFile& source) {
    LoadFile(source, 0);
    checker_.Finish();
    RunWaiting();
    for (Diagnostic& failure : failures_) {
      Diagnostic& reported = sink_.Error(failure.kind, failure.span, std::move(failure.message));
      reported.notes = std::move(failure.notes);
    }
    for (Diagnostic& warning : interpreter_.TakeWarnings()) {
      sink_.Warning(warning.kind, warning.span, std::move(warning.message));
    }
    if (sink_.error_count() == 0) WarnAboutTheWholeScene(scene_, sink_);
    if (sink_.error_count() == 0) result_.scene = std::move(scene_);
    result_.diagnostics = sink_.TakeSorted();
    result_.parallel_loops = interpreter_.parallel_loops();
    result_.second_thread_iterations = interpreter_.second_thread_iterations();
    AddIncludeNotes();
  }

 private:
  struct Identity {
    FoundFile file;
    std::size_t index;  // in result_.files
  };

  void LoadFile(const SourceFile& source, std::uint32_t base);
  void HandleItem(TopLevel& item, std::size_t errors_before);
  void Include(const IncludeStmt& include, const SourceFile& from);
  std::string Chain(std::size_t file) const;
  void AddIncludeNotes();

  // Items that ran are forgotten: their nodes live in `scratch_`, reset after each. Items
  // that must wait (or that later checks point into) move to `kept_`.
  void Keep() {
    scratch_.GiveBlocksTo(kept_);
    kept_constants_.push_back(std::move(scratch_constants_));
    scratch_constants_ = std::make_unique<ConstantPool>();
  }
  void Forget() {
    scratch_.Reset();
    scratch_constants_->clear();
  }
  // Every statement that checked cleanly runs, whatever errors other statements have: its
  // run-time errors are reported in the same run. Only a limit stops the rest.
  void RunStatement(const Stmt& statement) {
    if (stopped_) return;
    Failed(interpreter_.Run(statement));
  }
  // A 'put' the fast path read: what checking it would have folded, run as it would be (its
  // object built by the reading thread, or here).
  void RunFlatPut(const FlatPut& put) {
    if (stopped_) return;
    if (put.built != nullptr)
      return Failed(interpreter_.RunPut(*put.built, put.statement, put.value));
    const Object object = BuildObject(put.kind, {put.properties, put.count});
    Failed(interpreter_.RunPut(object, put.statement, put.value));
  }
  void Failed(std::optional<Diagnostic> failure) {
    if (!failure) return;
    stopped_ = IsLimit(failure->kind);
    failures_.push_back(std::move(*failure));
  }
  // Runs the statements that waited, in order, once nothing they call is unknown.
  void RunWaiting() {
    for (const Stmt* statement : waiting_) RunStatement(*statement);
    waiting_.clear();
  }

  const Limits& limits_;
  const LoadOptions& options_;
  const int threads_;  // LoadOptions::threads, 0 made HardwareThreads()
  LoadResult& result_;
  DiagnosticSink sink_;
  Interner interner_;
  scene::Scene scene_;
  Checker checker_;
  Interpreter interpreter_;
  Arena scratch_, kept_;
  std::unique_ptr<ConstantPool> scratch_constants_ = std::make_unique<ConstantPool>();
  std::vector<std::unique_ptr<ConstantPool>> kept_constants_;
  std::vector<const Stmt*> waiting_;
  std::vector<Diagnostic> failures_;
  bool stopped_ = false;  // a limit was reached: nothing more runs
  std::string standard_library_;
  std::uint64_t next_base_ = 0;
  std::vector<Identity> identities_;
  std::vector<std::size_t> parents_;     // per file: the file that included it (0 for the first)
  std::vector<Span> included_at_;        // per file: the include statement
  std::vector<std::size_t> open_files_;  // the chain of files being read, outermost first
};

void Loader::LoadFile(const SourceFile& source, std::uint32_t base) {
  Parser parser(source.text(), interner_, sink_, limits_, base);
  parser.SetArena(&scratch_);
  std::unique_ptr<ScanAhead> ahead;
  if (options_.flat_fast_path && threads_ > 1 && source.text().size() >= options_.scan_ahead_from) {
    ahead = std::make_unique<ScanAhead>(source.text(), interner_, limits_,
                                        std::max<std::uint32_t>(options_.scan_ahead_chunk, 1));
    // The spheres' reserved array is in huge pages from kHugePagesFrom bytes on.
    const std::size_t sphere_bytes = scene_.spheres.capacity() * sizeof(scene_.spheres[0]);
    if (base == 0 && scene_.spheres.empty() && sphere_bytes >= kHugePagesFrom)
      ahead->PrefaultAhead(scene_.spheres.data(), sphere_bytes, sizeof(scene_.spheres[0]));
    parser.SetScanAhead(ahead.get());
  }
  TopLevel item;
  FlatPut flat;
  constexpr std::uint32_t kReleaseStep = 4 << 20;
  std::uint32_t released_to = 0;
  for (;;) {
    const std::size_t errors_before = sink_.error_count();
    // Only where HandleItem would run the statement at once (nothing waits).
    if (options_.flat_fast_path && waiting_.empty() && !checker_.has_forward_calls() &&
        parser.NextFlatPut(flat)) {
      // As HandleItem: a statement whose last tokens' lexing reported an error does not run.
      if (sink_.error_count() == errors_before) RunFlatPut(flat);
      // The text read so far leaves memory a few MiB at a time (10^6 lines: 84 MiB).
      if (flat.end >= released_to + kReleaseStep) {
        released_to = flat.end - kReleaseStep / 2;
        source.ReleaseBefore(released_to);
      }
      continue;
    }
    if (!parser.Next(item)) break;
    if (item.statement && item.statement->kind == StmtKind::kInclude) {
      // Copied out: the included file's items reset the arena that holds the statement.
      const IncludeStmt include = *static_cast<const IncludeStmt*>(item.statement);
      Forget();
      Include(include, source);
      parser.SetArena(&scratch_);
      continue;
    }
    HandleItem(item, errors_before);
  }
}

void Loader::HandleItem(TopLevel& item, std::size_t errors_before) {
  if (item.procedure) {
    checker_.CheckProcedure(item.procedure, *scratch_constants_);
    item.procedure->faulty =
        item.procedure->broken || sink_.error_count() != errors_before || checker_.tainted();
    Keep();
    // Its definition may have been what the waiting statements called.
    if (!checker_.has_forward_calls()) RunWaiting();
    return;
  }
  const std::size_t forward_calls = checker_.forward_calls_seen();
  checker_.CheckTopLevel(item.statement, *scratch_constants_);
  const bool clean = sink_.error_count() == errors_before && !checker_.tainted();
  // Statements run in order: once one waits, all that follow wait too.
  if (clean && !checker_.has_forward_calls() && waiting_.empty()) {
    RunStatement(*item.statement);
    Forget();
  } else if (clean) {
    waiting_.push_back(item.statement);
    Keep();
  } else if (checker_.forward_calls_seen() != forward_calls) {
    Keep();  // Finish() will look at its calls
  } else {
    Forget();
  }
}

void Loader::Include(const IncludeStmt& include, const SourceFile& from) {
  const std::string name(interner_.Name(include.path));
  FoundFile found;
  std::vector<std::string> tried;
  if (!FindInclude(name, from.name(), options_.include_folders, standard_library_, found, tried)) {
    sink_.Error(DiagnosticKind::IncludeNotFound, include.path_span,
                IncludeNotFoundMessage(name, tried, !standard_library_.empty()));
    return;
  }
  for (const Identity& known : identities_) {
    if (known.file.device != found.device || known.file.inode != found.inode) continue;
    // Included already: a second include is nothing, unless the file is still being read.
    const auto open = std::find(open_files_.begin(), open_files_.end(), known.index);
    if (open != open_files_.end()) {
      sink_.Error(DiagnosticKind::IncludeCycle, include.path_span,
                  "'" + name + "' is included while it is being read: " + Chain(known.index));
    }
    return;
  }
  std::optional<SourceFile> file;
  std::string error;
  if (!SourceFile::Read(found.path, limits_.max_file_bytes, file, error)) {
    sink_.Error(DiagnosticKind::IncludeNotFound, include.path_span, error);
    return;
  }
  const std::uint64_t size = file->size();
  if (size != file->text().size() || next_base_ + size + 1 >= 0xFFFFFFFFu) {
    sink_.Error(DiagnosticKind::FileTooLarge, include.path_span,
                "'" + found.path + "' is too large to include (the limit is " +
                    std::to_string(limits_.max_file_bytes) + " bytes, and 4 GiB for all files)");
    return;
  }
  const auto base = static_cast<std::uint32_t>(next_base_);
  next_base_ += size + 1;
  const std::size_t index = result_.files.size();
  result_.included.push_back(std::make_unique<SourceFile>(std::move(*file)));
  result_.files.push_back({result_.included.back().get(), base});
  parents_.push_back(open_files_.back());
  included_at_.push_back(include.span);
  identities_.push_back({found, index});
  open_files_.push_back(index);
  LoadFile(*result_.files[index].file, base);
  open_files_.pop_back();
}

// "scene.scn -> a.scn -> b.scn -> a.scn": the files being read, from the one that is read again.
std::string Loader::Chain(std::size_t again) const {
  std::string chain;
  for (std::size_t file : open_files_) chain += result_.files[file].file->name() + " -> ";
  return chain + result_.files[again].file->name();
}

// A diagnostic in an included file says so, one note per level of inclusion.
void Loader::AddIncludeNotes() {
  if (result_.files.size() == 1) return;
  for (Diagnostic& diagnostic : result_.diagnostics) {
    std::size_t file = 0;
    for (std::size_t i = 1; i < result_.files.size(); ++i) {
      if (result_.files[i].base <= diagnostic.span.begin) file = i;
    }
    while (file != 0) {
      const std::size_t parent = parents_[file];
      const SourceRange& from = result_.files[parent];
      const LineColumn at = from.file->Locate(included_at_[file].begin - from.base);
      diagnostic.notes.push_back(
          {included_at_[file],
           "in the file included from " + from.file->name() + ":" + std::to_string(at.line)});
      file = parent;
    }
  }
}

}  // namespace

LoadResult LoadScene(const SourceFile& source, const Limits& limits, const LoadOptions& options) {
  LoadResult result;
  result.files.push_back({&source, 0});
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
  if (!RunWithStack(stack, [&] { Loader(source, limits, options, result).Run(source); })) {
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
