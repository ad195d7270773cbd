// The one place that knows the parallel backend (oneTBB). Everything else asks a
// ParallelContext for a chunked parallel loop; each chunk checks for cancellation and reports
// progress once, never per item.
#pragma once

#include <atomic>
#include <cstddef>
#include <functional>
#include <memory>

namespace archimedes {

class ParallelContext {
 public:
  using ChunkBody = std::function<void(std::size_t begin, std::size_t end)>;
  // Called after each finished chunk, never concurrently with itself.
  using ProgressFn = std::function<void(std::size_t done, std::size_t total)>;

  // threads <= 0 means every hardware thread.
  explicit ParallelContext(int threads = 0);
  ~ParallelContext();
  ParallelContext(const ParallelContext&) = delete;
  ParallelContext& operator=(const ParallelContext&) = delete;

  int threads() const { return threads_; }

  void Cancel() { cancelled_.store(true, std::memory_order_relaxed); }
  bool cancelled() const { return cancelled_.load(std::memory_order_relaxed); }
  void set_progress(ProgressFn progress) { progress_ = std::move(progress); }

  // Runs body over [0, n) in chunks of at most `grain` items inside this context's arena.
  // Chunks that start after Cancel() are skipped; returns false if any was skipped.
  // The first exception thrown by a chunk is rethrown here once the loop has stopped.
  bool ParallelFor(std::size_t n, std::size_t grain, const ChunkBody& body);

  // Runs fn inside the arena (so nested ParallelFor calls share its threads).
  void Execute(const std::function<void()>& fn);

 private:
  struct Arena;
  std::unique_ptr<Arena> arena_;
  int threads_ = 1;
  std::atomic<bool> cancelled_{false};
  ProgressFn progress_;
};

}  // namespace archimedes
