#include "tessera/raster/threading.h"

#include <xmmintrin.h>

#include <atomic>
#include <cstdlib>
#include <cstring>
#include <exception>
#include <mutex>
#include <thread>

#ifdef TESSERA_SCHEDULER_TBB
#include <tbb/blocked_range.h>
#include <tbb/global_control.h>
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#else
#include <algorithm>
#include <condition_variable>
#include <vector>
#endif
#include <memory>

namespace tessera {
namespace {

int hardwareThreads() {
  unsigned n = std::thread::hardware_concurrency();
  return n == 0 ? 1 : int(n);
}

std::atomic<int> gThreads{0};

bool simdDefault() {
  const char* v = std::getenv("TESSERA_SIMD");
  return !(v && (std::strcmp(v, "0") == 0 || std::strcmp(v, "off") == 0));
}
std::atomic<bool> gSimd{simdDefault()};

// Round to nearest, all exceptions masked, no FTZ/DAZ: the IEEE default, set explicitly because a
// worker may have been created by a thread with other settings.
void pinFloatingPoint() { _mm_setcsr(PinnedFloatingPoint::kDefault); }

// Runs body(i) for each i, remembering the first exception.
struct ErrorSlot {
  std::mutex m;
  std::exception_ptr first;
  void run(const std::function<void(size_t)>& body, size_t i) {
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(m);
      if (!first) first = std::current_exception();
    }
  }
};

#ifdef TESSERA_SCHEDULER_TBB

void runParallel(size_t count, const std::function<void(size_t)>& body, int threads) {
  // One arena per thread count; a draw in flight keeps its arena alive when another thread
  // count is set meanwhile.
  static std::mutex arenaMutex;
  static std::shared_ptr<tbb::task_arena> cached;
  static int cachedThreads = 0;  // what `cached` was made for (TBB may report another count)
  // TBB gives an arena no more workers than the machine has cores unless told otherwise; more
  // threads than cores are asked for on purpose (determinism tests, --threads), so allow them.
  static std::unique_ptr<tbb::global_control> allowed;
  std::shared_ptr<tbb::task_arena> arena;
  {
    std::lock_guard<std::mutex> lock(arenaMutex);
    if (cachedThreads != threads) {
      allowed.reset();
      if (threads > hardwareThreads())
        allowed = std::make_unique<tbb::global_control>(
            tbb::global_control::max_allowed_parallelism, size_t(threads));
      cached = std::make_shared<tbb::task_arena>(threads);
      cachedThreads = threads;
    }
    arena = cached;
  }
  ErrorSlot errors;
  arena->execute([&] {
    // Isolation: while this thread waits for the loop's other items, it runs only tasks of this
    // loop, never an item of another draw in flight (a nested draw's, say, or another cube
    // face's), so that no draw is suspended in the middle of a task by work of another.
    tbb::this_task_arena::isolate([&] {
      tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1),
                        [&](const tbb::blocked_range<size_t>& r) {
                          pinFloatingPoint();
                          for (size_t i = r.begin(); i != r.end(); ++i) errors.run(body, i);
                        });
    });
  });
  if (errors.first) std::rethrow_exception(errors.first);
}

#else

// A fixed pool of std::threads serving any number of loops at once. A loop is a Job on the
// caller's stack; the caller claims and runs items of its own job until none is left, then waits
// for the items that workers are still running. Nesting cannot deadlock: every claimed item is run
// to completion by the thread that claimed it, and a caller never waits for an unclaimed item.
class Pool {
 public:
  explicit Pool(int threads) {
    for (int i = 1; i < threads; ++i) workers_.emplace_back([this] { loop(); });
  }
  ~Pool() {
    {
      std::lock_guard<std::mutex> lock(m_);
      stop_ = true;
    }
    work_.notify_all();
    for (auto& t : workers_) t.join();
  }
  int size() const { return int(workers_.size()) + 1; }

  void run(size_t count, const std::function<void(size_t)>& body) {
    Job job{&body, count};
    {
      std::lock_guard<std::mutex> lock(m_);
      open_.push_back(&job);
    }
    work_.notify_all();
    for (;;) {
      size_t i;
      {
        std::lock_guard<std::mutex> lock(m_);
        if (job.next == count) break;
        i = claim(job);
      }
      pinFloatingPoint();
      job.errors.run(body, i);
      finish(job);
    }
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [&] { return job.finished == job.count; });
    if (job.errors.first) std::rethrow_exception(job.errors.first);
  }

 private:
  struct Job {
    const std::function<void(size_t)>* body;
    size_t count;
    size_t next = 0;      // items claimed (guarded by m_)
    size_t finished = 0;  // items run (guarded by m_)
    ErrorSlot errors;
  };

  // Takes the job's next item; a job whose last item is taken leaves the open list. Holds m_.
  size_t claim(Job& job) {
    const size_t i = job.next++;
    if (job.next == job.count) open_.erase(std::find(open_.begin(), open_.end(), &job));
    return i;
  }
  void finish(Job& job) {
    bool last;
    {
      std::lock_guard<std::mutex> lock(m_);
      last = ++job.finished == job.count;
    }
    // After the unlock the job may be gone (its caller returned); only pool members are used.
    if (last) done_.notify_all();
  }
  void loop() {
    for (;;) {
      Job* job;
      size_t i;
      {
        std::unique_lock<std::mutex> lock(m_);
        work_.wait(lock, [&] { return stop_ || !open_.empty(); });
        if (stop_) return;
        job = open_.front();
        i = claim(*job);
      }
      pinFloatingPoint();
      job->errors.run(*job->body, i);
      finish(*job);
    }
  }

  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable work_, done_;
  bool stop_ = false;
  std::vector<Job*> open_;  // jobs with unclaimed items, oldest first
};

void runParallel(size_t count, const std::function<void(size_t)>& body, int threads) {
  static std::mutex poolMutex;
  static std::shared_ptr<Pool> cached;
  std::shared_ptr<Pool> pool;
  {
    std::lock_guard<std::mutex> lock(poolMutex);
    if (!cached || cached->size() != threads) cached = std::make_shared<Pool>(threads);
    pool = cached;
  }
  pool->run(count, body);
}

#endif

}  // namespace

void setThreadCount(int threads) { gThreads.store(threads < 0 ? 0 : threads); }
int threadCount() {
  int n = gThreads.load();
  return n == 0 ? hardwareThreads() : n;
}
const char* schedulerName() {
#ifdef TESSERA_SCHEDULER_TBB
  return "tbb";
#else
  return "std";
#endif
}

void parallelFor(size_t count, const std::function<void(size_t)>& body) {
  if (count == 0) return;
  // The caller's thread runs items too: its floating-point state is put back afterwards.
  const PinnedFloatingPoint pinned;
  int threads = threadCount();
  if (threads == 1 || count == 1) {
    ErrorSlot errors;
    for (size_t i = 0; i < count; ++i) errors.run(body, i);
    if (errors.first) std::rethrow_exception(errors.first);
    return;
  }
  runParallel(count, body, threads);
}

void setSimdEnabled(bool enabled) { gSimd.store(enabled); }
bool simdEnabled() { return gSimd.load(); }

}  // namespace tessera
