#include "archimedes/kernels/mesh_topology.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstring>
#include <unordered_map>

namespace archimedes::kernels {

namespace {

struct BitwiseKey {
  std::uint64_t x, y, z;
  bool operator==(const BitwiseKey&) const = default;
};

struct BitwiseKeyHash {
  std::size_t operator()(const BitwiseKey& k) const {
    std::uint64_t h = k.x * 0x9E3779B97F4A7C15ull;
    h ^= k.y + 0x7F4A7C159E3779B9ull + (h << 6) + (h >> 2);
    h ^= k.z + 0x94D049BB133111EBull + (h << 6) + (h >> 2);
    return static_cast<std::size_t>(h);
  }
};

BitwiseKey KeyOf(const Vec3& v) {
  BitwiseKey k;
  // +0.0 and -0.0 must weld: normalise the sign of zero first.
  const double x = v.x() == 0 ? 0.0 : v.x(), y = v.y() == 0 ? 0.0 : v.y(),
               z = v.z() == 0 ? 0.0 : v.z();
  std::memcpy(&k.x, &x, 8);
  std::memcpy(&k.y, &y, 8);
  std::memcpy(&k.z, &z, 8);
  return k;
}

}  // namespace

WeldResult WeldExactVertices(std::span<const Vec3> vertices, std::span<const Triangle> triangles) {
  WeldResult out;
  std::unordered_map<BitwiseKey, std::uint32_t, BitwiseKeyHash> index;
  index.reserve(vertices.size());
  std::vector<std::uint32_t> remap(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    auto [it, inserted] =
        index.try_emplace(KeyOf(vertices[i]), static_cast<std::uint32_t>(out.vertices.size()));
    if (inserted) out.vertices.push_back(vertices[i]);
    remap[i] = it->second;
  }
  out.triangles.reserve(triangles.size());
  for (const Triangle& t : triangles) out.triangles.push_back({remap[t[0]], remap[t[1]], remap[t[2]]});
  return out;
}

std::size_t FindDegenerateTriangles(std::span<const Vec3> vertices,
                                    std::span<const Triangle> triangles, double min_area,
                                    std::vector<bool>& is_degenerate) {
  is_degenerate.assign(triangles.size(), false);
  std::size_t count = 0;
  for (std::size_t i = 0; i < triangles.size(); ++i) {
    const Triangle& t = triangles[i];
    bool bad = t[0] == t[1] || t[1] == t[2] || t[0] == t[2];
    if (!bad) {
      const Vec3& a = vertices[t[0]];
      const double area = 0.5 * (vertices[t[1]] - a).cross(vertices[t[2]] - a).norm();
      bad = !(area > min_area);
    }
    if (bad) {
      is_degenerate[i] = true;
      ++count;
    }
  }
  return count;
}

namespace {

// Vertex ids after snapping to a grid of cell `weld_tolerance`, so that separately tessellated
// faces share their boundary vertices.
std::vector<std::uint32_t> SnappedIds(std::span<const Vec3> vertices, double weld_tolerance) {
  const double cell = weld_tolerance > 0 ? weld_tolerance : 1.0;
  std::unordered_map<BitwiseKey, std::uint32_t, BitwiseKeyHash> snapped;
  snapped.reserve(vertices.size());
  std::vector<std::uint32_t> id(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) {
    Vec3 q = weld_tolerance > 0 ? Vec3((vertices[i] / cell).array().round()) : vertices[i];
    auto [it, inserted] = snapped.try_emplace(KeyOf(q), static_cast<std::uint32_t>(snapped.size()));
    id[i] = it->second;
  }
  return id;
}

std::uint64_t EdgeKey(std::uint32_t a, std::uint32_t b) {
  return (std::uint64_t(std::min(a, b)) << 32) | std::max(a, b);
}

}  // namespace

double EstimateChordalDeflection(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                                 double weld_tolerance, double smooth_angle) {
  const std::vector<std::uint32_t> id = SnappedIds(vertices, weld_tolerance);
  struct EdgeFaces {
    int count = 0;
    std::uint32_t first = 0, second = 0;
  };
  std::unordered_map<std::uint64_t, EdgeFaces> edges;
  edges.reserve(triangles.size() * 2);
  for (std::uint32_t t = 0; t < triangles.size(); ++t) {
    const Triangle& tri = triangles[t];
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = id[tri[e]], b = id[tri[(e + 1) % 3]];
      if (a == b) continue;
      EdgeFaces& f = edges[EdgeKey(a, b)];
      (f.count == 0 ? f.first : f.second) = t;
      ++f.count;
    }
  }
  const auto normal_and_area = [&](std::uint32_t t, Vec3& n) {
    const Triangle& tri = triangles[t];
    const Vec3 c = (vertices[tri[1]] - vertices[tri[0]]).cross(vertices[tri[2]] - vertices[tri[0]]);
    const double doubled = c.norm();
    n = doubled > 0 ? Vec3(c / doubled) : Vec3::Zero();
    return 0.5 * doubled;
  };
  const double cos_smooth = std::cos(smooth_angle);
  double deflection = 0.0;
  for (const auto& [key, f] : edges) {
    if (f.count != 2) continue;
    Vec3 n1, n2;
    const double a1 = normal_and_area(f.first, n1), a2 = normal_and_area(f.second, n2);
    const double cosine = std::clamp(n1.dot(n2), -1.0, 1.0);
    if (n1.isZero() || n2.isZero() || cosine < cos_smooth) continue;
    // The edge's length, from either triangle's copy of its end points.
    const Triangle& tri = triangles[f.first];
    double length = 0;
    for (int e = 0; e < 3; ++e) {
      if (EdgeKey(id[tri[e]], id[tri[(e + 1) % 3]]) == key) {
        length = (vertices[tri[(e + 1) % 3]] - vertices[tri[e]]).norm();
      }
    }
    if (!(length > 0)) continue;
    const double theta = std::acos(cosine);
    const double width = 2.0 * std::max(a1, a2) / length;  // across the edge
    deflection = std::max(deflection, width * theta / 8.0);
  }
  return deflection;
}

EdgeTopology AnalyzeEdges(std::span<const Vec3> vertices, std::span<const Triangle> triangles,
                          double weld_tolerance) {
  const std::vector<std::uint32_t> id = SnappedIds(vertices, weld_tolerance);
  struct EdgeUse {
    int forward = 0, backward = 0;
  };
  std::unordered_map<std::uint64_t, EdgeUse> edges;
  edges.reserve(triangles.size() * 2);
  for (const Triangle& t : triangles) {
    const std::uint32_t v[3] = {id[t[0]], id[t[1]], id[t[2]]};
    if (v[0] == v[1] || v[1] == v[2] || v[0] == v[2]) continue;
    for (int e = 0; e < 3; ++e) {
      const std::uint32_t a = v[e], b = v[(e + 1) % 3];
      EdgeUse& use = edges[EdgeKey(a, b)];
      (a < b ? use.forward : use.backward)++;
    }
  }
  EdgeTopology topo;
  topo.edges = edges.size();
  for (const auto& [key, use] : edges) {
    const int uses = use.forward + use.backward;
    if (uses == 1) ++topo.boundary_edges;
    if (uses > 2) ++topo.non_manifold_edges;
    if (uses == 2 && use.forward != 1) ++topo.inconsistent_edges;
  }
  return topo;
}

}  // namespace archimedes::kernels
