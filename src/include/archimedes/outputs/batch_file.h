// The batch result (DESIGN.md section 6): batch.h5 with the table /assemblies (one row per
// assembly) and one group per assembly holding that assembly's result.h5 layout.
#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "archimedes/outputs/atomic_file.h"

namespace archimedes {

struct BatchRow {
  std::string id, input;
  std::string error;  // empty when the plan ran
  int parts = 0;
  int inferred_fits = 0;  // fits and threads inferred from the geometry (DIR/inferred.anf)
  bool feasible = false;
  std::string count_linear = "0", count_trees = "0";  // decimal; lower bounds unless exact
  double log10_count_linear = 0, log10_count_trees = 0;
  bool counts_exact = true;
  std::optional<double> best_cost;
  double score = 0;
  double seconds = 0;
  std::vector<std::string> sequence;  // the best plan's parts in assembly order
  // The multi-move disassembly's level (moves to the first removal), when the search ran and
  // found one (batch --motions); else -1.
  int first_removal_moves = -1;
  // Not recorded: a stage ran out of memory, and the process that planned it is not to plan
  // another (see OutOfMemoryError).
  bool out_of_memory = false;
  bool ok() const { return error.empty(); }
};

// What a family study adds to the batch file: /family.
struct FamilyTable {
  std::vector<std::string> platform;      // the sequence prefix every feasible variant shares
  std::vector<int> divergence;            // per row: first step differing from the base's, -1
  std::vector<double> cost_change;        // per row: best cost minus the base's (NaN if none)
};

// Builds a batch file under a temporary name, so that the assemblies' results can be copied in
// as they complete (a supervising process copies while its worker plans the rest) and the
// table added at the end. Destroyed unfinished, it removes the temporary. Throws
// std::runtime_error on I/O failure.
class BatchFileWriter {
 public:
  explicit BatchFileWriter(std::filesystem::path path);
  ~BatchFileWriter();
  BatchFileWriter(const BatchFileWriter&) = delete;
  BatchFileWriter& operator=(const BatchFileWriter&) = delete;

  // Copies a result.h5 in as the group /ID (once per ID).
  void AddResult(const std::string& id, const std::filesystem::path& result);
  // Closes the file (before a fork: a child must not inherit it open); the next call reopens.
  void Suspend();
  // rows[i]'s group is a copy of results[i], none when that path is empty (copied now unless
  // added before: results once added are final); then the table (and the family), and the
  // rename to the final path.
  void Finish(const std::vector<BatchRow>& rows, const std::vector<std::filesystem::path>& results,
              const FamilyTable* family = nullptr);

 private:
  struct File;
  void Open();
  std::filesystem::path path_, temporary_;
  ScopedTemporary interruptible_;  // an interruption removes the temporary
  std::unique_ptr<File> file_;
  std::set<std::string> added_;
  bool created_ = false, finished_ = false;
};

// A whole batch file at once (BatchFileWriter::Finish on a new writer).
void WriteBatchFile(const std::filesystem::path& path, const std::vector<BatchRow>& rows,
                    const std::vector<std::filesystem::path>& results,
                    const FamilyTable* family = nullptr);

}  // namespace archimedes
