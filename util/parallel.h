// A parallel for-loop over indices, with the first exception carried back.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace sleight {

// The threads an option's `threads` asks for: itself, or one per core for 0
// (or less).
inline int ThreadCount(int threads) {
  return threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));
}

// body(i) for every i in [0, count), on `threads` threads (the caller's
// among them; 0: one per core), items taken in order as threads free up.
// The first exception stops further items and is rethrown here.
inline void ParallelFor(size_t count, int threads,
                        const std::function<void(size_t)>& body) {
  threads = ThreadCount(threads);
  std::atomic<size_t> next{0};
  std::exception_ptr failure;
  std::mutex mutex;
  auto work = [&] {
    for (size_t i; (i = next++) < count;) {
      try {
        body(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = count;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads && size_t(t) < count; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace sleight
