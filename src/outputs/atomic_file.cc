#include "archimedes/outputs/atomic_file.h"

#include <fmt/format.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <stdexcept>

#include "archimedes/core/error.h"

namespace archimedes {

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

void WriteFileAtomically(const std::filesystem::path& path, const std::string& text) {
  const std::filesystem::path temporary =
      path.parent_path() /
      fmt::format(".{}.{}.tmp", path.filename().string(), static_cast<long>(getpid()));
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
