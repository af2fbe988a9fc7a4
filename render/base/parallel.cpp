#include "render/base/parallel.h"

#include <algorithm>
#include <atomic>
#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace fluorosim {

int resolveThreads(int requested) {
  if (requested > 0) return requested;
  unsigned h = std::thread::hardware_concurrency();
  return h ? static_cast<int>(h) : 1;
}

namespace {

// The chunks of one loop: [k·chunk, min(n, (k + 1)·chunk)) for k < tasks, taken by whoever is free.
struct Job {
  const std::function<void(size_t, size_t)>* fn = nullptr;
  size_t n = 0, chunk = 0;
  int tasks = 0;
  std::atomic<int> next{0};
  int done = 0, helpers = 0, active = 0;  // chunks finished; workers wanted, workers inside (under the lock)
  std::exception_ptr error;
};

void runChunks(Job& job, std::mutex& m, std::condition_variable* finished = nullptr) {
  for (int k; (k = job.next.fetch_add(1)) < job.tasks;) {
    size_t b = static_cast<size_t>(k) * job.chunk, e = std::min(job.n, b + job.chunk);
    std::exception_ptr error;
    try {
      (*job.fn)(b, e);
    } catch (...) {
      error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(m);
    if (error && !job.error) job.error = error;
    if (++job.done == job.tasks && finished) finished->notify_all();
  }
}

// Persistent workers for parallelFor (starting threads for every loop cost more than many loops' work): one
// loop at a time; a loop started while another runs (from another thread, or nested in a chunk) starts threads
// of its own, as every loop did before.
class Pool {
 public:
  static Pool& instance() {
    static Pool* pool = new Pool;  // never destroyed: its workers wait until the process ends
    return *pool;
  }

  // Runs the job on the caller and threads − 1 workers; false (nothing run) when the pool is busy.
  bool run(Job& job, int threads) {
    bool idle = false;
    if (!busy_.compare_exchange_strong(idle, true)) return false;
    struct Release {
      std::atomic<bool>& busy;
      ~Release() { busy = false; }
    } release{busy_};
    {
      std::lock_guard<std::mutex> lock(m_);
      while (static_cast<int>(workers_.size()) < threads - 1) workers_.emplace_back([this] { work(); });
      job.helpers = threads - 1;
      job_ = &job;
      ++generation_;
    }
    wake_.notify_all();
    runChunks(job, m_, &done_);
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return job.done == job.tasks && job.active == 0; });
    job_ = nullptr;  // a worker waking later finds no job
    return true;
  }

 private:
  void work() {
    size_t seen = 0;
    std::unique_lock<std::mutex> lock(m_);
    for (;;) {
      wake_.wait(lock, [&] { return generation_ != seen; });
      seen = generation_;
      Job* job = job_;
      if (!job || job->helpers == 0) continue;
      --job->helpers;
      ++job->active;
      lock.unlock();
      runChunks(*job, m_, &done_);
      lock.lock();
      if (--job->active == 0) done_.notify_all();
    }
  }

  std::atomic<bool> busy_{false};
  std::mutex m_;
  std::condition_variable wake_, done_;
  std::vector<std::thread> workers_;
  Job* job_ = nullptr;
  size_t generation_ = 0;
};

}  // namespace

void parallelFor(int threads, size_t n, const std::function<void(size_t, size_t)>& fn) {
  threads = std::max(1, std::min<int>(threads, static_cast<int>(std::max<size_t>(n, 1))));
  if (threads == 1 || n < 2) {
    fn(0, n);
    return;
  }
  Job job;
  job.fn = &fn;
  job.n = n;
  job.chunk = (n + threads - 1) / threads;
  job.tasks = static_cast<int>((n + job.chunk - 1) / job.chunk);
  threads = std::min(threads, job.tasks);
  std::mutex m;
  if (!Pool::instance().run(job, threads)) {
    std::vector<std::thread> pool;
    for (int t = 1; t < threads; ++t) pool.emplace_back([&] { runChunks(job, m); });
    runChunks(job, m);
    for (auto& th : pool) th.join();
  }
  if (job.error) std::rethrow_exception(job.error);
}

}  // namespace fluorosim
