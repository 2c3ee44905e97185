// lightguide compare SPEC -o DIR [--photons N] [--seed S] [--threads T]
//   runs the base spec and every variant and sweep point of SPEC (lightguide/variants.h);
// lightguide compare A.json B.json ... -o DIR
//   runs separate specs, each named by its file stem (characters a shell would need quoted
//   become '_'; a clash, letter case ignored, gets -2, -3, ...).
// Each run is a `lightguide run` child process writing DIR/<name>/ (a variant's spec is
// written there as spec.json, with relative mesh file paths made absolute). Writes
// DIR/comparison.csv -- header row first, then a row per variant: name (its folder), a column
// per varied parameter named by its JSON pointer (numbers as numbers; several specs: the spec
// file), per detector efficiency and every uniformity metric with standard errors and the pass
// flag, runtime, status (ok, interrupted, not run, failed (...)); units and meanings in
// DIR/comparison.csv.json -- and prints a table
// ranked by the first detector's efficiency, and DIR/report.html, the variants side by side
// (analysis/compare_report.h).
// Every variant is loaded as a full spec before the first run (cli/variant_check.h; exit 2).
// A run that fails (exit 1, 2 or a signal) does not stop the others: its row has status
// "failed (exit N)" or "failed (signal N)" and empty metrics, and compare exits 1 at the end.
// SIGINT/SIGTERM (*cancel set) stop the running child with one SIGTERM; it writes what it
// computed ("interrupted", as `run` does), later runs are "not run", comparison.csv and
// report.html are written and compare exits 130. Children die with compare (also kill -9).
#pragma once

#include <CLI/CLI.hpp>
#include <atomic>
#include <functional>

namespace lg {

struct compare_subcommand {
  CLI::App* app;             // parsed() tells whether it was chosen
  std::function<int()> run;  // throws spec_error for a bad spec (exit 2), other errors (exit 1)
};

compare_subcommand add_compare_command(CLI::App& parent, std::atomic<bool>* cancel = nullptr);

}  // namespace lg
