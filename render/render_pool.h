// Rendering on several threads: one Renderer (and OSMesa context) per worker.
#pragma once

#include <functional>
#include <memory>
#include <vector>

#include "render/renderer.h"

namespace sleight {

class RenderPool {
 public:
  // `threads` <= 0 means one per core. The rig must outlive the pool.
  RenderPool(const HandRig& rig, int threads, RendererOptions options = {});
  ~RenderPool();
  RenderPool(const RenderPool&) = delete;
  RenderPool& operator=(const RenderPool&) = delete;

  int num_threads() const;

  // For every i in [0, count), on some worker: result = render(make(i)), then
  // consume(i, result). Both callbacks run on worker threads, concurrently.
  // Returns when all are done; the first exception thrown is rethrown here
  // (the remaining items are skipped).
  void Run(size_t count, const std::function<RenderRequest(size_t)>& make,
           const std::function<void(size_t, RenderResult&)>& consume);

  // Renders every request; results in request order.
  std::vector<RenderResult> RenderAll(const std::vector<RenderRequest>& requests);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sleight
