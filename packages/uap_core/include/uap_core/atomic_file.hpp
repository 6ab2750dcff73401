// Atomic output files (DESIGN §10: no partially written output): a temporary file in the target's
// folder, renamed onto the target only when complete.
#pragma once

#include <filesystem>
#include <functional>
#include <string_view>

namespace uap::core {

/// Writes `content` to `file` atomically. Throws std::runtime_error naming the file and the system
/// error; on failure nothing is left behind and an existing `file` is untouched.
void write_file_atomically(const std::filesystem::path& file, std::string_view content);

/// For writers that need a path of their own (cairo, other libraries): `write(tmp)` fills the
/// temporary file, which is then renamed onto `file`. Exceptions from `write` propagate after the
/// temporary file is removed.
void write_file_atomically(const std::filesystem::path& file,
                           const std::function<void(const std::filesystem::path& tmp)>& write);

}  // namespace uap::core
