// Equal-time comparison of luminance estimators on a light-guide view with 30-50 specular
// bounces per eye path (examples/pmma_rod_viewer.json): (a) SPPM with cone gathering,
// (b) SPPM with paths past the depth limit dropped (pbrt-v4's behaviour), (c) an eye path
// tracer with next-event estimation. Each gets the same wall-clock budget; MSE is against a
// longer SPPM reference with another seed, less the reference's own variance.
//   lightguide_luminance_bench [seconds per method, default 15]
#include <cstdio>
#include <cstdlib>

#include "core/path_tracer.h"
#include "core/sppm.h"
#include "lightguide/design.h"

namespace {

struct mse_result {
  double mse = 0.0;
  int passes = 0;
  double mean = 0.0;
};

mse_result compare(const lg::sppm_image& img, const lg::sppm_image& ref, double ref_var) {
  mse_result r;
  for (size_t k = 0; k < img.value.size(); ++k) {
    const double e = img.value[k] - ref.value[k];
    r.mse += e * e;
    r.mean += img.value[k];
  }
  r.mse = r.mse / double(img.value.size()) - ref_var;
  r.mean /= double(img.value.size());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const double budget = argc > 1 ? std::atof(argv[1]) : 15.0;
  const lg::design d = lg::load_design(LIGHTGUIDE_EXAMPLES "/pmma_rod_viewer.json");
  const lg::scene& s = *d.scn;

  lg::sppm_settings sp = d.solver.sppm;
  sp.passes = 1'000'000;
  sp.threads = 0;

  // Reference: four times the budget, another seed.
  lg::sppm_settings ref_settings = sp;
  ref_settings.time_limit_s = 4.0 * budget;
  ref_settings.seed = 987654321;
  const lg::sppm_result ref = lg::run_sppm(s, ref_settings);
  double ref_var = 0.0, ref_mean = 0.0;
  for (size_t k = 0; k < ref.cameras[0].value.size(); ++k) {
    ref_var += ref.cameras[0].stderr_[k] * ref.cameras[0].stderr_[k];
    ref_mean += ref.cameras[0].value[k];
  }
  ref_var /= double(ref.cameras[0].value.size());
  ref_mean /= double(ref.cameras[0].value.size());
  std::printf("reference: SPPM, %d passes in %.1f s, mean %.5g cd/m^2, mean pixel variance %.4g\n",
              ref.passes_done, ref.seconds, ref_mean, ref_var);

  sp.time_limit_s = budget;
  const lg::sppm_result a = lg::run_sppm(s, sp);
  lg::sppm_settings off = sp;
  off.cone_gathering = false;
  const lg::sppm_result b = lg::run_sppm(s, off);
  lg::path_settings pt;
  pt.passes = 1'000'000;
  pt.time_limit_s = budget;
  pt.seed = sp.seed;
  const lg::path_result c = lg::run_path_tracer(s, pt);

  const mse_result ma = compare(a.cameras[0], ref.cameras[0], ref_var);
  const mse_result mb = compare(b.cameras[0], ref.cameras[0], ref_var);
  const mse_result mc = compare(c.cameras[0], ref.cameras[0], ref_var);
  std::printf("budget %.1f s per method, %d x %d pixels, max_specular_depth %d\n", budget,
              a.cameras[0].width, a.cameras[0].height, sp.max_specular_depth);
  std::printf("  (a) SPPM + cone gathering   %6d passes  mean %10.5g  MSE %.4g\n", a.passes_done,
              ma.mean, ma.mse);
  std::printf("  (b) SPPM, cone off          %6d passes  mean %10.5g  MSE %.4g\n", b.passes_done,
              mb.mean, mb.mse);
  std::printf("  (c) path tracer + NEE       %6d passes  mean %10.5g  MSE %.4g\n", c.passes_done,
              mc.mean, mc.mse);
  std::printf("MSE ratios: (b)/(a) = %.3g, (c)/(a) = %.3g\n", mb.mse / ma.mse, mc.mse / ma.mse);
  return 0;
}
