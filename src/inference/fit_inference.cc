#include "archimedes/inference/fit_inference.h"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

#include "archimedes/core/names.h"
#include "archimedes/kernels/coaxial.h"

namespace archimedes {
namespace {

// A shank in a coaxial bore: from an interference, or from a cylindrical contact.
struct Candidate {
  int shaft = -1, hole = -1;
  Vec3 origin = Vec3::Zero(), axis = Vec3::UnitZ();
  double radius = 0.0, interference = 0.0, tolerance = 0.0;
  Vec3 stands_out_direction = Vec3::Zero();  // an interference's: the side the shaft stands out of
  kernels::CoaxialProfile shaft_profile, hole_profile;  // each part about the shared axis
};

kernels::CoaxialProfile Profile(const Part& part, const Candidate& c) {
  kernels::CoaxialRequest request;
  request.origin = c.origin;
  request.axis = c.axis;
  request.radius = c.radius;
  request.tolerance = c.tolerance + c.interference;
  return kernels::ProfileAboutAxis(part.mesh.vertices, part.mesh.triangles, request);
}

void ProfileBoth(const Assembly& assembly, Candidate& c) {
  c.shaft_profile = Profile(assembly.parts[c.shaft], c);
  c.hole_profile = Profile(assembly.parts[c.hole], c);
}

std::string Length(double value, const Assembly& assembly) {
  return fmt::format("{:.4g} {}", value, assembly.units.name);
}

class Inference {
 public:
  Inference(const InferenceInput& input, const InferenceOptions& options)
      : assembly_(*input.assembly),
        removability_(*input.removability),
        removal_options_(*input.removability_options),
        options_(options) {}

  std::optional<InferredFit> Infer(const Candidate& c) const {
    const Part& shaft = assembly_.parts[c.shaft];
    const Part& hole = assembly_.parts[c.hole];
    const kernels::CoaxialProfile &s = c.shaft_profile, &h = c.hole_profile;
    const double tol = c.tolerance + c.interference;
    // Where the shank is in the bore.
    double low = std::max(s.cylinder_min, h.cylinder_min), high = std::min(s.cylinder_max, h.cylinder_max);
    if (!(low <= high)) low = h.axial_min, high = h.axial_max;
    const bool head_above = s.HasWide() && s.wide_max > high + tol;
    const bool head_below = s.HasWide() && s.wide_min < low - tol;
    const std::string touching =
        c.interference > 0 ? fmt::format("interfering by {}", Length(c.interference, assembly_))
                           : std::string("flush");
    InferredFit fit;
    fit.axis_point = c.origin;
    fit.radius = c.radius;
    fit.interference = c.interference;
    if (const int sides = NutSides(hole, h, c); sides > 0) {
      if (head_above && head_below) return std::nullopt;  // no side to come on from
      fit.kind = FitKind::kThreaded;
      fit.part = c.hole;
      fit.onto = c.shaft;
      std::string side;
      Vec3 leave;  // the nut's way off the shank
      if (head_above || head_below) {
        leave = head_above ? Vec3(-c.axis) : c.axis;
        side = "the side away from its head";
      } else {
        const int above = Blockers(c.hole, c.shaft, c.axis), below = Blockers(c.hole, c.shaft, -c.axis);
        const double rest_above = s.axial_max - high, rest_below = low - s.axial_min;
        if (above >= 0 && below >= 0 && (above == 0) != (below == 0)) {
          leave = above == 0 ? c.axis : Vec3(-c.axis);
          side = "the side where it is free of the other parts";
        } else if (std::abs(rest_above - rest_below) > tol) {
          leave = rest_above < rest_below ? c.axis : Vec3(-c.axis);
          side = "the shank's nearer end";
        } else {
          leave = CanonicalAxis(c.axis);
          side = "either end (the same length of shank stands out of each)";
        }
      }
      fit.direction = -leave;
      fit.evidence = fmt::format(
          "nut: a {}-sided prism {} across flats around a bore of radius {}, {} on the shank of "
          "{}; it comes on from {}",
          sides, Length(2 * h.side_plane_distance, assembly_), Length(c.radius, assembly_), touching,
          QuoteName(shaft.name), side);
      return fit;
    }
    if (head_above != head_below && s.radial_max <= options_.nut_radius * c.radius) {
      // A headed screw whose tip ends in a blind hole.
      const Vec3 tip_direction = head_above ? Vec3(-c.axis) : c.axis;
      const double tip = head_above ? s.axial_min : s.axial_max;
      const double sign = head_above ? -1.0 : 1.0;
      const double bore_end = head_above ? h.cylinder_min : h.cylinder_max;
      const bool bore_reaches_tip = sign * (bore_end - tip) >= -c.radius;
      const auto bottom = std::find_if(h.axis_crossings.begin(), h.axis_crossings.end(), [&](double t) {
        const double beyond = sign * (t - tip);
        return beyond >= -tol && beyond <= options_.hole_bottom_radii * c.radius;
      });
      if (bore_reaches_tip && bottom != h.axis_crossings.end()) {
        fit.kind = FitKind::kThreaded;
        fit.part = c.shaft;
        fit.onto = c.hole;
        fit.direction = tip_direction;
        fit.evidence = fmt::format(
            "tapped hole: a headed screw of radius {}, {}, ends {} short of the bottom of a blind "
            "hole in {}; it goes in tip first",
            Length(c.radius, assembly_), touching, Length(std::max(0.0, sign * (*bottom - tip)), assembly_),
            QuoteName(hole.name));
        return fit;
      }
    }
    if (c.interference <= 0) return std::nullopt;  // a sliding fit
    fit.kind = FitKind::kPressfit;
    fit.part = c.shaft;
    fit.onto = c.hole;
    std::string side;
    if (head_above != head_below) {
      fit.direction = head_above ? Vec3(-c.axis) : c.axis;
      side = "its head's side";
    } else {
      fit.direction = c.stands_out_direction;
      side = "the side it stands out of";
    }
    fit.evidence = fmt::format(
        "press fit: interference {} over a cylinder of radius {} ({:.2g}% of it); the shaft comes "
        "in from {}",
        Length(c.interference, assembly_), Length(c.radius, assembly_), 100 * c.interference / c.radius,
        side);
    return fit;
  }

 private:
  // The number of sides when the part is a nut about this bore, else 0.
  int NutSides(const Part& part, const kernels::CoaxialProfile& p, const Candidate& c) const {
    const double across_corners = p.radial_max, length = p.axial_max - p.axial_min;
    if (across_corners > options_.nut_radius * c.radius || length > options_.nut_length * c.radius) return 0;
    if (p.side_planes < options_.nut_min_sides || p.side_planes > options_.nut_max_sides) return 0;
    if (p.side_plane_share < options_.nut_side_share || p.side_plane_distance <= c.radius) return 0;
    // Flats, not the facets of a round outside: the corners stand out of the flats by more
    // than a tessellation deviates from its surface.
    const double deviation = 2 * std::max(part.deflection, c.tolerance);
    if (across_corners - p.side_plane_distance <= deviation) return 0;
    return p.side_planes;
  }

  // How many parts other than `except` block `part` along `direction` (the nearest of the
  // relation's directions within the direction angle); -1 when none is that near.
  int Blockers(int part, int except, const Vec3& direction) const {
    const double cos_angle = std::cos(removal_options_.direction_angle);
    int best = -1;
    double best_dot = cos_angle;
    for (std::size_t d = 0; d < removability_.directions.size(); ++d) {
      const double dot = removability_.directions[d].dot(direction);
      if (dot >= best_dot) best_dot = dot, best = static_cast<int>(d);
    }
    if (best < 0) return -1;
    int count = 0;
    for (int b = 0; b < removability_.blocking.parts(); ++b) {
      if (b != part && b != except && removability_.blocking.Get(best, part, b)) ++count;
    }
    return count;
  }

  const Assembly& assembly_;
  const RemovabilityResult& removability_;
  const RemovabilityOptions& removal_options_;
  const InferenceOptions& options_;
};

std::pair<int, int> Key(int a, int b) { return {std::min(a, b), std::max(a, b)}; }

}  // namespace

std::vector<InferredFit> InferFits(const InferenceInput& input, const InferenceOptions& options) {
  const Assembly& assembly = *input.assembly;
  const RemovabilityOptions& removal = *input.removability_options;
  std::map<std::pair<int, int>, Candidate> candidates;
  for (const Interpenetration& i : input.interpenetrations) {
    if (!InferableInterference(i, options.max_depth_fraction)) continue;
    if (assembly.declarations.HasFit(i.part_a, i.part_b)) continue;
    Candidate c;
    c.shaft = i.fit_part;
    c.hole = i.fit_onto;
    c.origin = i.fit_axis_point;
    c.axis = i.fit_direction.normalized();
    c.radius = i.fit_radius;
    c.interference = i.max_depth;
    c.tolerance = removal.PairTolerance(i.part_a, i.part_b);
    c.stands_out_direction = i.fit_direction;
    ProfileBoth(assembly, c);
    candidates.emplace(Key(i.part_a, i.part_b), std::move(c));
  }
  for (const Contact& contact : input.removability->contacts) {
    const kernels::ContactPatch& patch = contact.patch;
    if (patch.type != kernels::ContactType::kCylinderCylinder || !(patch.exact || patch.fitted) ||
        patch.surface.kind != AnalyticSurface::Kind::kCylinder) {
      continue;
    }
    const auto key = Key(contact.part_a, contact.part_b);
    if (candidates.count(key) || assembly.declarations.HasFit(key.first, key.second)) continue;
    Candidate c;
    c.origin = patch.surface.origin;
    c.axis = patch.surface.axis.normalized();
    c.radius = patch.surface.radius;
    c.tolerance = removal.PairTolerance(key.first, key.second);
    c.shaft = contact.part_a;
    c.hole = contact.part_b;
    ProfileBoth(assembly, c);
    if (c.hole_profile.Shank() && c.shaft_profile.Bore()) {
      std::swap(c.shaft, c.hole);
      std::swap(c.shaft_profile, c.hole_profile);
    } else if (!(c.shaft_profile.Shank() && c.hole_profile.Bore())) {
      continue;  // not a shank in a bore
    }
    candidates.emplace(key, std::move(c));
  }
  std::vector<InferredFit> out;
  const Inference inference(input, options);
  for (const auto& [key, c] : candidates) {
    if (std::optional<InferredFit> fit = inference.Infer(c)) out.push_back(std::move(*fit));
  }
  return out;
}

ResolvedFit ToResolvedFit(const InferredFit& fit, const std::string& file, int line) {
  ResolvedFit resolved;
  resolved.kind = fit.kind;
  resolved.part_a = fit.part;
  resolved.part_b = fit.onto;
  resolved.direction = fit.direction.normalized();
  resolved.from_bare_name = false;
  resolved.where = SourceLocation{file, line};
  return resolved;
}

std::string InferredAnfText(const Assembly& assembly, std::span<const InferredFit> fits) {
  std::string text =
      "# Declarations inferred from the geometry (archimedes plan; --no-infer turns this off).\n"
      "# Copy a line into the .anf to keep it, or declare the pair otherwise: the .anf wins.\n";
  for (const InferredFit& f : fits) {
    text += fmt::format("{}  # {}\n", FitLine(assembly, f.kind, f.part, f.onto, f.direction), f.evidence);
  }
  return text;
}

}  // namespace archimedes
