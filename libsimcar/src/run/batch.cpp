// Parallel runs: see simcar/run/batch.hpp.
#include "simcar/run/batch.hpp"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>

#include "simcar/core/error.hpp"

namespace simcar {

void parallel_for(int n, int jobs, const std::function<void(int)>& body) {
  if (jobs <= 0) jobs = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  jobs = std::min(jobs, std::max(n, 1));
  std::atomic<int> next{0};
  std::mutex guard;
  std::exception_ptr first;  // the first exception a body threw
  const auto worker = [&] {
    for (int i = next++; i < n; i = next++) {
      try {
        body(i);
      } catch (...) {  // no further index starts; rethrown once every thread has ended
        const std::lock_guard<std::mutex> l(guard);
        if (!first) first = std::current_exception();
        next = n;
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& t : pool) t.join();
  if (first) std::rethrow_exception(first);
}

std::vector<BatchResult> run_batch(const std::vector<BatchItem>& items, int jobs, const Progress& progress) {
  const int total = static_cast<int>(items.size());
  std::vector<BatchResult> results(items.size());
  std::mutex report;
  int done = 0, failed = 0;
  parallel_for(total, jobs, [&](int i) {
    BatchResult& r = results[static_cast<std::size_t>(i)];
    try {
      r.run = run_scenario(items[static_cast<std::size_t>(i)].scenario, items[static_cast<std::size_t>(i)].options);
      r.ok = true;
    } catch (const std::exception& e) {
      r.error = e.what();
    }
    const std::lock_guard<std::mutex> lock(report);
    ++done;
    if (!r.ok) ++failed;
    if (progress) progress(done, total, failed);
  });
  return results;
}

}  // namespace simcar
