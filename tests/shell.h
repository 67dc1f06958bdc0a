#pragma once

// What the tests that run the lancer binary through the shell share.
#include <sys/wait.h>

#include <cstdio>
#include <string>

namespace lancer::testing {

struct ShellRun {
  int status = -1;
  std::string output;  // stdout and stderr
};

// Runs `command` with sh, stderr joined to stdout; its exit status (-1 if it did not exit).
inline ShellRun Shell(const std::string& command) {
  ShellRun run;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return run;
  char buffer[4096];
  for (std::size_t n; (n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0;)
    run.output.append(buffer, n);
  const int status = ::pclose(pipe);
  run.status = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return run;
}

}  // namespace lancer::testing
