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
  // The command that continues this run when it is interrupted, when not `run --resume DIR`
  // (optimize's runs: their folder goes, optimize --resume goes on).
  std::string resume_hint;
  std::atomic<bool>* cancel = nullptr;  // set by SIGINT/SIGTERM
};

inline constexpr int exit_spec_error = 2;
inline constexpr int exit_interrupted = 130;

int run_command(run_options o);

struct design;
// --photons N applied to a loaded design as `run` does (forward: N photons; sppm, auto: spread
// over the passes), then held to its ray files' count rule; throws spec_error.
void apply_photon_option(design& d, uint64_t n);

// A count given on the command line, read as the spec reads numbers: 1000000, 1e6 and 2.5e5
// are the same kind of value; it must be a whole number in [lo, hi]. Throws
// std::invalid_argument saying what is wrong ("must be an integer, got 1.5").
uint64_t parse_count(const std::string& text, uint64_t lo, uint64_t hi);

}  // namespace lg
