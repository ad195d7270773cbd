// The `batch` pipeline (DESIGN.md sections 5 and 6): the whole plan pipeline over many
// assemblies, in parallel on one TBB pool shared by the assemblies and their stages. Each
// assembly's outputs go to DIR/assemblies/ID/; DIR/batch.h5 gathers the table /assemblies and
// one group per assembly, DIR/batch.html shows them. A failure is recorded in its row and the
// batch goes on; a crash of the planner is caught by a supervising process, which records it
// against the input that caused it and resumes.
#pragma once

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "archimedes/outputs/batch_file.h"
#include "archimedes/pipelines/plan.h"

namespace archimedes::pipelines {

struct BatchItem {
  std::string id;               // unique; names DIR/assemblies/ID and the group in batch.h5
  std::filesystem::path input;  // as given (manifest paths are relative to the manifest)
};

// One path per line; '#' starts a comment; blank lines are skipped. Paths are relative to the
// manifest's directory. A manifest that cannot be read raises InputError.
std::vector<BatchItem> ReadManifest(const std::filesystem::path& manifest);
// A name made fit for an id: letters, digits, '-' and '.'; anything else becomes '_'.
std::string BatchItemId(const std::string& name);
// Items with ids made from the inputs' names (made unique with _2, _3, ...).
std::vector<BatchItem> ItemsFor(const std::vector<std::filesystem::path>& inputs);

struct BatchProgress {
  std::size_t done = 0, total = 0, failed = 0;
  double seconds = 0;  // since the start
};

struct BatchRequest {
  std::vector<BatchItem> items;
  std::filesystem::path out_dir;
  int threads = 0;
  bool resume = false;  // keep the rows already complete in out_dir
  // Settings for every assembly (input, out_dir, threads and parallel are set per item).
  PlanRequest plan;
  std::function<void(const BatchProgress&)> on_progress;  // after each assembly
  // Run the assemblies in this process only (no supervising process, so a crash ends the
  // batch; --resume then continues it).
  bool in_process = false;
  bool write_batch_files = true;  // batch.h5 and batch.html (a family study writes its own)
};

struct BatchOutcome {
  std::vector<BatchRow> rows;  // in item order
  std::vector<std::filesystem::path> results;  // each row's result.h5 (empty when it failed)
  std::filesystem::path batch_h5, batch_html;
  std::size_t skipped = 0;  // complete before this run (--resume)
};

BatchOutcome RunBatch(const BatchRequest& request);

// Under mpirun: the ranks share the items dynamically and rank 0 writes the batch files (the
// rows and files equal a single-process run's). Crashes are not supervised (fork and MPI do
// not mix): a crash ends the run and --resume continues it. `rank` is set to this process's
// rank; only rank 0's outcome holds rows.
BatchOutcome RunBatchMpi(const BatchRequest& request, int& rank);
bool BatchMpiAvailable();

// The pieces RunBatch is made of (also used by the MPI driver):
// creates out_dir and, unless resuming, forgets earlier rows; returns how many are complete.
std::size_t PrepareBatch(const BatchRequest& request);
// Indices of the items not complete, those a crashed run was planning first.
std::vector<std::size_t> PendingItems(const BatchRequest& request);
// Plans one item and records its row in out_dir.
BatchRow PlanAndRecord(const BatchRequest& request, const BatchItem& item, ParallelContext& parallel);

// Runs the assemblies not yet complete in request.out_dir (the worker side of RunBatch).
void RunBatchItems(const BatchRequest& request);
// Reads the rows the items left in out_dir and writes batch.h5 (finishing `writer`, which may
// hold some results already) and batch.html.
BatchOutcome FinishBatch(const BatchRequest& request, BatchFileWriter* writer = nullptr);

}  // namespace archimedes::pipelines
