// Declarations inferred from the geometry (DESIGN section 10): the press fits and threads a
// designer would write in the .anf, each with the evidence it was inferred from.
#pragma once

#include <span>
#include <string>
#include <vector>

#include "archimedes/blocking/removability.h"
#include "archimedes/checks/validate.h"
#include "archimedes/model/assembly.h"

namespace archimedes {

struct InferenceOptions {
  // A cylindrical interference at most this fraction of its radius deep is a fit (a press fit,
  // or a thread modelled at its major diameter); deeper, a modelling error.
  double max_depth_fraction = 0.25;
  // A nut: a prism of 3 to 12 sides about its bore, within `nut_radius` bore radii of the axis
  // and at most `nut_length` bore radii long.
  double nut_radius = 3.0;
  double nut_length = 6.0;
  int nut_min_sides = 3, nut_max_sides = 12;
  double nut_side_share = 0.9;  // of its side area on those planes
  // A tapped hole's bottom lies at most this many radii beyond the screw's tip.
  double hole_bottom_radii = 2.0;
};

struct InferredFit {
  FitKind kind = FitKind::kPressfit;
  int part = -1, onto = -1;  // the .anf's P and Q: part approaches onto along direction
  Vec3 direction = Vec3::Zero();
  Vec3 axis_point = Vec3::Zero();
  double radius = 0.0;        // of the shared cylinder (the shank's, for an interference)
  double interference = 0.0;  // radial depth; 0 for a flush contact
  std::string evidence;       // what the geometry showed, one line
};

struct InferenceInput {
  const Assembly* assembly = nullptr;
  std::span<const Interpenetration> interpenetrations;
  const RemovabilityResult* removability = nullptr;  // contacts and the relation before fits
  const RemovabilityOptions* removability_options = nullptr;
};

// The fits and threads the geometry shows between pairs with no declared fit, by pair:
// - threaded: a shank in a coaxial bore (touching on it, or interfering by at most
//   max_depth_fraction of the radius) of a nut (a prism around the bore), or a headed screw
//   whose tip ends in a blind hole; the nut comes onto its bolt from the side without the
//   bolt's head (a rod: the side where the nut is free of the other parts, else its nearer
//   end), the screw tip first.
// - pressfit: any other such interference; the shaft comes in tip first, its head or the side
//   it stands out of behind.
std::vector<InferredFit> InferFits(const InferenceInput& input, const InferenceOptions& options = {});

// The fit as a declaration (not from a bare name; its location names `file`).
ResolvedFit ToResolvedFit(const InferredFit& fit, const std::string& file, int line);

// DIR/inferred.anf: one pasteable line per fit with its evidence as a comment.
std::string InferredAnfText(const Assembly& assembly, std::span<const InferredFit> fits);

}  // namespace archimedes
