// libFuzzer target: CommonRoad XML bytes -> uap::scenario::read_scenario_string. Bad input must end
// in ScenarioError (the reader's documented error); anything else (another exception, a crash,
// a sanitizer report, a leak, more than a second, a message without the file's name) is a bug.
#include "uap_scenario/io.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <string>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string xml(reinterpret_cast<const char*>(data), size);
  try {
    const uap::scenario::Scenario scenario = uap::scenario::read_scenario_string(xml, "fuzz.xml");
    (void)scenario;
  } catch (const uap::scenario::ScenarioError& e) {
    // the documented error path: a message naming the file, element and problem
    if (std::string(e.what()).rfind("fuzz.xml: ", 0) != 0) {
      std::fprintf(stderr, "error message that does not start with the file's name: %s\n", e.what());
      std::abort();
    }
  }
  return 0;
}
