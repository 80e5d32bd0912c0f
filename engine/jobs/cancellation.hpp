#pragma once
// Cancellation and progress for long computations (DESIGN.md conventions). A token is cheap to copy;
// all copies share one flag.
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

namespace ambstudio::jobs {

class CancellationToken {
 public:
  CancellationToken() : flag_(std::make_shared<std::atomic<bool>>(false)) {}
  void cancel() const { flag_->store(true, std::memory_order_relaxed); }
  bool is_cancelled() const { return flag_->load(std::memory_order_relaxed); }
  /// Throws ambstudio::Cancelled if cancel() was called on any copy.
  void throw_if_cancelled() const;

 private:
  std::shared_ptr<std::atomic<bool>> flag_;
};

/// Called with the completed fraction in [0, 1] and a short message. May be called from worker threads:
/// a GUI must marshal it to its own thread.
using ProgressCallback = std::function<void(double fraction, const std::string& message)>;

/// Independent, well-mixed seed for task `index` of a batch started with `base_seed` (SplitMix64), so that
/// a task's random stream does not depend on which thread runs it or in which order.
std::uint64_t task_seed(std::uint64_t base_seed, std::uint64_t index);

}  // namespace ambstudio::jobs
