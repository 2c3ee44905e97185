// Numbers read from photometric and ray files held to the spec's own limits, the photon count
// rule of ray files against the solver as it is read, and the memory budget checked before
// anything large is built (issue 31): every error names the spec, the JSON pointer and the
// file's line.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <unistd.h>

#include "lightguide/design.h"

namespace lg {
namespace {

namespace fs = std::filesystem;

fs::path dir() {
  const fs::path d = fs::temp_directory_path() / ("lg_file_limits_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

void write(const fs::path& p, const std::string& text) { std::ofstream(p, std::ios::binary) << text; }

// A rotationally symmetric IES file whose opening (line 4) and candela multiplier are given.
std::string ies(const std::string& units_w_l = "1 2 0.02 0.04", const std::string& multiplier = "1",
                const std::string& candela = "100 66 33 0") {
  return "IESNA:LM-63-2002\n[TEST] t\nTILT=NONE\n1 -1 " + multiplier + " 4 1 " + units_w_l + " 0\n1 1 0\n" +
         "0 30 60 90\n0\n" + candela + "\n";
}

json spec(const json& source, const json& solver = {{"method", "forward"}, {"photons", 1000}}) {
  return {{"name", "t"},
          {"geometry", json::array()},
          {"sources", json::array({source})},
          {"detectors", json::array({{{"id", "floor"}, {"type", "irradiance_plane"}, {"center", {0, 0, 0}},
                                      {"normal", {0, 0, 1}}, {"size", {100, 100}}, {"cells", {4, 4}}}})},
          {"solver", solver}};
}

std::string error_of(const json& j) {
  try {
    load_design_from_text(j.dump(2), "spec.json", dir().string());
  } catch (const spec_error& e) {
    return e.what();
  }
  return "";
}

json ies_source(const std::string& file) { return {{"type", "ies"}, {"file", file}, {"position", {0, 0, 50}}}; }

TEST(file_limits, ies_openings_are_held_to_the_spec_length_limits) {
  // 1e16 ft: positions beyond what Embree takes (it aborted the run); 1e5 ft: accepted, and
  // written into a resolved spec that validate then refused.
  for (const char* w : {"1e16", "1e5", "1e-12"}) {
    SCOPED_TRACE(w);
    write(dir() / "open.ies", ies(std::string("1 1 ") + w + " " + w));
    const std::string e = error_of(spec(ies_source("open.ies")));
    EXPECT_NE(e.find("spec.json: /sources/0/file: "), std::string::npos) << e;
    EXPECT_NE(e.find("open.ies:4: the luminous opening's width must be in [1e-06, 10000000] mm"), std::string::npos) << e;
  }
  // A round opening of 1e9 m.
  write(dir() / "round.ies", ies("1 2 -1e9 -1e9"));
  EXPECT_NE(error_of(spec(ies_source("round.ies"))).find("round.ies:4: the luminous opening's diameter"),
            std::string::npos);
  // The spec's own opening instead is fine, and a file's opening in range resolves to a spec
  // that loads again.
  json j = spec(ies_source("open.ies"));
  j["sources"][0]["opening"] = {{"disc", {{"diameter", 80}}}};
  EXPECT_EQ(error_of(j), "");
  write(dir() / "ok.ies", ies());
  const design d = load_design_from_text(spec(ies_source("ok.ies")).dump(), "spec.json", dir().string());
  EXPECT_EQ(d.resolved["/sources/0/opening/rect/size"_json_pointer], json({20.0, 40.0}));
  EXPECT_EQ(error_of(d.resolved), "");
}

TEST(file_limits, ies_flux_that_cannot_be_scaled_is_a_clear_error) {
  // Candela so small that scaling them to flux_lm overflows: sampling looped forever.
  write(dir() / "tiny.ies", ies("1 2 0 0", "1", "1e-300 1e-300 1e-300 1e-300"));
  json j = spec(ies_source("tiny.ies"));
  j["sources"][0]["flux_lm"] = 1e12;
  const std::string e = error_of(j);
  EXPECT_NE(e.find("spec.json: /sources/0/file: "), std::string::npos) << e;
  EXPECT_NE(e.find("tiny.ies: the candela values integrate to 6.28319e-300 lm, too little to scale to flux_lm 1e+12"),
            std::string::npos)
      << e;
  // Without flux_lm: the flux as it is, not "holds 0.000000 lm".
  write(dir() / "small.ies", ies("1 2 0 0", "1e-20"));
  const std::string s = error_of(spec(ies_source("small.ies")));
  EXPECT_EQ(s.find("0.000000"), std::string::npos) << s;
  EXPECT_NE(s.find("lm (the spec's limits for flux_lm), got 2.26318"), std::string::npos) << s;
}

json ray_source(const std::string& file) { return {{"type", "ray_file"}, {"file", file}}; }

std::string rays(int n, const std::string& first = "0 0 0") {
  std::string t = "x y z dx dy dz flux\n" + first + " 0 0 1 1\n";
  for (int i = 1; i < n; ++i) t += std::to_string(i) + " 0 0 0 0 1 1\n";
  return t;
}

TEST(file_limits, ray_start_points_are_held_to_the_coordinate_limits) {
  write(dir() / "far.txt", rays(10, "1e19 0 0"));
  const std::string e = error_of(spec(ray_source("far.txt"), {{"method", "forward"}, {"photons", 10}}));
  EXPECT_NE(e.find("spec.json: /sources/0/file: "), std::string::npos) << e;
  EXPECT_NE(e.find("far.txt: line 2: the start point's x (placed by position, axis, up and units) must be in "
                   "[-10000000, 10000000] mm"),
            std::string::npos)
      << e;
  // Placed: units m make 2e4 m 2e7 mm; a position moves the points.
  write(dir() / "m.txt", rays(10, "0 2e4 0"));
  json j = spec(ray_source("m.txt"), {{"method", "forward"}, {"photons", 10}});
  EXPECT_EQ(error_of(j), "");
  j["sources"][0]["units"] = "m";
  EXPECT_NE(error_of(j).find("m.txt: line 2: the start point's y"), std::string::npos) << error_of(j);
  j["sources"][0].erase("units");
  j["sources"][0]["position"] = {0, 9.99e6, 0};
  EXPECT_NE(error_of(j).find("m.txt: line 2: the start point's y"), std::string::npos);
}

TEST(file_limits, the_ray_count_rule_reads_counts_as_the_solver_does) {
  write(dir() / "hundred.txt", rays(100));
  // 1e2 is 100: the run uses each ray once (it was refused as "not fixed").
  EXPECT_EQ(error_of(spec(ray_source("hundred.txt"), {{"method", "sppm"}, {"photons", 1e2}, {"passes", 4}})), "");
  EXPECT_EQ(error_of(spec(ray_source("hundred.txt"), {{"method", "forward"}, {"photons", 1e2}})), "");
  EXPECT_EQ(error_of(spec(ray_source("hundred.txt"), {{"method", "sppm"}, {"photons_per_pass", 2.5e1}, {"passes", 4.0}})),
            "");
  const std::string e = error_of(spec(ray_source("hundred.txt"), {{"method", "sppm"}, {"photons_per_pass", 5e1}, {"passes", 4}}));
  EXPECT_NE(e.find("spec.json: /sources/0/file: "), std::string::npos) << e;
  EXPECT_NE(e.find("hundred.txt holds 100 rays, and the run traces 200 photons"), std::string::npos) << e;
  // A command-line count is held to the same rule (lightguide run --photons, rays -n).
  const design d = load_design_from_text(spec(ray_source("hundred.txt"), {{"method", "forward"}, {"photons", 100}}).dump(),
                                         "spec.json", dir().string());
  EXPECT_NO_THROW(check_ray_file_limits(d, 100, "--photons 100"));
  try {
    check_ray_file_limits(d, 101, "--photons 101");
    ADD_FAILURE() << "101 photons from 100 rays without reuse";
  } catch (const spec_error& x) {
    EXPECT_NE(std::string(x.what()).find("the run traces 101 photons (--photons 101): rays are taken without "
                                         "replacement, so lower --photons 101 to at most 100"),
              std::string::npos)
        << x.what();
  }
}

TEST(file_limits, tiny_pitches_are_refused_before_any_position_is_made) {
  // 1e-6 mm built 3e8 positions (7.5 GB, 100 s), 1e-7 threw std::bad_alloc, 1e-9 overflowed.
  const json base = json::parse(R"({"name": "bar", "materials": {"pmma": {"type": "dielectric", "ior": 1.49},
    "ink": {"type": "lambertian", "reflectance": 0.8}},
    "geometry": [{"id": "bar", "type": "perforated_solid_guide", "material": "pmma", "width": 10, "thickness": 5,
                  "length": 300}],
    "sources": [{"type": "point", "flux_lm": 1, "position": [0, 0, -5]}],
    "detectors": [], "solver": {"method": "forward", "photons": 1000}})");
  for (double pitch : {1e-6, 1e-7, 1e-9}) {
    for (const char* feature : {"holes", "dots"}) {
      json j = base;
      j["geometry"][0][feature] = {{"diameter", 1}, {"pitch", pitch}};
      if (std::string(feature) == "holes") j["geometry"][0][feature]["depth"] = 1;
      else j["geometry"][0][feature]["material"] = "ink";
      const auto start = std::chrono::steady_clock::now();
      const std::string e = error_of(j);
      EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(), 2.0);
      EXPECT_NE(e.find(std::string("spec.json: /geometry/0/") + feature + "/pitch: makes "), std::string::npos) << e;
      EXPECT_NE(e.find("between start and end (at most 100000, as for count)"), std::string::npos) << e;
    }
  }
}

TEST(file_limits, detector_counters_are_budgeted_for_all_threads_together) {
  // 2048 x 2048 cells x 16 batches: 512 MiB of counters a thread, the old per-thread cap. Eight
  // threads took 4 GiB and more; now at most four fit beside the merged copies.
  json j = spec(ies_source("ok.ies"));
  write(dir() / "ok.ies", ies());
  j["sources"][0] = {{"type", "point"}, {"flux_lm", 1}, {"position", {0, 0, 5}}};
  j["detectors"][0]["cells"] = {2048, 2048};
  j["solver"]["threads"] = 8;
  const std::string e = error_of(j);
  EXPECT_NE(e.find("spec.json: /solver/threads: 8 threads need 512 MiB of detector counters each"), std::string::npos) << e;
  EXPECT_NE(e.find("at most 4 threads fit"), std::string::npos) << e;
  j["solver"]["threads"] = 4;
  EXPECT_EQ(error_of(j), "");
  // All cores: as many as fit.
  j["solver"]["threads"] = 0;
  design d = load_design_from_text(j.dump(), "spec.json", dir().string());
  EXPECT_GE(d.solver.threads, 0);
  EXPECT_LE(d.solver.threads, 4);
  d.solver.threads = 6;
  EXPECT_THROW(fit_threads_to_budget(d, "--threads 6"), spec_error);
  // The files' tables count against the same budget.
  const design with_ies = load_design_from_text(spec(ies_source("ok.ies")).dump(), "spec.json", dir().string());
  EXPECT_GT(with_ies.budget_used, 0u);
}

}  // namespace
}  // namespace lg
