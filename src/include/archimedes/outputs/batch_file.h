// The batch result (DESIGN.md section 6): batch.h5 with the table /assemblies (one row per
// assembly) and one group per assembly holding that assembly's result.h5 layout.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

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
  bool ok() const { return error.empty(); }
};

// What a family study adds to the batch file: /family.
struct FamilyTable {
  std::vector<std::string> platform;      // the sequence prefix every feasible variant shares
  std::vector<int> divergence;            // per row: first step differing from the base's, -1
  std::vector<double> cost_change;        // per row: best cost minus the base's (NaN if none)
};

// rows[i]'s group is a copy of results[i] (skipped when that path is empty). Written to a
// temporary name and renamed. Throws std::runtime_error on I/O failure.
void WriteBatchFile(const std::filesystem::path& path, const std::vector<BatchRow>& rows,
                    const std::vector<std::filesystem::path>& results,
                    const FamilyTable* family = nullptr);

}  // namespace archimedes
