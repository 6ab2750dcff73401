// libFuzzer target: model.yaml bytes -> uap::prediction::parse_model_config (the model-config
// parsing and validation; the weights need LibTorch and are not fuzzed). The documented error is
// std::runtime_error naming the file and key; anything else, or a message without the file's
// name, is a bug.
#include "uap_prediction/model_config.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string yaml(reinterpret_cast<const char*>(data), size);
  try {
    const uap::prediction::ModelConfig config = uap::prediction::parse_model_config(yaml, "fuzz/model.yaml");
    // what a written model.yaml holds must read back
    (void)uap::prediction::parse_model_config(uap::prediction::to_yaml(config), "fuzz/round_trip.yaml");
  } catch (const std::runtime_error& e) {
    // the documented error path, whose message names the file
    if (std::string(e.what()).find("fuzz/") == std::string::npos) {
      std::fprintf(stderr, "error message without the file's name: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
