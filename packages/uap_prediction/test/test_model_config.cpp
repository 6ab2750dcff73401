// parse_model_config: the shipped configs read and round-trip; malformed YAML gives
// std::runtime_error naming the file and the key (inputs found by fuzz_model_config, fuzz/README.md).
#include "uap_prediction/model_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace uap::prediction {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    (void)parse_model_config(yaml, "m.yaml");
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ModelConfig, TheShippedConfigsReadAndRoundTrip) {
  int n = 0;
  for (const auto& e : std::filesystem::directory_iterator(UAP_PREDICTION_CONFIG_DIR "/models")) {
    std::ifstream in(e.path());
    std::stringstream text;
    text << in.rdbuf();
    const ModelConfig c = parse_model_config(text.str(), e.path().string());
    EXPECT_EQ(to_yaml(parse_model_config(to_yaml(c), "back.yaml")), to_yaml(c)) << e.path();
    ++n;
  }
  EXPECT_GT(n, 0);
}

TEST(ModelConfig, KinematicHistoryIsReadWrittenOnlyWhenOnAndTypeChecked) {
  const std::string base = "name: m\nnetwork:\n  features:\n";
  const ModelConfig off = parse_model_config(base + "    history_steps: 30\n", "m.yaml");
  EXPECT_FALSE(off.network.features.kinematics);
  EXPECT_EQ(to_yaml(off).find("kinematics"), std::string::npos);  // the shipped models' files are unchanged
  const ModelConfig on = parse_model_config(base + "    kinematics: true\n", "m.yaml");
  EXPECT_TRUE(on.network.features.kinematics);
  EXPECT_TRUE(parse_model_config(to_yaml(on), "back.yaml").network.features.kinematics);
  const std::string e = error_of(base + "    kinematics: seven\n");
  EXPECT_NE(e.find("m.yaml"), std::string::npos) << e;
  EXPECT_NE(e.find("features.kinematics"), std::string::npos) << e;
}

// "? :" (an empty key at the top level), then a list as a key inside a section: yaml-cpp's "bad
// conversion" without the file or the key before the fix.
TEST(ModelConfig, AKeyThatIsNotANameNamesTheFileAndLine) {
  std::string e = error_of("? :");
  EXPECT_EQ(e.rfind("m.yaml: key '(top level)': line 1: a key that is empty, a list or a map", 0), 0u) << e;
  e = error_of("name: m\nnetwork:\n  ? [a]\n  : 1\n");
  EXPECT_EQ(e.rfind("m.yaml: key 'network': line 3: a key that is empty", 0), 0u) << e;
  e = error_of("name: m\nnetwork:\n  features:\n    ? {a: 1}\n    : 2\n");
  EXPECT_EQ(e.rfind("m.yaml: key 'features': line 4", 0), 0u) << e;
}

}  // namespace
}  // namespace uap::prediction
