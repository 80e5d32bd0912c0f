#include "jobs/thread_pool.hpp"

#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <atomic>
#include <condition_variable>
#include <mutex>
#include <exception>
#include <thread>

#include "core/errors.hpp"

namespace ambstudio::jobs {

void CancellationToken::throw_if_cancelled() const {
  if (is_cancelled()) throw Cancelled();
}

std::uint64_t task_seed(std::uint64_t base, std::uint64_t index) {
  std::uint64_t z = base + 0x9E3779B97F4A7C15ull * (index + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

struct ThreadPool::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
  // Submitted jobs still running; the destructor waits for them (enqueue guarantees a worker even for
  // a one-thread arena, unlike spawning into a task_group that nobody waits on).
  std::mutex mutex;
  std::condition_variable idle;
  int pending = 0;
};

ThreadPool::ThreadPool(int threads)
    : arena_(std::make_unique<Arena>(threads > 0 ? threads
                                                 : static_cast<int>(std::max(1u, std::thread::hardware_concurrency())))) {}

ThreadPool::~ThreadPool() {
  std::unique_lock<std::mutex> lock(arena_->mutex);
  arena_->idle.wait(lock, [&] { return arena_->pending == 0; });
}

int ThreadPool::threads() const { return arena_->arena.max_concurrency(); }

void ThreadPool::enqueue(std::function<void()> work) {
  {
    std::lock_guard<std::mutex> lock(arena_->mutex);
    ++arena_->pending;
  }
  Arena* a = arena_.get();
  a->arena.enqueue([a, work = std::move(work)] {
    work();
    std::lock_guard<std::mutex> lock(a->mutex);
    if (--a->pending == 0) a->idle.notify_all();
  });
}

void ThreadPool::run_indexed(std::size_t count, const std::function<void(std::size_t)>& body, const BatchOptions& o) {
  std::atomic<std::size_t> done{0};
  std::mutex progress_mutex, error_mutex;
  std::exception_ptr error;
  arena_->arena.execute([&] {
    tbb::parallel_for(tbb::blocked_range<std::size_t>(0, count, 1), [&](const tbb::blocked_range<std::size_t>& r) {
      for (std::size_t i = r.begin(); i != r.end(); ++i) {
        if (o.cancel.is_cancelled()) return;
        {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (error) return;
        }
        try {
          body(i);
        } catch (...) {
          std::lock_guard<std::mutex> lock(error_mutex);
          if (!error) error = std::current_exception();
          return;
        }
        const std::size_t finished = ++done;
        if (o.progress) {
          std::lock_guard<std::mutex> lock(progress_mutex);
          o.progress(double(finished) / double(count), o.label + ": " + std::to_string(finished) + "/" +
                                                           std::to_string(count));
        }
      }
    });
  });
  if (error) std::rethrow_exception(error);
  o.cancel.throw_if_cancelled();
}

}  // namespace ambstudio::jobs
