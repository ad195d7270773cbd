#include "archimedes/outputs/result_layout.h"

#include <string_view>

namespace archimedes {

namespace {

using Q = Quantity;

constexpr DatasetInfo kDatasets[] = {
    {"/parts/name", "instance name, per part", Q::kNone},
    {"/parts/base_name", "the name a bare .anf name matches, per part", Q::kNone},
    {"/parts/source", "the file the part came from, per part", Q::kNone},
    {"/parts/transform",
     "part frame to world, per part: a 4 x 4 row-major matrix (rotation dimensionless, translation "
     "in the run's unit)",
     Q::kLength},
    {"/parts/bounds", "world bounding box, per part: min x, y, z, max x, y, z", Q::kLength},
    {"/parts/triangles", "triangles of its mesh, per part", Q::kNone},
    {"/parts/vertices", "vertices of its mesh, per part", Q::kNone},
    {"/parts/deflection",
     "chordal deflection its tessellation used, per part (0: a mesh read as it is)", Q::kLength},
    {"/declarations/tool_operations/tool",
     "declared two-part tool operation, per operation: the tool", Q::kNone},
    {"/declarations/tool_operations/parts", "per operation: the two parts (indices into /parts)",
     Q::kNone},
    {"/declarations/tool_operations/point", "per operation: where it acts, x, y, z (product frame)",
     Q::kLength},
    {"/declarations/tool_operations/direction",
     "per operation: the tool's direction, x, y, z (unit vector)", Q::kDimensionless},
    {"/declarations/inferred/kind", "fit inferred from the geometry, per fit: threaded or pressfit",
     Q::kNone},
    {"/declarations/inferred/parts",
     "per fit: P and Q (indices into /parts); P approaches Q along direction", Q::kNone},
    {"/declarations/inferred/direction",
     "per fit: the direction P approaches Q, x, y, z (unit vector)", Q::kDimensionless},
    {"/declarations/inferred/axis_point", "per fit: a point on the fit's axis, x, y, z (world)",
     Q::kLength},
    {"/declarations/inferred/radius", "per fit: the radius of the cylinder they share", Q::kLength},
    {"/declarations/inferred/interference", "per fit: radial interference (0: a flush contact)",
     Q::kLength},
    {"/declarations/inferred/evidence", "per fit: why it was inferred, a sentence", Q::kNone},
    {"/validation/warning_code", "per warning: its stable code", Q::kNone},
    {"/validation/warning_message", "per warning: the message", Q::kNone},
    {"/validation/warning_count", "per warning: how many instances it stands for", Q::kNone},
    {"/validation/part_tolerance",
     "contact tolerance per part (a pair is judged at the smaller of its two)", Q::kLength},
    {"/validation/interpenetration_pairs",
     "per undeclared interpenetration: the two parts (indices into /parts)", Q::kNone},
    {"/validation/interpenetration_depth", "per interpenetration: the greatest depth", Q::kLength},
    {"/validation/interpenetration_area",
     "per interpenetration: the surface area inside the other part", Q::kArea},
    {"/validation/interpenetration_inside",
     "per interpenetration: the part wholly inside the other, or -1", Q::kNone},
    {"/validation/degenerate_triangles_dropped",
     "per part: degenerate triangles dropped from its mesh", Q::kNone},
    {"/validation/boundary_edges", "per part: boundary edges of its mesh (0: closed)", Q::kNone},
    {"/validation/non_manifold_edges", "per part: edges shared by three or more triangles",
     Q::kNone},
    {"/contacts/pairs", "per contact patch: the two parts a < b (indices into /parts)", Q::kNone},
    {"/contacts/type",
     "per patch: plane-plane, plane-cylinder, cylinder-cylinder, cone-cone, ... or other",
     Q::kNone},
    {"/contacts/exact", "per patch: 1 when classified from the faces' exact surfaces (STEP)",
     Q::kNone},
    {"/contacts/fitted",
     "per patch: 1 when classified from a primitive fitted to the facets (mesh input)", Q::kNone},
    {"/contacts/radius",
     "per patch: the exact or fitted surface's radius (cone: at its origin), else 0", Q::kLength},
    {"/contacts/area", "per patch: its area", Q::kArea},
    {"/contacts/normal",
     "per patch: mean normal, x, y, z, pointing from pairs[:, 0] into pairs[:, 1] (unit vector)",
     Q::kDimensionless},
    {"/contacts/axis",
     "per patch: the cylinder or cone axis, x, y, z (zero when neither side is one)",
     Q::kDimensionless},
    {"/contacts/centroid", "per patch: its centroid, x, y, z (world)", Q::kLength},
    {"/contacts/normal_offset",
     "per patch, and one more: the clustered normals of patch c are rows normal_offset[c] to "
     "normal_offset[c + 1] - 1 of /contacts/normals",
     Q::kNone},
    {"/contacts/normals",
     "clustered normal, x, y, z, pointing from pairs[:, 0] into pairs[:, 1] (unit vector)",
     Q::kDimensionless},
    {"/contacts/normal_area", "per clustered normal: the area it stands for", Q::kArea},
    {"/contacts/liaisons", "the liaison graph: per unique touching pair, the two parts a < b",
     Q::kNone},
    {"/directions",
     "per direction: x, y, z (unit vector); attribute origin says where each came from",
     Q::kDimensionless},
    {"/blocking",
     "blocking relation [direction, mover, obstacle]: 1 when the mover, translated along the "
     "direction, collides with the obstacle",
     Q::kNone},
    {"/sequences/ranked/cost", "per ranked sequence, cheapest first: its cost (the weighted terms)",
     Q::kNone},
    {"/sequences/ranked/terms", "per ranked sequence: the cost terms named in the attribute names",
     Q::kNone},
    {"/sequences/ranked/order",
     "per ranked sequence: the parts in assembly order (indices into /parts)", Q::kNone},
    {"/sequences/ranked/steps", "per ranked sequence: its plan text", Q::kNone},
    {"/sequences/ranked/linear", "per ranked sequence: 1 when it places one part at a time",
     Q::kNone},
    {"/sequences/ranked/optimal", "per ranked sequence: 1 when proven cheapest of its rank",
     Q::kNone},
    {"/sequences/ranked/origin", "per ranked sequence: optimizer or geometric engine", Q::kNone},
    {"/sequences/ranked/grasps", "per ranked sequence: 'PART: grasp' lines (plan --grasps auto)",
     Q::kNone},
    {"/sequences/ranked/stable",
     "per ranked sequence: 1 when every state after each step was checked and stands under "
     "gravity, 0 when the stability rule was off",
     Q::kNone},
    {"/sequences/ranked/margins",
     "[sequence, step]: the sideways margin after the step, as a fraction of gravity (the "
     "largest sideways acceleration every part withstands); NaN past its steps or unchecked",
     Q::kDimensionless},
    {"/sequences/linear_graph/states",
     "state graph of all linear sequences: per state, per part, 1 when placed", Q::kNone},
    {"/sequences/linear_graph/edges",
     "per edge: from state, to state, part placed, direction (indices)", Q::kNone},
    {"/sequences/and_or/states",
     "AND/OR graph of all assembly trees: per node, per part, 1 when in the subassembly", Q::kNone},
    {"/sequences/and_or/edges", "per edge: node, moving node, rest node, direction (indices)",
     Q::kNone},
    {"/plan/text", "the best plan as plan.txt holds it (empty when none exists)", Q::kNone},
    {"/motions/parts",
     "multi-move disassembly (plan --motions multi), per move: per part, 1 when it moves",
     Q::kNone},
    {"/motions/direction", "per move: its direction, x, y, z (unit vector)", Q::kDimensionless},
    {"/motions/distance",
     "per move: how far (a removal: until the group's bounds clear the rest's)", Q::kLength},
    {"/motions/removal", "per move: 1 when it takes its group away for good", Q::kNone},
    {"/timings/name",
     "per stage: load, validate, removability, sequences, motions (when run), write (until "
     "/timings), total",
     Q::kNone},
    {"/timings/seconds", "per stage: wall-clock time", Q::kSeconds},
};

}  // namespace

std::span<const DatasetInfo> ResultDatasets() { return kDatasets; }

const DatasetInfo* FindResultDataset(const std::string& path) {
  for (const DatasetInfo& d : kDatasets) {
    if (std::string_view(d.path) == path) return &d;
  }
  return nullptr;
}

std::string UnitsOf(Quantity quantity, const std::string& unit) {
  switch (quantity) {
    case Quantity::kNone: return "";
    case Quantity::kDimensionless: return "1";
    case Quantity::kLength: return unit;
    case Quantity::kArea: return unit + "^2";
    case Quantity::kSeconds: return "s";
  }
  return "";
}

}  // namespace archimedes
