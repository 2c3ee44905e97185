// Exact unpolarised Fresnel reflectance of a smooth dielectric interface.
#pragma once

namespace lg {

// Reflectance for light arriving at cos_i (> 0) from a medium of index n1 into n2.
// Returns 1 under total internal reflection. cos_t receives the cosine of the refracted ray.
double fresnel_dielectric(double cos_i, double n1, double n2, double* cos_t = nullptr);

}  // namespace lg
