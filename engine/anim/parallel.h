// A bounded parallel loop over independent items (poses), with std::thread.
#pragma once

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace strata::anim {

/// Number of worker threads for `requested` (0: hardware concurrency), at least 1.
inline int workerCount(int requested, int items) {
  int n = requested > 0 ? requested : static_cast<int>(std::thread::hardware_concurrency());
  return std::max(1, std::min(n, std::max(items, 1)));
}

/// Calls fn(i) for i in [0, n) on up to `threads` threads; each index runs exactly once.
/// The first exception thrown by fn is rethrown here after all threads joined.
template <class F>
void parallelFor(int n, int threads, F&& fn) {
  const int workers = workerCount(threads, n);
  if (workers <= 1 || n <= 1) {
    for (int i = 0; i < n; ++i) fn(i);
    return;
  }
  std::atomic<int> next{0};
  std::exception_ptr error;
  std::mutex errorMutex;
  auto body = [&] {
    for (int i = next.fetch_add(1); i < n; i = next.fetch_add(1)) {
      try {
        fn(i);
      } catch (...) {
        std::lock_guard<std::mutex> lock(errorMutex);
        if (!error) error = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  pool.reserve(static_cast<std::size_t>(workers - 1));
  for (int t = 0; t + 1 < workers; ++t) pool.emplace_back(body);
  body();
  for (auto& th : pool) th.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace strata::anim
