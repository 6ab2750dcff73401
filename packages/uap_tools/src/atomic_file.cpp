// Atomic output files (DESIGN §10: no partially written output).
#include "atomic_file.hpp"

#include <stdexcept>
#include <string>
#include <unistd.h>

namespace uap::tools {

void write_atomically(const std::filesystem::path& target,
                      const std::function<void(const std::filesystem::path&)>& write) {
  namespace fs = std::filesystem;
  const fs::path dir = target.has_parent_path() ? target.parent_path() : fs::path(".");
  if (!fs::is_directory(dir)) {
    throw std::runtime_error(target.string() + ": output folder '" + dir.string() + "' does not exist");
  }
  std::string name = target.filename().string();
  name.insert(0, 1, '.');
  name += ".tmp" + std::to_string(::getpid());
  const fs::path tmp = dir / name;
  try {
    write(tmp);
    fs::rename(tmp, target);
  } catch (...) {
    std::error_code ec;
    fs::remove(tmp, ec);
    throw;
  }
}

}  // namespace uap::tools
