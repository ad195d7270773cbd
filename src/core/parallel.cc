#include "archimedes/core/parallel.h"

#include <tbb/blocked_range.h>
#include <tbb/info.h>
#include <tbb/parallel_for.h>
#include <tbb/partitioner.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <mutex>

namespace archimedes {

struct ParallelContext::Arena {
  explicit Arena(int threads) : arena(threads) {}
  tbb::task_arena arena;
  std::mutex progress_mutex;
};

ParallelContext::ParallelContext(int threads) {
  const int hardware = std::max(1, tbb::info::default_concurrency());
  threads_ = threads <= 0 ? hardware : threads;
  arena_ = std::make_unique<Arena>(threads_);
}

ParallelContext::~ParallelContext() = default;

bool ParallelContext::ParallelFor(std::size_t n, std::size_t grain, const ChunkBody& body) {
  if (n == 0) return !cancelled();
  grain = std::max<std::size_t>(1, grain);
  std::size_t done = 0;  // guarded by progress_mutex
  std::atomic<bool> skipped{false};
  arena_->arena.execute([&] {
    tbb::parallel_for(
        tbb::blocked_range<std::size_t>(0, n, grain),
        [&](const tbb::blocked_range<std::size_t>& range) {
          if (cancelled()) {
            skipped.store(true, std::memory_order_relaxed);
            return;
          }
          body(range.begin(), range.end());
          if (progress_) {
            std::lock_guard<std::mutex> lock(arena_->progress_mutex);
            done += range.size();
            progress_(done, n);
          }
        },
        tbb::simple_partitioner());
  });
  return !skipped.load();
}

void ParallelContext::Execute(const std::function<void()>& fn) { arena_->arena.execute(fn); }

}  // namespace archimedes
