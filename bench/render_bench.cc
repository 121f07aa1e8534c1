#include "bench/render_bench.h"

#include <algorithm>
#include <atomic>
#include <chrono>
#include <random>

#include "models/rig_loader.h"
#include "render/render_pool.h"
#include "util/error.h"
#include "util/parallel.h"

namespace sleight {
namespace {

// Random configurations within the joint limits and small wrist turns, so
// that the benchmark draws the variety a database generator would.
std::vector<HandPose> RandomPoses(size_t count, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<HandPose> poses(count);
  for (HandPose& pose : poses) {
    for (int d = 0; d < kNumFingerDofs; ++d) {
      const DofLimit& limit = DofLimits(d);
      pose.angles_deg[d] =
          std::uniform_real_distribution<double>(limit.min_deg, limit.max_deg)(rng);
    }
    pose.yaw_deg = std::uniform_real_distribution<double>(-40, 40)(rng);
  }
  return poses;
}

double Measure(RenderPool& pool, const std::vector<HandPose>& poses, int size,
               unsigned outputs, double seconds) {
  const Camera camera = MakeCamera(size, size, ViewPlacement{});
  auto make = [&](size_t i) {
    RenderRequest request;
    request.pose = poses[i % poses.size()];
    request.camera = camera;
    request.outputs = outputs;
    return request;
  };
  std::atomic<size_t> checksum{0};
  auto consume = [&](size_t, RenderResult& r) {
    const Image8& image = outputs == kOutputMask ? r.mask : r.grey;
    checksum += image.pixels[image.pixels.size() / 2];  // keep the read-back observable
  };
  pool.Run(64, make, consume);  // warm-up
  using Clock = std::chrono::steady_clock;
  const auto start = Clock::now();
  size_t rendered = 0;
  // Batches grow to 512, so that a short record (a test's) stays short.
  for (size_t batch = 64;
       std::chrono::duration<double>(Clock::now() - start).count() < seconds;
       batch = std::min<size_t>(512, 2 * batch)) {
    pool.Run(batch, make, consume);
    rendered += batch;
  }
  const double elapsed = std::chrono::duration<double>(Clock::now() - start).count();
  (void)checksum;
  return rendered / elapsed;
}

}  // namespace

void RenderBenchOptions::Check() const {
  if (!(seconds_per_case > 0 && seconds_per_case <= 600))
    throw OptionError("--seconds: must be in (0, 600]");
  for (int s : sizes)
    if (s < 16 || s > 4096) throw OptionError("bench: sizes must be 16..4096");
  if (max_threads < 0 || max_threads > 256)
    throw OptionError("--threads: must be 0..256");
}

std::vector<RenderBenchRecord> RunRenderBench(const RenderBenchOptions& options) {
  options.Check();
  const HandRig rig = LoadDefaultRig(Side::kRight);
  const std::vector<HandPose> poses = RandomPoses(1024, options.seed);
  const int cores = ThreadCount(options.max_threads);
  std::vector<int> thread_counts{1};
  if (cores > 1) thread_counts.push_back(cores);
  std::vector<RenderBenchRecord> records;
  RendererOptions opengl;
  opengl.cpu_silhouettes = false;
  for (int threads : thread_counts) {
    RenderPool pool(rig, threads), opengl_pool(rig, threads, opengl);
    for (int size : options.sizes) {
      // The two silhouette paths one after the other, so that their ratio
      // sees the same machine.
      records.push_back(
          {size, "silhouette", "cpu", threads,
           Measure(pool, poses, size, kOutputMask, options.seconds_per_case)});
      records.push_back(
          {size, "silhouette", "opengl", threads,
           Measure(opengl_pool, poses, size, kOutputMask, options.seconds_per_case)});
      records.push_back(
          {size, "shaded", "opengl", threads,
           Measure(pool, poses, size, kOutputGrey, options.seconds_per_case)});
    }
  }
  return records;
}

}  // namespace sleight
