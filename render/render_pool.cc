#include "render/render_pool.h"

#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>

#include "util/error.h"
#include "util/parallel.h"

namespace sleight {

struct RenderPool::Impl {
  struct Job {
    size_t count = 0;
    const std::function<RenderRequest(size_t)>* make = nullptr;
    const std::function<void(size_t, RenderResult&)>* consume = nullptr;
    std::atomic<size_t> next{0};
    std::atomic<bool> failed{false};
    std::exception_ptr error;
  };

  const HandRig& rig;
  RendererOptions options;
  std::vector<std::thread> workers;
  std::mutex mutex;
  std::condition_variable wake, done;
  Job* job = nullptr;
  uint64_t generation = 0;
  int busy = 0;
  bool stopping = false;
  std::exception_ptr startup_error;
  int started = 0;

  Impl(const HandRig& r, int threads, RendererOptions o) : rig(r), options(o) {
    try {
      for (int t = 0; t < threads; ++t) workers.emplace_back([this] { WorkerLoop(); });
    } catch (const std::system_error& e) {
      Stop();
      throw ResourceError(std::string("cannot start render threads: ") + e.what());
    }
    std::unique_lock lock(mutex);
    done.wait(lock, [&] { return started == int(workers.size()); });
  }

  ~Impl() { Stop(); }

  void Stop() {
    {
      std::lock_guard lock(mutex);
      stopping = true;
    }
    wake.notify_all();
    for (std::thread& t : workers) t.join();
    workers.clear();
  }

  void WorkerLoop() {
    std::unique_ptr<Renderer> renderer;
    try {
      renderer = std::make_unique<Renderer>(rig, options);
    } catch (...) {
      std::lock_guard lock(mutex);
      if (!startup_error) startup_error = std::current_exception();
    }
    uint64_t seen = 0;
    {
      std::lock_guard lock(mutex);
      ++started;
    }
    done.notify_all();
    RenderResult result;
    while (true) {
      Job* current;
      {
        std::unique_lock lock(mutex);
        wake.wait(lock, [&] { return stopping || generation != seen; });
        if (stopping) return;
        seen = generation;
        current = job;
        if (!current) continue;  // that job finished before this worker woke
        ++busy;
      }
      while (renderer && !current->failed) {
        const size_t i = current->next++;
        if (i >= current->count) break;
        try {
          renderer->Render((*current->make)(i), &result);
          (*current->consume)(i, result);
        } catch (...) {
          std::lock_guard lock(mutex);
          if (!current->failed.exchange(true)) current->error = std::current_exception();
        }
      }
      {
        std::lock_guard lock(mutex);
        --busy;
      }
      done.notify_all();
    }
  }
};

RenderPool::RenderPool(const HandRig& rig, int threads, RendererOptions options) {
  impl_ = std::make_unique<Impl>(rig, ThreadCount(threads), options);
  if (impl_->startup_error) std::rethrow_exception(impl_->startup_error);
}

RenderPool::~RenderPool() = default;

int RenderPool::num_threads() const { return int(impl_->workers.size()); }

void RenderPool::Run(size_t count, const std::function<RenderRequest(size_t)>& make,
                     const std::function<void(size_t, RenderResult&)>& consume) {
  if (count == 0) return;
  Impl::Job job;
  job.count = count;
  job.make = &make;
  job.consume = &consume;
  {
    std::lock_guard lock(impl_->mutex);
    impl_->job = &job;
    ++impl_->generation;
  }
  impl_->wake.notify_all();
  {
    std::unique_lock lock(impl_->mutex);
    // Wait until every worker has taken this job and finished with it.
    impl_->done.wait(
        lock, [&] { return impl_->busy == 0 && (job.next >= count || job.failed); });
    impl_->job = nullptr;
  }
  if (job.error) std::rethrow_exception(job.error);
}

std::vector<RenderResult> RenderPool::RenderAll(
    const std::vector<RenderRequest>& requests) {
  std::vector<RenderResult> results(requests.size());
  Run(
      requests.size(), [&](size_t i) { return requests[i]; },
      [&](size_t i, RenderResult& r) { results[i] = r; });
  return results;
}

}  // namespace sleight
