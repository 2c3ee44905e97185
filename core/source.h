// Light sources. Each samples a photon's starting point and direction from its emission
// distribution; flux is carried separately (all photons of a run carry the same weight).
#pragma once

#include <memory>
#include <string>

#include "core/math.h"
#include "core/rng.h"

namespace lg {

struct emission {
  vec3 position;
  vec3 direction;
};

class source {
 public:
  explicit source(double flux_lm) : flux_lm_(flux_lm) {}
  virtual ~source() = default;
  virtual emission sample(pcg32& rng) const = 0;
  // A point inside the source, used to find which media it sits in.
  virtual vec3 reference_point() const = 0;
  virtual std::string to_string() const = 0;
  double flux_lm() const { return flux_lm_; }

 private:
  double flux_lm_;
};

std::unique_ptr<source> make_point_source(double flux_lm, const vec3& position);
std::unique_ptr<source> make_lambertian_disc(double flux_lm, const vec3& center, const vec3& normal,
                                             double radius);
std::unique_ptr<source> make_lambertian_rect(double flux_lm, const vec3& center, const vec3& normal,
                                             const vec3& up, double width, double height);
// divergence_deg: half-angle of a cone of directions sampled uniformly in solid angle (0 = ideal).
std::unique_ptr<source> make_collimated_disc(double flux_lm, const vec3& center,
                                             const vec3& direction, double radius,
                                             double divergence_deg);

}  // namespace lg
