// Run-time lookup of uap_sim's default config files.
#include "uap_sim/config_paths.hpp"

#include <cstdlib>
#include <stdexcept>
#include <vector>

namespace uap::sim {

std::filesystem::path default_config_path(const std::string& name) {
  std::vector<std::filesystem::path> tried;
  if (const char* env = std::getenv("UAP_SIM_CONFIG_DIR"); env != nullptr && *env != '\0') {
    tried.emplace_back(std::filesystem::path(env) / name);
  }
  tried.emplace_back(std::filesystem::path(UAP_SIM_INSTALL_SHARE) / "config" / name);
  tried.emplace_back(std::filesystem::path(UAP_SIM_SOURCE_DIR) / "config" / name);
  for (const auto& p : tried) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(p, ec)) return p;
  }
  std::string msg = "uap_sim: config file ";
  msg += name;
  msg += " not found; tried:";
  for (const auto& p : tried) {
    msg += ' ';
    msg += p.string();
  }
  throw std::runtime_error(msg);
}

std::filesystem::path source_repo_root() { return std::filesystem::path(UAP_REPO_ROOT); }

}  // namespace uap::sim
