#include "engine/parallel/task_pool.h"

#include <algorithm>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

namespace atlas {
namespace {

// One parallel_for call: indices are claimed in order under the pool's lock.
struct Loop {
  size_t n = 0;
  size_t next = 0;      // first unclaimed index
  size_t finished = 0;  // indices run (or skipped after an error)
  const std::function<void(size_t)>* body = nullptr;
  std::exception_ptr error;
  std::condition_variable all_finished;
};

class Pool {
 public:
  ~Pool() { resize(0); }

  void set_threads(int n) {
    const int threads = n > 0 ? n : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    if (threads == threads_ && workers_.size() == static_cast<size_t>(threads - 1)) return;  // as it is
    resize(threads - 1);
    threads_ = threads;
  }

  int threads() {
    std::call_once(started_, [this] {
      if (threads_ == 0) set_threads(0);
    });
    return threads_;
  }

  void run(size_t n, const std::function<void(size_t)>& body) {
    if (n == 0) return;
    if (threads() == 1 || n == 1) {
      for (size_t i = 0; i < n; ++i) body(i);
      return;
    }
    Loop loop;
    loop.n = n;
    loop.body = &body;
    std::unique_lock<std::mutex> lock(mutex_);
    open_.push_back(&loop);
    work_.notify_all();
    // The caller works on its own loop until every index is claimed, then waits for the rest.
    while (loop.next < loop.n) run_one(&loop, lock);
    loop.all_finished.wait(lock, [&] { return loop.finished == loop.n; });
    lock.unlock();
    if (loop.error) std::rethrow_exception(loop.error);
  }

 private:
  // Claims and runs the next index of `loop`; called and returns with the lock held.
  void run_one(Loop* loop, std::unique_lock<std::mutex>& lock) {
    const size_t i = loop->next++;
    if (loop->next == loop->n) open_.erase(std::find(open_.begin(), open_.end(), loop));
    const bool skip = static_cast<bool>(loop->error);
    lock.unlock();
    std::exception_ptr error;
    if (!skip) {
      try {
        (*loop->body)(i);
      } catch (...) {
        error = std::current_exception();
      }
    }
    lock.lock();
    if (error && !loop->error) loop->error = error;
    if (++loop->finished == loop->n) loop->all_finished.notify_all();
  }

  void worker() {
    std::unique_lock<std::mutex> lock(mutex_);
    for (;;) {
      work_.wait(lock, [&] { return stopping_ || !open_.empty(); });
      if (stopping_) return;
      // The innermost (newest) loop first: an item's trials finish before new items start.
      run_one(open_.back(), lock);
    }
  }

  void resize(int workers) {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    work_.notify_all();
    for (std::thread& t : workers_) t.join();
    workers_.clear();
    stopping_ = false;
    for (int k = 0; k < workers; ++k) workers_.emplace_back([this] { worker(); });
  }

  std::mutex mutex_;
  std::condition_variable work_;
  std::vector<Loop*> open_;  // loops with unclaimed indices, oldest first
  std::vector<std::thread> workers_;
  bool stopping_ = false;
  int threads_ = 0;
  std::once_flag started_;
};

Pool& pool() {
  static Pool p;
  return p;
}

}  // namespace

void set_worker_threads(int n) {
  if (n < 0) throw std::invalid_argument("thread count must be at least 1 (0: one per core), got " + std::to_string(n));
  pool().set_threads(n);
}

int worker_threads() { return pool().threads(); }

void parallel_for(size_t n, const std::function<void(size_t)>& body) { pool().run(n, body); }

}  // namespace atlas
