#include "archimedes/stability/stability_model.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

namespace archimedes {

namespace {

// Of `points`, the farthest along directions around `n` (as the contact patches' supports).
std::vector<Vec3> Outline(const std::vector<Vec3>& points, const Vec3& n) {
  const std::vector<Vec3> normals(points.size(), n);
  std::vector<Vec3> out;
  for (const auto& s : kernels::SupportPoints(points, normals)) out.push_back(s.point);
  return out;
}

}  // namespace

MassProperties MeshMassProperties(const TriangleMesh& mesh) {
  double volume = 0.0, area = 0.0;
  Vec3 moment = Vec3::Zero(), surface = Vec3::Zero();
  for (const Triangle& t : mesh.triangles) {
    const Vec3 &a = mesh.vertices[t[0]], &b = mesh.vertices[t[1]], &c = mesh.vertices[t[2]];
    const double v = a.dot(b.cross(c)) / 6.0;  // the tetrahedron with the origin
    volume += v;
    moment += v * (a + b + c) / 4.0;
    const double s = 0.5 * (b - a).cross(c - a).norm();
    area += s;
    surface += s * (a + b + c) / 3.0;
  }
  MassProperties out;
  const double size = mesh.bounds().diagonal();
  if (std::abs(volume) > 1e-9 * size * size * size && std::abs(volume) > 0) {
    out.mass = std::abs(volume);
    out.center = moment / volume;
  } else if (area > 0) {
    out.mass = area * size * 1e-3;
    out.center = surface / area;
  }
  return out;
}

planning::StabilityModel BuildStabilityModel(const Assembly& assembly,
                                             const RemovabilityResult& removability,
                                             double tolerance, const StabilityOptions& options) {
  planning::StabilityModel m;
  m.parts = static_cast<int>(assembly.parts.size());
  m.workcell = !assembly.workcell.file.empty();
  if (!m.workcell && options.gravity) m.gravity = options.gravity->normalized();
  m.friction = options.friction;
  m.tolerance = tolerance;
  m.length_scale = std::max(assembly.bounds().diagonal(), 1e-12);
  m.units = assembly.units.name;
  for (const Part& part : assembly.parts) {
    const MassProperties props = MeshMassProperties(part.mesh);
    m.mass.push_back(props.mass);
    m.center.push_back(props.center);
  }
  for (const ResolvedFit& fit : assembly.declarations.fits)
    m.joints.emplace_back(fit.part_a, fit.part_b);
  for (const ResolvedTool& tool : assembly.declarations.tools) {
    if (tool.part_a >= 0 && tool.part_b >= 0) m.joints.emplace_back(tool.part_a, tool.part_b);
  }
  for (auto& [a, b] : m.joints) {
    if (a > b) std::swap(a, b);
  }
  std::sort(m.joints.begin(), m.joints.end());
  m.joints.erase(std::unique(m.joints.begin(), m.joints.end()), m.joints.end());
  // Parts joined whenever both are present never press on each other as separate bodies.
  for (const Contact& contact : removability.contacts) {
    if (std::binary_search(m.joints.begin(), m.joints.end(),
                           std::pair(contact.part_a, contact.part_b)))
      continue;
    for (const kernels::ContactPatch::SupportPoint& s : contact.patch.support) {
      m.contacts.push_back({contact.part_a, contact.part_b, s.point, s.normal});
    }
  }
  const int orientations = m.workcell ? planning::kOrientationCount : 1;
  m.lowest.assign(orientations, std::vector<double>(m.parts, 0.0));
  m.bottom.assign(orientations, std::vector<std::vector<Vec3>>(m.parts));
  for (int o = 0; o < orientations; ++o) {
    const Vec3 up = m.Up(o);
    for (int p = 0; p < m.parts; ++p) {
      const std::vector<Vec3>& vertices = assembly.parts[p].mesh.vertices;
      double lowest = std::numeric_limits<double>::infinity();
      for (const Vec3& v : vertices) lowest = std::min(lowest, up.dot(v));
      std::vector<Vec3> at_bottom;
      for (const Vec3& v : vertices) {
        if (up.dot(v) <= lowest + tolerance) at_bottom.push_back(v);
      }
      m.lowest[o][p] = vertices.empty() ? 0.0 : lowest;
      m.bottom[o][p] = Outline(at_bottom, up);
    }
  }
  m.fixture_parts = assembly.workcell.fixture_parts;
  return m;
}

}  // namespace archimedes
