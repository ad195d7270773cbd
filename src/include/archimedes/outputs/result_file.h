// The HDF5 result (DESIGN.md section 6). Written to a temporary name in the target directory
// and renamed on Commit(), so an interrupted run never leaves a half-written result.h5.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "archimedes/blocking/removability.h"
#include "archimedes/checks/validate.h"
#include "archimedes/core/diagnostics.h"
#include "archimedes/inference/fit_inference.h"
#include "archimedes/model/assembly.h"
#include "archimedes/motions/multi_move.h"
#include "archimedes/outputs/atomic_file.h"
#include "archimedes/planning/sequence_planner.h"

namespace archimedes {

struct StageTiming {
  std::string name;
  double seconds = 0.0;
};

struct ResultHeader {
  std::string tool_version;
  std::string input;  // as typed; the file also gets it absolute ("input"), for programs run elsewhere
  std::string units;
  std::string parameters_json;
};

inline constexpr int kResultFormatVersion = 6;  // docs/result-h5.md has the changes

// What a robot program needs back from a result.h5: the parts and the run's unit.
struct ResultSummary {
  std::string input, units;
  std::string parameters;  // the root's parameters attribute (JSON)
  std::vector<std::string> names;
  std::vector<Bounds> bounds;
  struct ToolOperation {
    std::string tool;
    int part_a = -1, part_b = -1;  // indices into names
    Vec3 point = Vec3::Zero();     // product frame
  };
  std::vector<ToolOperation> tools;  // /declarations/tool_operations
  // /sequences/ranked/stable: how many plans are ranked, and whether the first was checked to
  // stand in every state (false for files from before format 5).
  int ranked = 0;
  bool first_stands = false;
};
// Throws InputError naming the file when it is missing or not an Archimedes result.
ResultSummary ReadResultSummary(const std::filesystem::path& path);

class ResultFileWriter {
 public:
  // Creates the temporary file next to `path`. Throws std::runtime_error on I/O failure.
  explicit ResultFileWriter(std::filesystem::path path);
  ~ResultFileWriter();  // removes the temporary file unless committed
  ResultFileWriter(const ResultFileWriter&) = delete;
  ResultFileWriter& operator=(const ResultFileWriter&) = delete;

  void WriteHeader(const ResultHeader& header);
  void WriteParts(const Assembly& assembly);
  // /declarations/inferred (after WriteParts): the fits inferred from the geometry.
  void WriteInferredFits(std::span<const InferredFit> fits);
  void WriteValidation(const ValidationReport& report, const Diagnostics& diagnostics);
  // /contacts, /directions and /blocking.
  void WriteRemovability(const RemovabilityResult& removability);
  // /sequences (counts, the ranked sequences, the state graphs when small) and /plan/text.
  void WriteSequences(const planning::SequenceResult& sequences);
  // /motions (DESIGN.md section 11), when the multi-move search ran.
  void WriteMotions(const MultiMoveResult& motions, int parts, const std::vector<Vec3>& directions);
  void WriteTimings(const std::vector<StageTiming>& timings);

  // Closes the file and renames it to its final name.
  void Commit();

  const std::filesystem::path& temporary_path() const { return temporary_; }

 private:
  struct File;
  std::filesystem::path path_;
  std::filesystem::path temporary_;
  std::string units_;  // the run's length unit, for the datasets' units
  std::unique_ptr<ScopedTemporary> interruptible_;  // an interruption removes the temporary
  std::unique_ptr<File> file_;
  bool committed_ = false;
};

}  // namespace archimedes
