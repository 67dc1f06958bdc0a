#include <cstdio>

#include "cli/cli.h"

namespace lancer::cli {

int RenderCommand(const std::vector<std::string>&) {
  std::fprintf(stderr, "lancer render: not built yet\n");
  return kExitUsage;
}

}  // namespace lancer::cli
