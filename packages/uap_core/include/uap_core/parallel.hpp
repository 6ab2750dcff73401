// A small fork-based parallel map for batch jobs (scenario generation): each worker process
// computes every jobs-th index and reports one text line per index back through a temporary file,
// with one byte per finished index on a pipe for the progress bar.
#pragma once

#include <functional>
#include <string>
#include <vector>

namespace uap::core {

/// Runs fn(i) for i in [0, total) in `jobs` processes (in-process when jobs <= 1) and returns the
/// lines in index order. `progress(done)` is called in the parent. Throws std::runtime_error when a
/// worker fails (its message is printed on stderr).
std::vector<std::string> parallel_map(int total, int jobs, const std::function<std::string(int)>& fn,
                                      const std::function<void(int)>& progress);

}  // namespace uap::core
