// Progress of a long run: on a terminal one line updated in place (step, t, dt, ETA); otherwise
// a plain log line at every 10 % of the simulated time.
#pragma once

#include <chrono>

namespace cspm {

class Progress {
 public:
  Progress(double t_end, bool enabled);
  void update(long step, double t, double dt);
  void finish();

 private:
  double t_end_;
  bool enabled_, tty_;
  int next_decile_ = 1;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_, last_;
};

}  // namespace cspm
