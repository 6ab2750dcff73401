// The project's one way to open a YAML config file: parse errors become std::runtime_error naming
// the file and what was being read. Header-only, and the one uap_core header that needs yaml-cpp:
// include it only from packages that link yaml-cpp (uap_core itself does not).
#pragma once

#include <yaml-cpp/yaml.h>

#include <filesystem>
#include <ios>
#include <stdexcept>
#include <string>

namespace uap::core {

/// The parsed file. Throws std::runtime_error "<file>: cannot read[ <what>]: <parser message>".
[[nodiscard]] inline YAML::Node load_yaml_file(const std::filesystem::path& file, const std::string& what) {
  const std::string reading = file.string() + ": cannot read" + (what.empty() ? "" : " " + what) + ": ";
  std::error_code ec;
  // A folder opens as a stream whose first read fails with libstdc++'s bare
  // "basic_filebuf::underflow error reading the file: Is a directory" (found by fuzzing).
  if (std::filesystem::is_directory(file, ec)) throw std::runtime_error(reading + "is a folder, not a YAML file");
  try {
    return YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw std::runtime_error(reading + e.what());
  } catch (const std::ios_base::failure& e) {
    throw std::runtime_error(reading + e.what());
  }
}

/// The file's top-level `key`, which must be a map. Throws std::runtime_error as load_yaml_file, or
/// "<file>: no '<key>' map", or "<file>: the top level is ..., not a map with '<key>'".
[[nodiscard]] inline YAML::Node load_yaml_map(const std::filesystem::path& file, const std::string& key,
                                              const std::string& what) {
  const YAML::Node root = load_yaml_file(file, what);
  // yaml-cpp's operator[] on a scalar or a list throws its own message, without the file (fuzzing).
  if (root.IsScalar() || root.IsSequence()) {
    throw std::runtime_error(file.string() + ": the top level is " + (root.IsScalar() ? "plain text" : "a list") +
                             ", not a map with '" + key + "'" + (what.empty() ? "" : " (" + what + ")"));
  }
  YAML::Node map = root[key];
  if (!map || !map.IsMap()) throw std::runtime_error(file.string() + ": no '" + key + "' map");
  return map;
}

}  // namespace uap::core
