#include "cli/optimize_run.h"

#include <charconv>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "cli/child_run.h"
#include "analysis/results.h"
#include "core/input_file.h"

namespace lg {

namespace fs = std::filesystem;

std::string optimize_run_name(int k) {
  char b[32];
  std::snprintf(b, sizeof b, "run_%03d", k);
  return b;
}

std::string optimize_number(double v) {
  if (!std::isfinite(v)) return "";
  // The shortest text that reads back as v: 0.38796, not 0.38795999999999997.
  char b[40];
  return std::string(b, std::to_chars(b, b + sizeof b, v).ptr);
}

uint64_t first_photons(uint64_t given, const nlohmann::json& resolved) {
  if (given) return given;
  const nlohmann::json& sv = resolved.value("solver", nlohmann::json::object());
  if (!sv.contains("photons") || !sv["photons"].is_number()) return 0;
  const double n = sv["photons"].get<double>();
  return n >= 1 ? uint64_t(n) : 0;
}

nlohmann::json read_json_file(const fs::path& p) {
  std::string text;
  try {
    text = read_input_file(p.string(), max_spec_bytes, "a results file");
  } catch (const input_file_error& e) {
    std::error_code ec;
    if (!fs::exists(fs::symlink_status(p, ec))) throw std::runtime_error(p.string() + ": missing");
    throw std::runtime_error(e.what());
  }
  try {
    return nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    // "[json.exception.parse_error.101] parse error at line 3, column 1: ..." without the tag.
    std::string what = e.what();
    const size_t at = what.find("] ");
    throw std::runtime_error(p.string() + ": not valid JSON (" + (at == std::string::npos ? what : what.substr(at + 2)) +
                             "): damaged");
  }
}

std::string run_into_folder(const fs::path& rd, const nlohmann::json& spec, uint64_t photons,
                            std::optional<int> threads, std::atomic<bool>* cancel) {
  std::error_code ec;
  fs::create_directories(rd, ec);
  if (ec) throw std::runtime_error(rd.string() + ": cannot create: " + ec.message());
  fs::remove(rd / "summary.json", ec);  // a leftover of an interrupted optimisation
  write_file_atomic((rd / "spec.json").string(), spec.dump(2) + "\n");
  // An interrupted run's folder is removed (below): the way on is optimize's own --resume.
  std::vector<std::string> args = {"run", (rd / "spec.json").string(), "-o", rd.string(), "--quiet",
                                   "--resume-hint", "lightguide optimize --resume " + rd.parent_path().string()};
  if (photons) args.insert(args.end(), {"--photons", std::to_string(photons)});
  if (threads) args.insert(args.end(), {"--threads", std::to_string(*threads)});
  const child_end end = run_lightguide_child(args, cancel);
  if (end.code == 0) return "";
  fs::remove_all(rd, ec);
  return rd.filename().string() + " failed (" +
         (end.signal ? "signal " + std::to_string(end.signal) : "exit " + std::to_string(end.code)) + ")";
}

bool optimize_better(bool maximize, double a, double b) {
  if (!std::isfinite(a)) return false;
  if (!std::isfinite(b)) return true;
  return maximize ? a > b : a < b;
}

bool meets_constraints(const optimize_settings& s, const std::function<double(const std::string&)>& value_of) {
  for (const auto& [m, b] : s.constraints) {
    const double v = value_of(m);
    if (!std::isfinite(v) || (b.min && v < *b.min) || (b.max && v > *b.max)) return false;
  }
  return true;
}

}  // namespace lg
