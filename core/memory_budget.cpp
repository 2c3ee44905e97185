#include "core/memory_budget.h"

#include <algorithm>

#include "core/input_file.h"

namespace lg {

std::string memory_text(uint64_t bytes) { return byte_size_text(bytes); }

void memory_budget::reserve(uint64_t bytes, const std::string& what) {
  if (!fits(bytes))
    throw memory_budget_error(what + " need " + memory_text(bytes) + " of memory" +
                              (used_ > 0 ? " besides the " + memory_text(used_) + " the spec takes already" : "") +
                              ", beyond lightguide's memory budget of " + memory_text(limit_) +
                              " (all threads together)");
  used_ += bytes;
}

}  // namespace lg
