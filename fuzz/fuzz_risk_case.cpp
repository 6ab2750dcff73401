// libFuzzer target: risk-case JSON bytes -> what `uap risk --json` does (nlohmann::json::parse,
// then uap::risk::evaluate_case: parse_risk_case's validation and every risk model). The error
// paths are the ones cmd_risk.cpp handles: json's parse / out-of-range errors and the case's
// std::invalid_argument naming the JSON path. Anything else is a bug.
#include "uap_risk/risk_case.hpp"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <cstdint>
#include <stdexcept>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  nlohmann::json input;
  try {
    input = nlohmann::json::parse(data, data + size);
  } catch (const nlohmann::json::exception&) {
    return 0;  // not JSON: cmd_risk reports "not valid JSON"
  }
  try {
    const nlohmann::json report = uap::risk::evaluate_case(input);
    (void)report.dump();
  } catch (const std::invalid_argument&) {
    // the documented error path: "<json path>: <problem>"
  }
  return 0;
}
