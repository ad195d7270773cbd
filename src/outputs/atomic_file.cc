#include "archimedes/outputs/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <stdexcept>
#include <string>

#include "archimedes/core/error.h"

namespace archimedes {

namespace {

// Fixed storage the signal handler can read without allocating: a path per slot, live while
// its flag is set.
constexpr int kSlots = 64;
constexpr std::size_t kPathBytes = 4096;
char slot_paths[kSlots][kPathBytes];
std::atomic<bool> slot_live[kSlots];
std::atomic<bool> slot_taken[kSlots];

extern "C" void RemoveTemporariesAndExit(int signal) {
  for (int i = 0; i < kSlots; ++i) {
    if (slot_live[i].load()) unlink(slot_paths[i]);
  }
  const char* message = signal == SIGINT ? "archimedes: interrupted (SIGINT); temporary files removed\n"
                                         : "archimedes: terminated (SIGTERM); temporary files removed\n";
  [[maybe_unused]] const ssize_t written = write(STDERR_FILENO, message, std::strlen(message));
  _exit(128 + signal);
}

}  // namespace

ScopedTemporary::ScopedTemporary(const std::filesystem::path& path) {
  const std::string text = path.string();
  if (text.size() >= kPathBytes) return;
  for (int i = 0; i < kSlots; ++i) {
    bool expected = false;
    if (!slot_taken[i].compare_exchange_strong(expected, true)) continue;
    std::memcpy(slot_paths[i], text.c_str(), text.size() + 1);
    slot_live[i].store(true);
    slot_ = i;
    return;
  }
}

ScopedTemporary::~ScopedTemporary() {
  if (slot_ < 0) return;
  slot_live[slot_].store(false);
  slot_taken[slot_].store(false);
}

void InstallInterruptCleanup() {
  struct sigaction action {};
  action.sa_handler = RemoveTemporariesAndExit;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

void EnsureWritableDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec || !std::filesystem::is_directory(dir)) {
    throw InputError(dir.string(), 0,
                     fmt::format("cannot create the output directory: {}",
                                 ec ? ec.message() : std::string("a file of that name is in the way")));
  }
  const std::filesystem::path probe = dir / fmt::format(".write-test.{}.tmp", static_cast<long>(getpid()));
  std::ofstream out(probe, std::ios::binary | std::ios::trunc);
  if (!out) {
    throw InputError(dir.string(), 0,
                     fmt::format("cannot write into the output directory: {}", std::strerror(errno)));
  }
  out.close();
  std::filesystem::remove(probe, ec);
}

OutputDirectory::OutputDirectory(const std::filesystem::path& dir) {
  std::error_code ec;
  for (std::filesystem::path p = std::filesystem::absolute(dir, ec).lexically_normal();
       !p.empty() && !std::filesystem::exists(p, ec); p = p.parent_path()) {
    created_ = p;
    if (p == p.parent_path()) break;
  }
  EnsureWritableDirectory(dir);
}

OutputDirectory::~OutputDirectory() {
  if (created_.empty()) return;
  std::error_code ec;
  for (std::filesystem::recursive_directory_iterator it(created_, ec), end; !ec && it != end; it.increment(ec)) {
    if (!it->is_directory(ec)) return;  // the run wrote something: keep it all
  }
  std::filesystem::remove_all(created_, ec);
}

std::filesystem::path TemporaryPathFor(const std::filesystem::path& path) {
  return path.parent_path() /
         fmt::format(".{}.{}.tmp", path.filename().string(), static_cast<long>(getpid()));
}

namespace {

// Whether a process runs (a killed one lingers as a zombie until it is reaped).
bool ProcessRuns(long pid) {
  if (kill(static_cast<pid_t>(pid), 0) != 0) return errno != ESRCH;
  std::ifstream stat(fmt::format("/proc/{}/stat", pid));
  std::string line;
  std::getline(stat, line);
  const std::size_t paren = line.rfind(')');
  return paren == std::string::npos || paren + 2 >= line.size() || line[paren + 2] != 'Z';
}

}  // namespace

void RemoveStaleTemporaries(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() < 6 || name[0] != '.' || !name.ends_with(".tmp")) continue;
    const std::string stem = name.substr(0, name.size() - 4);
    const std::size_t dot = stem.rfind('.');
    if (dot == std::string::npos) continue;
    char* end = nullptr;
    const long pid = std::strtol(stem.c_str() + dot + 1, &end, 10);
    if (pid <= 0 || *end != '\0') continue;
    if (!ProcessRuns(pid)) std::filesystem::remove(entry.path(), ec);
  }
}

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary = TemporaryPathFor(path);
  const ScopedTemporary interruptible(temporary);
  {
    std::ofstream out(temporary, std::ios::binary | std::ios::trunc);
    out << text;
    out.close();
    if (!out) {
      std::error_code ignored;
      std::filesystem::remove(temporary, ignored);
      throw std::runtime_error(fmt::format("cannot write '{}'", temporary.string()));
    }
  }
  std::filesystem::rename(temporary, path);
}

}  // namespace archimedes
