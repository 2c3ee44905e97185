// Photon tracing throughput on a 200k-triangle hollow mirror pipe, against raw Embree
// rtcIntersect1 on the same mesh with rays recorded from the same photon paths, both on one
// thread. The ratio says how much of Embree's speed the tracer keeps (materials, media, tallies).
//
//   lightguide_bench                      # about 20 s
//   lightguide_bench --benchmark_filter=raw
#include <benchmark/benchmark.h>
#include <pmmintrin.h>
#include <xmmintrin.h>

#include <chrono>
#include <limits>
#include <memory>
#include <vector>

#include "core/photon_tracer.h"
#include "core/scene.h"
#include "core/shapes.h"

namespace {

using lg::vec3;

constexpr int segments_around = 1000, rings = 100;  // 2 * 1000 * 100 = 200k triangles
constexpr double radius = 25.0, length = 1000.0;    // aspect ratio L / D = 20

// Side wall of a cylinder along +z, open at both ends, normals pointing inward (the tracer does
// not care which way an open mirror faces; inward keeps the convention of a light pipe).
lg::triangle_mesh make_tube() {
  lg::triangle_mesh m;
  m.roles = {"wall"};
  for (int j = 0; j <= rings; ++j)
    for (int i = 0; i < segments_around; ++i) {
      const double phi = 2.0 * lg::pi * i / segments_around;
      m.add_vertex(vec3(radius * std::cos(phi), radius * std::sin(phi), length * j / rings));
    }
  const auto v = [](int i, int j) {
    return size_t(j) * segments_around + size_t(i % segments_around);
  };
  for (int j = 0; j < rings; ++j)
    for (int i = 0; i < segments_around; ++i) {
      m.add_triangle(v(i, j), v(i, j + 1), v(i + 1, j + 1));
      m.add_triangle(v(i, j), v(i + 1, j + 1), v(i + 1, j));
    }
  return m;
}

struct pipe_fixture {
  lg::scene s;
  std::vector<vec3> ray_o, ray_d;  // a sample of the photons' ray segments

  pipe_fixture() {
    const int wall = s.add_material("mirror", lg::make_mirror(0.95, 0.0));
    s.add_object({"pipe", make_tube(), {wall}, -1});
    lg::irradiance_detector exit;
    exit.id = "exit";
    exit.center = vec3(0.0, 0.0, length + 1.0);
    exit.normal = -vec3::UnitZ();
    exit.width = exit.height = 4.0 * radius;
    exit.nx = exit.ny = 20;
    s.add_detector(exit);
    // Lambertian entrance just inside the pipe: every angle up to grazing, like daylight input.
    s.add_source(
        lg::make_lambertian_disc(1000.0, vec3(0.0, 0.0, 0.5), vec3::UnitZ(), 0.96 * radius));
    s.commit();
    record_rays(1'000'000);
  }

  // Follows photons with the scene's own materials and records every segment they trace.
  void record_rays(size_t count) {
    ray_o.reserve(count);
    ray_d.reserve(count);
    for (uint64_t photon = 0; ray_o.size() < count; ++photon) {
      lg::pcg32 rng(7, photon);
      const lg::emission e = s.sources()[0]->sample(rng);
      vec3 o = e.position, d = e.direction;
      for (int bounce = 0; bounce < 10'000 && ray_o.size() < count; ++bounce) {
        ray_o.push_back(o);
        ray_d.push_back(d);
        lg::ray_hit h;
        if (!s.intersect(o, d, h)) break;
        const lg::surface& sf = s.surfaces()[h.surface];
        if (sf.detector >= 0) break;
        const double cos_d = d.dot(h.ng);
        const lg::interaction it{d, cos_d < 0.0 ? h.ng : vec3(-h.ng), 1.0, 1.0};
        const lg::scatter_result r = s.materials()[sf.material]->sample(it, rng);
        if (r.kind == lg::scatter_kind::absorbed) break;
        d = r.dir;
        o = lg::scene::offset_origin(h.p, h.ng, d);
      }
    }
  }
};

pipe_fixture& fixture() {
  static pipe_fixture f;
  return f;
}


// Raw Embree: one rtcIntersect1 per recorded ray, nothing else.
double run_raw(benchmark::State* state) {
  const pipe_fixture& f = fixture();
  _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
  _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
  const RTCScene rtc = f.s.embree_scene();
  uint64_t rays = 0, hits = 0;
  const auto start = std::chrono::steady_clock::now();
  const auto one_pass = [&] {
    for (size_t i = 0; i < f.ray_o.size(); ++i) {
      RTCIntersectContext ctx;
      rtcInitIntersectContext(&ctx);
      RTCRayHit rh;
      rh.ray.org_x = float(f.ray_o[i].x());
      rh.ray.org_y = float(f.ray_o[i].y());
      rh.ray.org_z = float(f.ray_o[i].z());
      rh.ray.dir_x = float(f.ray_d[i].x());
      rh.ray.dir_y = float(f.ray_d[i].y());
      rh.ray.dir_z = float(f.ray_d[i].z());
      rh.ray.tnear = 0.0f;
      rh.ray.tfar = std::numeric_limits<float>::infinity();
      rh.ray.mask = ~0u;
      rh.ray.time = 0.0f;
      rh.ray.flags = 0;
      rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
      rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
      rtcIntersect1(rtc, &ctx, &rh);
      hits += rh.hit.geomID != RTC_INVALID_GEOMETRY_ID;
    }
    rays += f.ray_o.size();
  };
  if (state) {
    for (auto _ : *state) one_pass();
  } else {
    one_pass();
  }
  benchmark::DoNotOptimize(hits);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (state) {
    state->SetItemsProcessed(int64_t(rays));
    state->counters["rays_per_s"] = double(rays) / seconds;
    state->counters["hit_fraction"] = double(hits) / double(rays);
    state->counters["triangles"] = double(f.s.triangle_count());
  }
  return double(rays) / seconds;
}

void BM_raw_intersect(benchmark::State& state) {
  run_raw(&state);
}

// The photon tracer on one thread: segments (rtcIntersect1 calls) per second of trace time.
void BM_trace_photons(benchmark::State& state) {
  const pipe_fixture& f = fixture();
  lg::trace_settings st;
  st.photons = uint64_t(state.range(0));
  st.threads = 1;
  uint64_t segments = 0, photons = 0, detected = 0;
  double seconds = 0.0, raw_sum = 0.0;
  int rounds = 0;
  for (auto _ : state) {
    // Raw rays and the tracer alternate, so both see the same machine load (shared machines
    // are noisy); the ratio uses the mean raw rate over these rounds.
    raw_sum += run_raw(nullptr);
    ++rounds;
    st.seed = 1 + state.iterations();
    const lg::trace_result r = lg::trace_photons(f.s, st);
    state.SetIterationTime(r.seconds);
    segments += r.segments;
    photons += r.ledger.emitted;
    detected += r.ledger.detected;
    seconds += r.seconds;
  }
  const double rate = double(segments) / seconds;
  state.SetItemsProcessed(int64_t(segments));
  state.counters["segments_per_s"] = rate;
  state.counters["segments_per_photon"] = double(segments) / double(photons);
  state.counters["transmission"] = double(detected) / double(photons);
  const double raw = raw_sum / rounds;
  state.counters["raw_rays_per_s"] = raw;
  state.counters["tracer_over_raw"] = rate / raw;
}

// Fixed iteration counts keep the whole run near 20 s. trace_photons reports up to 100 ms of
// polling latency in its seconds, so each call traces a few seconds' worth of photons.
BENCHMARK(BM_raw_intersect)->Unit(benchmark::kMillisecond)->Iterations(5);
BENCHMARK(BM_trace_photons)
    ->Arg(400'000)
    ->Unit(benchmark::kMillisecond)
    ->UseManualTime()
    ->Iterations(4);

}  // namespace

BENCHMARK_MAIN();
