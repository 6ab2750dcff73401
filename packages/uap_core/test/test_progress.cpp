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

TEST(Progress, LogModeAlsoPrintsAfterThirtySecondsWithoutALine) {
  std::ostringstream out;
  core::ProgressBar bar(&out, 1000, "work", false);
  bar.update_at(0, 0.0);    // 0 %
  bar.update_at(5, 10.0);   // same tenth, 10 s: nothing
  bar.update_at(6, 31.0);   // same tenth, 31 s since the last line: a line
  bar.update_at(7, 40.0);   // 9 s later: nothing
  bar.update_at(100, 45.0); // a new tenth: a line
  const std::string s = out.str();
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 3) << s;
  EXPECT_NE(s.find("6/1000"), std::string::npos) << s;
  EXPECT_NE(s.find("100/1000"), std::string::npos) << s;
  EXPECT_EQ(s.find("5/1000"), std::string::npos) << s;
}

TEST(Progress, LineHasTheRate) {
  EXPECT_NE(core::progress_line(10, 40, 5.0).find("2.00/s"), std::string::npos) << core::progress_line(10, 40, 5.0);
  EXPECT_NE(core::progress_line(300, 400, 10.0).find("30.0/s"), std::string::npos);
  EXPECT_EQ(core::progress_line(0, 40, 0.0).find("/s"), std::string::npos);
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

TEST(Progress, DetailFollowsTheBarAndMessagesKeepTheirOwnLine) {
  std::ostringstream log;
  core::ProgressBar off(&log, 10, "train", false);
  off.update_at(5, 1.0, "loss 0.25");
  off.message("model a: done");
  off.update_at(10, 2.0, "loss 0.125");
  EXPECT_EQ(log.str(),
            "train " + core::progress_line(5, 10, 1.0) + "  loss 0.25\nmodel a: done\ntrain " +
                core::progress_line(10, 10, 2.0) + "  loss 0.125\n");

  std::ostringstream tty;
  core::ProgressBar on(&tty, 10, "train", true);
  on.update_at(5, 1.0, "loss 0.25");
  on.message("model a: done");  // erases the bar's line first
  on.finish();                  // nothing drawn since the message: no empty line
  const std::string s = tty.str();
  EXPECT_NE(s.find("\r\033[Kmodel a: done\n"), std::string::npos) << s;
  EXPECT_EQ(std::count(s.begin(), s.end(), '\n'), 1) << s;
}

}  // namespace
