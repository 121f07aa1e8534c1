// Database generation speed: samples a second, rendering, degradation,
// compression and writing included.
#pragma once

namespace sleight {

struct SynthBenchResult {
  long samples;
  int size;
  int threads;
  double seconds;
  double samples_per_s;
};

// Generates `samples` (rounded up to whole letters x views) at `size` pixels
// into a temporary folder, which it removes; `segment`: with segmentation
// in the loop (SynthOptions::segment).
SynthBenchResult RunSynthBench(long samples, int size, int threads, bool segment = false);

}  // namespace sleight
