#pragma once
// Console output of a run: lines go to stdout and log.txt; a progress line
// with ETA goes to stderr only when stderr is a terminal.
#include <chrono>
#include <fstream>
#include <string>

namespace sandfish::run {

class Console {
 public:
  explicit Console(bool quiet = false);
  // Start mirroring lines into a log file (appends).
  void open_log(const std::string& path);
  void line(const std::string& text);
  // Progress for a run of `total` simulated seconds; rate-limited to 2 Hz.
  void progress(double t, double total, std::uint64_t steps);
  void clear_progress();
  bool is_tty() const { return tty_; }

 private:
  bool quiet_, tty_;
  std::ofstream log_;
  std::chrono::steady_clock::time_point start_, last_;
  bool shown_ = false;
};

// Catch SIGINT/SIGTERM: the run loop polls interrupted() and stops cleanly.
void install_signal_handlers();
bool interrupted();
void reset_interrupt();
// Ask the run loop to stop (tests use this to exercise the Ctrl-C path).
void request_interrupt();

}  // namespace sandfish::run
