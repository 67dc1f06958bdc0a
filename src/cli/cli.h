#pragma once

#include <string>
#include <vector>

#include "lang/diagnostic.h"
#include "lang/limits.h"
#include "lang/load_scene.h"

namespace lancer::cli {

// Exit codes, documented in README.md.
inline constexpr int kExitOk = 0;
inline constexpr int kExitSceneError = 1;
inline constexpr int kExitUsage = 2;     // bad options, unreadable input, unwritable output
inline constexpr int kExitLostRank = 3;  // a rank of a distributed render was lost

// Entry point of the `lancer` binary.
int Main(int argc, char** argv);

// Options shared by the commands that read scenes.
struct FrontEndOptions {
  lang::Limits limits;
  lang::ColorMode color = lang::ColorMode::Auto;
  bool json = false;
  bool warnings_as_errors = false;  // --warnings=error
  lang::LoadOptions load;           // -I folders, --set parameters
};

// LoadScene with the options: under --warnings=error a warning is an error (and no scene).
lang::LoadResult Load(const lang::SourceFile& source, const FrontEndOptions& options);

// Prints the diagnostics of one file to stderr (text) or appends them to `json`.
void PrintDiagnostics(const lang::LoadResult& result, const FrontEndOptions& options);

// The commands: each takes the arguments after its name.
int CheckCommand(const std::vector<std::string>& arguments);
int RenderCommand(const std::vector<std::string>& arguments);
int FmtCommand(const std::vector<std::string>& arguments);
int LspCommand(const std::vector<std::string>& arguments);
int WatchCommand(const std::vector<std::string>& arguments);

}  // namespace lancer::cli
