#pragma once
// Progress of a long stage on stderr: stage, step, simulated time, T, pressure (when known),
// particle-steps per second and the time to completion. On a terminal one line refreshed in
// place (at most 4 times a second); otherwise a first line once the stage has run 2 s (its rate
// and time to completion), then a line every 10% of the stage (every 30 s when its length is
// unknown). Silent when disabled (--quiet).
#include <chrono>
#include <cstdint>
#include <string>

namespace granudiff {

class Progress {
public:
  Progress(bool enabled, int disks);
  // A new stage of `total` steps (0: unknown length, e.g. a calibration), starting at `first`.
  void stage(const std::string& name, std::int64_t first, std::int64_t total);
  void update(std::int64_t step, double time, double temperature, double pressure);
  // Ends the line of the stage (on a terminal).
  void end_stage();

private:
  bool enabled_, tty_;
  int disks_;
  std::string name_;
  std::int64_t first_ = 0, total_ = 0;
  int last_decile_ = -1;
  std::chrono::steady_clock::time_point start_, last_print_;
  bool printed_ = false;    // a line on the terminal is open
  bool stage_line_ = false; // this stage has printed a line
};

} // namespace granudiff
