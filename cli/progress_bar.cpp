#include "cli/progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace lg {

progress_bar::progress_bar(bool enabled, const char* unit)
    : enabled_(enabled && ::isatty(STDERR_FILENO)), unit_(unit), start_(std::chrono::steady_clock::now()) {}

void progress_bar::update(uint64_t done, uint64_t total) {
  if (!enabled_ || total == 0) return;
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  if (elapsed < 1.0 && !drawn_) return;
  const double f = double(done) / double(total);
  const int width = 40, filled = int(f * width);
  const double eta = f > 0.0 ? elapsed * (1.0 - f) / f : 0.0;
  std::fprintf(stderr, "\r  [%.*s%*s] %5.1f%%  %llu/%llu %s  %.0f s left ", filled,
               "========================================", width - filled, "", 100.0 * f,
               (unsigned long long)done, (unsigned long long)total, unit_, eta);
  std::fflush(stderr);
  drawn_ = true;
}

void progress_bar::finish() {
  if (drawn_) std::fprintf(stderr, "\n");
  drawn_ = false;
}

}  // namespace lg
