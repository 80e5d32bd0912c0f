#pragma once
// ThreadPool: runs batches of independent, cancellable tasks on a fixed number of threads (oneTBB's
// task arena underneath). Results are stored by task index, so they are identical whatever the thread
// count; each task derives its randomness from task_seed(base, index).
#include <functional>
#include <future>
#include <memory>
#include <vector>

#include "jobs/cancellation.hpp"

namespace ambstudio::jobs {

struct BatchOptions {
  CancellationToken cancel;
  ProgressCallback progress;  ///< called after each finished task (serialized; may run on a worker thread)
  std::string label = "batch";
};

class ThreadPool {
 public:
  /// threads = 0: one per hardware thread.
  explicit ThreadPool(int threads = 0);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  int threads() const;

  /// Runs task(i) for i in [0, count) in parallel and returns the results in index order.
  /// Throws ambstudio::Cancelled if cancelled (remaining tasks are skipped), or the first task exception.
  template <class Task>
  auto map(std::size_t count, Task task, const BatchOptions& options = {}) -> std::vector<decltype(task(std::size_t{}))>;

  /// Starts `job` asynchronously on the pool and returns at once (the GUI's way to stay responsive).
  template <class Job>
  auto submit(Job job) -> std::future<decltype(job())>;

 private:
  void run_indexed(std::size_t count, const std::function<void(std::size_t)>& body, const BatchOptions& options);
  void enqueue(std::function<void()> work);
  struct Arena;  // oneTBB stays out of this header (its names clash with Qt's macros)
  std::unique_ptr<Arena> arena_;
};

template <class Task>
auto ThreadPool::map(std::size_t count, Task task, const BatchOptions& options)
    -> std::vector<decltype(task(std::size_t{}))> {
  std::vector<decltype(task(std::size_t{}))> results(count);
  run_indexed(count, [&](std::size_t i) { results[i] = task(i); }, options);
  return results;
}

template <class Job>
auto ThreadPool::submit(Job job) -> std::future<decltype(job())> {
  auto packaged = std::make_shared<std::packaged_task<decltype(job())()>>(std::move(job));
  auto future = packaged->get_future();
  enqueue([packaged] { (*packaged)(); });
  return future;
}

}  // namespace ambstudio::jobs
