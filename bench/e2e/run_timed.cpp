// run_timed OUT COMMAND ARGS...: runs COMMAND (stdin, stdout and stderr as given) and writes
// to OUT "wall_seconds peak_rss_kib": the time from just before fork to the end of wait4, to
// the microsecond, and the child's maximum resident set (wait4's rusage, in KiB as
// /usr/bin/time %M gives it). scripts/bench.sh times both renderers with it: /usr/bin/time
// rounds the wall to 10 ms, a twentieth of a 0.2 s render. Exits with the command's status.
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

int main(int argc, char** argv) {
  if (argc < 3) {
    std::fprintf(stderr, "usage: run_timed OUT COMMAND [ARGS...]\n");
    return 2;
  }
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) {
    std::perror("run_timed: fork");
    return 2;
  }
  if (pid == 0) {
    execvp(argv[2], argv + 2);
    std::fprintf(stderr, "run_timed: cannot run '%s': %s\n", argv[2], std::strerror(errno));
    _exit(127);
  }
  int status = 0;
  rusage usage{};
  while (wait4(pid, &status, 0, &usage) < 0) {
    if (errno != EINTR) {
      std::perror("run_timed: wait4");
      return 2;
    }
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::FILE* out = std::fopen(argv[1], "w");
  if (out == nullptr || std::fprintf(out, "%.6f %ld\n", wall, usage.ru_maxrss) < 0 ||
      std::fclose(out) != 0) {
    std::perror("run_timed: writing the result");
    return 2;
  }
  if (WIFEXITED(status)) return WEXITSTATUS(status);
  return 128 + (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
}
