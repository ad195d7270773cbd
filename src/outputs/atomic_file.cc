#include "archimedes/outputs/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <cstring>
#include <fstream>
#include <stdexcept>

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

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary =
      path.parent_path() /
      fmt::format(".{}.{}.tmp", path.filename().string(), static_cast<long>(getpid()));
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
