// Helpers shared by the tests: scratch directories, files, running the CLI, reading results.
#pragma once

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

namespace archimedes::testing {

// A fresh directory under the system temp dir, removed when the object dies.
class ScratchDir {
 public:
  ScratchDir();
  ~ScratchDir();
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  std::filesystem::path path_;
};

void WriteFile(const std::filesystem::path& path, const std::string& text);
// The whole file ("" when it cannot be read).
std::string ReadFile(const std::filesystem::path& path);

struct CommandResult {
  int exit_code = -1;
  std::string output;  // stdout and stderr together
};

// Runs the archimedes CLI with these arguments (each shell-quoted).
CommandResult RunCli(const std::vector<std::string>& args);

// The source tree's root (README.md, docs/).
std::filesystem::path SourceDir();

// ../shared/datasets, or empty when ../shared is absent (tests then skip).
std::filesystem::path SharedDatasets();

// Reads a 1-D string dataset, e.g. "/parts/name".
std::vector<std::string> ReadStrings(const std::filesystem::path& file, const std::string& name);
// Reads a numeric dataset as doubles (row-major) with its shape.
std::vector<double> ReadDoubles(const std::filesystem::path& file, const std::string& name,
                                std::vector<unsigned long long>* shape = nullptr);
// Attributes by "/object/name" (or "name" on the root group).
std::string ReadStringAttribute(const std::filesystem::path& file, const std::string& name);
double ReadNumberAttribute(const std::filesystem::path& file, const std::string& name);
// Every dataset's path in the file, e.g. "/contacts/area", in name order.
std::vector<std::string> DatasetPaths(const std::filesystem::path& file);
// Whether the object at `path` has an attribute `name`.
bool HasAttribute(const std::filesystem::path& file, const std::string& path, const std::string& name);
// A scalar string dataset, e.g. "/plan/text".
std::string ReadScalarString(const std::filesystem::path& file, const std::string& name);

// The what() of the InputError that fn throws ("file:line: message"), or "no error".
std::string InputErrorOf(const std::function<void()>& fn);

}  // namespace archimedes::testing

#define ARCHIMEDES_REQUIRE_SHARED(dir)                                                   \
  const std::filesystem::path dir = ::archimedes::testing::SharedDatasets();             \
  if (dir.empty()) GTEST_SKIP() << "../shared/datasets is absent: skipping this test"
