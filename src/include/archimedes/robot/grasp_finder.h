// Grasps found from the geometry (seed 5.1.3), for a part in its assembled pose, held from
// above in the cell's frame:
//   parallel jaw: two opposed parallel planar faces whose normals are horizontal, a width
//                 within the gripper's range, and both jaws reachable from above, to the
//                 faces' mid-height or just into their top, without hitting the parts
//                 already present (Embree rays);
//   vacuum:       an upward planar face of sufficient area, the cup on the face itself (not on
//                 a hole) and nothing above it.
#pragma once

#include <optional>
#include <span>
#include <string>
#include <vector>

#include "archimedes/kernels/embree_scene.h"
#include "archimedes/model/mesh.h"
#include "archimedes/model/workcell.h"

namespace archimedes::robot {

struct GraspQuery {
  const TriangleMesh* part = nullptr;                          // cell frame
  std::vector<const kernels::TriangleScene*> obstacles;        // the parts present
  double min_width = 0.0, max_width = 1e300;                   // parallel jaw range
  double min_face_area = 0.0;                                  // vacuum
  double clearance = 0.0;  // how far outside the faces the jaws must be free
};

struct FoundGrasp {
  std::string kind;              // "parallel_jaw" or "vacuum"
  Vec3 normal = Vec3::Zero();    // jaw axis (horizontal), or the face normal (+z)
  Vec3 point = Vec3::Zero();     // between the jaws at mid-height, or the cup's centre
  double width = 0.0;            // jaw opening
  double area = 0.0;             // of the smaller jaw face, or of the vacuum face
  bool near_top = false;         // parallel jaw: held by the top of the faces, not mid-height
};

std::optional<FoundGrasp> FindParallelJawGrasp(const GraspQuery& query);
std::optional<FoundGrasp> FindVacuumGrasp(const GraspQuery& query);

// Every grasp of a part with `gripper` ("vacuum" or a parallel-jaw gripper with that width
// range), with the parts (indices into `scenes`, the parts in the same frame) that would be in
// the way; `self` is the part's own index.
struct GraspCandidate {
  FoundGrasp grasp;
  std::vector<int> blockers;
};
std::vector<GraspCandidate> GraspCandidates(const TriangleMesh& part, int self,
                                            const std::vector<const kernels::TriangleScene*>& scenes,
                                            const std::string& gripper, double min_width, double max_width);

// The planner's grasp options (SequenceProblem::grasps): per orientation and part, the
// blocker sets of its candidates with its declared gripper (workcell ranges); parts with no
// gripper declared get one candidate that nothing blocks.
struct GraspOptionsInput {
  std::vector<const TriangleMesh*> meshes;  // product frame
  std::vector<std::string> gripper_of_part;  // "" when none
  const Workcell* workcell = nullptr;
};
std::vector<std::vector<GraspCandidate>> ComputeGraspCandidates(const GraspOptionsInput& input,
                                                                const kernels::EmbreeDevice& device,
                                                                int orientation);
// "parallel_jaw 2.0000 across (1, 0, 0)" or "vacuum at (x, y)": what a candidate is.
std::string GraspLabel(const FoundGrasp& grasp);

// A grasp for every part the plan inserts (`program --grasps auto`): with the plan's gripper,
// in the orientation the cell holds the product at that step, against the parts present then.
// Meshes are the parts in assembled pose (product frame), in the order of `names`. Throws
// InputError naming the plan line when a step has no feasible grasp.
struct GraspTable;
struct PlanOperation;
GraspTable FindPlanGrasps(const std::vector<PlanOperation>& plan, const std::vector<std::string>& names,
                          const std::vector<const TriangleMesh*>& meshes, const Workcell& workcell,
                          const kernels::EmbreeDevice& device, const std::string& plan_file);

}  // namespace archimedes::robot
