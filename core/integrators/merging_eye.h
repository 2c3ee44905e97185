// Eye paths of the merging integrator (methods sppm and auto): where each camera sample stops
// to merge photons, what it collected on the way, and (auto) its continuation to the emitters.
// Internal to core/integrators.
#pragma once

#include <cstdint>

#include "core/kernel_estimate.h"
#include "core/sampler.h"
#include "core/scene.h"
#include "core/solver_settings.h"

namespace lg {

enum class vp_kind : uint8_t { none, detector, diffuse, cone };

// A visible point of the current pass: where photons are merged.
struct visible_point {
  vec3 p = vec3::Zero();
  vec3 n = vec3::UnitZ();   // normal on the side photons must arrive from
  vec3 ws = vec3::UnitZ();  // cone axis: the specular direction towards the light
  double weight = 0.0;      // eye throughput x BSDF value (diffuse) or specular weight (cone)
  double r2 = 0.0, s = 0.0; // middle bandwidths this pass (mm^2, sin^2)
  double norm_m2 = 1.0;     // middle kernel measure: m^2, times sr for cones
  double area_mm2[kernel_levels] = {0.0, 0.0, 0.0};  // the three discs, clipped to the region
  double cos_s = 1.0;       // cones: |n . ws|
  int region = -1;          // the smooth patch it lies on (photons must land on it too)
  // auto: a photon with q > 0 (see photon_transport.h) merges with MIS weight X / (1 + X),
  // X = mis_a * q; 0 for no MIS (weight 1).
  double mis_a = 0.0;
  int surface = -1;
  vp_kind kind = vp_kind::none;
};

// What one camera sample brought back besides its visible point.
struct eye_record {
  visible_point vp;
  double direct = 0.0;    // emission seen before the merge vertex (weight 1), cd/m^2
  double suffix_w = 0.0;  // auto: MIS-weighted emission found by continuing past the merge
  double suffix_u = 0.0;  // the same without MIS weights (for the technique statistics)
  bool suffix_hit = false;
  double fp_r = 0.0, fp_theta = 0.0;  // footprint half-widths at the merge vertex (mm, rad)
  uint64_t segments = 0;
};

struct eye_tracer_settings {
  int max_specular_depth = 8;
  bool cone_gathering = true;
  bool continue_past_merge = false;  // auto
  int max_depth = 1000;
  double photon_count = 1.0;         // photons per pass
  double eye_samples = 1.0;          // eye samples per pixel and pass (the balance heuristic
                                     // counts the eye side that many times)
  double total_flux_lm = 1.0;
  double q_ref = 1.0;                // largest source Le / n^2 (MIS reference density)
  // First kernels of a pixel (its state not yet initialised): from spec values, or the
  // footprint at the merge vertex, kept within [r_floor_mm, r_max_mm] and s <= s_max.
  double init_radius_mm = 0.0, init_cone_deg = 0.0;
  double r_floor_mm = 1e-6, r_max_mm = 1.0, s_max = 0.25;
};

// Traces camera c's sample through pixel (x, y) and lens (lu, lv). `ks` holds the pixel's
// bandwidths; while it is not initialised the first kernels come from eye_tracer_settings and
// the footprint, and the record's vp carries them for the caller to keep. `odds` is the
// pixel's MIS technique factor (auto; < 0: the balance heuristic).
eye_record trace_camera_sample(const scene& s, const eye_tracer_settings& st, size_t camera,
                               const media_stack& media, double x, double y, double lu, double lv,
                               const kernel_state& ks, double odds, sample_stream& u);

}  // namespace lg
