// MethodRegistry::load: the shipped methods file reads, and malformed files give std::runtime_error
// naming the file, the method and the problem (inputs found by fuzz_method_file, fuzz/README.md).
#include "uap_sim/methods.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace uap::sim {
namespace {

std::filesystem::path write_file(const std::string& name, const std::string& text) {
  const auto dir = std::filesystem::temp_directory_path() / ("uap_test_methods_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto file = dir / name;
  std::ofstream(file, std::ios::binary) << text;
  return file;
}

std::string error_of(const std::filesystem::path& file) {
  try {
    (void)MethodRegistry::load(file);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(MethodFile, TheShippedFileReads) {
  const MethodRegistry r = MethodRegistry::load(std::filesystem::path(UAP_REPO_ROOT) / "scenarios/experiments/methods.yaml");
  EXPECT_EQ(r.spec("cv").predictor, "cv");
}

// A file of one word ("u"): yaml-cpp's "operator[] call on a scalar", without the file.
TEST(MethodFile, PlainTextNamesTheFile) {
  const auto file = write_file("plain.yaml", "u");
  const std::string e = error_of(file);
  EXPECT_EQ(e.rfind(file.string() + ": the top level is plain text", 0), 0u) << e;
}

// An empty key ("? :"), then a list as a key: yaml-cpp's "bad conversion", without file or method.
TEST(MethodFile, AKeyThatIsNotANameNamesTheFileMethodAndLine) {
  const auto empty = write_file("empty_key.yaml", "methods:\n ? :");
  std::string e = error_of(empty);
  EXPECT_EQ(e.rfind(empty.string() + ": methods: line 2: a key that is empty, a list or a map", 0), 0u) << e;

  const auto list = write_file("list_key.yaml", "methods:\n  cv:\n    predictor: cv\n    ? [a, b]\n    : 1\n");
  e = error_of(list);
  EXPECT_EQ(e.rfind(list.string() + ": method 'cv': line 4: a key that is empty", 0), 0u) << e;
}

// A misspelt key (`risc:` for `risk:`) was taken as a factory parameter and the method ran without
// a risk model. Now only MethodSpec's fields and the declared parameter keys are accepted.
TEST(MethodFile, AMisspeltKeyIsRefusedWithTheKnownOnes) {
  const auto file = write_file("misspelt.yaml", "methods:\n  cv:\n    predictor: cv\n    risc: sau\n");
  const std::string e = error_of(file);
  EXPECT_EQ(e.rfind(file.string() + ": method 'cv': key 'risc': unknown key (known: planner, planner_fixed, predictor, risk,", 0),
            0u)
      << e;
  EXPECT_NE(e.find("planner_config"), std::string::npos) << e;
  // A key declared by a factory registered elsewhere is accepted.
  register_method_parameter("risc");
  EXPECT_EQ(error_of(file), "");
  // The shipped methods file uses only known keys.
  EXPECT_NO_THROW((void)MethodRegistry::load(std::filesystem::path(UAP_REPO_ROOT) / "scenarios/experiments/methods.yaml"));
}

}  // namespace
}  // namespace uap::sim
