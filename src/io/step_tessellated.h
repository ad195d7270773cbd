// AP242 tessellated shapes (tessellated_shape_representation: tessellated solids and shells of
// triangulated faces and surface sets) in a STEP file's product structure, which
// OpenCASCADE 7.6 does not translate. Private to io.
#pragma once

#include <string>
#include <string_view>
#include <vector>

#include "archimedes/model/mesh.h"
#include "archimedes/model/pose.h"

namespace archimedes::io {

struct TessellatedBody {
  std::string product;  // the product's name
  std::string path;     // occurrence path, as for B-rep leaves
  Pose pose;            // product frame to file frame, mm
  TriangleMesh mesh;    // file frame, mm
};

struct TessellatedContent {
  std::vector<TessellatedBody> bodies;  // in product-structure order
  std::vector<std::string> notes;       // products of several tessellated bodies
};

// Whether a STEP entity type is one of the triangulated faces or surface sets this reads.
bool IsTessellatedFaceType(std::string_view type);

// Every tessellated body of every product occurrence. Coordinates in a unit other than mm are
// converted by their representation's context (`fallback_mm_per_unit` where it names none).
// InputError at the line of an entity that is malformed, refers to what is not there, or indexes
// points it does not have.
TessellatedContent ReadTessellatedBodies(std::string text, const std::string& file_name,
                                         double fallback_mm_per_unit);

}  // namespace archimedes::io
