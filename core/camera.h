// Luminance cameras and luminance meters: eye-path origins whose pixels estimate the mean
// luminance (cd/m^2) over their rays.
//   camera  a pinhole, or a thin lens when aperture_radius_mm > 0 (focused at
//           focus_distance_mm along the view axis), the way imaging photometers and the eye see
//           a small LED through a guide. fov_deg is the full vertical field of view; pixels are
//           square. A pixel's value is the mean radiance over its area on the image plane and,
//           with a lens, over the lens disc (no cos^4 vignetting: a calibrated luminance).
//   meter   one reading: the radiance averaged over the aperture disc (radius
//           aperture_radius_mm, normal to `direction`, 0 = a point) and the acceptance cone of
//           half_angle_deg, weighted by the cosine to the axis (the flux through the aperture
//           inside the cone over its etendue), as a spot luminance meter reads.
#pragma once

#include <array>
#include <string>

#include "core/math.h"
#include "core/sampling.h"

namespace lg {

enum class camera_kind { camera, meter };

struct camera_ray {
  vec3 o, d;
};

struct luminance_camera {
  std::string id;
  camera_kind kind = camera_kind::camera;
  vec3 position = vec3::Zero();
  vec3 look_at = vec3::UnitZ();  // meter: position + direction
  vec3 up = vec3::UnitY();
  double fov_deg = 40.0;
  int width = 64, height = 64;  // meter: 1 x 1
  double aperture_radius_mm = 0.0;
  double focus_distance_mm = 0.0;  // camera with a lens: distance of the plane in focus
  double half_angle_deg = 0.0;     // meter: acceptance half-angle

  vec3 forward() const { return (look_at - position).normalized(); }

  // The camera's axes and image half-sizes, computed once per camera for the per-sample calls.
  struct frame_axes {
    vec3 f, r, u;
    double half_w = 0.0, half_h = 0.0;
  };
  frame_axes axes() const {
    frame_axes a;
    a.f = forward();
    a.r = a.f.cross(up).normalized();
    a.u = a.r.cross(a.f);
    a.half_h = std::tan(0.5 * deg_to_rad(fov_deg));
    a.half_w = a.half_h * double(width) / double(height);
    return a;
  }

  // Direction through image point (x, y) in pixel units, x right, y down, (0, 0) the top-left,
  // through the centre of the lens.
  vec3 ray_direction(double x, double y) const { return ray_direction(axes(), x, y); }
  vec3 ray_direction(const frame_axes& a, double x, double y) const {
    const double sx = (2.0 * x / width - 1.0) * a.half_w;
    const double sy = (1.0 - 2.0 * y / height) * a.half_h;
    return (a.f + sx * a.r + sy * a.u).normalized();
  }

  // The ray of image point (x, y) (pixel units; for a meter [0,1)^2 picks a direction in the
  // cone) and lens sample (lu, lv) in [0,1)^2.
  camera_ray generate_ray(double x, double y, double lu, double lv) const {
    return generate_ray(axes(), x, y, lu, lv);
  }
  camera_ray generate_ray(const frame_axes& a, double x, double y, double lu, double lv) const {
    vec3 o = position;
    if (aperture_radius_mm > 0.0) {
      const Eigen::Vector2d p = sample_uniform_disc(lu, lv) * aperture_radius_mm;
      o += p.x() * a.r + p.y() * a.u;
    }
    if (kind == camera_kind::meter) {
      // Uniform over the projected solid angle of the cone: a uniform disc of radius sin(a).
      const Eigen::Vector2d q = sample_uniform_disc(x, y) * std::sin(deg_to_rad(half_angle_deg));
      const double z = safe_sqrt(1.0 - q.squaredNorm());
      return {o, (q.x() * a.r + q.y() * a.u + z * a.f).normalized()};
    }
    const vec3 d = ray_direction(a, x, y);
    if (aperture_radius_mm <= 0.0) return {o, d};
    const vec3 focus = position + d * (focus_distance_mm / d.dot(a.f));
    return {o, (focus - o).normalized()};
  }

  // Ray differentials of a sample, each a half-width of the sample's footprint: the change of
  // the ray for half a pixel step in x and in y (for a meter: the cone's half-angle) and for a
  // lens offset of one aperture radius along the two lens axes, as (do, dd) pairs. A pinhole
  // has zero lens differentials.
  std::array<camera_ray, 4> differentials(double x, double y, double lu, double lv) const {
    const camera_ray base = generate_ray(x, y, lu, lv);
    const auto diff = [&](const camera_ray& c) { return camera_ray{c.o - base.o, c.d - base.d}; };
    std::array<camera_ray, 4> out{camera_ray{vec3::Zero(), vec3::Zero()},
                                  camera_ray{vec3::Zero(), vec3::Zero()},
                                  camera_ray{vec3::Zero(), vec3::Zero()},
                                  camera_ray{vec3::Zero(), vec3::Zero()}};
    if (kind == camera_kind::meter) {
      const double a = deg_to_rad(half_angle_deg);
      const vec3 f = forward(), r = f.cross(up).normalized(), u = r.cross(f);
      out[0] = {vec3::Zero(), a * r};
      out[1] = {vec3::Zero(), a * u};
      out[2] = {aperture_radius_mm * r, vec3::Zero()};
      out[3] = {aperture_radius_mm * u, vec3::Zero()};
      return out;
    }
    out[0] = diff(generate_ray(x + 0.5, y, lu, lv));
    out[1] = diff(generate_ray(x, y + 0.5, lu, lv));
    if (aperture_radius_mm > 0.0) {
      const vec3 f = forward(), r = f.cross(up).normalized(), u = r.cross(f);
      const vec3 focus = base.o + base.d * (focus_distance_mm / base.d.dot(f));
      for (int k = 0; k < 2; ++k) {
        const vec3 o = base.o + aperture_radius_mm * (k == 0 ? r : u);
        out[2 + k] = {o - base.o, (focus - o).normalized() - base.d};
      }
    }
    return out;
  }

  int pixel_count() const { return width * height; }
};

}  // namespace lg
