#include "archimedes/datasets/primitives.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "archimedes/core/base64.h"

namespace archimedes::datasets {

void WriteText(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
}

TriangleMesh BoxMesh(const Vec3& min, const Vec3& max) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices.emplace_back(i & 1 ? max.x() : min.x(), i & 2 ? max.y() : min.y(),
                               i & 4 ? max.z() : min.z());
  }
  // Counter-clockwise seen from outside.
  mesh.triangles = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                    {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  return mesh;
}

TriangleMesh CylinderMesh(const Vec3& base_center, double radius, double height, int segments) {
  TriangleMesh mesh;
  const auto n = static_cast<std::uint32_t>(segments);
  for (std::uint32_t i = 0; i < n; ++i) {
    const double a = 2.0 * std::numbers::pi * i / n;
    const Vec3 offset(radius * std::cos(a), radius * std::sin(a), 0.0);
    mesh.vertices.push_back(base_center + offset);
    mesh.vertices.push_back(base_center + offset + Vec3(0, 0, height));
  }
  const std::uint32_t bottom = 2 * n, top = 2 * n + 1;
  mesh.vertices.push_back(base_center);
  mesh.vertices.push_back(base_center + Vec3(0, 0, height));
  for (std::uint32_t i = 0; i < n; ++i) {
    const std::uint32_t j = (i + 1) % n;
    const std::uint32_t b0 = 2 * i, t0 = 2 * i + 1, b1 = 2 * j, t1 = 2 * j + 1;
    mesh.triangles.push_back({b0, b1, t1});
    mesh.triangles.push_back({b0, t1, t0});
    mesh.triangles.push_back({bottom, b1, b0});
    mesh.triangles.push_back({top, t0, t1});
  }
  return mesh;
}

TriangleMesh VoxelSurfaceMesh(const std::array<int, 3>& dims, double cell, const Vec3& origin,
                              const std::function<bool(int, int, int)>& filled) {
  TriangleMesh mesh;
  std::unordered_map<std::int64_t, std::uint32_t> vertex_of;
  const auto vertex = [&](int i, int j, int k) {
    const std::int64_t key = (std::int64_t(i) * (dims[1] + 1) + j) * (dims[2] + 1) + k;
    auto [it, inserted] = vertex_of.try_emplace(key, static_cast<std::uint32_t>(mesh.vertices.size()));
    if (inserted) mesh.vertices.push_back(origin + cell * Vec3(i, j, k));
    return it->second;
  };
  const auto inside = [&](int i, int j, int k) {
    return i >= 0 && j >= 0 && k >= 0 && i < dims[0] && j < dims[1] && k < dims[2] &&
           filled(i, j, k);
  };
  for (int i = 0; i < dims[0]; ++i) {
    for (int j = 0; j < dims[1]; ++j) {
      for (int k = 0; k < dims[2]; ++k) {
        if (!filled(i, j, k)) continue;
        for (int axis = 0; axis < 3; ++axis) {
          for (int side = 0; side < 2; ++side) {
            int n[3] = {i, j, k};
            n[axis] += side ? 1 : -1;
            if (inside(n[0], n[1], n[2])) continue;
            // The face's four corners, ordered counter-clockwise seen from outside.
            const int u = (axis + 1) % 3, v = (axis + 2) % 3;
            int c[4][3];
            for (int q = 0; q < 4; ++q) {
              c[q][0] = i;
              c[q][1] = j;
              c[q][2] = k;
              c[q][axis] += side;
            }
            c[1][u] += 1;
            c[2][u] += 1;
            c[2][v] += 1;
            c[3][v] += 1;
            std::uint32_t id[4];
            for (int q = 0; q < 4; ++q) id[q] = vertex(c[q][0], c[q][1], c[q][2]);
            if (side) {
              mesh.triangles.push_back({id[0], id[1], id[2]});
              mesh.triangles.push_back({id[0], id[2], id[3]});
            } else {
              mesh.triangles.push_back({id[0], id[2], id[1]});
              mesh.triangles.push_back({id[0], id[3], id[2]});
            }
          }
        }
      }
    }
  }
  return mesh;
}

const char* MeshFormatExtension(MeshFormat format) {
  switch (format) {
    case MeshFormat::kObj: return ".obj";
    case MeshFormat::kStlAscii:
    case MeshFormat::kStlBinary: return ".stl";
    case MeshFormat::kPly: return ".ply";
  }
  return "";
}

namespace {

Vec3 FaceNormal(const TriangleMesh& mesh, const Triangle& t) {
  const Vec3 n = (mesh.vertices[t[1]] - mesh.vertices[t[0]])
                     .cross(mesh.vertices[t[2]] - mesh.vertices[t[0]]);
  return n.norm() > 0 ? Vec3(n.normalized()) : Vec3::Zero();
}

}  // namespace

void WriteMesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format) {
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
  switch (format) {
    case MeshFormat::kObj:
      out << "# written by archimedes datasets\n";
      for (const Vec3& v : mesh.vertices) out << fmt::format("v {:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z());
      for (const Triangle& t : mesh.triangles) out << fmt::format("f {} {} {}\n", t[0] + 1, t[1] + 1, t[2] + 1);
      break;
    case MeshFormat::kStlAscii:
      out << "solid archimedes\n";
      for (const Triangle& t : mesh.triangles) {
        const Vec3 n = FaceNormal(mesh, t);
        out << fmt::format("facet normal {:.9g} {:.9g} {:.9g}\n outer loop\n", n.x(), n.y(), n.z());
        for (std::uint32_t i : t) {
          const Vec3& v = mesh.vertices[i];
          out << fmt::format("  vertex {:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z());
        }
        out << " endloop\nendfacet\n";
      }
      out << "endsolid archimedes\n";
      break;
    case MeshFormat::kStlBinary: {
      char header[80] = "archimedes binary stl";
      out.write(header, 80);
      const auto count = static_cast<std::uint32_t>(mesh.triangles.size());
      out.write(reinterpret_cast<const char*>(&count), 4);
      for (const Triangle& t : mesh.triangles) {
        const Vec3 n = FaceNormal(mesh, t);
        float values[12];
        for (int k = 0; k < 3; ++k) values[k] = static_cast<float>(n[k]);
        for (int c = 0; c < 3; ++c) {
          for (int k = 0; k < 3; ++k) values[3 + 3 * c + k] = static_cast<float>(mesh.vertices[t[c]][k]);
        }
        out.write(reinterpret_cast<const char*>(values), sizeof(values));
        const std::uint16_t attribute = 0;
        out.write(reinterpret_cast<const char*>(&attribute), 2);
      }
      break;
    }
    case MeshFormat::kPly:
      out << "ply\nformat ascii 1.0\n"
          << "element vertex " << mesh.vertices.size() << "\n"
          << "property double x\nproperty double y\nproperty double z\n"
          << "element face " << mesh.triangles.size() << "\n"
          << "property list uchar int vertex_indices\nend_header\n";
      for (const Vec3& v : mesh.vertices) out << fmt::format("{:.17g} {:.17g} {:.17g}\n", v.x(), v.y(), v.z());
      for (const Triangle& t : mesh.triangles) out << fmt::format("3 {} {} {}\n", t[0], t[1], t[2]);
      break;
  }
  if (!out) throw std::runtime_error(fmt::format("error writing '{}'", path.string()));
}

namespace {

template <typename T>
void AppendBytes(std::string& buffer, const T& value) {
  buffer.append(reinterpret_cast<const char*>(&value), sizeof(T));
}

}  // namespace

void WriteGltfScene(const std::vector<GltfNode>& nodes, const std::filesystem::path& path) {
  std::string buffer, views, accessors, meshes, node_text;
  int view = 0, accessor = 0, mesh_index = 0;
  std::vector<bool> listed(nodes.size(), false);
  for (const GltfNode& n : nodes) {
    for (int c : n.children) listed[c] = true;
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const GltfNode& n = nodes[i];
    std::string primitives;
    for (const TriangleMesh& m : n.primitives) {
      const std::size_t position_offset = buffer.size();
      Vec3 lo = Vec3::Constant(1e300), hi = Vec3::Constant(-1e300);
      for (const Vec3& v : m.vertices) {
        for (int k = 0; k < 3; ++k) AppendBytes(buffer, static_cast<float>(v[k]));
        lo = lo.cwiseMin(v);
        hi = hi.cwiseMax(v);
      }
      const std::size_t index_offset = buffer.size();
      for (const Triangle& t : m.triangles) {
        for (std::uint32_t k : t) AppendBytes(buffer, k);
      }
      views += fmt::format("{}{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{}}},"
                           "{{\"buffer\":0,\"byteOffset\":{},\"byteLength\":{}}}",
                           view ? "," : "", position_offset, index_offset - position_offset, index_offset,
                           buffer.size() - index_offset);
      accessors += fmt::format(
          "{}{{\"bufferView\":{},\"componentType\":5126,\"count\":{},\"type\":\"VEC3\","
          "\"min\":[{},{},{}],\"max\":[{},{},{}]}},"
          "{{\"bufferView\":{},\"componentType\":5125,\"count\":{},\"type\":\"SCALAR\"}}",
          accessor ? "," : "", view, m.vertices.size(), static_cast<float>(lo.x()), static_cast<float>(lo.y()),
          static_cast<float>(lo.z()), static_cast<float>(hi.x()), static_cast<float>(hi.y()),
          static_cast<float>(hi.z()), view + 1, 3 * m.triangles.size());
      primitives += fmt::format("{}{{\"attributes\":{{\"POSITION\":{}}},\"indices\":{}}}",
                                primitives.empty() ? "" : ",", accessor, accessor + 1);
      view += 2;
      accessor += 2;
    }
    std::string fields = fmt::format("\"name\":\"{}\",\"translation\":[{},{},{}]", n.name, n.translation.x(),
                                     n.translation.y(), n.translation.z());
    if (!primitives.empty()) {
      meshes += fmt::format("{}{{\"primitives\":[{}]}}", mesh_index ? "," : "", primitives);
      fields += fmt::format(",\"mesh\":{}", mesh_index++);
    }
    if (!n.children.empty()) {
      std::string children;
      for (int c : n.children) children += fmt::format("{}{}", children.empty() ? "" : ",", c);
      fields += ",\"children\":[" + children + "]";
    }
    node_text += fmt::format("{}{{{}}}", i ? "," : "", fields);
  }
  std::string roots;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    if (!listed[i]) roots += fmt::format("{}{}", roots.empty() ? "" : ",", i);
  }
  const std::string text = fmt::format(
      "{{\"asset\":{{\"version\":\"2.0\"}},\"scene\":0,\"scenes\":[{{\"nodes\":[{}]}}],"
      "\"nodes\":[{}],\"meshes\":[{}],\"accessors\":[{}],\"bufferViews\":[{}],"
      "\"buffers\":[{{\"byteLength\":{},\"uri\":\"data:application/octet-stream;base64,{}\"}}]}}\n",
      roots, node_text, meshes, accessors, views, buffer.size(), Base64(buffer.data(), buffer.size()));
  if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
  std::ofstream out(path, std::ios::binary);
  out << text;
  if (!out) throw std::runtime_error(fmt::format("cannot write '{}'", path.string()));
}

}  // namespace archimedes::datasets
