// Fuzzes the whole front end — lex, parse, check, evaluate — with small limits, so that every
// input ends quickly; any crash, sanitizer report, hang or blow-up is a bug.
#include <cstddef>
#include <cstdint>
#include <string>

#include "fuzz_limits.h"
#include "lang/load_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const lancer::lang::Limits limits = lancer::fuzz::SmallLimits();
  const lancer::lang::SourceFile source("fuzz.scn",
                                        std::string(reinterpret_cast<const char*>(data), size));
  const lancer::lang::LoadResult result = lancer::lang::LoadScene(source, limits);
  // Printing is part of the contract too: every span must be printable.
  const std::string text = lancer::lang::RenderText(source, result.diagnostics, /*color=*/true);
  std::string json;
  bool first = true;
  lancer::lang::AppendJson(source, result.diagnostics, json, first);
  return 0;
}
