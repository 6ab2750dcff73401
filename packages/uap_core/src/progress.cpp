// The progress bar of long work.
#include "uap_core/progress.hpp"

#include <cmath>
#include <cstdio>
#include <ostream>
#include <unistd.h>

namespace uap::core {

std::string progress_line(int done, int total, double elapsed_s, int width) {
  const double f = total > 0 ? static_cast<double>(done) / total : 1.0;
  const int fill = static_cast<int>(std::round(f * width));
  std::string bar(1, '[');  // appended, not "[" + std::string(...): GCC 12's -Wrestrict false positive
  bar.append(static_cast<std::size_t>(fill), '#');
  bar.append(static_cast<std::size_t>(width - fill), '.');
  bar += ']';
  char buf[160];
  char rate[32] = "";
  if (done > 0 && elapsed_s >= 0.5) {  // a rate over less than half a second says nothing
    const double r = done / elapsed_s;
    std::snprintf(rate, sizeof rate, "  %.*f/s", r < 10.0 ? 2 : 1, r);
  }
  if (done > 0 && done < total) {
    const double eta = elapsed_s / done * (total - done);
    std::snprintf(buf, sizeof buf, " %d/%d %3.0f%%%s  elapsed %.0fs  ETA %.0fs", done, total, 100 * f, rate, elapsed_s,
                  eta);
  } else {
    std::snprintf(buf, sizeof buf, " %d/%d %3.0f%%%s  elapsed %.0fs", done, total, 100 * f, rate, elapsed_s);
  }
  return bar + buf;
}

ProgressBar::ProgressBar(std::ostream* out, int total, std::string label, bool interactive)
    : out_(out), total_(total), label_(std::move(label)), interactive_(interactive), t0_(std::chrono::steady_clock::now()) {}

ProgressBar::ProgressBar(std::ostream* out, int total, std::string label)
    : ProgressBar(out, total, std::move(label), ::isatty(STDERR_FILENO) != 0) {}

void ProgressBar::update(int done, const std::string& detail) {
  if (out_ == nullptr || finished_) return;
  update_at(done, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count(), detail);
}

void ProgressBar::update_at(int done, double el, const std::string& detail) {
  if (out_ == nullptr || finished_) return;
  const std::string line = label_ + ' ' + progress_line(done, total_, el) + (detail.empty() ? "" : "  " + detail);
  if (interactive_) {
    *out_ << "\r" << line << "\033[K" << std::flush;  // erase what a longer line left
    drawn_ = true;
    return;
  }
  const int decile = total_ > 0 ? done * 10 / total_ : 10;
  if (decile == last_decile_ && el - last_line_s_ < kLogInterval_s) return;
  last_decile_ = decile;
  last_line_s_ = el;
  *out_ << line << '\n' << std::flush;
}

void ProgressBar::message(const std::string& line) {
  if (out_ == nullptr) return;
  if (interactive_ && drawn_) *out_ << "\r\033[K";
  drawn_ = false;
  *out_ << line << '\n' << std::flush;
}

void ProgressBar::finish() {
  if (out_ == nullptr || finished_) return;
  finished_ = true;
  if (interactive_ && drawn_) *out_ << '\n' << std::flush;
}

ProgressBar::~ProgressBar() { finish(); }

}  // namespace uap::core
