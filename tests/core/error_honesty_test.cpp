// Are the printed error bounds honest? Analytic cases across the methods (mirror chains, slabs,
// a TIR rod, tubes, furnaces, detectors under point sources, small and large sources,
// specular depth 1 to 64), each run with several seeds; the reported 95 % bound of its mean
// (camera mean, meter reading or detector flux) must hold the actual error in at least 90 % of
// the runs, and on average be under 5x the actual RMS error (a bound that is always far too
// wide would pass the first test by being useless).
#include <gtest/gtest.h>

#include <cstdio>
#include <functional>

#include "core/integrator.h"
#include "core/shapes.h"
#include "tests/core/solver_util.h"

namespace lg {
namespace {

struct honesty_case {
  std::string name;
  std::function<double(scene&)> build;  // builds the scene, returns the exact value
  solver_settings settings;
  // What is judged: the first camera's mean (or meter reading), else the first detector's flux.
};

luminance_camera camera(const vec3& pos, const vec3& at, const vec3& up, double fov, int n) {
  luminance_camera c;
  c.id = "cam";
  c.position = pos;
  c.look_at = at;
  c.up = up;
  c.fov_deg = fov;
  c.width = c.height = n;
  return c;
}

void add_surface(scene& s, const std::string& id, triangle_mesh m, int material) {
  scene_object o;
  o.id = id;
  o.role_material.assign(m.roles.size(), material);
  o.mesh = std::move(m);
  s.add_object(std::move(o));
}

solver_settings settings(solver_method m, int passes, uint64_t photons, int depth = 8) {
  solver_settings st = test::solver(m, passes, photons);
  st.max_specular_depth = depth;
  return st;
}

// Periscope of DESIGN's bias report: emitter of exitance 100 lm/m^2 (side mm) seen via two
// plane mirrors R 0.9 and 0.8 over 500 mm; every pixel sees 0.72 M / pi.
enum class eye { pinhole, lens, meter };

double periscope(scene& s, double side, double fov, int pixels, eye kind = eye::pinhole) {
  const int m1 = s.add_material("m1", make_mirror(0.9, 0.0));
  const int m2 = s.add_material("m2", make_mirror(0.8, 0.0));
  const double c = std::sqrt(0.5);
  add_surface(s, "mirror1", make_rectangle({150, 0, 0}, {-c, c, 0}, vec3::UnitZ(), 80, 80), m1);
  add_surface(s, "mirror2", make_rectangle({150, 200, 0}, {c, -c, 0}, vec3::UnitZ(), 120, 120), m2);
  s.add_source(make_lambertian_rect(100.0 * side * side * 1e-6, {300, 200, 0}, -vec3::UnitX(),
                                    vec3::UnitZ(), side, side));
  luminance_camera cam = camera(vec3::Zero(), vec3::UnitX(), vec3::UnitZ(), fov, pixels);
  if (kind == eye::lens) {  // every lens ray still sees the emitter's interior
    cam.aperture_radius_mm = 5.0;
    cam.focus_distance_mm = 300.0;
  } else if (kind == eye::meter) {
    cam.kind = camera_kind::meter;
    cam.width = cam.height = 1;
    cam.half_angle_deg = 0.5 * fov;
    cam.aperture_radius_mm = 5.0;
  }
  s.add_camera(cam);
  s.commit();
  return 0.72 * 100.0 / pi;
}

// Closed sphere of radius 100 mm emitting 100 lm inward from its wall: L = Le / (1 - a).
double furnace(scene& s, std::unique_ptr<material> wall, double albedo) {
  const int m = s.add_material("wall", std::move(wall));
  triangle_mesh sphere = make_sphere(vec3::Zero(), 100.0, 48);
  const double area = surface_area(sphere);
  scene_object o;
  o.id = "sphere";
  o.role_material.assign(sphere.roles.size(), m);
  o.mesh = std::move(sphere);
  const int obj = s.add_object(std::move(o));
  s.add_surface_emitter(obj, -1, false, 100.0);
  s.add_camera(camera(vec3::Zero(), {1, 0.3, 0.2}, vec3::UnitZ(), 60.0, 6));
  s.commit();
  return 100.0 / (area * 1e-6) / pi / (1.0 - albedo);
}

double fresnel_r(double cos_i, double n) {
  const double st = std::sqrt(1.0 - cos_i * cos_i) / n, ct = std::sqrt(1.0 - st * st);
  const double rs = std::pow((cos_i - n * ct) / (cos_i + n * ct), 2);
  const double rp = std::pow((n * cos_i - ct) / (n * cos_i + ct), 2);
  return 0.5 * (rs + rp);
}

// Lossless PMMA rod 5 x 5 x length seen end on at 30 degrees: (1 - R) / (1 + R) of Le.
double rod(scene& s, double length, int pixels) {
  const int pmma = s.add_material("pmma", make_dielectric(1.49, 0.0));
  scene_object o;
  o.id = "rod";
  o.mesh = make_box({0, 0, 0.5 * length}, {5, 5, length});
  o.role_material.assign(o.mesh.roles.size(), pmma);
  o.medium = pmma;
  s.add_object(std::move(o));
  s.add_source(make_lambertian_rect(0.12566, {0, 0, length + 1}, -vec3::UnitZ(),
                                    vec3::UnitY(), 20, 20));
  const double a = deg_to_rad(30.0);
  s.add_camera(camera(100.0 * vec3(std::sin(a), 0, -std::cos(a)), vec3::Zero(), vec3::UnitY(), 1.6, pixels));
  s.commit();
  const double R = fresnel_r(std::cos(a), 1.49);
  return (1.0 - R) / (1.0 + R) * s.sources()[0]->luminance_cd_m2();
}

// Camera looking at an emitter through a lossless slab at normal incidence.
double slab(scene& s) {
  const int glass = s.add_material("glass", make_dielectric(1.5, 0.0));
  scene_object o;
  o.id = "slab";
  o.mesh = make_box({0, 0, 50}, {200, 200, 10});
  o.role_material.assign(o.mesh.roles.size(), glass);
  o.medium = glass;
  s.add_object(std::move(o));
  s.add_source(make_lambertian_rect(1.0, {0, 0, 100}, -vec3::UnitZ(), vec3::UnitY(), 300, 300));
  s.add_camera(camera(vec3::Zero(), vec3::UnitZ(), vec3::UnitY(), 10.0, 8));
  s.commit();
  const double R = std::pow(0.5 / 2.5, 2);
  // Near-normal rays (5 degrees at most): the Fresnel change over the field is ~1e-5.
  return (1.0 - R) / (1.0 + R) * s.sources()[0]->luminance_cd_m2();
}

// A square floor detector 2a x 2a under an isotropic point source at height h: flux
// I * 4 asin(a^2 / (a^2 + h^2)).
double point_over_floor(scene& s, double a, double h, int cells) {
  irradiance_detector d;
  d.id = "floor";
  d.width = d.height = 2.0 * a;
  d.nx = d.ny = cells;
  s.add_detector(d);
  const double flux = 1000.0;
  s.add_source(make_point_source(flux, {0, 0, h}));
  s.commit();
  return flux / (4.0 * pi) * 4.0 * std::asin(a * a / (a * a + h * h));
}

// Square mirror tube (R) of width w, length L, open at both ends, a Lambertian emitter at the
// far end: pixels see R^n M / pi; the image mean from 32 x 32 sub-pixel rays of each pixel.
double tube(scene& s, int pixels) {
  const double w = 40.0, len = 120.0, R = 0.9, flux = 100.0;
  const int mirror = s.add_material("mirror", make_mirror(R, 0.0));
  const double hw = 0.5 * w, zc = 0.5 * len;
  add_surface(s, "x+", make_rectangle({hw, 0, zc}, -vec3::UnitX(), vec3::UnitZ(), w, len), mirror);
  add_surface(s, "x-", make_rectangle({-hw, 0, zc}, vec3::UnitX(), vec3::UnitZ(), w, len), mirror);
  add_surface(s, "y+", make_rectangle({0, hw, zc}, -vec3::UnitY(), vec3::UnitZ(), w, len), mirror);
  add_surface(s, "y-", make_rectangle({0, -hw, zc}, vec3::UnitY(), vec3::UnitZ(), w, len), mirror);
  s.add_source(make_lambertian_rect(flux, {0, 0, len - 1e-3}, -vec3::UnitZ(), vec3::UnitY(), w, w));
  const luminance_camera cam = camera({0.0, 0.0, 0.01}, {0, 0, len}, vec3::UnitY(), 80.0, pixels);
  s.add_camera(cam);
  s.commit();
  const auto crossings = [&](const vec3& d) {
    const double t = (len - 0.01) / d.z();
    const auto count = [&](double b) { return std::abs(std::floor((b + 0.5 * w) / w) - std::floor(0.5)); };
    return count(t * d.x()) + count(t * d.y());
  };
  double sum = 0.0;
  const int sub = 32;
  for (int k = 0; k < cam.pixel_count(); ++k)
    for (int i = 0; i < sub; ++i)
      for (int j = 0; j < sub; ++j) {
        const vec3 d = cam.ray_direction(k % pixels + (i + 0.5) / sub, k / pixels + (j + 0.5) / sub);
        sum += std::pow(R, crossings(d));
      }
  return sum / (double(cam.pixel_count()) * sub * sub) * flux / (w * w * 1e-6) / pi;
}

std::vector<honesty_case> cases() {
  using M = solver_method;
  std::vector<honesty_case> v;
  const auto add = [&](std::string name, std::function<double(scene&)> b, solver_settings st) {
    v.push_back({std::move(name), std::move(b), st});
  };
  add("periscope 100 mm, sppm, depth 1", [](scene& s) { return periscope(s, 100, 6, 8); }, settings(M::sppm, 64, 20000, 1));
  add("periscope 25 mm, sppm, depth 1", [](scene& s) { return periscope(s, 25, 2, 8); }, settings(M::sppm, 64, 20000, 1));
  add("periscope 100 mm, sppm, depth 2", [](scene& s) { return periscope(s, 100, 6, 8); }, settings(M::sppm, 64, 20000, 2));
  add("periscope 100 mm, sppm classic, depth 1", [](scene& s) { return periscope(s, 100, 6, 8); }, [] {
    solver_settings st = settings(M::sppm, 64, 20000, 1);
    st.schedule = kernel_schedule::classic;
    return st;
  }());
  add("periscope 25 mm, auto, depth 1", [](scene& s) { return periscope(s, 25, 2, 8); }, settings(M::automatic, 32, 5000, 1));
  add("diffuse furnace, sppm", [](scene& s) { return furnace(s, make_lambertian(0.5), 0.5); }, settings(M::sppm, 32, 4000));
  add("diffuse furnace, auto", [](scene& s) { return furnace(s, make_lambertian(0.7), 0.7); }, settings(M::automatic, 32, 4000));
  add("diffuse furnace, path", [](scene& s) { return furnace(s, make_lambertian(0.6), 0.6); }, settings(M::path, 32, 0));
  add("mirror furnace, sppm, depth 4", [](scene& s) { return furnace(s, make_mirror(0.8, 0.0), 0.8); }, settings(M::sppm, 32, 4000, 4));
  add("mirror furnace, auto, depth 2", [](scene& s) { return furnace(s, make_mirror(0.7, 0.0), 0.7); }, settings(M::automatic, 32, 4000, 2));
  add("mirror furnace with diffuse share, path", [](scene& s) { return furnace(s, make_mirror(0.7, 0.3), 0.7); }, settings(M::path, 32, 0));
  add("TIR rod 100 mm, auto, depth 8", [](scene& s) { return rod(s, 100, 12); }, settings(M::automatic, 32, 4000, 8));
  add("TIR rod 100 mm, path", [](scene& s) { return rod(s, 100, 12); }, settings(M::path, 32, 0));
  add("TIR rod 100 mm, auto, depth 64", [](scene& s) { return rod(s, 100, 12); }, settings(M::automatic, 32, 4000, 64));
  add("slab, sppm, depth 1", [](scene& s) { return slab(s); }, settings(M::sppm, 64, 20000, 1));
  add("slab, auto, depth 2", [](scene& s) { return slab(s); }, settings(M::automatic, 32, 4000, 2));
  add("mirror tube, sppm, depth 3", [](scene& s) { return tube(s, 12); }, settings(M::sppm, 32, 20000, 3));
  add("mirror tube, auto, depth 3", [](scene& s) { return tube(s, 12); }, settings(M::automatic, 32, 5000, 3));
  add("point over floor, forward", [](scene& s) { return point_over_floor(s, 100, 100, 8); }, [] {
    solver_settings st = settings(M::forward, 0, 0);
    st.photons = 20000;
    return st;
  }());
  add("point over floor, sppm", [](scene& s) { return point_over_floor(s, 100, 100, 8); }, settings(M::sppm, 32, 2000));
  add("point over floor, auto", [](scene& s) { return point_over_floor(s, 100, 100, 8); }, settings(M::automatic, 32, 2000));
  add("point over floor, path", [](scene& s) { return point_over_floor(s, 60, 100, 4); }, settings(M::path, 32, 0));
  add("periscope, thin lens, sppm, depth 1", [](scene& s) { return periscope(s, 100, 4, 8, eye::lens); }, settings(M::sppm, 64, 20000, 1));
  add("periscope, luminance meter, sppm, depth 1", [](scene& s) { return periscope(s, 100, 4, 1, eye::meter); }, settings(M::sppm, 64, 20000, 1));
  add("periscope, luminance meter, path", [](scene& s) { return periscope(s, 100, 4, 1, eye::meter); }, settings(M::path, 32, 0));
  return v;
}

struct case_result {
  int runs = 0, covered = 0;
  double sq_error = 0.0, bound = 0.0;
};

TEST(error_honesty, bounds_hold_the_actual_error_and_are_not_vacuous) {
  const std::vector<honesty_case> list = cases();
  ASSERT_GE(list.size(), 20u);
  const int seeds = 4;
  int runs = 0, covered = 0;
  double ratio_sum = 0.0;
  int ratios = 0;
  for (const honesty_case& c : list) {
    case_result r;
    double scale = 0.0;
    for (int k = 0; k < seeds; ++k) {
      scene s;
      const double exact = c.build(s);
      scale = std::abs(exact);
      solver_settings st = c.settings;
      st.seed = test::test_seed() + 7919 * uint64_t(k);
      const solver_output out = run_solver(s, st);
      const estimate e = s.cameras().empty() ? out.detectors[0].flux_lm : out.cameras[0].mean;
      const double err = e.value - exact;
      ++r.runs;
      r.covered += std::abs(err) <= e.error + 1e-12 * std::abs(exact);  // round-off
      r.sq_error += err * err;
      r.bound += e.error;
      std::printf("  %-42s seed %d: %.6g vs exact %.6g (%+.2e), bound %.2e, bias %+.2e\n",
                  c.name.c_str(), k, e.value, exact, err / exact, e.error / exact, e.bias / exact);
    }
    const double rms = std::sqrt(r.sq_error / r.runs), mean_bound = r.bound / r.runs;
    runs += r.runs;
    covered += r.covered;
    if (rms > 1e-9 * scale && mean_bound > 0.0) {  // exact cases say nothing
      ratio_sum += mean_bound / rms;
      ++ratios;
    }
    std::printf("%-44s covered %d/%d, mean bound / RMS error = %.2f\n", c.name.c_str(), r.covered,
                r.runs, rms > 0.0 ? mean_bound / rms : 0.0);
  }
  const double coverage = double(covered) / runs, tightness = ratio_sum / ratios;
  std::printf("coverage %d/%d = %.3f; mean bound / RMS error over %d cases = %.2f\n", covered, runs,
              coverage, ratios, tightness);
  ::testing::Test::RecordProperty("coverage", std::to_string(coverage));
  ::testing::Test::RecordProperty("tightness", std::to_string(tightness));
  EXPECT_GE(coverage, 0.90);
  EXPECT_LT(tightness, 5.0);
}

}  // namespace
}  // namespace lg
