// Progress reporting (see progress.hpp): ETA from the simulated-time rate so far.
// Writes to stderr so stdout stays clean for the results.
#include "progress.hpp"

#include <spdlog/spdlog.h>
#include <unistd.h>

#include <cstdio>

namespace cspm {

Progress::Progress(double t_end, bool enabled)
    : t_end_(t_end),
      enabled_(enabled),
      tty_(::isatty(STDERR_FILENO) == 1),
      start_(std::chrono::steady_clock::now()),
      last_(start_) {}

void Progress::update(long step, double t, double dt) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double eta = t > 0 ? elapsed * (t_end_ - t) / t : 0;
  if (tty_) {
    if (now - last_ < std::chrono::milliseconds(200)) return;
    last_ = now;
    std::fprintf(stderr, "\r  step %8ld  t = %-11.6g dt = %-11.4g %5.1f %%  ETA %7.1f s ", step, t,
                 dt, 100 * t / t_end_, eta);
    std::fflush(stderr);
    drawn_ = true;
  } else if (t >= t_end_ * next_decile_ / 10.0 * (1 - 1e-12)) {
    while (t >= t_end_ * next_decile_ / 10.0 * (1 - 1e-12)) ++next_decile_;
    spdlog::info("step {} t = {:.6g} dt = {:.4g} ({:.0f} %) ETA {:.1f} s", step, t, dt,
                 100 * t / t_end_, eta);
  }
}

void Progress::finish() {
  if (drawn_) std::fprintf(stderr, "\r%80s\r", "");
}

}  // namespace cspm
