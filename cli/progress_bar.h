// A one-line progress bar on stderr, shown only on a terminal and only for runs over a second.
#pragma once

#include <chrono>
#include <cstdint>

namespace lg {

class progress_bar {
 public:
  progress_bar(bool enabled, const char* unit = "photons");
  void update(uint64_t done, uint64_t total);
  void finish();

 private:
  bool enabled_;
  const char* unit_;
  bool drawn_ = false;
  std::chrono::steady_clock::time_point start_;
};

}  // namespace lg
