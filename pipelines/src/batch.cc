#include "archimedes/pipelines/batch.h"

#include <fcntl.h>
#include <fmt/format.h>
#include <poll.h>
#include <sys/mman.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "archimedes/core/error.h"
#include "archimedes/core/memory.h"
#include "archimedes/outputs/atomic_file.h"
#include "archimedes/reports/batch_report.h"

namespace archimedes::pipelines {

namespace fs = std::filesystem;

namespace {

using nlohmann::json;

fs::path ItemDir(const BatchRequest& r, const BatchItem& item) {
  return r.out_dir / "assemblies" / item.id;
}
fs::path RowFile(const BatchRequest& r, const BatchItem& item) {
  return ItemDir(r, item) / "row.json";
}
// Present while an assembly is being planned; left by a batch that was killed, whose resumed
// run plans the assembly first.
fs::path RunningMarker(const BatchRequest& r, const BatchItem& item) {
  return ItemDir(r, item) / ".running";
}

json RowJson(const BatchRow& r) {
  return {{"id", r.id},
          {"input", r.input},
          {"error", r.error},
          {"parts", r.parts},
          {"inferred_fits", r.inferred_fits},
          {"feasible", r.feasible},
          {"count_linear", r.count_linear},
          {"count_trees", r.count_trees},
          {"log10_count_linear",
           std::isfinite(r.log10_count_linear) ? json(r.log10_count_linear) : json(nullptr)},
          {"log10_count_trees",
           std::isfinite(r.log10_count_trees) ? json(r.log10_count_trees) : json(nullptr)},
          {"counts_exact", r.counts_exact},
          {"best_cost", r.best_cost ? json(*r.best_cost) : json(nullptr)},
          {"score", r.score},
          {"seconds", r.seconds},
          {"sequence", r.sequence},
          {"first_removal_moves", r.first_removal_moves}};
}

BatchRow RowFromJson(const json& j) {
  BatchRow r;
  r.id = j.at("id");
  r.input = j.at("input");
  r.error = j.at("error");
  r.parts = j.at("parts");
  r.inferred_fits = j.value("inferred_fits", 0);
  r.feasible = j.at("feasible");
  r.count_linear = j.at("count_linear");
  r.count_trees = j.at("count_trees");
  const double minus_inf = -std::numeric_limits<double>::infinity();
  r.log10_count_linear =
      j.at("log10_count_linear").is_null() ? minus_inf : j.at("log10_count_linear").get<double>();
  r.log10_count_trees =
      j.at("log10_count_trees").is_null() ? minus_inf : j.at("log10_count_trees").get<double>();
  r.counts_exact = j.at("counts_exact");
  if (!j.at("best_cost").is_null()) r.best_cost = j.at("best_cost").get<double>();
  r.score = j.at("score");
  r.seconds = j.at("seconds");
  r.sequence = j.value("sequence", std::vector<std::string>{});
  r.first_removal_moves = j.value("first_removal_moves", -1);
  return r;
}

std::optional<BatchRow> ReadRow(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return std::nullopt;
  try {
    return RowFromJson(json::parse(in));
  } catch (const std::exception&) {
    return std::nullopt;  // a torn or foreign file: plan the assembly again
  }
}

// The result.h5 a recorded row's assembly has in batch.h5, or none (a failed row's).
fs::path ResultOf(const BatchRequest& r, const BatchItem& item, const BatchRow& row) {
  std::error_code ec;
  const fs::path result = ItemDir(r, item) / "result.h5";
  return row.ok() && fs::exists(result, ec) ? result : fs::path();
}

void WriteRow(const BatchRequest& r, const BatchItem& item, const BatchRow& row) {
  WriteFileAtomically(RowFile(r, item), RowJson(row).dump(2) + "\n");
}

BatchRow PlanOne(const BatchRequest& request, const BatchItem& item, ParallelContext& parallel) {
  BatchRow row;
  row.id = item.id;
  row.input = item.input.string();
  const auto start = std::chrono::steady_clock::now();
  // A test aid: make the planner crash on chosen inputs, to exercise the supervisor.
  if (const char* crash = std::getenv("ARCHIMEDES_TEST_CRASH_ON")) {
    if (*crash && row.input.find(crash) != std::string::npos) std::abort();
  }
  try {
    PlanRequest plan = request.plan;
    plan.load.input = item.input;
    plan.out_dir = ItemDir(request, item);
    plan.parallel = &parallel;
    plan.on_stage = nullptr;
    const PlanOutcome outcome = RunPlan(plan);
    const planning::SequenceResult& s = outcome.sequences;
    row.parts = static_cast<int>(outcome.assembly.parts.size());
    row.inferred_fits = static_cast<int>(outcome.inferred.size());
    row.feasible = s.feasible;
    row.count_linear = s.counts.linear.decimal;
    row.count_trees = s.counts.trees.decimal;
    row.log10_count_linear = s.counts.linear.log10;
    row.log10_count_trees = s.counts.trees.log10;
    row.counts_exact = s.counts.linear.exact && s.counts.trees.exact;
    if (!s.ranked.empty()) {
      row.best_cost = s.ranked.front().cost;
      for (int p : planning::AssemblyOrder(s.ranked.front()))
        row.sequence.push_back(outcome.assembly.parts[p].name);
    }
    row.score = s.score.score;
    if (outcome.motions && outcome.motions->found)
      row.first_removal_moves = outcome.motions->first_removal_moves;
  } catch (const OutOfMemoryError& e) {
    row.error = e.what();
    row.out_of_memory = true;
  } catch (const InputError& e) {
    row.error = e.what();
  } catch (const std::exception& e) {
    row.error = std::string("internal error: ") + e.what();
  }
  row.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return row;
}

}  // namespace

BatchRow PlanAndRecord(const BatchRequest& request, const BatchItem& item,
                       ParallelContext& parallel) {
  std::error_code ec;
  fs::create_directories(ItemDir(request, item), ec);
  WriteFileAtomically(RunningMarker(request, item), "running\n");
  BatchRow row = PlanOne(request, item, parallel);
  WriteRow(request, item, row);
  fs::remove(RunningMarker(request, item), ec);
  return row;
}

std::vector<std::size_t> PendingItems(const BatchRequest& request) {
  std::vector<std::size_t> suspects, pending;
  for (std::size_t i = 0; i < request.items.size(); ++i) {
    const BatchItem& item = request.items[i];
    if (ReadRow(RowFile(request, item))) continue;
    (fs::exists(RunningMarker(request, item)) ? suspects : pending).push_back(i);
  }
  suspects.insert(suspects.end(), pending.begin(), pending.end());
  return suspects;
}

std::size_t PrepareBatch(const BatchRequest& request) {
  std::error_code ec;
  EnsureWritableDirectory(request.out_dir);
  EnsureWritableDirectory(request.out_dir / "assemblies");
  RemoveStaleTemporaries(request.out_dir);
  std::size_t complete = 0;
  for (const BatchItem& item : request.items) {
    if (!request.resume) {
      fs::remove(RowFile(request, item), ec);
      fs::remove(RunningMarker(request, item), ec);
    } else if (ReadRow(RowFile(request, item))) {
      ++complete;
    } else {
      // It was being planned when killed, or about to be: a kill can come while its marker is
      // still being written, so its directory may hold a dead run's temporaries without one.
      RemoveStaleTemporaries(ItemDir(request, item));
    }
  }
  return complete;
}

std::string BatchItemId(const std::string& name) {
  std::string id;
  for (char c : name)
    id += (std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '.') ? c : '_';
  if (id.empty() || id == "assemblies" || id[0] == '.') id = "a_" + id;
  return id;
}

std::vector<BatchItem> ItemsFor(const std::vector<fs::path>& inputs) {
  std::vector<BatchItem> items;
  std::set<std::string> used;
  for (const fs::path& input : inputs) {
    const fs::path name =
        input.filename().empty() ? input.parent_path().filename() : input.filename();
    const std::string base = BatchItemId(name.stem().string());
    std::string id = base;
    for (int k = 2; used.count(id); ++k) id = fmt::format("{}_{}", base, k);
    used.insert(id);
    items.push_back({id, input});
  }
  return items;
}

std::vector<BatchItem> ReadManifest(const fs::path& manifest) {
  std::error_code ec;
  if (!fs::is_regular_file(manifest, ec)) {
    throw InputError(manifest.string(), 0, "the manifest is missing or not a file");
  }
  std::ifstream in(manifest);
  if (!in) throw InputError(manifest.string(), 0, "cannot read the manifest");
  std::vector<fs::path> inputs;
  for (std::string text; std::getline(in, text);) {
    if (const std::size_t hash = text.find('#'); hash != std::string::npos) text.resize(hash);
    const std::size_t first = text.find_first_not_of(" \t\r");
    if (first == std::string::npos) continue;
    const std::size_t last = text.find_last_not_of(" \t\r");
    const fs::path path = text.substr(first, last - first + 1);
    inputs.push_back(path.is_absolute() ? path : manifest.parent_path() / path);
  }
  if (inputs.empty()) throw InputError(manifest.string(), 0, "the manifest lists no input");
  return ItemsFor(inputs);
}

void RunBatchItems(const BatchRequest& request) {
  ParallelContext parallel(request.threads);
  std::vector<const BatchItem*> suspects, pending;
  std::size_t done = 0, failed = 0;
  for (const BatchItem& item : request.items) {
    if (const auto row = ReadRow(RowFile(request, item))) {
      ++done;
      failed += !row->ok();
    } else if (fs::exists(RunningMarker(request, item))) {
      suspects.push_back(&item);
    } else {
      pending.push_back(&item);
    }
  }
  std::mutex mutex;
  const auto start = std::chrono::steady_clock::now();
  auto run = [&](const BatchItem& item) {
    const BatchRow row = PlanAndRecord(request, item, parallel);
    std::lock_guard<std::mutex> lock(mutex);
    ++done;
    failed += !row.ok();
    if (request.on_progress) {
      request.on_progress(BatchProgress{
          done, request.items.size(), failed,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    }
  };
  // Inputs that were being planned when a run crashed go first and one at a time, so that a
  // second crash points at exactly one of them.
  for (const BatchItem* item : suspects) parallel.Execute([&] { run(*item); });
  parallel.ParallelFor(pending.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) run(*pending[i]);
  });
}

BatchOutcome FinishBatch(const BatchRequest& request, BatchFileWriter* writer) {
  BatchOutcome outcome;
  std::vector<fs::path> results;
  for (const BatchItem& item : request.items) {
    std::optional<BatchRow> row = ReadRow(RowFile(request, item));
    if (!row) {
      row = BatchRow{};
      row->id = item.id;
      row->input = item.input.string();
      row->error = "internal error: the batch ended before this assembly was planned";
    }
    results.push_back(ResultOf(request, item, *row));
    outcome.rows.push_back(std::move(*row));
  }
  outcome.results = results;
  if (!request.write_batch_files) return outcome;
  outcome.batch_h5 = request.out_dir / "batch.h5";
  if (writer) {
    writer->Finish(outcome.rows, results);
  } else {
    WriteBatchFile(outcome.batch_h5, outcome.rows, results);
  }
  outcome.batch_html = request.out_dir / "batch.html";
  std::vector<reports::BatchReportRow> report_rows;
  for (std::size_t i = 0; i < outcome.rows.size(); ++i) {
    const fs::path report = ItemDir(request, request.items[i]) / "report.html";
    report_rows.push_back({outcome.rows[i], fs::exists(report)
                                                ? fs::relative(report, request.out_dir).string()
                                                : ""});
  }
  WriteFileAtomically(outcome.batch_html, reports::RenderBatchReport(report_rows));
  return outcome;
}

// The bound is reached outside every assembly's stages (where it would be that assembly's
// failure): the batch itself cannot run within it.
[[noreturn]] void ThrowBatchOutOfMemory(const BatchRequest& request) {
  throw InputError(
      "batch", 0,
      request.plan.memory_bound > 0
          ? fmt::format("ran out of memory outside the assemblies' stages: the process is "
                        "bounded to {} MiB ({}); raise --max-memory",
                        request.plan.memory_bound >> 20, request.plan.memory_bound_rule)
          : std::string("ran out of memory outside the assemblies' stages"));
}

constexpr int kWorkerOutOfMemory = 5;
constexpr int kWorkerRenew = 6;  // ended after an assembly ran out of memory: start a fresh one

// What the supervisor and its worker processes share (anonymous shared memory): the next entry
// of the queue to take, and the entry each worker is planning (-1: none), so that when a worker
// dies the input it was planning is known.
class SharedQueue {
 public:
  explicit SharedQueue(int workers)
      : bytes_(sizeof(std::atomic<std::size_t>) + workers * sizeof(std::atomic<long long>)) {
    void* memory = mmap(nullptr, bytes_, PROT_READ | PROT_WRITE, MAP_SHARED | MAP_ANONYMOUS, -1, 0);
    if (memory == MAP_FAILED)
      throw std::runtime_error("cannot share the batch's queue with its workers");
    next_ = new (memory) std::atomic<std::size_t>(0);
    current_ = reinterpret_cast<std::atomic<long long>*>(next_ + 1);
    for (int w = 0; w < workers; ++w) new (&current_[w]) std::atomic<long long>(-1);
  }
  ~SharedQueue() { munmap(next_, bytes_); }
  SharedQueue(const SharedQueue&) = delete;
  SharedQueue& operator=(const SharedQueue&) = delete;

  std::atomic<std::size_t>& next() { return *next_; }
  std::atomic<long long>& current(int worker) { return current_[worker]; }

 private:
  std::size_t bytes_;
  std::atomic<std::size_t>* next_;
  std::atomic<long long>* current_;
};

// A worker process: takes the queue's entries one at a time until none is left, planning each
// on one thread, and tells the supervisor each entry it recorded (4 bytes on the pipe: one
// write, which a pipe never interleaves).
[[noreturn]] void RunWorker(const BatchRequest& request, const std::vector<const BatchItem*>& queue,
                            SharedQueue& shared, int slot, int notify) {
  // Never outlive the supervisor; SIGTERM, so the worker's handler removes its temporaries
  // first.
  prctl(PR_SET_PDEATHSIG, SIGTERM);
  if (getppid() == 1) _exit(4);
  try {
    BatchRequest own = request;
    own.on_progress = nullptr;
    if (own.plan.memory_bound > 0)
      own.plan.memory_bound = BoundProcessMemory(own.plan.memory_bound);
    ParallelContext parallel(1);
    for (;;) {
      const std::size_t k = shared.next().fetch_add(1);
      if (k >= queue.size()) break;
      shared.current(slot).store(static_cast<long long>(k));
      const BatchRow row = PlanAndRecord(own, *queue[k], parallel);
      shared.current(slot).store(-1);
      const std::uint32_t entry = static_cast<std::uint32_t>(k);
      while (write(notify, &entry, sizeof entry) < 0 && errno == EINTR) {
      }
      if (row.out_of_memory) _exit(kWorkerRenew);
    }
  } catch (const std::bad_alloc&) {
    _exit(kWorkerOutOfMemory);
  } catch (const std::exception& e) {
    fmt::print(stderr, "archimedes: batch worker: {}\n", e.what());
    _exit(3);
  }
  _exit(0);
}

// The supervisor: one worker process per thread (processes, not threads: HDF5 serialises the
// threads of one process, and a batch of small assemblies spends a third of its time in it).
// It copies each result into batch.h5 as its worker reports it, and reports progress. A worker
// that dies is replaced; the input it was planning is recorded as the cause.
void SuperviseWorkers(const BatchRequest& request, std::unique_ptr<BatchFileWriter>& writer) {
  // Inputs that were being planned when a run was killed go first (PendingItems).
  std::vector<const BatchItem*> queue;
  for (const std::size_t i : PendingItems(request)) queue.push_back(&request.items[i]);
  std::size_t done = request.items.size() - queue.size(), failed = 0;
  if (done > 0) {  // a resumed batch: its progress counts the rows already recorded
    for (const BatchItem& item : request.items) {
      if (const auto row = ReadRow(RowFile(request, item))) failed += !row->ok();
    }
  }
  if (queue.empty()) return;
  const int workers = static_cast<int>(
      std::min<std::size_t>(queue.size(), ParallelContext(request.threads).threads()));
  SharedQueue shared(workers);
  int notify[2];
  if (pipe2(notify, O_CLOEXEC) != 0)
    throw std::runtime_error("cannot open a pipe to the batch's workers");
  fcntl(notify[0], F_SETFL, O_NONBLOCK);
  std::vector<pid_t> pids(workers, -1);
  const auto spawn = [&](int slot) {
    if (writer) writer->Suspend();  // a child never inherits the batch file open
    const pid_t child = fork();
    if (child < 0) throw std::runtime_error("fork failed: cannot supervise the batch");
    if (child == 0) {
      close(notify[0]);
      RunWorker(request, queue, shared, slot, notify[1]);
    }
    pids[slot] = child;
  };
  const auto stop_all = [&] {
    for (pid_t& pid : pids) {
      if (pid < 0) continue;
      kill(pid, SIGTERM);
      waitpid(pid, nullptr, 0);
      pid = -1;
    }
  };
  const auto start = std::chrono::steady_clock::now();
  const auto record = [&](std::size_t k) {
    const BatchItem& item = *queue[k];
    const std::optional<BatchRow> row = ReadRow(RowFile(request, item));
    if (!row) return;
    ++done;
    failed += !row->ok();
    if (writer) {
      try {
        if (const fs::path result = ResultOf(request, item, *row); !result.empty())
          writer->AddResult(item.id, result);
      } catch (const std::exception&) {
        writer.reset();  // FinishBatch writes the whole file, and reports what fails
      }
    }
    if (request.on_progress) {
      request.on_progress(BatchProgress{
          done, request.items.size(), failed,
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()});
    }
  };
  const auto drain = [&] {
    std::uint32_t entries[256];
    for (;;) {
      const ssize_t got = read(notify[0], entries, sizeof entries);
      if (got < 0 && errno == EINTR) continue;
      if (got <= 0) return;
      for (ssize_t i = 0; i < got / static_cast<ssize_t>(sizeof entries[0]); ++i)
        record(entries[i]);
    }
  };
  try {
    for (int slot = 0; slot < workers; ++slot) spawn(slot);
    for (int alive = workers; alive > 0;) {
      pollfd ready{notify[0], POLLIN, 0};
      poll(&ready, 1, 50);
      drain();
      for (int slot = 0; slot < workers; ++slot) {
        int status = 0;
        if (pids[slot] < 0 || waitpid(pids[slot], &status, WNOHANG) != pids[slot]) continue;
        pids[slot] = -1;
        drain();  // what it reported before it ended
        if (WIFEXITED(status) && WEXITSTATUS(status) == 0) {
          --alive;
          continue;
        }
        // A fresh worker takes the place of one that ended early, while entries are left.
        const auto renew = [&] {
          if (shared.next().load() < queue.size()) {
            spawn(slot);
          } else {
            --alive;
          }
        };
        if (WIFEXITED(status) && WEXITSTATUS(status) == kWorkerRenew) {
          renew();
          continue;
        }
        if (WIFEXITED(status)) {
          stop_all();
          if (WEXITSTATUS(status) == kWorkerOutOfMemory) ThrowBatchOutOfMemory(request);
          throw std::runtime_error("the batch worker failed (see above)");
        }
        // Killed by a signal: the input it was planning is the cause, unless it was recorded.
        // (Each fresh worker follows an input that ended its predecessor, so they are bounded.)
        const long long k = shared.current(slot).exchange(-1);
        if (k < 0) {
          stop_all();
          throw std::runtime_error(
              fmt::format("a batch worker was killed ({}) while it planned no assembly",
                          strsignal(WIFSIGNALED(status) ? WTERMSIG(status) : 0)));
        }
        if (!ReadRow(RowFile(request, *queue[k]))) {
          const BatchItem& item = *queue[k];
          BatchRow row;
          row.id = item.id;
          row.input = item.input.string();
          row.error = fmt::format("internal error: the planner crashed on this input ({})",
                                  strsignal(WIFSIGNALED(status) ? WTERMSIG(status) : 0));
          WriteRow(request, item, row);
          std::error_code ec;
          fs::remove(RunningMarker(request, item), ec);
          record(static_cast<std::size_t>(k));
        }
        renew();
      }
    }
  } catch (...) {
    stop_all();
    close(notify[0]);
    close(notify[1]);
    throw;
  }
  close(notify[0]);
  close(notify[1]);
}

BatchOutcome RunBatch(const BatchRequest& request) {
  const std::size_t complete = PrepareBatch(request);
  std::unique_ptr<BatchFileWriter> writer;
  if (request.in_process) {
    try {
      RunBatchItems(request);
    } catch (const std::bad_alloc&) {
      ThrowBatchOutOfMemory(request);
    }
  } else {
    if (request.write_batch_files)
      writer = std::make_unique<BatchFileWriter>(request.out_dir / "batch.h5");
    SuperviseWorkers(request, writer);
  }
  BatchOutcome outcome = FinishBatch(request, writer.get());
  outcome.skipped = complete;
  return outcome;
}

}  // namespace archimedes::pipelines
