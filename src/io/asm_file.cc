#include "archimedes/io/asm_file.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>

#include "io/text_lines.h"

namespace archimedes::io {

namespace {

struct Reader {
  AsmTree tree;
  struct Open {
    std::filesystem::path canonical;  // for cycle detection
    int file_index;
  };
  std::vector<Open> stack;

  void Read(const std::filesystem::path& file, const Pose& parent, const SourceLocation& from) {
    std::error_code ec;
    const std::filesystem::path canonical = std::filesystem::weakly_canonical(file, ec);
    if (ec) ThrowLookupError(from.line > 0 ? from : SourceLocation{DisplayPath(file), 0}, file, ec);
    if (std::any_of(stack.begin(), stack.end(),
                    [&](const Open& open) { return open.canonical == canonical; })) {
      throw InputError(from, fmt::format("'{}' includes itself (a cycle of subassemblies)",
                                         DisplayPath(file)));
    }
    if (from.line > 0 && !PathExists(file, from)) {
      throw InputError(from, fmt::format("no such file '{}'", DisplayPath(file)));
    }
    const std::string text = ReadTextFile(file);
    const int file_index = static_cast<int>(tree.files.size());
    tree.files.push_back(file);
    tree.instances_of.emplace_back();
    stack.push_back(Open{canonical, file_index});
    const std::string name = DisplayPath(file);
    for (const WordLine& line : SplitWordLines(text, name)) {
      const SourceLocation where{name, line.number};
      if (line.tokens.size() != 17) {
        throw InputError(where, fmt::format("expected a file name and 16 pose numbers (a "
                                            "row-major 4x4 matrix), found {} fields",
                                            line.tokens.size()));
      }
      Pose local;
      for (int k = 0; k < 16; ++k) {
        const std::string_view token = line.tokens[1 + k];
        const auto value = ParseNumber(token);
        if (!value) {
          throw InputError(where, fmt::format("pose entry m{}{} '{}' is not a number", k / 4,
                                              k % 4, token));
        }
        if (!std::isfinite(*value)) {
          throw InputError(where, fmt::format("pose entry m{}{} is {}: not finite", k / 4, k % 4,
                                              token));
        }
        local(k / 4, k % 4) = *value;
      }
      if (const auto why = WhyNotRigid(local)) {
        throw InputError(where, fmt::format("the pose of '{}' is not rigid: {}", line.tokens[0],
                                            *why));
      }
      const std::filesystem::path child = file.parent_path() / std::string(line.tokens[0]);
      const Pose world = parent * local;
      if (IsAsmFile(child)) {
        Read(child, world, where);
        continue;
      }
      if (!PathExists(child, where)) {
        throw InputError(where, fmt::format("no such file '{}'", DisplayPath(child)));
      }
      const int index = static_cast<int>(tree.instances.size());
      tree.instances.push_back(AsmInstance{child, world, where});
      // Every .asm file open on the stack contains this instance.
      for (const Open& open : stack) tree.instances_of[open.file_index].push_back(index);
    }
    stack.pop_back();
  }
};

}  // namespace

bool IsAsmFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
  return ext == ".asm";
}

AsmTree ReadAsmTree(const std::filesystem::path& top) {
  Reader reader;
  reader.Read(top, Pose::Identity(), SourceLocation{});
  return std::move(reader.tree);
}

}  // namespace archimedes::io
