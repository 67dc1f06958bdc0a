#include "dist/launch.h"

#include <charconv>
#include <cstdlib>
#include <cstring>

namespace lancer::dist {
namespace {

// The value of an environment variable holding a number >= 0, or -1.
int EnvironmentNumber(const char* name) {
  const char* text = std::getenv(name);
  if (text == nullptr) return -1;
  int value = -1;
  const auto [end, error] = std::from_chars(text, text + std::strlen(text), value);
  return error == std::errc() && *end == 0 && value >= 0 ? value : -1;
}

}  // namespace

Launch DetectLaunch() {
  static const char* const kVariables[][2] = {{"OMPI_COMM_WORLD_RANK", "OMPI_COMM_WORLD_SIZE"},
                                              {"PMI_RANK", "PMI_SIZE"},
                                              {"PMIX_RANK", "OMPI_UNIVERSE_SIZE"},
                                              {"SLURM_PROCID", "SLURM_NTASKS"}};
  for (const auto& [rank_name, size_name] : kVariables) {
    const int rank = EnvironmentNumber(rank_name), size = EnvironmentNumber(size_name);
    if (rank >= 0 && size > rank) return {rank, size};
  }
  return {};
}

bool BuiltWithMpi() { return LANCER_HAVE_MPI != 0; }

std::string WithoutMpiMessage(int size, const std::string& why) {
  const std::string what = why.empty() ? "this lancer was built without MPI (CMake option "
                                         "LANCER_MPI, Debian libopenmpi-dev)"
                                       : why;
  return "lancer render: started as " + std::to_string(size) + " ranks, but " + what +
         ": rank 0 renders everything alone, the other ranks exit";
}

}  // namespace lancer::dist
