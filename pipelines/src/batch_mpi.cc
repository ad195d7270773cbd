// `archimedes batch --mpi` under mpirun: every rank reads the same items; they take them one
// at a time from a shared counter (an MPI window on rank 0, fetch-and-add), plan each with
// their own threads and record its row in DIR; rank 0 then writes batch.h5 and batch.html
// from the rows, exactly as a single process does.
#include <fmt/format.h>
#include <mpi.h>

#include <chrono>
#include <fstream>

#include "archimedes/outputs/atomic_file.h"
#include "archimedes/pipelines/batch.h"

namespace archimedes::pipelines {

bool BatchMpiAvailable() { return true; }

BatchOutcome RunBatchMpi(const BatchRequest& request, int& rank_out) {
  int initialized = 0;
  MPI_Initialized(&initialized);
  if (!initialized) MPI_Init(nullptr, nullptr);
  int rank = 0, size = 1;
  MPI_Comm_rank(MPI_COMM_WORLD, &rank);
  MPI_Comm_size(MPI_COMM_WORLD, &size);
  rank_out = rank;

  std::size_t complete = 0;
  if (rank == 0) complete = PrepareBatch(request);
  MPI_Barrier(MPI_COMM_WORLD);
  // Rank 0 decides what is left; everyone takes the same list.
  std::vector<std::size_t> pending = rank == 0 ? PendingItems(request) : std::vector<std::size_t>{};
  unsigned long long count = pending.size();
  MPI_Bcast(&count, 1, MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);
  pending.resize(count);
  MPI_Bcast(pending.data(), static_cast<int>(count), MPI_UNSIGNED_LONG_LONG, 0, MPI_COMM_WORLD);

  long long* counter = nullptr;
  MPI_Win window;
  MPI_Win_allocate(rank == 0 ? sizeof(long long) : 0, sizeof(long long), MPI_INFO_NULL,
                   MPI_COMM_WORLD, &counter, &window);
  if (rank == 0) {
    MPI_Win_lock(MPI_LOCK_EXCLUSIVE, 0, 0, window);
    *counter = 0;
    MPI_Win_unlock(0, window);
  }
  MPI_Barrier(MPI_COMM_WORLD);

  ParallelContext parallel(request.threads);
  std::vector<std::string> planned;
  std::size_t done = 0, failed = 0;
  const auto start = std::chrono::steady_clock::now();
  const long long one = 1;
  while (true) {
    long long slot = 0;
    MPI_Win_lock(MPI_LOCK_SHARED, 0, 0, window);
    MPI_Fetch_and_op(&one, &slot, MPI_LONG_LONG, 0, 0, MPI_SUM, window);
    MPI_Win_unlock(0, window);
    if (slot >= static_cast<long long>(pending.size())) break;
    const BatchItem& item = request.items[pending[slot]];
    const BatchRow row = PlanAndRecord(request, item, parallel);
    planned.push_back(item.id);
    ++done;
    failed += !row.ok();
    if (request.on_progress) {
      request.on_progress(BatchProgress{done, pending.size(), failed,
                                        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    }
  }
  // Each rank's share, for the record.
  std::string ids;
  for (const std::string& id : planned) ids += id + "\n";
  std::error_code ec;
  std::filesystem::create_directories(request.out_dir / "ranks", ec);
  WriteFileAtomically(request.out_dir / "ranks" / fmt::format("rank-{}.txt", rank), ids);
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Win_free(&window);

  BatchOutcome outcome;
  if (rank == 0) {
    outcome = FinishBatch(request);
    outcome.skipped = complete;
  }
  MPI_Barrier(MPI_COMM_WORLD);
  MPI_Finalize();
  return outcome;
}

}  // namespace archimedes::pipelines
