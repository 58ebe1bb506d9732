// SPDX-License-Identifier: GPL-3.0-or-later
#pragma once
// Independent tasks on the cores there are (private to app/src): the
// strategies of a scenario, the tables of a report being written or read.
#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <system_error>
#include <thread>
#include <vector>

namespace glassgrind::app::detail {

/// Tells a running task of parallel_for that a task with a lower index has
/// failed: its own result will not be used, so it may stop early (by
/// throwing anything).
class ParallelStop {
 public:
  ParallelStop(const std::atomic<std::size_t>& failed, std::size_t index) : failed_(&failed), index_(index) {}
  bool operator()() const { return failed_->load(std::memory_order_relaxed) < index_; }

 private:
  const std::atomic<std::size_t>* failed_;
  std::size_t index_;
};

/// Threads parallel_for uses for n tasks: one per core, at most n, at least 1.
inline unsigned parallel_workers(std::size_t n) {
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  return static_cast<unsigned>(std::clamp<std::size_t>(n, 1, cores));
}

/// Runs task(i, stop) for every i in [0, n), handing the indexes out in
/// order to parallel_workers(n) threads (the calling one among them), and
/// returns when all are done. If tasks throw, the exception of the lowest
/// index that threw is rethrown: the same one a sequential loop would throw
/// first, whatever the timing. Tasks above a failed index are not started,
/// and the running ones see stop() turn true.
template <class Task>
void parallel_for(std::size_t n, const Task& task) {
  if (n == 0) return;
  std::atomic<std::size_t> next{0};
  std::atomic<std::size_t> failed{n};  // lowest index that threw so far
  std::vector<std::exception_ptr> errors(n);
  auto work = [&] {
    for (;;) {
      const std::size_t i = next.fetch_add(1);
      if (i >= n || failed.load() < i) return;
      try {
        task(i, ParallelStop(failed, i));
      } catch (...) {
        errors[i] = std::current_exception();
        std::size_t lowest = failed.load();
        while (i < lowest && !failed.compare_exchange_weak(lowest, i)) {
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (unsigned w = 1; w < parallel_workers(n); ++w) {
    try {
      pool.emplace_back(work);
    } catch (const std::system_error&) {
      break;  // no more threads to be had: the ones there are do the work
    }
  }
  work();
  for (auto& t : pool) t.join();
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

}  // namespace glassgrind::app::detail
