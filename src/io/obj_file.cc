#include "io/obj_file.h"

#include <charconv>
#include <string_view>

namespace archimedes::io {

std::optional<CornerMesh> ReadPlainObj(std::span<const TextLine> lines) {
  std::vector<Vec3> positions;
  CornerMesh mesh;
  int objects = 0;
  for (const TextLine& line : lines) {
    if (line.tokens.back().ends_with('\\')) return std::nullopt;  // a line continued
    const std::string_view key = line.tokens[0];
    if (key == "v") {
      if (line.tokens.size() < 4 || line.tokens.size() > 5) return std::nullopt;
      Vec3 p;
      for (int k = 0; k < 3; ++k) {
        const std::string_view token = line.tokens[1 + k];
        float value = 0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
        if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
        p[k] = value;
      }
      positions.push_back(p);
    } else if (key == "f") {
      if (line.tokens.size() != 4) return std::nullopt;
      Triangle t;
      for (int k = 0; k < 3; ++k) {
        std::string_view token = line.tokens[1 + k];
        token = token.substr(0, token.find('/'));
        long long index = 0;
        const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), index);
        if (error != std::errc() || end != token.data() + token.size()) return std::nullopt;
        const long long count = static_cast<long long>(positions.size());
        const long long at = index < 0 ? count + index : index - 1;
        if (index == 0 || at < 0 || at >= count) return std::nullopt;
        t[k] = static_cast<std::uint32_t>(mesh.vertices.size());
        mesh.vertices.push_back(positions[at]);
      }
      mesh.triangles.push_back(t);
    } else if (key == "o" || key == "g") {
      if (++objects > 1) return std::nullopt;
    } else if (key != "vn" && key != "vt" && key != "vp" && key != "s") {
      return std::nullopt;  // l, p, usemtl, mtllib, curves, ...
    }
  }
  if (mesh.triangles.empty()) return std::nullopt;
  return mesh;
}

}  // namespace archimedes::io
