// lightguide compare SPEC -o DIR [--photons N] [--seed S] [--threads T]
//   runs the base spec and every variant and sweep point of SPEC (lightguide/variants.h);
// lightguide compare A.json B.json ... -o DIR
//   runs separate specs, each named by its file stem.
// Each run is a `lightguide run` child process writing DIR/<name>/ (a variant's spec is
// written there as spec.json, with relative mesh file paths made absolute). Writes
// DIR/comparison.csv -- a row per variant: name, parameters, per detector efficiency and every
// uniformity metric with standard errors and the pass flag, runtime -- and prints a table
// ranked by the first detector's efficiency, and DIR/report.html, the variants side by side
// (analysis/compare_report.h).
#pragma once

#include <CLI/CLI.hpp>
#include <functional>

namespace lg {

struct compare_subcommand {
  CLI::App* app;             // parsed() tells whether it was chosen
  std::function<int()> run;  // throws spec_error for a bad spec (exit 2), other errors (exit 1)
};

compare_subcommand add_compare_command(CLI::App& parent);

}  // namespace lg
