// Fork-based worker processes for batch jobs (scenario generation, evaluation): each worker
// reports its output through a temporary file and one byte per finished unit on a pipe for the
// progress bar; a parallel map on top.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace uap::core {

/// Runs `work(j, tick)` for j in [0, jobs) in `jobs` forked worker processes and returns each
/// worker's output string, in worker order. A worker calls `tick()` once per finished unit of work;
/// the parent calls `progress(done)` with the running count (first with 0). The outputs travel
/// through a temporary folder, removed afterwards. Throws std::runtime_error naming `what` when a
/// worker fails (its message is printed on stderr).
std::vector<std::string> run_workers(int jobs, const std::function<std::string(int, const std::function<void()>&)>& work,
                                     const std::function<void(int)>& progress, const std::string& what);

/// Runs fn(i) for i in [0, total) in `jobs` processes (in-process when jobs <= 1) and returns the
/// lines in index order. `progress(done)` is called in the parent. Throws std::runtime_error when a
/// worker fails (its message is printed on stderr).
std::vector<std::string> parallel_map(int total, int jobs, const std::function<std::string(int)>& fn,
                                      const std::function<void(int)>& progress);

}  // namespace uap::core
