// Issue 11 item 1: a run cancelled before its first pass or photon (a signal just after
// loading) has no light to report; reducing and writing it must give complete files that say
// so, never a crash in write_results, for every method.
#include <gtest/gtest.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "analysis/results.h"
#include "core/integrator.h"
#include "lightguide/design.h"

namespace fs = std::filesystem;
using nlohmann::json;

TEST(zero_work, run_cancelled_before_it_starts_writes_every_file) {
  for (const char* method : {"forward", "sppm", "auto", "path"}) {
    json j = {{"name", "cancelled"},
              {"geometry", json::array()},
              {"sources", {{{"type", "lambertian_disc"}, {"flux_lm", 10}, {"center", {0, 0, 0}},
                            {"normal", {0, 0, 1}}, {"radius", 5}}}},
              {"detectors", json::array()},
              {"solver", {{"method", method}, {"seed", 1}}}};
    const std::string m = method;
    if (m != "path")
      j["detectors"].push_back({{"id", "floor"}, {"type", "irradiance_plane"}, {"center", {0, 0, 50}},
                                {"normal", {0, 0, -1}}, {"size", {40, 40}}, {"cells", {8, 8}}});
    if (m != "forward")
      j["detectors"].push_back({{"id", "eye"}, {"type", "luminance_camera"}, {"position", {0, 0, 80}},
                                {"look_at", {0, 0, 0}}, {"fov_deg", 20}, {"pixels", {4, 4}}});
    if (m == "forward") j["solver"]["photons"] = 10000;
    else j["solver"]["passes"] = 4;
    const lg::design d = lg::load_design_from_text(j.dump(), "cancelled.json", ".");
    const auto solver = lg::make_integrator(*d.scn, d.solver);
    std::atomic<bool> cancel{true};
    lg::run_control control;
    control.cancel = &cancel;
    lg::run_record rec;
    rec.spec_name = d.name;
    rec.spec_file = "cancelled.json";
    rec.resolved_spec = d.resolved;
    rec.material_names = d.scn->material_names();
    rec.detectors = d.scn->detectors();
    rec.cameras = d.scn->cameras();
    rec.emitted_lm = d.scn->total_flux_lm();
    rec.method = method;
    rec.confidence = d.solver.confidence;
    rec.out = solver->run(control);
    EXPECT_FALSE(rec.out.complete) << method;
    const lg::run_report rep = lg::reduce_run(rec);
    const fs::path dir = fs::temp_directory_path() / (std::string("lightguide_zero_work_") + method);
    fs::remove_all(dir);
    ASSERT_NO_THROW(lg::write_results(dir.string(), rec, rep)) << method;
    std::ifstream in(dir / "summary.json");
    const json s = json::parse(in);
    EXPECT_FALSE(s["complete"].get<bool>()) << method;
    EXPECT_TRUE(fs::exists(dir / "report.html")) << method;
    EXPECT_TRUE(fs::exists(dir / "timing.json")) << method;
    std::ostringstream text;
    text << std::ifstream(dir / "summary.json").rdbuf();
    EXPECT_EQ(text.str().find("NaN"), std::string::npos) << method;
  }
}
