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
#include <map>
#include <optional>
#include <sstream>

#include "archimedes/core/error.h"
#include "archimedes/kernels/mesh_topology.h"
#include "io/obj_file.h"
#include "io/text_lines.h"

namespace archimedes::io {

namespace {

std::string LowerExtension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// An ASCII STL starts with "solid" (binary ones are not scanned as text).
bool StartsWithSolid(const std::filesystem::path& path) {
  char head[5] = {};
  std::ifstream in(path, std::ios::binary);
  return in.read(head, 5) && std::string_view(head, 5) == "solid";
}

bool IsNonFiniteToken(std::string_view token) {
  std::string lower(token);
  std::transform(lower.begin(), lower.end(), lower.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (!lower.empty() && (lower[0] == '-' || lower[0] == '+')) lower.erase(0, 1);
  return lower.starts_with("nan") || lower.starts_with("inf") || lower.starts_with("1.#");
}

// Assimp's text parsers read "nan" and "inf" without complaint (some as 0), so the lines of
// the text formats are scanned first to name the line. (PLY files are checked, finite numbers
// included, by CheckPly.)
void ScanForNonFiniteCoordinates(const std::string& name, const std::string& ext,
                                 std::span<const TextLine> lines) {
  for (const TextLine& line : lines) {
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
        throw InputError(name, line.number,
                         fmt::format("coordinate '{}' is not a finite number", line.tokens[i]));
      }
    }
  }
}

// Assimp 5.2's PLY reader loops without end, corrupts its heap or allocates gigabytes on
// files it does not expect (found by fuzzing: a garbled end_header, junk after "ply", a list
// An OFF header's counts against the lines that follow (a vertex or a face a line): a count
// past the data is an error here, not the gigabytes Assimp reserves for it.
void CheckOff(const std::string& name, const std::vector<TextLine>& lines) {
  if (lines.empty()) return;
  std::size_t first = 0;
  std::vector<std::string_view> counts(lines[0].tokens.begin() + 1, lines[0].tokens.end());
  // Assimp takes any first line as a header and its numbers as counts ("OFF3\n 1111..." asks
  // for gigabytes): the keyword must be one of OFF's, alone.
  if (!lines[0].tokens[0].ends_with("OFF")) {
    throw InputError(name, lines[0].number,
                     fmt::format("'{}' is not an OFF header (OFF, COFF, NOFF, STOFF, 4OFF, ...)", lines[0].tokens[0]));
  }
  if (counts.empty()) {
    if (lines.size() < 2)
      throw InputError(name, lines[0].number, "the OFF header has no counts line");
    first = 1;
    counts.assign(lines[1].tokens.begin(), lines[1].tokens.end());
  }
  const int line = lines[first].number;
  if (counts.size() < 2)
    throw InputError(name, line, "an OFF counts line holds vertices, faces and edges");
  unsigned long long declared[2] = {0, 0};
  for (int k = 0; k < 2; ++k) {
    const std::string_view token = counts[k];
    const auto [end, error] =
        std::from_chars(token.data(), token.data() + token.size(), declared[k]);
    if (error != std::errc() || end != token.data() + token.size()) {
      throw InputError(
          name, line,
          fmt::format("'{}' is not a count of {}", token, k == 0 ? "vertices" : "faces"));
    }
  }
  const unsigned long long after = lines.size() - first - 1;
  if (declared[0] > after || declared[1] > after - declared[0]) {
    throw InputError(
        name, line,
        fmt::format("the header declares {} vertices and {} faces, but only {} lines follow it",
                    declared[0], declared[1], after));
  }
  // Assimp reads past its arrays on a face that names a vertex the file does not have.
  for (unsigned long long v = 0; v < declared[0]; ++v) {
    const TextLine& l = lines[first + 1 + v];
    if (l.tokens.size() < 3 || !ParseNumber(l.tokens[0]) || !ParseNumber(l.tokens[1]) ||
        !ParseNumber(l.tokens[2])) {
      throw InputError(name, l.number, fmt::format("OFF vertex {} is not three numbers", v));
    }
  }
  for (unsigned long long f = 0; f < declared[1]; ++f) {
    const TextLine& l = lines[first + 1 + declared[0] + f];
    unsigned long long corners = 0;
    const std::string_view count = l.tokens[0];
    const auto [end, error] = std::from_chars(count.data(), count.data() + count.size(), corners);
    if (error != std::errc() || end != count.data() + count.size() || corners < 3 ||
        corners + 1 > l.tokens.size()) {
      throw InputError(
          name, l.number,
          fmt::format("OFF face {} is not a count of three or more vertices and their indices", f));
    }
    for (unsigned long long c = 1; c <= corners; ++c) {
      unsigned long long index = 0;
      const std::string_view token = l.tokens[c];
      const auto [at, bad] = std::from_chars(token.data(), token.data() + token.size(), index);
      if (bad != std::errc() || at != token.data() + token.size() || index >= declared[0]) {
        throw InputError(name, l.number,
                         fmt::format("OFF face {} names vertex '{}' of {}", f, token, declared[0]));
      }
    }
  }
}

// whose counts run past the data), so a PLY file is checked first against the format: "ply",
// a format line, comment, obj_info, element and property lines up to end_header, then a body
// holding exactly what the header declares (numbers in ascii, enough bytes in binary).
void CheckPly(const std::string& name, const std::string& text) {
  static const std::map<std::string, int> kTypeSizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto is_integer_type = [](const std::string& t) {
    return t != "float" && t != "float32" && t != "double" && t != "float64";
  };
  const auto is_signed_type = [](const std::string& t) {
    return t == "char" || t == "int8" || t == "short" || t == "int16" || t == "int" || t == "int32";
  };
  struct Property {
    std::string name;
    bool list = false;
    int count_size = 0, item_size = 0;  // bytes; count_size 0 for a scalar
    bool count_signed = false;
  };
  struct Element {
    std::string name;
    unsigned long long count = 0;
    std::vector<Property> properties;
  };
  std::vector<Element> elements;
  std::string format;
  std::size_t at = 0;  // start of the next line
  int number = 0;
  bool ended = false;
  while (!ended) {
    if (at >= text.size()) throw InputError(name, number, "the PLY header has no end_header line");
    std::size_t eol = text.find('\n', at);
    if (eol == std::string::npos) eol = text.size();
    std::string line = text.substr(at, eol - at);
    at = eol + 1;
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
    } else if (number == 2) {
      if (t.size() != 3 || t[0] != "format" ||
          (t[1] != "ascii" && t[1] != "binary_little_endian" && t[1] != "binary_big_endian")) {
        bad("the second line is 'format ascii|binary_little_endian|binary_big_endian VERSION'");
      }
      format = t[1];
    } else if (t.empty() || t[0] == "comment" || t[0] == "obj_info") {
    } else if (t[0] == "end_header" && t.size() == 1) {
      ended = true;
    } else if (t[0] == "element") {
      unsigned long long count = 0;
      const char* first = t.size() == 3 ? t[2].data() : nullptr;
      const char* last = first ? first + t[2].size() : nullptr;
      const auto [end, error] = first
                                    ? std::from_chars(first, last, count)
                                    : std::from_chars_result{nullptr, std::errc::invalid_argument};
      if (t.size() != 3 || error != std::errc() || end != last)
        bad("expected 'element NAME COUNT'");
      if (count > text.size()) {
        throw InputError(
            name, number,
            fmt::format("PLY element '{}' has count {}: more than this file of {} bytes can hold",
                        t[1], count, text.size()));
      }
      elements.push_back({t[1], count, {}});
    } else if (t[0] == "property") {
      if (elements.empty()) bad("a property before any element");
      if (t.size() == 5 && t[1] == "list" && kTypeSizes.count(t[2]) && kTypeSizes.count(t[3]) &&
          is_integer_type(t[2])) {
        elements.back().properties.push_back(
            {t[4], true, kTypeSizes.at(t[2]), kTypeSizes.at(t[3]), is_signed_type(t[2])});
      } else if (t.size() == 3 && kTypeSizes.count(t[1])) {
        elements.back().properties.push_back({t[2], false, 0, kTypeSizes.at(t[1]), false});
      } else {
        bad("expected 'property TYPE NAME' or 'property list INTEGER_TYPE TYPE NAME'");
      }
    } else {
      bad("the header ends at end_header");
    }
  }
  const auto short_body = [&](const Element& e, unsigned long long i, int line) {
    throw InputError(
        name, line,
        fmt::format("the file ends inside element '{}' {} of {} (the header declares more)", e.name,
                    i, e.count));
  };
  if (format == "ascii") {
    int line = number + 1, last_line = number;  // last_line: of the last token read
    const auto next = [&](std::string_view& token) {
      while (at < text.size() && std::isspace(static_cast<unsigned char>(text[at]))) {
        if (text[at] == '\n') ++line;
        ++at;
      }
      const std::size_t from = at;
      while (at < text.size() && !std::isspace(static_cast<unsigned char>(text[at]))) ++at;
      token = std::string_view(text).substr(from, at - from);
      if (!token.empty()) last_line = line;
      return !token.empty();
    };
    const auto number_at = [&](const Element& e, const Property& p, unsigned long long i) {
      std::string_view token;
      if (!next(token)) short_body(e, i, last_line);
      double value = 0;
      const auto [end, error] = std::from_chars(token.data(), token.data() + token.size(), value);
      if (error != std::errc() || end != token.data() + token.size()) {
        throw InputError(name, line,
                         fmt::format("'{}' is not a number (property '{}' of element '{}' {})",
                                     std::string(token.substr(0, 40)), p.name, e.name, i));
      }
      if (!std::isfinite(value)) {
        throw InputError(name, line, fmt::format("coordinate '{}' is not a finite number", token));
      }
      return value;
    };
    for (const Element& e : elements) {
      for (unsigned long long i = 0; i < e.count; ++i) {
        for (const Property& p : e.properties) {
          const double value = number_at(e, p, i);
          if (!p.list) continue;
          if (!(value >= 0) || value != std::floor(value) ||
              value > static_cast<double>(text.size())) {
            throw InputError(
                name, line,
                fmt::format("list count {} of property '{}' of element '{}' {} is not a "
                            "count this file can hold",
                            value, p.name, e.name, i));
          }
          for (long long k = 0; k < static_cast<long long>(value); ++k) number_at(e, p, i);
        }
      }
    }
    return;
  }
  const bool big_endian = format == "binary_big_endian";
  for (const Element& e : elements) {
    for (unsigned long long i = 0; i < e.count; ++i) {
      for (const Property& p : e.properties) {
        unsigned long long items = 1;
        if (p.list) {
          if (text.size() - std::min(at, text.size()) < static_cast<std::size_t>(p.count_size))
            short_body(e, i, 0);
          unsigned long long count = 0;
          for (int k = 0; k < p.count_size; ++k) {
            const auto byte =
                static_cast<unsigned char>(text[at + (big_endian ? k : p.count_size - 1 - k)]);
            count = (count << 8) | byte;
          }
          if (p.count_signed && (count >> (8 * p.count_size - 1)) != 0) {
            throw InputError(
                name, 0,
                fmt::format("a negative list count in property '{}' of element '{}' {}", p.name,
                            e.name, i));
          }
          at += p.count_size;
          items = count;
        }
        const std::size_t left = text.size() - std::min(at, text.size());
        if (items > left / static_cast<std::size_t>(p.item_size)) short_body(e, i, 0);
        at += items * p.item_size;
      }
    }
  }
}

// One object per node that holds meshes (all of them: a glTF mesh's primitives, an OBJ
// object's materials), its vertices through the node's composed transform.
void Collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             std::vector<MeshObject>& objects, long long& non_triangles) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  if (node->mNumMeshes > 0) {
    MeshObject object;
    object.name = node->mName.C_Str();
    std::vector<Vec3>& vertices = object.mesh.vertices;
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
        object.mesh.triangles.push_back(
            {base + face.mIndices[0], base + face.mIndices[1], base + face.mIndices[2]});
      }
    }
    if (!object.mesh.triangles.empty()) objects.push_back(std::move(object));
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c) {
    Collect(scene, node->mChildren[c], transform, objects, non_triangles);
  }
}

TriangleMesh Welded(const TriangleMesh& mesh) {
  kernels::WeldResult welded = kernels::WeldExactVertices(mesh.vertices, mesh.triangles);
  return TriangleMesh{std::move(welded.vertices), std::move(welded.triangles), {}, {}};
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

std::vector<MeshObject> ReadMeshObjects(const std::filesystem::path& path,
                                        Diagnostics& diagnostics) {
  RequireReadableFile(path);
  const std::string name = DisplayPath(path);
  // The text formats are read and split once, for the checks and the plain OBJ reader.
  const std::string ext = LowerExtension(path);
  if (ext == ".ply") CheckPly(name, ReadTextFile(path));
  if (ext == ".obj" || ext == ".off" || (ext == ".stl" && StartsWithSolid(path))) {
    const std::string text = ReadTextFile(path);
    const std::vector<TextLine> lines = SplitLines(text);
    ScanForNonFiniteCoordinates(name, ext, lines);
    if (ext == ".off") CheckOff(name, lines);
    if (ext == ".obj") {
      if (std::optional<CornerMesh> plain = ReadPlainObj(lines)) {
        kernels::WeldResult welded = kernels::WeldExactVertices(plain->vertices, plain->triangles);
        std::vector<MeshObject> one(1);
        one[0].mesh = TriangleMesh{std::move(welded.vertices), std::move(welded.triangles), {}, {}};
        return one;
      }
    }
  }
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
  std::vector<MeshObject> objects;
  long long non_triangles = 0;
  Collect(scene, scene->mRootNode, aiMatrix4x4(), objects, non_triangles);
  std::size_t index = 0;
  for (const MeshObject& object : objects) {
    for (const Vec3& v : object.mesh.vertices) {
      if (!v.allFinite()) {
        throw InputError(name, 0, fmt::format("vertex {} has a NaN or infinite coordinate", index));
      }
      ++index;
    }
  }
  if (objects.empty()) throw InputError(name, 0, "the mesh has no triangles");
  if (non_triangles > 0) {
    diagnostics.Warn("non-triangle-primitives",
                     fmt::format("{}: {} point or line primitives ignored", name, non_triangles),
                     non_triangles);
  }
  for (MeshObject& object : objects) object.mesh = Welded(object.mesh);
  return objects;
}

TriangleMesh ReadMeshFile(const std::filesystem::path& path, Diagnostics& diagnostics) {
  std::vector<MeshObject> objects = ReadMeshObjects(path, diagnostics);
  if (objects.size() == 1) return std::move(objects[0].mesh);
  TriangleMesh all;
  for (const MeshObject& object : objects) all.Append(object.mesh);
  return Welded(all);
}

}  // namespace archimedes::io
