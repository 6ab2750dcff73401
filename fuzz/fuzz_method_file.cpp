// libFuzzer target: methods.yaml bytes -> uap::sim::MethodRegistry::load, then every method's
// spec by name. load reads a file only, so each input goes to one file on tmpfs (/dev/shm when
// present). The documented error is std::runtime_error naming the file (spec: invalid_argument);
// anything else, or a message without the file's name, is a bug.
#include "tmpfs_folder.hpp"
#include "uap_sim/methods.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace {

const std::filesystem::path& file() {
  // Never destroyed: the atexit handler runs after the statics' destructors.
  static const std::filesystem::path* const f = [] {
    const auto* p = new std::filesystem::path(uap::fuzz::tmpfs_folder("uap_fuzz_method_file_") / "methods.yaml");
    std::atexit([] { std::filesystem::remove_all(file().parent_path()); });
    return p;
  }();
  return *f;
}

void check_names_file(const std::exception& e) {
  if (std::string(e.what()).find(file().string()) == std::string::npos) {
    std::fprintf(stderr, "error message without the file's name: %s\n", e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  {
    std::ofstream out(file(), std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const uap::sim::MethodRegistry registry = uap::sim::MethodRegistry::load(file());
    for (const std::string& name : registry.names()) (void)registry.spec(name);
    try {
      (void)registry.spec("no such method");
    } catch (const std::invalid_argument& e) {
      check_names_file(e);
    }
  } catch (const std::runtime_error& e) {
    check_names_file(e);
  }
  return 0;
}
