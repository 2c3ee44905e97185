// The memory budget: an estimate of what a run will build from its inputs, added up before
// anything large is built, for all threads together, so that a typo or a hostile file is an
// error naming what is too large instead of gigabytes allocated (or std::bad_alloc).
//
// What counts (each estimated from counts the spec and file headers give, before building):
//   ray files            the rays (32 bytes each) and the source's index over them
//   photometric files    the intensity table with its symmetries expanded and its cdf
//   detector counters    8 bytes x batches x (cells + far-field cells + angular cells), once
//                        per worker thread plus the merged copies (counter_copies below)
// Meshes (file size limit, core/input_file.h), generated triangles (the per-mesh triangle
// budget, lightguide/generators.h) and the cell and pixel count (4096^2) have their own caps.
#pragma once

#include <algorithm>
#include <cstdint>
#include <stdexcept>
#include <string>

namespace lg {

inline constexpr uint64_t memory_budget_bytes = 4ull << 30;  // 4 GiB, all threads together

// Copies of the detector counters besides one per worker thread: the run's merged total, a
// round's or pass's result being merged, and the output.
inline constexpr uint64_t counter_copies = 4;

class memory_budget_error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class memory_budget {
 public:
  explicit memory_budget(uint64_t limit = memory_budget_bytes) : limit_(limit) {}
  // Adds `bytes` for `what` ("the 170000000 rays of rays.txt"); throws memory_budget_error
  // saying what needs how much, what is taken already and the budget when the total passes it.
  void reserve(uint64_t bytes, const std::string& what);
  // Whether `bytes` more would still fit.
  bool fits(uint64_t bytes) const { return bytes <= limit_ - std::min(limit_, used_); }
  uint64_t used() const { return used_; }
  uint64_t limit() const { return limit_; }

 private:
  uint64_t limit_, used_ = 0;
};

// "4 GiB", "1.3 GB": what the messages print (core/input_file.h byte_size_text).
std::string memory_text(uint64_t bytes);

}  // namespace lg
