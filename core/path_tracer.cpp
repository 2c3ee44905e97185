#include "core/path_tracer.h"

#include <pmmintrin.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <xmmintrin.h>

#include <chrono>

#include "core/path_sampler.h"

namespace lg {
namespace {

class path_tracer {
 public:
  path_tracer(const scene& s, const path_settings& st) : s_(s), st_(st), ps_(s, st.max_depth) {
    for (const auto& d : s.detectors()) {
      offsets_.push_back(points_);
      points_ += size_t(d.cell_count());
    }
    detector_points_ = points_;
    for (const auto& c : s.cameras()) {
      offsets_.push_back(points_);
      points_ += size_t(c.pixel_count());
    }
  }

  path_result run() {
    const auto start = std::chrono::steady_clock::now();
    std::vector<double> sum(points_, 0.0), sum2(points_, 0.0), pass(points_, 0.0);
    std::vector<uint64_t> segments(points_, 0);
    const int threads = st_.threads > 0 ? st_.threads : tbb::info::default_concurrency();
    tbb::task_arena arena(threads);
    path_result res;
    int p = 0;
    for (; p < st_.passes; ++p) {
      if (st_.cancel && st_.cancel->load()) break;
      arena.execute([&] {
        tbb::parallel_for(tbb::blocked_range<size_t>(0, points_, 64), [&](const auto& range) {
          _MM_SET_FLUSH_ZERO_MODE(_MM_FLUSH_ZERO_ON);
          _MM_SET_DENORMALS_ZERO_MODE(_MM_DENORMALS_ZERO_ON);
          for (size_t k = range.begin(); k != range.end(); ++k) {
            double v = 0.0;
            for (int j = 0; j < st_.samples_per_pass; ++j) {
              sample_stream u(st_.seed, k, uint64_t(p) * uint64_t(st_.samples_per_pass) + uint64_t(j));
              v += sample_point(k, u, segments[k]);
            }
            pass[k] = v / st_.samples_per_pass;
          }
        });
      });
      for (size_t k = 0; k < points_; ++k) sum[k] += pass[k], sum2[k] += pass[k] * pass[k];
      if (st_.progress) st_.progress(p + 1, st_.passes);
      if (st_.time_limit_s > 0.0 &&
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >=
              st_.time_limit_s) {
        ++p;
        break;
      }
    }
    res.passes_done = p;
    res.complete = p == st_.passes || (st_.time_limit_s > 0.0 && !(st_.cancel && st_.cancel->load()));
    const int P = std::max(1, p);
    const auto image = [&](size_t offset, int w, int h) {
      sppm_image img;
      img.width = w;
      img.height = h;
      for (size_t k = offset; k < offset + size_t(w) * h; ++k) {
        const double mean = sum[k] / P;
        img.value.push_back(mean);
        img.stderr_.push_back(P > 1 ? std::sqrt(std::max(0.0, sum2[k] / P - mean * mean) / (P - 1)) : 0.0);
      }
      return img;
    };
    size_t i = 0;
    for (const auto& d : s_.detectors()) res.detectors.push_back(image(offsets_[i++], d.nx, d.ny));
    for (const auto& c : s_.cameras()) res.cameras.push_back(image(offsets_[i++], c.width, c.height));
    for (uint64_t n : segments) res.segments += n;
    res.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return res;
  }

 private:
  double sample_point(size_t k, sample_stream& u, uint64_t& segments) const {
    if (k < detector_points_) {
      size_t d = 0;
      while (d + 1 < s_.detectors().size() && k >= offsets_[d + 1]) ++d;
      return ps_.detector_sample(d, int(k - offsets_[d]), u, segments);
    }
    size_t c = 0;
    while (c + 1 < s_.cameras().size() && k >= offsets_[s_.detectors().size() + c + 1]) ++c;
    return ps_.camera_sample(c, int(k - offsets_[s_.detectors().size() + c]), u, segments);
  }

  const scene& s_;
  const path_settings& st_;
  path_sampler ps_;
  size_t points_ = 0, detector_points_ = 0;
  std::vector<size_t> offsets_;
};

}  // namespace

path_result run_path_tracer(const scene& s, const path_settings& st) {
  if (s.sources().empty()) throw std::invalid_argument("the scene has no sources");
  path_tracer pt(s, st);
  return pt.run();
}

}  // namespace lg
