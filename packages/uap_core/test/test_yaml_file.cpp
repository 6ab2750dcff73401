// load_yaml_file / load_yaml_map: every bad file gives std::runtime_error naming the file.
#include "uap_core/yaml_file.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace uap::core {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("uap_test_yaml_file_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string error_of(const std::filesystem::path& file) {
  try {
    (void)load_yaml_map(file, "methods", "methods");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(YamlFile, MapIsRead) {
  const auto file = write_file("ok.yaml", "methods:\n  cv: {planner: sampling}\n");
  EXPECT_TRUE(load_yaml_map(file, "methods", "methods")["cv"].IsMap());
}

// Found by fuzz_method_file (fuzz/README.md): a file holding one word ("u") made yaml-cpp's
// operator[] throw "operator[] call on a scalar" without the file's name.
TEST(YamlFile, PlainTextTopLevelNamesTheFile) {
  const auto file = write_file("plain.yaml", "u");
  const std::string e = error_of(file);
  EXPECT_NE(e.find(file.string()), std::string::npos) << e;
  EXPECT_NE(e.find("the top level is plain text, not a map with 'methods'"), std::string::npos) << e;
}

TEST(YamlFile, ListTopLevelNamesTheFile) {
  const auto file = write_file("list.yaml", "- a\n- b\n");
  const std::string e = error_of(file);
  EXPECT_NE(e.find(file.string()), std::string::npos) << e;
  EXPECT_NE(e.find("a list, not a map"), std::string::npos) << e;
}

TEST(YamlFile, MissingKeyAndBrokenYamlNameTheFile) {
  EXPECT_NE(error_of(write_file("other.yaml", "presets: {}\n")).find("no 'methods' map"), std::string::npos);
  const auto broken = write_file("broken.yaml", "methods: [\n");
  const std::string e = error_of(broken);
  EXPECT_NE(e.find(broken.string() + ": cannot read methods"), std::string::npos) << e;
}

// Found by fuzz_experiment_plan: a folder (an empty `methods_file` or `base`) reached yaml-cpp,
// whose read threw libstdc++'s bare "basic_filebuf::underflow error reading the file".
TEST(YamlFile, AFolderNamesTheFile) {
  const auto dir = write_file("x.yaml", "").parent_path();
  try {
    (void)load_yaml_file(dir, "methods");
    ADD_FAILURE() << "a folder was read";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(std::string(e.what()), dir.string() + ": cannot read methods: is a folder, not a YAML file");
  }
}

}  // namespace
}  // namespace uap::core
