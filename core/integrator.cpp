#include "core/integrator.h"

#include <stdexcept>

namespace lg {

std::unique_ptr<integrator> make_integrator(const scene& s, const solver_settings& st) {
  if (s.sources().empty()) throw std::invalid_argument("the scene has no sources");
  st.check();
  switch (st.method) {
    case solver_method::forward:
      // Meters with an aperture read the photons through it; cameras need eye paths.
      for (const luminance_camera& c : s.cameras())
        if (c.kind != camera_kind::meter || !(c.aperture_radius_mm > 0.0))
          throw std::invalid_argument("luminance cameras and point meters need eye paths: method 'auto', "
                                      "'sppm' or 'path', not 'forward'");
      return make_forward_integrator(s, st);
    case solver_method::path: return make_path_integrator(s, st);
    case solver_method::sppm:
    case solver_method::automatic: return make_merging_integrator(s, st);
  }
  throw std::invalid_argument("unknown solver method (valid: auto, sppm, forward, path)");
}

solver_output run_solver(const scene& s, const solver_settings& st, const run_control& control) {
  return make_integrator(s, st)->run(control);
}

}  // namespace lg
