// The sample's library links, its include folder and the test's definitions reach the test.
#include "uap_sample/sample.hpp"

#include <gtest/gtest.h>

TEST(Sample, LibraryAndDefinitionsReachTheTest) { EXPECT_EQ(uap::sample::answer(), UAP_SAMPLE_ANSWER); }
