// archimedes-datasets: writes a generated assembly to a directory.
#include <CLI/CLI.hpp>
#include <fmt/format.h>

#include <cstdio>

#include "archimedes/datasets/generators.h"

int main(int argc, char** argv) {
  CLI::App app{"Write a generated assembly with known structure to a directory."};
  std::string name;
  std::string out;
  int count = 3;
  std::string names_help = "dataset to write:";
  for (const auto& [n, description] : archimedes::datasets::GeneratorNames()) {
    names_help += fmt::format("\n  {:16} {}", n, description);
  }
  app.add_option("name", name, names_help)->required();
  app.add_option("--out", out, "directory to write into (created)")->required();
  app.add_option("--count", count, "size parameter of the family (default 3)")->check(CLI::Range(1, 100000));
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e) == 0 ? 0 : 1;
  }
  try {
    const auto generated = archimedes::datasets::GenerateByName(name, out, count);
    fmt::print("{}\n", generated.entry.string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "archimedes-datasets: error: {}\n", e.what());
    return 1;
  }
  return 0;
}
