// Benchmark of the batch pipeline (not a test): assemblies per second over a generated batch
// of small assemblies (towers, pins on plates, pins through plates and caps), with 1 and 2
// worker processes (--threads 1 and 2), and with 2 MPI ranks of 1 thread each (mpirun on the
// CLI).
//
//   build/batch_bench [--count N] [--cli build/archimedes]
#include <fmt/format.h>
#include <unistd.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "archimedes/core/memory.h"
#include "archimedes/datasets/generators.h"
#include "archimedes/pipelines/batch.h"
#include "bench_util.h"

namespace fs = std::filesystem;
using namespace archimedes;
using bench::Seconds;

int main(int argc, char** argv) {
  KeepFreedMemoryForReuse();  // as the CLI runs
  int count = 1000;
  std::string cli = "build/archimedes";
  for (int i = 1; i + 1 < argc; i += 2) {
    const std::string arg = argv[i];
    if (arg == "--count") count = std::stoi(argv[i + 1]);
    if (arg == "--cli") cli = argv[i + 1];
  }
  const fs::path scratch = fs::temp_directory_path() / fmt::format("archimedes-batchbench-{}", getpid());
  fs::create_directories(scratch);
  // A few kinds of small assembly, each written once and listed many times.
  std::vector<fs::path> kinds;
  for (int k = 1; k <= 5; ++k) kinds.push_back(datasets::GenerateBlockStack(scratch / fmt::format("stack{}", k), k).entry);
  for (int k = 1; k <= 4; ++k) kinds.push_back(datasets::GeneratePinsOnPlate(scratch / fmt::format("pins{}", k), k).entry);
  for (int k = 1; k <= 3; ++k) kinds.push_back(datasets::GeneratePinsThroughPlateAndCap(scratch / fmt::format("cap{}", k), k).entry);
  std::vector<fs::path> inputs;
  {
    std::ofstream manifest(scratch / "manifest.txt");
    for (int i = 0; i < count; ++i) {
      inputs.push_back(kinds[i % kinds.size()]);
      manifest << inputs.back().string() << "\n";
    }
  }
  fmt::print("batch benchmark: {} small assemblies ({} kinds, 1 to 6 parts), no per-assembly reports\n\n", count,
             kinds.size());
  fmt::print("{:<34} {:>9} {:>14}\n", "run", "seconds", "assemblies/s");
  double one_thread = 0;
  for (int threads : {1, 2}) {
    pipelines::BatchRequest request;
    request.items = pipelines::ItemsFor(inputs);
    request.out_dir = scratch / fmt::format("out{}", threads);
    request.threads = threads;
    request.plan.write_report = false;
    const auto start = std::chrono::steady_clock::now();
    const pipelines::BatchOutcome outcome = pipelines::RunBatch(request);
    const double s = Seconds(start);
    if (threads == 1) one_thread = s;
    fmt::print("{:<34} {:>9.2f} {:>14.1f}{}\n",
               fmt::format("{} worker process{}", threads, threads > 1 ? "es" : ""), s,
               outcome.rows.size() / s,
               threads > 1 ? fmt::format("   ({:.2f}x 1 thread)", one_thread / s) : "");
  }
  if (std::system("command -v mpirun > /dev/null 2>&1") == 0) {
    const std::string command = fmt::format(
        "OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 mpirun --oversubscribe -np 2 {} batch --mpi "
        "--threads 1 --no-reports --manifest {} --out {} > /dev/null 2>&1",
        cli, (scratch / "manifest.txt").string(), (scratch / "mpi").string());
    const auto start = std::chrono::steady_clock::now();
    const int status = std::system(command.c_str());
    const double s = Seconds(start);
    if (status == 0) {
      fmt::print("{:<34} {:>9.2f} {:>14.1f}   ({:.2f}x 1 thread; includes mpirun start-up)\n",
                 "2 MPI ranks x 1 thread", s, count / s, one_thread / s);
    } else {
      fmt::print("2 MPI ranks: mpirun failed (status {})\n", status);
    }
  } else {
    fmt::print("2 MPI ranks: mpirun is not installed\n");
  }
  fs::remove_all(scratch);
  return 0;
}
