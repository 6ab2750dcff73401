// Where uap_sim's default config files are found at run time.
#pragma once

#include <filesystem>
#include <string>

namespace uap::sim {

/// `$UAP_SIM_CONFIG_DIR/<name>`, else the installed `share/uap_sim/config/<name>`, else the source
/// tree's `config/<name>`; the first that exists. Throws std::runtime_error listing what was tried.
[[nodiscard]] std::filesystem::path default_config_path(const std::string& name);

/// The repository root the package was built from (for scenarios/experiments defaults).
[[nodiscard]] std::filesystem::path source_repo_root();

}  // namespace uap::sim
