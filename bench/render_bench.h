// Render throughput: renders a second for silhouettes and shaded images at
// 128 and 256 pixels, one thread and all cores, read-back included.
// Silhouettes are measured on both paths in the same run: rasterised on the
// CPU (the default, render/silhouette_raster.h) and drawn with OpenGL.
#pragma once

#include <string>
#include <vector>

namespace sleight {

struct RenderBenchRecord {
  int size;
  std::string output;  // "silhouette" or "shaded"
  std::string path;    // "cpu" (silhouettes rasterised on the CPU) or "opengl"
  int threads;
  double renders_per_s;
};

struct RenderBenchOptions {
  double seconds_per_case = 2.0;  // measuring time per record
  std::vector<int> sizes{128, 256};
  int max_threads = 0;  // 0: the machine's cores
  unsigned seed = 1;    // for the random poses rendered
  void Check() const;
};

std::vector<RenderBenchRecord> RunRenderBench(const RenderBenchOptions& options);

}  // namespace sleight
