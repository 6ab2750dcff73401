// The progress bar of long work: the line's counts and ETA, one line per tenth in logs, in-place
// redraws on a terminal.
#include "uap_core/progress.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <sstream>
#include <string>

namespace {

using namespace uap;

TEST(Progress, LineHasCountsAndEta) {
  const auto l = core::progress_line(10, 40, 5.0);
  EXPECT_NE(l.find("10/40"), std::string::npos);
  EXPECT_NE(l.find("ETA 15s"), std::string::npos);
}

TEST(Progress, LogModePrintsOneLinePerTenthAndNoCarriageReturn) {
  std::ostringstream out;
  {
    core::ProgressBar bar(&out, 200, "work", false);
    for (int i = 0; i <= 200; ++i) bar.update(i);
  }
  const std::string s = out.str();
  EXPECT_EQ(s.find('\r'), std::string::npos);
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 11);  // 0 %, 10 %, ..., 100 %
  EXPECT_NE(s.find("work [##############################] 200/200"), std::string::npos);
}

TEST(Progress, TerminalModeRedrawsInPlace) {
  std::ostringstream out;
  core::ProgressBar bar(&out, 3, "work", true);
  for (int i = 0; i <= 3; ++i) bar.update(i);
  bar.finish();
  const std::string s = out.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\r'), 4);
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1);
}

}  // namespace
