#include "src/run/progress.hpp"

#include <cmath>
#include <cstdio>
#include <unistd.h>

namespace granudiff {

Progress::Progress(bool enabled, int disks)
    : enabled_(enabled), tty_(enabled && isatty(STDERR_FILENO)), disks_(disks) {}

void Progress::stage(const std::string& name, std::int64_t first, std::int64_t total) {
  end_stage();
  name_ = name;
  first_ = first;
  total_ = total;
  last_decile_ = 0;
  stage_line_ = false;
  start_ = last_print_ = std::chrono::steady_clock::now();
}

void Progress::update(std::int64_t step, double time, double temperature, double pressure) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - start_ < std::chrono::seconds(2)) return; // short stages stay silent
  const std::int64_t done = step - first_;
  const double fraction = total_ > 0 ? double(done) / total_ : 0;
  if (tty_) {
    if (now - last_print_ < std::chrono::milliseconds(250)) return;
  } else {
    const int decile = total_ > 0 ? static_cast<int>(std::floor(10 * fraction + 1e-12)) : 0;
    const bool periodic = total_ == 0 && now - last_print_ > std::chrono::seconds(30);
    if (decile <= last_decile_ && !periodic && stage_line_) return;
    last_decile_ = decile;
  }
  last_print_ = now;
  const double seconds = std::chrono::duration<double>(now - start_).count();
  const double rate = seconds > 0 ? double(disks_) * done / seconds : 0;
  char eta[32] = "";
  if (total_ > 0 && done > 0)
    std::snprintf(eta, sizeof eta, ", %.0f s left", seconds * (1 / fraction - 1));
  char p[48] = "";
  if (std::isfinite(pressure)) std::snprintf(p, sizeof p, "  P %.4g", pressure);
  char share[24] = "";
  if (total_ > 0) std::snprintf(share, sizeof share, " (%3.0f%%)", 100 * fraction);
  std::fprintf(stderr, "%s%s: step %lld%s  t %.5g  T %.5g%s  %.3g particle-steps/s%s%s",
               tty_ ? "\r\033[K" : "", name_.c_str(), (long long)step, share, time, temperature, p,
               rate, eta, tty_ ? "" : "\n");
  std::fflush(stderr);
  printed_ = stage_line_ = true;
}

void Progress::end_stage() {
  if (tty_ && printed_) std::fprintf(stderr, "\n");
  printed_ = false;
}

} // namespace granudiff
