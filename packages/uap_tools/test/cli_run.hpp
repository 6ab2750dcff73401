// Runs the `uap` binary under test (UAP_BINARY) with a shell command line and collects its output
// and exit status: the harness of the end-to-end CLI tests.
#pragma once

#include <array>
#include <cstdio>
#include <string>
#include <sys/wait.h>

namespace uap::tools::testing {

struct CliRun {
  int status = -1;  ///< exit status, -1 when it did not exit normally
  std::string out;  ///< stdout, and stderr too unless left out
};

/// `uap ARGS`; with_stderr = false drops stderr (e.g. to parse JSON from stdout alone).
inline CliRun run(const std::string& args, bool with_stderr = true) {
  const std::string cmd = std::string(UAP_BINARY) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  CliRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  std::array<char, 4096> buf{};
  std::size_t n = 0;
  while ((n = fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  const int st = pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  return r;
}

}  // namespace uap::tools::testing
