// One eye-path sample at a time: a camera pixel's luminance or a detector cell's illuminance,
// by path tracing with next-event estimation at diffuse vertices. Used by the path tracer
// (method "path") and by the combined solver for its detector cells.
//
// Paths follow specular surfaces, sample Lambertian lobes by their cosine and connect every
// diffuse vertex to a light by a shadow ray; emission is counted directly only at the end of a
// purely specular chain (the light sample covers it otherwise). A shadow ray cannot pass glass
// or mirrors, so light reaching a diffuse vertex through them is left to chance.
// Russian roulette depends on the throughput only, without the radiance scaling (n1/n2)^2 of
// refraction (pbrt-v4's etaScale): inside PMMA the throughput is 0.45 though nothing is lost,
// and a lossless TIR chain is never cut.
#pragma once

#include <cstdint>
#include <vector>

#include "core/primary_guide.h"
#include "core/sampler.h"
#include "core/scene.h"

namespace lg {

class path_sampler {
 public:
  path_sampler(const scene& s, int max_depth);

  // Luminance (cd/m^2) of one sample of pixel `pixel` of camera c. With a guide and a lens
  // (or a meter's aperture), the lens point is drawn from guide pixel `guided`'s density and the
  // sample recorded there (core/primary_guide.h).
  double camera_sample(size_t camera, int pixel, sample_stream& u, uint64_t& segments,
                       primary_guide* guide = nullptr, size_t guided = 0) const;
  // Illuminance (lux) of one sample of cell `cell` of detector d: a point uniform in the cell,
  // E = light sampled directly plus pi x the radiance of a cosine-sampled ray.
  double detector_sample(size_t detector, int cell, sample_stream& u, uint64_t& segments) const;

  // Emitted luminance reaching x along the sampled light direction, by one light sample for a
  // diffuse vertex with BSDF value f and normal n (next-event estimation).
  double direct_light(const vec3& x, const vec3& n, double f, sample_stream& u,
                      uint64_t& segments) const;
  // Radiance arriving at o from direction -d. count_emission: whether emission reached next
  // counts (false right after a diffuse vertex whose light sample covered it). With `first`,
  // the ray's first hit is given (at o: an eye path that starts on a face), and detector `own`
  // lying on that face is not met there (the path starts from it).
  double radiance(vec3 o, vec3 d, media_stack media, bool count_emission, sample_stream& u,
                  uint64_t& segments, const ray_hit* first = nullptr, int own = -1) const;

 private:
  // The hit on the object face that detector d lies on at p (core/face_attachments.h), if any.
  bool face_under(size_t d, const vec3& p, ray_hit& h) const;
  std::vector<media_stack> detector_media(size_t d) const;
  // Illuminance of one sample of a surface receiver's cell: a point uniform on the faces in it.
  double receiver_sample(size_t d, int cell, sample_stream& u, uint64_t& segments) const;
  struct side_media {
    unsigned geom;
    media_stack plus, minus;  // on the side a face's winding normal points to, and the other
  };

  const scene& s_;
  int max_depth_;
  std::vector<media_stack> camera_media_;
  std::vector<std::vector<media_stack>> detector_media_;  // per detector: one, or one per cell
  // Per detector lying on faces: the media on its side of them (empty stack otherwise).
  std::vector<media_stack> layer_media_;
  // Per surface receiver: the media on either side of its faces, per geometry.
  std::vector<std::vector<side_media>> receiver_media_;
  std::vector<luminance_camera::frame_axes> camera_axes_;
};

}  // namespace lg
