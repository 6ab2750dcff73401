// Progress of long work (generation, evaluation, training): a one-line bar with the counts, the
// rate, the elapsed time and an ETA, redrawn in place on a terminal and written as one line per
// tenth (or per 30 s, whichever comes first) elsewhere.
#pragma once

#include <chrono>
#include <iosfwd>
#include <string>

namespace uap::core {

/// A one-line progress bar: "[#####.....] 12/40  30%  3.0/s  elapsed 4s  ETA 9s".
[[nodiscard]] std::string progress_line(int done, int total, double elapsed_s, int width = 30);

/// Progress of long work on a stream: on a terminal one bar redrawn in place ("\r"); elsewhere (CI
/// logs, pipes) one full line per tenth of the work, and one more whenever kLogInterval_s passed
/// without one, so logs stay readable and a slow run still shows it is alive.
class ProgressBar {
 public:
  /// `out` may be null (silent). `interactive`: redraw in place; default: whether stderr is a terminal.
  ProgressBar(std::ostream* out, int total, std::string label, bool interactive);
  ProgressBar(std::ostream* out, int total, std::string label);
  static constexpr double kLogInterval_s = 30.0;
  /// `detail` (optional) follows the bar on its line, e.g. a training loss.
  void update(int done, const std::string& detail = {});
  /// update() at a given elapsed time (what update() passes from its clock; tests pass their own).
  void update_at(int done, double elapsed_s, const std::string& detail = {});
  /// A line of its own (e.g. "model x: done") that the bar does not overwrite; the next update
  /// draws the bar again below it.
  void message(const std::string& line);
  /// Ends the bar's line (interactive) once.
  void finish();
  ~ProgressBar();
  ProgressBar(const ProgressBar&) = delete;
  ProgressBar& operator=(const ProgressBar&) = delete;

 private:
  std::ostream* out_;
  int total_;
  std::string label_;
  bool interactive_;
  int last_decile_ = -1;
  double last_line_s_ = 0.0;
  bool finished_ = false;
  bool drawn_ = false;  // a bar is on the current line (interactive)
  std::chrono::steady_clock::time_point t0_;
};

}  // namespace uap::core
