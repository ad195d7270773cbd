// One Embree BVH per part, built once and shared by the stages that query the geometry
// (validation's interference check, contacts and sweeps).
#pragma once

#include <memory>
#include <vector>

#include "archimedes/core/parallel.h"
#include "archimedes/kernels/embree_scene.h"
#include "archimedes/model/assembly.h"

namespace archimedes {

using PartScenes = std::vector<std::unique_ptr<kernels::TriangleScene>>;

// Scenes of the parts flagged in `which` (all parts when it is empty); the others stay null.
PartScenes BuildPartScenes(const std::vector<Part>& parts, const kernels::EmbreeDevice& device,
                           ParallelContext& parallel, const std::vector<bool>& which = {});

}  // namespace archimedes
