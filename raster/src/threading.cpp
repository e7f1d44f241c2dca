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
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>
#include <memory>
#else
#include <condition_variable>
#include <vector>
#endif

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
void pinFloatingPoint() { _mm_setcsr(0x1f80); }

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

struct Arena {
  int threads = 0;
  std::unique_ptr<tbb::task_arena> arena;
};

void runParallel(size_t count, const std::function<void(size_t)>& body, int threads) {
  static std::mutex arenaMutex;
  static Arena cached;
  tbb::task_arena* arena;
  {
    std::lock_guard<std::mutex> lock(arenaMutex);
    if (cached.threads != threads) {
      cached.arena = std::make_unique<tbb::task_arena>(threads);
      cached.threads = threads;
    }
    arena = cached.arena.get();
  }
  ErrorSlot errors;
  arena->execute([&] {
    tbb::parallel_for(tbb::blocked_range<size_t>(0, count, 1),
                      [&](const tbb::blocked_range<size_t>& r) {
                        pinFloatingPoint();
                        for (size_t i = r.begin(); i != r.end(); ++i) errors.run(body, i);
                      });
  });
  if (errors.first) std::rethrow_exception(errors.first);
}

#else

// A fixed pool of std::threads; work items are claimed with an atomic counter.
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
    cv_.notify_all();
    for (auto& t : workers_) t.join();
  }
  int size() const { return int(workers_.size()) + 1; }

  void run(size_t count, const std::function<void(size_t)>& body) {
    ErrorSlot errors;
    {
      std::lock_guard<std::mutex> lock(m_);
      body_ = &body;
      errors_ = &errors;
      count_ = count;
      next_.store(0);
      active_ = int(workers_.size());
      ++generation_;
    }
    cv_.notify_all();
    pinFloatingPoint();
    work();
    std::unique_lock<std::mutex> lock(m_);
    done_.wait(lock, [this] { return active_ == 0; });
    body_ = nullptr;
    if (errors.first) std::rethrow_exception(errors.first);
  }

 private:
  void work() {
    for (size_t i; (i = next_.fetch_add(1)) < count_;) errors_->run(*body_, i);
  }
  void loop() {
    uint64_t seen = 0;
    for (;;) {
      {
        std::unique_lock<std::mutex> lock(m_);
        cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
        if (stop_) return;
        seen = generation_;
      }
      pinFloatingPoint();
      work();
      {
        std::lock_guard<std::mutex> lock(m_);
        --active_;
      }
      done_.notify_one();
    }
  }

  std::vector<std::thread> workers_;
  std::mutex m_;
  std::condition_variable cv_, done_;
  bool stop_ = false;
  uint64_t generation_ = 0;
  int active_ = 0;
  const std::function<void(size_t)>* body_ = nullptr;
  ErrorSlot* errors_ = nullptr;
  size_t count_ = 0;
  std::atomic<size_t> next_{0};
};

void runParallel(size_t count, const std::function<void(size_t)>& body, int threads) {
  static std::mutex poolMutex;
  static std::unique_ptr<Pool> pool;
  std::lock_guard<std::mutex> lock(poolMutex);  // one parallel phase at a time
  if (!pool || pool->size() != threads) {
    pool.reset();
    pool = std::make_unique<Pool>(threads);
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
  int threads = threadCount();
  if (threads == 1 || count == 1) {
    unsigned saved = _mm_getcsr();
    pinFloatingPoint();
    ErrorSlot errors;
    for (size_t i = 0; i < count; ++i) errors.run(body, i);
    _mm_setcsr(saved);
    if (errors.first) std::rethrow_exception(errors.first);
    return;
  }
  runParallel(count, body, threads);
}

void setSimdEnabled(bool enabled) { gSimd.store(enabled); }
bool simdEnabled() { return gSimd.load(); }

}  // namespace tessera
