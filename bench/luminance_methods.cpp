// Equal-time comparison of luminance estimators on a light-guide view with 30-50 specular
// bounces per eye path (examples/pmma_rod_viewer.json, a small LED and a white reflector at
// the far end of a PMMA rod): auto (merging combined with the eye continuation), sppm with
// adaptive kernels, sppm with the classic shrink rule, sppm with paths past the depth limit
// dropped (pbrt-v4), and the path tracer. Each gets the same wall-clock budget; MSE is against
// an auto run of four times the budget with another seed, less the reference's own variance.
// Each method's reported error bound of the image mean is printed beside its actual error.
//   lightguide_luminance_bench [seconds per method, default 15]
#include <cstdio>
#include <cstdlib>

#include "core/integrator.h"
#include "lightguide/design.h"

namespace {

struct mse_result {
  double mse = 0.0, mean = 0.0;
};

mse_result compare(const lg::image_estimate& img, const lg::image_estimate& ref, double ref_var) {
  mse_result r;
  for (size_t k = 0; k < img.pixels.size(); ++k) {
    const double e = img.pixels[k].value - ref.pixels[k].value;
    r.mse += e * e;
    r.mean += img.pixels[k].value;
  }
  r.mse = r.mse / double(img.pixels.size()) - ref_var;
  r.mean /= double(img.pixels.size());
  return r;
}

}  // namespace

int main(int argc, char** argv) {
  const double budget = argc > 1 ? std::atof(argv[1]) : 15.0;
  const lg::design d = lg::load_design(LIGHTGUIDE_EXAMPLES "/pmma_rod_viewer.json");
  const lg::scene& s = *d.scn;

  lg::solver_settings base = d.solver;
  base.passes = 0;  // open-ended: the time limit decides
  base.photons = 0;
  base.photons_per_pass = 0;  // auto adapts it; sppm picks it from the points
  base.threads = 0;

  lg::solver_settings ref_settings = base;
  ref_settings.method = lg::solver_method::automatic;
  ref_settings.time_limit_s = 4.0 * budget;
  ref_settings.seed = 987654321;
  const lg::solver_output ref = lg::run_solver(s, ref_settings);
  double ref_var = 0.0;
  for (const lg::estimate& e : ref.cameras[0].pixels) ref_var += e.stderr_ * e.stderr_;
  ref_var /= double(ref.cameras[0].pixels.size());
  std::printf("reference: auto, %d passes in %.1f s, mean %.5g +- %.3g cd/m^2 (bound), mean pixel "
              "variance %.4g\n",
              ref.passes_done, ref.seconds, ref.cameras[0].mean.value, ref.cameras[0].mean.error, ref_var);

  struct method {
    const char* name;
    lg::solver_settings st;
  };
  std::vector<method> methods;
  lg::solver_settings st = base;
  st.time_limit_s = budget;
  st.method = lg::solver_method::automatic;
  methods.push_back({"auto", st});
  st.method = lg::solver_method::sppm;
  methods.push_back({"sppm adaptive", st});
  st.schedule = lg::kernel_schedule::classic;
  methods.push_back({"sppm classic", st});
  st.cone_gathering = false;
  methods.push_back({"sppm, cone off", st});
  st = base;
  st.time_limit_s = budget;
  st.method = lg::solver_method::path;
  methods.push_back({"path", st});

  std::printf("budget %.1f s per method, %d x %d pixels, max_specular_depth %d\n", budget,
              ref.cameras[0].width, ref.cameras[0].height, base.max_specular_depth);
  double first = 0.0;
  for (size_t i = 0; i < methods.size(); ++i) {
    const lg::solver_output r = lg::run_solver(s, methods[i].st);
    const mse_result m = compare(r.cameras[0], ref.cameras[0], ref_var);
    if (i == 0) first = m.mse;
    std::printf("  %-16s %6d passes  mean %10.5g (bound %.3g, actual %+.3g)  MSE %.4g  (x%.3g of auto)\n",
                methods[i].name, r.passes_done, m.mean, r.cameras[0].mean.error,
                m.mean - ref.cameras[0].mean.value, m.mse, m.mse / first);
  }
  return 0;
}
