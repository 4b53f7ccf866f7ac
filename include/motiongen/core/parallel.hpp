// A small fixed thread pool for the data-parallel loops of the methods (STOMP's rollouts, a
// vectorized environment's steps): `run(n, f)` calls f(task, thread) for every task in [0, n),
// thread t taking the contiguous block [t·n/T, (t+1)·n/T). The block assignment is fixed, so a
// caller that keeps one workspace per thread and derives its random streams from the task index
// (Rng::split) gets the same result whatever the thread count. Needs the standard library only.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <exception>
#include <mutex>
#include <thread>
#include <type_traits>
#include <utility>
#include <vector>

#include "motiongen/core/error.hpp"
#include "motiongen/core/types.hpp"

namespace motiongen {

/// T − 1 worker threads plus the calling thread. Not copyable or movable (the workers point at
/// it). One `run` at a time: `run` is not re-entrant and must be called from one thread.
class ThreadPool {
 public:
  /// threads >= 1; 1 runs everything on the calling thread and starts no worker.
  explicit ThreadPool(int threads) : threads_(threads) {
    check(threads >= 1, "ThreadPool: threads must be at least 1, got ", threads);
    workers_.reserve(static_cast<std::size_t>(threads - 1));
    for (int t = 1; t < threads; ++t) workers_.emplace_back([this, t] { worker(t); });
  }
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;
  ThreadPool(ThreadPool&&) = delete;
  ThreadPool& operator=(ThreadPool&&) = delete;

  ~ThreadPool() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    start_.notify_all();
    for (auto& w : workers_) w.join();
  }

  [[nodiscard]] int size() const { return threads_; }

  /// The first task of thread `t`'s block when n tasks are split over `threads` threads.
  [[nodiscard]] static Index block_begin(Index n, int threads, int t) {
    return static_cast<Index>((static_cast<std::int64_t>(n) * t) / threads);
  }

  /// Calls f(task, thread) for every task in [0, n) and returns when all are done. An exception
  /// thrown by f is rethrown here (the first one; the other blocks still run to completion).
  /// Allocation-free: f is passed by address, never copied into a std::function.
  template <class F>
  void run(Index n, F&& f) {
    check(n >= 0, "ThreadPool::run: the task count must not be negative, got ", n);
    using Fn = std::remove_reference_t<F>;
    Fn* fp = &f;
    auto trampoline = [](void* ctx, Index task, int thread) { (*static_cast<Fn*>(ctx))(task, thread); };
    if (threads_ == 1 || n <= 1) {
      for (Index i = 0; i < n; ++i) f(i, 0);
      return;
    }
    {
      std::lock_guard<std::mutex> lock(mutex_);
      ctx_ = static_cast<void*>(fp);
      call_ = trampoline;
      n_ = n;
      pending_ = threads_ - 1;
      error_ = nullptr;
      ++generation_;
    }
    start_.notify_all();
    run_block(0);
    std::unique_lock<std::mutex> lock(mutex_);
    done_.wait(lock, [this] { return pending_ == 0; });
    if (error_) std::rethrow_exception(std::exchange(error_, nullptr));
  }

 private:
  void run_block(int t) {
    const Index begin = block_begin(n_, threads_, t), end = block_begin(n_, threads_, t + 1);
    try {
      for (Index i = begin; i < end; ++i) call_(ctx_, i, t);
    } catch (...) {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!error_) error_ = std::current_exception();
    }
  }

  void worker(int t) {
    std::uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(mutex_);
        start_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      run_block(t);
      bool last = false;
      {
        std::lock_guard<std::mutex> lock(mutex_);
        last = --pending_ == 0;
      }
      if (last) done_.notify_one();
    }
  }

  int threads_;
  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable start_, done_;
  std::uint64_t generation_ = 0;
  bool stop_ = false;
  void* ctx_ = nullptr;
  void (*call_)(void*, Index, int) = nullptr;
  Index n_ = 0;
  int pending_ = 0;
  std::exception_ptr error_;
};

}  // namespace motiongen
