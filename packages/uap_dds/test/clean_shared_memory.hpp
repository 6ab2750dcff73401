// The DDS test programs' cleanup: the Fast DDS shared-memory files of the participants a program
// created (in process; those of killed nodes launch() cleans) go once its tests are done.
#pragma once

#include "uap_dds/launch.hpp"

#include <gtest/gtest.h>

namespace uap::dds::test {

class CleanSharedMemory : public ::testing::Environment {
 public:
  void TearDown() override { (void)clean_shared_memory(); }
};

/// Registered once per program, however many of its files include this.
inline const auto* const kCleanSharedMemory = ::testing::AddGlobalTestEnvironment(new CleanSharedMemory);

}  // namespace uap::dds::test
