// Atomic output: complete files or nothing.
#include "uap_core/atomic_file.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <stdexcept>
#include <unistd.h>

namespace fs = std::filesystem;

namespace {
fs::path fresh_dir() {
  const fs::path d = fs::temp_directory_path() / ("uap_atomic_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}
std::string slurp(const fs::path& p) {
  std::ifstream f(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(f), {}};
}
}  // namespace

TEST(AtomicFile, WritesAndReplaces) {
  const fs::path d = fresh_dir();
  uap::core::write_file_atomically(d / "a.txt", "first");
  uap::core::write_file_atomically(d / "a.txt", "second");
  EXPECT_EQ(slurp(d / "a.txt"), "second");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator{}), 1) << "temporary file left";
  EXPECT_EQ(fs::status(d / "a.txt").permissions() & fs::perms::others_read, fs::perms::others_read);
  fs::remove_all(d);
}

TEST(AtomicFile, MissingFolderNamesTheFile) {
  const fs::path d = fresh_dir();
  try {
    uap::core::write_file_atomically(d / "nope" / "b.txt", "x");
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("b.txt"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST(AtomicFile, FailingWriterLeavesTheOldFileAndNoTemporary) {
  const fs::path d = fresh_dir();
  uap::core::write_file_atomically(d / "c.txt", "old");
  EXPECT_THROW(uap::core::write_file_atomically(d / "c.txt",
                                                [](const fs::path& tmp) {
                                                  std::ofstream(tmp) << "half";
                                                  throw std::runtime_error("writer failed");
                                                }),
               std::runtime_error);
  EXPECT_EQ(slurp(d / "c.txt"), "old");
  EXPECT_EQ(std::distance(fs::directory_iterator(d), fs::directory_iterator{}), 1);
  fs::remove_all(d);
}
