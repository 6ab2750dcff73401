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
  std::string bar = "[" + std::string(static_cast<std::size_t>(fill), '#') +
                    std::string(static_cast<std::size_t>(width - fill), '.') + "]";
  char buf[160];
  char rate[32] = "";
  if (done > 0 && elapsed_s > 0.0) {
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

void ProgressBar::update(int done) {
  if (out_ == nullptr || finished_) return;
  update_at(done, std::chrono::duration<double>(std::chrono::steady_clock::now() - t0_).count());
}

void ProgressBar::update_at(int done, double el) {
  if (out_ == nullptr || finished_) return;
  if (interactive_) {
    *out_ << "\r" << label_ << ' ' << progress_line(done, total_, el) << std::flush;
    return;
  }
  const int decile = total_ > 0 ? done * 10 / total_ : 10;
  if (decile == last_decile_ && el - last_line_s_ < kLogInterval_s) return;
  last_decile_ = decile;
  last_line_s_ = el;
  *out_ << label_ << ' ' << progress_line(done, total_, el) << '\n' << std::flush;
}

void ProgressBar::finish() {
  if (out_ == nullptr || finished_) return;
  finished_ = true;
  if (interactive_) *out_ << '\n' << std::flush;
}

ProgressBar::~ProgressBar() { finish(); }

}  // namespace uap::core
