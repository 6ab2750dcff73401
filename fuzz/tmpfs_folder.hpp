// The per-process folder on tmpfs the file-reading harnesses write their input to. A run that ends
// on a finding leaves through _Exit (no atexit), so each start removes the folders of processes
// that are gone.
#pragma once

#include <signal.h>
#include <unistd.h>

#include <cerrno>
#include <filesystem>
#include <string>

namespace uap::fuzz {

inline std::filesystem::path tmpfs_folder(const std::string& prefix) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::path shm("/dev/shm");
  const fs::path root = fs::is_directory(shm, ec) ? shm : fs::temp_directory_path();
  for (const auto& e : fs::directory_iterator(root, ec)) {
    const std::string name = e.path().filename().string();
    if (name.rfind(prefix, 0) != 0) continue;
    try {
      const int pid = std::stoi(name.substr(prefix.size()));
      if (::kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(e.path(), ec);
    } catch (const std::exception&) {
      // not one of ours
    }
  }
  const fs::path dir = root / (prefix + std::to_string(::getpid()));
  fs::create_directories(dir);
  return dir;
}

}  // namespace uap::fuzz
