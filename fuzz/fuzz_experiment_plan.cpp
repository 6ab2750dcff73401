// libFuzzer target: experiment-plan YAML bytes -> uap::experiments::load_experiment_plan, then
// experiment_cells. The loader reads files only (and resolves `base:` and `methods_file:` against
// the plan's folder), so each input is written to fuzz_plan.yaml in a folder on tmpfs that also
// holds the shipped scenarios/experiments/*.yaml (what a plan's base and methods file name).
// Documented errors: std::invalid_argument naming the plan (and std::runtime_error of the methods
// file it names); anything else, or a message that names no file, is a bug.
#include "tmpfs_folder.hpp"
#include "uap_experiments/experiments.hpp"

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <stdexcept>
#include <string>

namespace {

namespace fs = std::filesystem;

fs::path make_folder() {
  const fs::path dir = uap::fuzz::tmpfs_folder("uap_fuzz_experiment_plan_");
  for (const auto& e : fs::directory_iterator(fs::path(UAP_FUZZ_REPO_ROOT) / "scenarios" / "experiments")) {
    if (e.path().extension() == ".yaml") fs::copy_file(e.path(), dir / e.path().filename(), fs::copy_options::overwrite_existing);
  }
  return dir;
}

const fs::path& folder() {
  // Never destroyed: the atexit handler runs after the statics' destructors.
  static const fs::path* const dir = [] {
    const auto* d = new fs::path(make_folder());
    std::atexit([] { fs::remove_all(folder()); });
    return d;
  }();
  return *dir;
}

void check_names_a_file(const std::exception& e) {
  const std::string what = e.what();
  if (what.find(folder().string()) == std::string::npos && what.rfind('/', 0) != 0) {
    std::fprintf(stderr, "error message that names no file: %s\n", e.what());
    std::abort();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const fs::path file = folder() / "fuzz_plan.yaml";
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    const uap::experiments::ExperimentPlan plan = uap::experiments::load_experiment_plan(file);
    (void)uap::experiments::experiment_cells(plan);
  } catch (const std::invalid_argument& e) {
    check_names_a_file(e);
  } catch (const std::runtime_error& e) {
    check_names_a_file(e);
  }
  return 0;
}
