#include "archimedes/model/part_scenes.h"

namespace archimedes {

PartScenes BuildPartScenes(const std::vector<Part>& parts, const kernels::EmbreeDevice& device,
                           ParallelContext& parallel, const std::vector<bool>& which) {
  PartScenes scenes(parts.size());
  parallel.ParallelFor(parts.size(), 1, [&](std::size_t begin, std::size_t end) {
    for (std::size_t i = begin; i < end; ++i) {
      if (!which.empty() && !which[i]) continue;
      scenes[i] = std::make_unique<kernels::TriangleScene>(device, parts[i].mesh.vertices,
                                                           parts[i].mesh.triangles);
    }
  });
  return scenes;
}

}  // namespace archimedes
