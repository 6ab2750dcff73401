// Writing output files atomically: a temporary file beside the target, renamed on success.
#pragma once

#include <filesystem>
#include <functional>

namespace uap::tools {

/// Calls `write(tmp)` with a temporary path in the target's folder, then renames it onto `target`.
/// On any exception the temporary file is removed and the exception propagates: no half-written
/// output is ever left at `target`.
void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write);

}  // namespace uap::tools
