#include "archimedes/reports/report.h"

#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "archimedes/core/base64.h"
#include "archimedes/outputs/atomic_file.h"
#include "archimedes/planning/plan_text.h"
#include "display_mesh.h"
#include "template_fill.h"

namespace archimedes::reports {

namespace assets {
std::string ThreeJs();
std::string OrbitControlsJs();
std::string ReportHtml();
std::string ReportCss();
std::string ReportJs();
}  // namespace assets

namespace {

using json = nlohmann::ordered_json;

json Vector(const Vec3& v) { return json::array({v.x(), v.y(), v.z()}); }

json Members(const planning::PartSet& set) { return set.Members(); }

// An orientation as the turns the viewer applies: degrees about x, then about y.
json Turn(int orientation) {
  const planning::OrientationTurn t = planning::TurnOf(orientation);
  return json::array({t.about_x, t.about_y});
}

json Count(const planning::ExactCount& c) {
  return {{"decimal", c.decimal},
          {"log10", std::isfinite(c.log10) ? json(c.log10) : json(nullptr)},
          {"exact", c.exact},
          {"stopped_by", c.stopped_by}};
}

json Steps(const planning::SequenceProblem& problem, const planning::Plan& plan) {
  json steps = json::array();
  for (const planning::PlanStep& step : plan.steps) {
    json s;
    s["text"] = planning::FormatPlanStep(problem, step);
    // As the cell holds the product during the step (an invert or turn: after it).
    s["orientation"] = Turn(step.orientation);
    if (step.kind == planning::StepKind::kInvert) s["from"] = Turn(step.turned_from);
    switch (step.kind) {
      case planning::StepKind::kMate:
        s["kind"] = "mate";
        // Only the moving parts: the page accumulates them, and listing each step's fixed
        // ones grows as N^2 (350 MB at 10,648 parts: the write stage ran out of 4 GiB).
        s["moving"] = Members(step.moving);
        s["insertion"] = Vector(step.fixed.Empty() ? Vec3(0, 0, -1) : step.insertion);
        s["gripper"] = step.gripper >= 0 ? problem.grippers[step.gripper] : "";
        break;
      case planning::StepKind::kWeld: {
        s["kind"] = "weld";
        const planning::ToolOperation& op = problem.tools[step.tool];
        s["point"] = Vector(op.point);
        s["direction"] = Vector(op.direction);
        s["parts"] = json::array({step.weld_part, step.weld_other});
        break;
      }
      case planning::StepKind::kInvert:
        s["kind"] = "invert";
        s["parts"] = Members(step.moving);
        break;
      case planning::StepKind::kHold:
        s["kind"] = "hold";
        s["parts"] = Members(step.moving);
        break;
    }
    steps.push_back(std::move(s));
  }
  return steps;
}

// How each state of a plan stands (DESIGN.md section 12): its sideways margin and the contact
// forces that hold it, the largest first (at most kForces a step: a state's forces are as many
// as its contacts), each [x, y, z, fx, fy, fz] in the product's frame, in weights.
json Support(const std::vector<planning::StateStability>& states) {
  constexpr std::size_t kForces = 48;
  json out = json::array();
  for (const planning::StateStability& state : states) {
    std::vector<const planning::StateStability::Force*> forces;
    for (const auto& f : state.forces) forces.push_back(&f);
    std::stable_sort(forces.begin(), forces.end(), [](const auto* a, const auto* b) {
      return a->force.squaredNorm() > b->force.squaredNorm();
    });
    if (forces.size() > kForces) forces.resize(kForces);
    json arrows = json::array();
    for (const auto* f : forces) {
      arrows.push_back(
          {f->point.x(), f->point.y(), f->point.z(), f->force.x(), f->force.y(), f->force.z()});
    }
    out.push_back({{"stands", state.stands},
                   {"margin", state.margin},
                   {"forces", std::move(arrows)},
                   {"held", state.held}});
  }
  return out;
}

json Data(const ReportInput& in, const ReportOptions& options) {
  const Assembly& a = in.assembly;
  json d;
  d["tool_version"] = in.tool_version;
  d["input"] = a.input;
  d["format"] = InputFormatName(a.format);
  d["units"] = a.units.name;
  d["contact_tolerance"] = in.validation.contact_tolerance;

  std::vector<const TriangleMesh*> meshes;
  std::size_t triangles = 0;
  for (const Part& p : a.parts) {
    meshes.push_back(&p.mesh);
    triangles += p.mesh.triangles.size();
  }
  // Parts that are copies of one shape carry it once: the page grows with the distinct
  // shapes, not with the parts.
  const DisplayShapes display = InstancedDisplayMeshes(meshes, options.display_triangles);
  json shapes = json::array();
  for (const DisplayMesh& m : display.shapes) {
    shapes.push_back(
        {{"positions", Base64(m.positions.data(), m.positions.size() * sizeof(float))},
         {"indices", Base64(m.indices.data(), m.indices.size() * sizeof(std::uint32_t))}});
  }
  d["shapes"] = std::move(shapes);
  json parts = json::array();
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    const Part& p = a.parts[i];
    parts.push_back({{"name", p.name},
                     {"source", p.source},
                     {"triangles", p.mesh.triangles.size()},
                     {"gripper", a.declarations.gripper_of_part[i]},
                     {"shape", display.shape_of[i]},
                     {"offset", Vector(display.offset_of[i])}});
  }
  d["parts"] = std::move(parts);
  d["triangles"] = triangles;
  d["display_triangles"] = display.shown_triangles;
  d["display_simplified"] = display.simplified;

  const RemovabilityResult& r = in.removability;
  json contacts = json::array();
  for (const Contact& c : r.contacts) {
    contacts.push_back({{"a", c.part_a},
                        {"b", c.part_b},
                        {"type", kernels::ContactTypeName(c.patch.type)},
                        {"area", c.patch.area}});
  }
  d["contacts"] = std::move(contacts);
  json liaisons = json::array();
  for (const auto& [x, y] : r.liaisons) liaisons.push_back({x, y});
  d["liaisons"] = std::move(liaisons);
  json interferences = json::array();  // liaisons that are undeclared interference, not contact
  for (const Interpenetration& i : in.validation.interpenetrations) {
    interferences.push_back({i.part_a, i.part_b});
  }
  d["interferences"] = std::move(interferences);
  json inferred = json::array();
  for (const InferredFit& f : in.inferred) {
    inferred.push_back({{"kind", FitKindName(f.kind)},
                        {"part", f.part},
                        {"onto", f.onto},
                        {"direction", Vector(f.direction)},
                        {"line", FitLine(a, f.kind, f.part, f.onto, f.direction)},
                        {"evidence", f.evidence}});
  }
  d["inferred"] = std::move(inferred);
  json directions = json::array();
  for (const Vec3& v : r.directions) directions.push_back(Vector(v));
  d["directions"] = std::move(directions);
  // Per direction, the relation as compressed rows (it grows with the blocked pairs, not with
  // N^2): for each mover in order, the number of its blockers, then the blockers in increasing
  // order as gaps (the first from -1), each an unsigned LEB128 varint (a byte for most).
  const int n = r.blocking.parts();
  json blocking = json::array();
  std::vector<std::uint8_t> rows;
  std::vector<std::uint32_t> row;
  const auto varint = [&rows](std::uint32_t value) {
    for (; value >= 0x80; value >>= 7) rows.push_back(static_cast<std::uint8_t>(value | 0x80));
    rows.push_back(static_cast<std::uint8_t>(value));
  };
  for (int dir = 0; dir < r.blocking.directions(); ++dir) {
    rows.clear();
    for (int x = 0; x < n; ++x) {
      row.clear();
      r.blocking.ForEachBlocker(dir, x,
                                [&](int b) { row.push_back(static_cast<std::uint32_t>(b)); });
      varint(static_cast<std::uint32_t>(row.size()));
      std::uint32_t previous = ~std::uint32_t{0};
      for (const std::uint32_t b : row) {
        varint(b - previous);
        previous = b;
      }
    }
    blocking.push_back(Base64(rows.data(), rows.size()));
  }
  d["blocking"] = std::move(blocking);

  const planning::SequenceResult& s = in.sequences;
  d["counts"] = {{"linear", Count(s.counts.linear)}, {"trees", Count(s.counts.trees)}};
  if (s.counts.standing) d["counts"]["standing"] = Count(*s.counts.standing);
  if (s.counts.standing_trees) d["counts"]["standing_trees"] = Count(*s.counts.standing_trees);
  d["feasible"] = s.feasible;
  d["score"] = {{"score", s.score.score},
                {"cost", s.score.cost},
                {"directions", s.score.directions},
                {"freedom", s.score.freedom},
                {"free_parts", s.score.free_parts}};
  d["workcell"] = s.problem.workcell;
  d["orientations"] = s.problem.workcell ? s.problem.orientations : 1;
  d["proof"] = s.proof;
  d["notes"] = s.notes;
  json groups = json::array();  // each stuck group of the proof, shown in its own colour
  for (const planning::StuckGroup& g : s.geometric.proof.groups) groups.push_back(Members(g.parts));
  d["stuck_groups"] = std::move(groups);
  if (s.fall) {  // no plan stands: the state where the cheapest plan without the rule falls
    d["fall"] = {{"present", s.fall->present}, {"body", s.fall->body}, {"text", s.fall->text}};
  }
  json witnesses = json::array();
  for (const ProofWitness& w : in.witnesses) {
    witnesses.push_back({{"group", w.group},
                         {"part", w.part},
                         {"by", w.by},
                         {"direction", w.direction},
                         {"point", {w.point.x(), w.point.y(), w.point.z()}}});
  }
  d["witnesses"] = std::move(witnesses);
  json subassemblies = json::array();  // declared, in the .anf's order (the heatmap groups them)
  for (const ResolvedSubassembly& sub : a.declarations.subassemblies) {
    subassemblies.push_back({{"name", sub.name}, {"parts", sub.parts}});
  }
  d["subassemblies"] = std::move(subassemblies);
  json ranked = json::array();
  for (std::size_t i = 0; i < s.ranked.size(); ++i) {
    const planning::Plan& plan = s.ranked[i];
    json terms;
    const auto values = plan.terms.Values();
    for (std::size_t t = 0; t < values.size(); ++t) terms[planning::CostTerms::kNames[t]] = values[t];
    ranked.push_back({{"cost", plan.cost},
                      {"terms", std::move(terms)},
                      {"optimal", plan.optimal},
                      {"linear", plan.linear},
                      {"origin", plan.origin},
                      {"text", planning::FormatPlan(s.problem, plan)},
                      {"steps", Steps(s.problem, plan)}});
    if (i < s.stability.size()) ranked.back()["support"] = Support(s.stability[i]);
  }
  d["ranked"] = std::move(ranked);
  // The multi-move disassembly, a move at a time, for the viewer to play.
  if (in.motions && in.motions->found) {
    std::vector<std::string> names;
    for (const Part& p : a.parts) names.push_back(p.name);
    json moves = json::array();
    for (const Motion& m : in.motions->motions) {
      moves.push_back({{"parts", m.parts},
                       {"direction", Vector(r.directions[m.direction].normalized())},
                       {"distance", m.distance},
                       {"removal", m.removal},
                       {"text", FormatMotion(m, names, r.directions)}});
    }
    d["motions"] = {{"level", in.motions->first_removal_moves},
                    {"optimal", in.motions->optimal},
                    {"moves", std::move(moves)}};
  }
  json timings = json::array();
  for (const StageTiming& t : in.timings) timings.push_back({{"name", t.name}, {"seconds", t.seconds}});
  d["timings"] = std::move(timings);
  json warnings = json::array();
  for (const auto& w : in.diagnostics.warnings()) warnings.push_back({{"code", w.code}, {"message", w.message}});
  d["warnings"] = std::move(warnings);
  return d;
}

}  // namespace

std::string EscapeHtml(const std::string& text) {
  std::string out;
  out.reserve(text.size());
  for (char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&#39;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string EscapeJsonForScript(const std::string& json_text) {
  std::string out;
  out.reserve(json_text.size());
  for (std::size_t i = 0; i < json_text.size(); ++i) {
    const char c = json_text[i];
    if (c == '<') {
      out += "\\u003c";
    } else if (c == '>') {
      out += "\\u003e";
    } else if (c == '&') {
      out += "\\u0026";
    } else if (c == '\xe2' && i + 2 < json_text.size() && json_text[i + 1] == '\x80' &&
               (json_text[i + 2] == '\xa8' || json_text[i + 2] == '\xa9')) {
      out += json_text[i + 2] == '\xa8' ? "\\u2028" : "\\u2029";
      i += 2;
    } else {
      out += c;
    }
  }
  return out;
}

std::string RenderReport(const ReportInput& input, const ReportOptions& options) {
  const json data = Data(input, options);
  return FillTemplate(assets::ReportHtml(),
              {{"@TITLE@", EscapeHtml("Archimedes: " + input.assembly.input)},
               {"/*@CSS@*/", assets::ReportCss()},
               {"@DATA@", EscapeJsonForScript(data.dump(-1, ' ', false, json::error_handler_t::replace))},
               {"//@THREE@", ScriptText(assets::ThreeJs())},
               {"//@ORBIT@", ScriptText(assets::OrbitControlsJs())},
               {"//@APP@", ScriptText(assets::ReportJs())}});
}

void WriteReport(const std::filesystem::path& path, const std::string& html) {
  WriteFileAtomically(path, html);
}

}  // namespace archimedes::reports
