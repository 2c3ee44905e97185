// `lightguide run`: load a spec, run its solver, reduce and write the results. Runs can be
// checkpointed and resumed (cli/checkpoint_file.h); a resumed run gives exactly the results
// of an uninterrupted one.
#pragma once

#include <atomic>
#include <cstdint>
#include <optional>
#include <string>

namespace lg {

struct run_options {
  std::string spec, out;
  std::optional<uint64_t> photons, seed;
  std::optional<int> threads;
  bool quiet = false, csv_grid = false;
  int checkpoint_every = 0;  // passes (forward tracer: rounds of photons), 0 = only on interrupt
  std::string resume;        // a results directory with a checkpoint to continue
  int stop_after = 0;        // testing: behave as if interrupted once this many passes are done
  std::atomic<bool>* cancel = nullptr;  // set by SIGINT/SIGTERM
};

inline constexpr int exit_spec_error = 2;
inline constexpr int exit_interrupted = 130;

int run_command(run_options o);

}  // namespace lg
