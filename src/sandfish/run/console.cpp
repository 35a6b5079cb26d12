#include "sandfish/run/console.hpp"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>

namespace sandfish::run {

Console::Console(bool quiet)
    : quiet_(quiet),
      tty_(isatty(STDERR_FILENO) != 0),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Console::open_log(const std::string& path) { log_.open(path, std::ios::app); }

void Console::line(const std::string& text) {
  clear_progress();
  if (!quiet_) std::fprintf(stdout, "%s\n", text.c_str());
  std::fflush(stdout);
  if (log_) {
    log_ << text << '\n';
    log_.flush();
  }
}

void Console::progress(double t, double total, std::uint64_t steps) {
  if (!tty_ || quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(500)) return;
  last_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double frac = total > 0 ? std::min(1.0, t / total) : 0;
  const double eta = frac > 0 ? wall * (1 - frac) / frac : 0;
  const int e = static_cast<int>(eta);
  std::fprintf(stderr, "\r[%5.1f%%] t = %.4g / %.4g s  %8.0f steps/s  ETA %d:%02d:%02d   ",
               100 * frac, t, total, wall > 0 ? steps / wall : 0.0, e / 3600, e / 60 % 60, e % 60);
  std::fflush(stderr);
  shown_ = true;
}

void Console::clear_progress() {
  if (!shown_) return;
  std::fprintf(stderr, "\r%80s\r", "");
  std::fflush(stderr);
  shown_ = false;
}

namespace {
std::atomic<bool> g_interrupted{false};
extern "C" void on_signal(int) { g_interrupted.store(true); }
}  // namespace

void install_signal_handlers() {
  std::signal(SIGINT, on_signal);
  std::signal(SIGTERM, on_signal);
}
bool interrupted() { return g_interrupted.load(std::memory_order_relaxed); }
void reset_interrupt() { g_interrupted.store(false); }
void request_interrupt() { g_interrupted.store(true); }

}  // namespace sandfish::run
