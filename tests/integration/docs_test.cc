// Every ```console block of README.md and docs/*.md is run and must print what it shows, so
// the documentation cannot drift from the program. A block's "$ " lines are commands (a line
// ending in '\' continues), run from the source directory with "build/" meaning the build
// directory (a here-document's lines belong to its command); the lines after a command are its
// output (stdout and stderr; a line "..." stands for any lines). Blocks of one file
// run in order in one scratch directory, which stands for "/tmp/" in commands and output.
// Seconds and rates ("0.86 s", "14.35/s") are not compared. A block that reads ../shared is
// skipped, with the rest of its file, when ../shared is absent.
#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "test_support.h"

namespace fs = std::filesystem;
using archimedes::testing::ReadFile;
using archimedes::testing::ScratchDir;

namespace {

struct Command {
  int line = 0;  // in the markdown file
  std::string text;
  std::string expected;
};

struct Block {
  int line = 0;
  std::vector<Command> commands;
};

std::vector<Block> ConsoleBlocks(const std::string& markdown) {
  std::vector<Block> blocks;
  std::istringstream in(markdown);
  std::string line;
  int number = 0;
  Block* block = nullptr;
  bool continued = false;
  std::string heredoc;  // the end marker of a here-document the command is reading
  static const std::regex here(R"(<<-?\s*'?([A-Za-z_]+)'?)");
  while (std::getline(in, line)) {
    ++number;
    if (!block) {
      if (line == "```console") {
        blocks.push_back({number, {}});
        block = &blocks.back();
      }
      continue;
    }
    if (line == "```") {
      block = nullptr;
      continue;
    }
    if (!heredoc.empty()) {
      block->commands.back().text += "\n" + line;
      if (line == heredoc) heredoc.clear();
      continue;
    }
    if (continued) {
      block->commands.back().text += "\n" + line;
    } else if (line.starts_with("$ ")) {
      block->commands.push_back({number, line.substr(2), ""});
    } else if (!block->commands.empty()) {
      block->commands.back().expected += line + "\n";
    }
    std::smatch m;
    if ((continued || line.starts_with("$ ")) && std::regex_search(line, m, here)) heredoc = m[1].str();
    continued = !block->commands.empty() && line.ends_with("\\") && block->commands.back().expected.empty();
  }
  return blocks;
}

std::string ReplaceAll(std::string text, const std::string& from, const std::string& to) {
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
  return text;
}

// Whether `actual` is `expected`, where a line "..." in `expected` stands for any lines.
bool Matches(const std::string& expected, const std::string& actual) {
  std::vector<std::string> pieces(1);
  std::istringstream in(expected);
  for (std::string line; std::getline(in, line);) {
    if (line == "...") {
      pieces.emplace_back();
    } else {
      pieces.back() += line + "\n";
    }
  }
  if (pieces.size() == 1) return actual == expected;
  if (!actual.starts_with(pieces.front()) || !actual.ends_with(pieces.back())) return false;
  std::size_t at = pieces.front().size();
  for (std::size_t k = 1; k + 1 < pieces.size(); ++k) {
    at = actual.find(pieces[k], at);
    if (at == std::string::npos) return false;
    at += pieces[k].size();
  }
  return at <= actual.size() - pieces.back().size();
}

// Seconds and rates vary from run to run.
std::string WithoutTimes(const std::string& text) {
  static const std::regex seconds(R"(\b\d+(\.\d+)?(e[-+]?\d+)?( s\b|/s\b))");
  return std::regex_replace(text, seconds, "#$3");
}

std::string RunShell(const std::string& command) {
  std::string output;
  FILE* pipe = popen(("cd '" ARCHIMEDES_SOURCE_DIR "' && bash -c '" + ReplaceAll(command, "'", "'\\''") + "' 2>&1").c_str(), "r");
  if (!pipe) return "popen failed";
  char buffer[4096];
  while (const std::size_t n = fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  pclose(pipe);
  return output;
}

// README.md and the docs/*.md that hold console blocks.
std::vector<std::string> DocumentedFiles() {
  std::vector<std::string> docs;
  for (const auto& entry : fs::directory_iterator(fs::path(ARCHIMEDES_SOURCE_DIR) / "docs")) {
    if (entry.path().extension() == ".md") docs.push_back("docs/" + entry.path().filename().string());
  }
  std::sort(docs.begin(), docs.end());
  docs.insert(docs.begin(), "README.md");
  std::vector<std::string> files;
  for (const std::string& f : docs) {
    if (ReadFile(fs::path(ARCHIMEDES_SOURCE_DIR) / f).find("```console\n") != std::string::npos) files.push_back(f);
  }
  return files;
}

// The README says what the tool is, how to set it up, one example and where to read on.
TEST(Readme, IsShort) {
  EXPECT_LT(fs::file_size(fs::path(ARCHIMEDES_SOURCE_DIR) / "README.md"), 20u * 1024);
}

class ConsoleExamples : public ::testing::TestWithParam<std::string> {};

TEST_P(ConsoleExamples, PrintWhatTheyShow) {
  const std::string file = GetParam();
  const std::vector<Block> blocks = ConsoleBlocks(ReadFile(fs::path(ARCHIMEDES_SOURCE_DIR) / file));
  ScratchDir dir;
  const std::string scratch = dir.path().string() + "/";
  const std::string build = fs::path(ARCHIMEDES_CLI).parent_path().string() + "/";
  const bool shared = !archimedes::testing::SharedDatasets().empty();
  for (const Block& block : blocks) {
    for (const Command& c : block.commands) {
      if (!shared && c.text.find("../shared") != std::string::npos) {
        GTEST_SKIP() << file << ":" << c.line << " and what follows read ../shared, which is absent";
      }
      std::string command = ReplaceAll(c.text, "/tmp/", scratch);
      command = std::regex_replace(command, std::regex(R"((^|[\s=])build/)"), "$1" + build);
      const std::string expected = WithoutTimes(ReplaceAll(c.expected, "/tmp/", scratch));
      const std::string actual = WithoutTimes(RunShell(command));
      EXPECT_TRUE(Matches(expected, actual))
          << file << ":" << c.line << ": $ " << c.text << "\n--- expected\n" << expected << "--- actual\n" << actual;
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Docs, ConsoleExamples, ::testing::ValuesIn(DocumentedFiles()),
                         [](const ::testing::TestParamInfo<std::string>& file) {
                           std::string name = file.param;
                           for (char& ch : name) {
                             if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
                           }
                           return name;
                         });

}  // namespace
