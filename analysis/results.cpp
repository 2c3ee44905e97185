#include "analysis/results.h"

#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "core/exr_image.h"

namespace lg {
namespace {

nlohmann::json estimate_json(const estimate& e) { return {{"value", e.value}, {"stderr", e.stderr_}}; }

std::string temp_name(const std::string& path) {
  const auto p = std::filesystem::path(path);
  return (p.parent_path() / ("." + p.filename().string() + ".tmp" + std::to_string(::getpid())))
      .string();
}

void commit_temp(const std::string& tmp, const std::string& path) {
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw std::runtime_error(path + ": cannot write: " + ec.message());
  }
}

}  // namespace

void write_file_atomic(const std::string& path, const std::string& text) {
  const std::string tmp = temp_name(path);
  {
    std::ofstream out(tmp, std::ios::binary);
    out << text;
    out.flush();
    if (!out) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw std::runtime_error(path + ": cannot write");
    }
  }
  commit_temp(tmp, path);
}

run_report reduce_run(const run_record& r) {
  run_report rep;
  const trace_result& t = r.result;
  const photon_ledger& L = t.ledger;
  const double w = t.photon_flux_lm;
  using nlohmann::json;

  json absorbed_by = json::object();
  for (size_t m = 0; m < L.absorbed_surface.size(); ++m)
    if (L.absorbed_surface[m]) absorbed_by["surface:" + r.material_names[m]] = L.absorbed_surface[m] * w;
  for (size_t m = 0; m < L.absorbed_bulk.size(); ++m)
    if (L.absorbed_bulk[m]) absorbed_by["bulk:" + r.medium_names[m]] = L.absorbed_bulk[m] * w;
  if (L.absorbed_detector_back) absorbed_by["detector_back"] = L.absorbed_detector_back * w;

  json ledger = {
      {"emitted_lm", L.emitted * w},
      {"detected_lm", L.detected * w},
      {"absorbed_lm", L.absorbed() * w},
      {"escaped_lm", L.escaped * w},
      {"terminated_lm", L.terminated * w},
      {"absorbed_by", absorbed_by},
      {"photons",
       {{"emitted", L.emitted},
        {"detected", L.detected},
        {"absorbed", L.absorbed()},
        {"escaped", L.escaped},
        {"terminated", L.terminated}}},
      {"closes", L.closes()},
  };

  json detectors = json::object();
  for (size_t i = 0; i < r.detectors.size(); ++i) {
    detector_stats s = reduce_detector(r.detectors[i], t.detectors[i], t, r.emitted_lm);
    const auto& d = r.detectors[i];
    detectors[s.id] = {
        {"flux_lm", s.flux_lm.value},
        {"flux_stderr_lm", s.flux_lm.stderr_},
        {"efficiency", s.efficiency.value},
        {"efficiency_stderr", s.efficiency.stderr_},
        {"mean_lux", s.mean_lux},
        {"min_lux", s.min_lux},
        {"max_lux", s.max_lux},
        {"cells", {d.nx, d.ny}},
        {"size_mm", {d.width, d.height}},
        {"absorbing", d.absorbing},
        {"photons", t.detectors[i].total()},
    };
    rep.detectors.push_back(std::move(s));
  }

  rep.summary = {
      {"name", r.spec_name},
      {"spec", r.spec_file},
      {"complete", t.complete},
      {"method", "forward"},
      {"photons", L.emitted},
      {"photons_requested", t.photons_requested},
      {"seed", r.seed},
      {"batches", t.batches},
      {"ledger", ledger},
      {"detectors", detectors},
      {"resolved_spec", r.resolved_spec},
  };
  return rep;
}

void write_results(const std::string& dir, const run_record& r, const run_report& rep) {
  std::filesystem::create_directories(dir);
  for (size_t i = 0; i < r.detectors.size(); ++i) {
    const irradiance_plane& d = r.detectors[i];
    const detector_stats& s = rep.detectors[i];
    std::ostringstream csv;
    csv.precision(8);
    csv << "# lightguide irradiance detector '" << d.id << "' of spec '" << r.spec_name << "' ("
        << r.spec_file << ")\n"
        << "# x_mm, y_mm: cell centre in the detector frame (x = up x normal, y = up), mm\n"
        << "# illuminance_lux: lm/m^2 on the front side; stderr_lux: standard error from "
        << r.result.batches << " independent batches\n"
        << "# photons " << r.result.ledger.emitted << ", seed " << r.seed
        << (r.result.complete ? "" : ", INCOMPLETE run") << "\n"
        << "x_mm,y_mm,illuminance_lux,stderr_lux\n";
    for (int iy = 0; iy < d.ny; ++iy)
      for (int ix = 0; ix < d.nx; ++ix) {
        const estimate& e = s.cell_lux[size_t(iy) * d.nx + ix];
        csv << d.cell_x(ix) << ',' << d.cell_y(iy) << ',' << e.value << ',' << e.stderr_ << '\n';
      }
    write_file_atomic((std::filesystem::path(dir) / (d.id + ".csv")).string(), csv.str());

    // EXR rows run top to bottom: the top row is the detector's +y edge.
    std::vector<float> img(size_t(d.nx) * d.ny);
    for (int iy = 0; iy < d.ny; ++iy)
      for (int ix = 0; ix < d.nx; ++ix)
        img[size_t(d.ny - 1 - iy) * d.nx + ix] = float(s.cell_lux[size_t(iy) * d.nx + ix].value);
    const std::string exr = (std::filesystem::path(dir) / (d.id + ".exr")).string();
    const std::string tmp = exr + ".partial.exr";
    write_exr_luminance(tmp, d.nx, d.ny, img);
    std::filesystem::rename(tmp, exr);
  }
  write_file_atomic((std::filesystem::path(dir) / "summary.json").string(),
                    rep.summary.dump(2) + "\n");
}

}  // namespace lg
