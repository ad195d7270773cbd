#include "archimedes/io/mesh_file.h"

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <fmt/format.h>

#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <charconv>
#include <cmath>
#include <fstream>
#include <set>
#include <sstream>

#include "archimedes/core/error.h"
#include "archimedes/kernels/mesh_topology.h"
#include "io/text_lines.h"

namespace archimedes::io {

namespace {

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

bool IsNonFiniteToken(std::string_view token) {
  std::string lower(token);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!lower.empty() && (lower[0] == '-' || lower[0] == '+')) lower.erase(0, 1);
  return lower.starts_with("nan") || lower.starts_with("inf") || lower.starts_with("1.#");
}

// Assimp's text parsers read "nan" and "inf" without complaint (some as 0), so the text
// formats are scanned first to name the line.
void ScanTextForNonFiniteCoordinates(const std::filesystem::path& path) {
  const std::string ext = LowerExtension(path);
  if (ext != ".obj" && ext != ".stl" && ext != ".ply" && ext != ".off") return;
  const std::string text = ReadTextFile(path);
  if (ext == ".stl" && !text.starts_with("solid")) return;  // binary STL
  if (ext == ".ply" && text.find("format ascii") == std::string::npos) return;
  bool in_ply_body = ext != ".ply";
  for (const TextLine& line : SplitLines(text)) {
    if (!in_ply_body) {
      in_ply_body = line.tokens[0] == "end_header";
      continue;
    }
    const std::string_view key = line.tokens[0];
    std::size_t first = 0;  // first numeric token
    if (ext == ".obj") {
      if (key != "v" && key != "vn" && key != "vt") continue;
      first = 1;
    } else if (ext == ".stl") {
      if (key != "vertex" && key != "facet") continue;
      first = key == "facet" ? 2 : 1;
    }
    for (std::size_t i = first; i < line.tokens.size(); ++i) {
      if (IsNonFiniteToken(line.tokens[i])) {
        throw InputError(DisplayPath(path), line.number,
                         fmt::format("coordinate '{}' is not a finite number", line.tokens[i]));
      }
    }
  }
}

// Assimp 5.2's PLY reader loops without end, or corrupts its heap, on headers it does not
// expect (found by fuzzing: a garbled end_header, junk after "ply"), so the header is checked
// first against the format's grammar: "ply", a format line, then comment, obj_info, element
// and property lines up to end_header, with element counts that fit in the file.
void CheckPlyHeader(const std::filesystem::path& path) {
  if (LowerExtension(path) != ".ply") return;
  const std::string name = DisplayPath(path);
  std::error_code ec;
  const auto file_size = std::filesystem::file_size(path, ec);
  const auto is_type = [](const std::string& t) {
    static const std::set<std::string> kTypes = {
        "char", "uchar", "short", "ushort", "int",   "uint",   "float",   "double",
        "int8", "uint8", "int16", "uint16", "int32", "uint32", "float32", "float64"};
    return kTypes.count(t) > 0;
  };
  std::ifstream in(path, std::ios::binary);
  int number = 0;
  bool in_element = false;
  for (std::string line; std::getline(in, line);) {
    ++number;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream stream(line);
    std::vector<std::string> t;
    for (std::string token; stream >> token;) t.push_back(token);
    const auto bad = [&](const std::string& why) {
      throw InputError(name, number,
                       fmt::format("not a PLY header line ('{}'): {}", line.substr(0, 60), why));
    };
    if (number == 1) {
      if (line != "ply") throw InputError(name, 1, "not a PLY file: the first line is not 'ply'");
      continue;
    }
    if (number == 2) {
      if (t.size() != 3 || t[0] != "format" ||
          (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian")) {
        bad("the second line is 'format ascii|binary_little_endian|binary_big_endian VERSION'");
      }
      continue;
    }
    if (t.empty() || t[0] == "comment" || t[0] == "obj_info") continue;
    if (t[0] == "end_header" && t.size() == 1) return;
    if (t[0] == "element") {
      unsigned long long count = 0;
      const char* first = t.size() == 3 ? t[2].data() : nullptr;
      const char* last = first ? first + t[2].size() : nullptr;
      const auto [end, error] = first
                                    ? std::from_chars(first, last, count)
                                    : std::from_chars_result{nullptr, std::errc::invalid_argument};
      if (t.size() != 3 || error != std::errc() || end != last)
        bad("expected 'element NAME COUNT'");
      if (!ec && count > file_size) {
        throw InputError(
            name, number,
            fmt::format("PLY element '{}' has count {}: more than this file of {} bytes can hold",
                        t[1], count, file_size));
      }
      in_element = true;
      continue;
    }
    if (t[0] == "property") {
      if (!in_element) bad("a property before any element");
      const bool list = t.size() == 5 && t[1] == "list" && is_type(t[2]) && is_type(t[3]);
      if (!list && !(t.size() == 3 && is_type(t[1]))) {
        bad("expected 'property TYPE NAME' or 'property list TYPE TYPE NAME'");
      }
      continue;
    }
    bad("the header ends at end_header");
  }
  throw InputError(name, number, "the PLY header has no end_header line");
}

void Collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             std::vector<Vec3>& vertices, std::vector<Triangle>& triangles,
             long long& non_triangles) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned m = 0; m < node->mNumMeshes; ++m) {
    const aiMesh* mesh = scene->mMeshes[node->mMeshes[m]];
    const auto base = static_cast<std::uint32_t>(vertices.size());
    for (unsigned v = 0; v < mesh->mNumVertices; ++v) {
      const aiVector3D p = transform * mesh->mVertices[v];
      vertices.emplace_back(p.x, p.y, p.z);
    }
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices != 3) {
        ++non_triangles;
        continue;
      }

      triangles.push_back(
          {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    Collect(scene, node->mChildren[c], transform, vertices, triangles, non_triangles);
  }
}

}  // namespace

bool IsMeshFile(const std::filesystem::path& path) {
  const std::string ext = LowerExtension(path);
  if (ext.empty() || ext == ".stp" || ext == ".step" || ext == ".asm" || ext == ".anf" ||
      ext == ".json" || ext == ".txt" || ext == ".md") {
    return false;
  }
  Assimp::Importer importer;
  return importer.IsExtensionSupported(ext);
}

TriangleMesh ReadMeshFile(const std::filesystem::path& path, Diagnostics& diagnostics) {
  RequireReadableFile(path);
  const std::string name = DisplayPath(path);
  CheckPlyHeader(path);
  ScanTextForNonFiniteCoordinates(path);
  Assimp::Importer importer;
  const auto fail_unless_read = [&](const aiScene* read) {
    if (!read || !read->mRootNode || (read->mFlags & AI_SCENE_FLAGS_INCOMPLETE)) {
      std::string why = importer.GetErrorString();
      if (why.empty()) why = "the file could not be parsed";
      throw InputError(name, 0, fmt::format("cannot read mesh: {}", why));
    }
    return read;
  };
  const aiScene* scene = fail_unless_read(importer.ReadFile(path.string(), 0));
  // Assimp passes faces as written (found by fuzzing: a PLY face naming a vertex the file does
  // not have read past the vertices, and a face with no vertices made Assimp's triangulation
  // abort the process), so they are checked before anything uses them.
  bool polygons = false;
  for (unsigned m = 0; m < scene->mNumMeshes; ++m) {
    aiMesh* mesh = scene->mMeshes[m];
    const std::string which = scene->mNumMeshes > 1 ? fmt::format(" of mesh {}", m) : "";
    unsigned types = 0;
    for (unsigned f = 0; f < mesh->mNumFaces; ++f) {
      const aiFace& face = mesh->mFaces[f];
      if (face.mNumIndices == 0)
        throw InputError(name, 0, fmt::format("face {}{} has no vertices", f, which));
      for (unsigned k = 0; k < face.mNumIndices; ++k) {
        if (face.mIndices[k] >= mesh->mNumVertices) {
          throw InputError(
              name, 0,
              fmt::format("face {}{} refers to vertex {}, but the mesh has {} vertices", f, which,
                          face.mIndices[k], mesh->mNumVertices));
        }
      }
      const unsigned n = face.mNumIndices;
      types |= n == 1   ? aiPrimitiveType_POINT
               : n == 2 ? aiPrimitiveType_LINE
               : n == 3 ? aiPrimitiveType_TRIANGLE
                        : aiPrimitiveType_POLYGON;
    }
    // The types from the faces themselves: triangulation trusts them.
    mesh->mPrimitiveTypes = types;
    polygons = polygons || (types & aiPrimitiveType_POLYGON);
  }
  // Then only triangulation: no step that changes geometry silently (no degenerate removal,
  // no normal fixing); our own validation reports those.
  if (polygons) scene = fail_unless_read(importer.ApplyPostProcessing(aiProcess_Triangulate));
  std::vector<Vec3> vertices;
  std::vector<Triangle> triangles;
  long long non_triangles = 0;
  Collect(scene, scene->mRootNode, aiMatrix4x4(), vertices, triangles, non_triangles);
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    if (!vertices[i].allFinite()) {
      throw InputError(name, 0, fmt::format("vertex {} has a NaN or infinite coordinate", i));
    }
  }
  if (triangles.empty()) throw InputError(name, 0, "the mesh has no triangles");
  if (non_triangles > 0) {
    diagnostics.Warn("non-triangle-primitives",
                     fmt::format("{}: {} point or line primitives ignored", name, non_triangles),
                     non_triangles);
  }
  kernels::WeldResult welded = kernels::WeldExactVertices(vertices, triangles);
  return TriangleMesh{std::move(welded.vertices), std::move(welded.triangles)};
}

}  // namespace archimedes::io
