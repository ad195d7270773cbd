// Closed, outward-oriented triangle meshes of simple solids, and plain mesh file writers,
// for the generated datasets and the tests.
#pragma once

#include <array>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "archimedes/model/mesh.h"

namespace archimedes::datasets {

TriangleMesh BoxMesh(const Vec3& min, const Vec3& max);

// A prism approximating a cylinder along +z from base_center, with `segments` sides.
TriangleMesh CylinderMesh(const Vec3& base_center, double radius, double height, int segments);

// The closed surface of the voxels for which `filled(i, j, k)` holds in a grid of
// dims[0] x dims[1] x dims[2] cells of size `cell` from `origin`. Vertices are shared at grid
// points, so the mesh is watertight (edge-touching voxels give non-manifold edges).
TriangleMesh VoxelSurfaceMesh(const std::array<int, 3>& dims, double cell, const Vec3& origin,
                              const std::function<bool(int, int, int)>& filled);

enum class MeshFormat { kObj, kStlAscii, kStlBinary, kPly };
const char* MeshFormatExtension(MeshFormat format);

// Writes the text as it is; throws std::runtime_error on I/O failure.
void WriteText(const std::filesystem::path& path, const std::string& text);

// Writes the mesh (creating parent directories); throws std::runtime_error on I/O failure.
void WriteMesh(const TriangleMesh& mesh, const std::filesystem::path& path, MeshFormat format);

// A glTF 2.0 scene (.gltf, its buffer embedded as base64): nodes with a name, a translation,
// their meshes' primitives (each a mesh of its own here, so a node's primitives are the
// meshes it lists) and children (indices into `nodes`; the roots are those no node lists).
struct GltfNode {
  std::string name;
  Vec3 translation = Vec3::Zero();
  std::vector<TriangleMesh> primitives;  // empty: a grouping node
  std::vector<int> children;
};
void WriteGltfScene(const std::vector<GltfNode>& nodes, const std::filesystem::path& path);

}  // namespace archimedes::datasets
