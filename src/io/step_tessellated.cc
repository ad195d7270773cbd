#include "io/step_tessellated.h"

#include <fmt/format.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <map>
#include <set>
#include <unordered_map>

#include "archimedes/kernels/mesh_topology.h"
#include "io/step_part21.h"

namespace archimedes::io {

namespace {

using part21::File;
using part21::Instance;
using part21::Record;
using part21::Value;

constexpr int kMaxAssemblyDepth = 64;

double SiPrefix(const std::string& prefix) {
  static const std::map<std::string, double> prefixes = {
      {"EXA", 1e18},  {"PETA", 1e15},  {"TERA", 1e12},   {"GIGA", 1e9},
      {"MEGA", 1e6},  {"KILO", 1e3},   {"HECTO", 1e2},   {"DECA", 1e1},
      {"DECI", 1e-1}, {"CENTI", 1e-2}, {"MILLI", 1e-3},  {"MICRO", 1e-6},
      {"NANO", 1e-9}, {"PICO", 1e-12}, {"FEMTO", 1e-15}, {"ATTO", 1e-18}};
  const auto it = prefixes.find(prefix);
  return it == prefixes.end() ? 0.0 : it->second;
}

class Reader {
 public:
  Reader(std::string text, const std::string& name, double fallback_mm_per_unit)
      : file_(std::move(text), name), fallback_mm_(fallback_mm_per_unit) {
    Index();
  }

  TessellatedContent Read() {
    for (const Instance* pd : file_.OfType("PRODUCT_DEFINITION")) {
      if (!related_.contains(pd->id)) Walk(*pd, Pose::Identity(), ProductName(*pd), 0);
    }
    ReadUnusedRepresentations();
    return std::move(content_);
  }

 private:
  struct Parsed {
    const Instance* instance;
    std::vector<Record> records;
    const Record& main() const { return records.front(); }
  };

  Parsed Get(std::int64_t id, const Instance& from) const {
    const Instance* instance = file_.Find(id);
    if (!instance)
      file_.Fail(from, fmt::format("refers to #{}, which the file does not define", id));
    return {instance, file_.Records(*instance)};
  }

  const Value& Param(const Parsed& p, const Record& r, std::size_t i) const {
    if (i >= r.params.size()) {
      file_.Fail(*p.instance, fmt::format("{} has {} parameters, expected at least {}", r.type,
                                          r.params.size(), i + 1));
    }
    return r.params[i];
  }
  const Value& Param(const Parsed& p, std::size_t i) const { return Param(p, p.main(), i); }

  std::int64_t Ref(const Parsed& p, const Value& v, const char* what) const {
    if (v.kind != Value::Kind::kRef)
      file_.Fail(*p.instance, fmt::format("its {} is not an entity reference", what));
    return v.ref;
  }

  const std::vector<Value>& List(const Parsed& p, const Value& v, const char* what) const {
    if (v.kind != Value::Kind::kList)
      file_.Fail(*p.instance, fmt::format("its {} is not a list", what));
    return v.items;
  }

  double Number(const Parsed& p, const Value& v, const char* what) const {
    const Value* n = &v;
    if (n->kind == Value::Kind::kTyped && n->items.size() == 1)
      n = &n->items[0];  // LENGTH_MEASURE(x)
    if (n->kind != Value::Kind::kNumber)
      file_.Fail(*p.instance, fmt::format("its {} is not a number", what));
    return n->number;
  }

  Vec3 Triple(const Parsed& p, const Value& v, const char* what) const {
    const std::vector<Value>& xyz = List(p, v, what);
    if (xyz.size() != 3)
      file_.Fail(*p.instance,
                 fmt::format("its {} has {} coordinates, expected 3", what, xyz.size()));
    return Vec3(Number(p, xyz[0], what), Number(p, xyz[1], what), Number(p, xyz[2], what));
  }

  void Index() {
    for (const Instance* i : file_.OfType("PRODUCT_DEFINITION_SHAPE")) {
      const Parsed p{i, file_.Records(*i)};
      pds_of_definition_[Ref(p, Param(p, 2), "definition")].push_back(i->id);
    }
    for (const Instance* i : file_.OfType("SHAPE_DEFINITION_REPRESENTATION")) {
      const Parsed p{i, file_.Records(*i)};
      reps_of_pds_[Ref(p, Param(p, 0), "definition")].push_back(
          Ref(p, Param(p, 1), "used representation"));
    }
    // Representations of one product linked without a placement (a shape representation and its
    // tessellated counterpart); links with a transformation place components.
    for (const Instance* i : file_.OfType("REPRESENTATION_RELATIONSHIP")) {
      const Parsed p{i, file_.Records(*i)};
      if (part21::FindRecord(p.records, "REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION"))
        continue;
      const Record& r = *part21::FindRecord(p.records, "REPRESENTATION_RELATIONSHIP");
      Link(p, r);
    }
    for (const Instance* i : file_.OfType("SHAPE_REPRESENTATION_RELATIONSHIP")) {
      const Parsed p{i, file_.Records(*i)};
      if (p.records.size() == 1) Link(p, p.main());
    }
    for (const Instance* i : file_.OfType("NEXT_ASSEMBLY_USAGE_OCCURRENCE")) {
      const Parsed p{i, file_.Records(*i)};
      const std::int64_t parent = Ref(p, Param(p, 3), "relating product definition");
      const std::int64_t child = Ref(p, Param(p, 4), "related product definition");
      children_[parent].push_back(i->id);
      related_.insert(child);
    }
    for (const Instance* i : file_.OfType("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION")) {
      const Parsed p{i, file_.Records(*i)};
      relation_of_pds_[Ref(p, Param(p, 1), "represented product relation")] =
          Ref(p, Param(p, 0), "representation relation");
    }
  }

  void Link(const Parsed& p, const Record& r) {
    const std::int64_t a = Ref(p, Param(p, r, 2), "first representation");
    const std::int64_t b = Ref(p, Param(p, r, 3), "second representation");
    linked_[a].push_back(b);
    linked_[b].push_back(a);
  }

  std::string ProductName(const Instance& pd_instance) const {
    const Parsed pd{&pd_instance, file_.Records(pd_instance)};
    const Parsed formation = Get(Ref(pd, Param(pd, 2), "formation"), pd_instance);
    const Parsed product = Get(Ref(formation, Param(formation, 2), "product"), *formation.instance);
    for (std::size_t k : {1, 0}) {  // the name, else the id
      const Value& v = Param(product, k);
      if (v.kind == Value::Kind::kString && !v.text.empty()) return v.text;
    }
    return "part";
  }

  // Every representation of a product definition (directly, and linked to those).
  std::vector<std::int64_t> RepresentationsOf(std::int64_t pd) const {
    std::vector<std::int64_t> out;
    std::set<std::int64_t> seen;
    const auto pds = pds_of_definition_.find(pd);
    if (pds == pds_of_definition_.end()) return out;
    std::vector<std::int64_t> stack;
    for (std::int64_t s : pds->second) {
      if (const auto reps = reps_of_pds_.find(s); reps != reps_of_pds_.end()) {
        stack.insert(stack.end(), reps->second.begin(), reps->second.end());
      }
    }
    while (!stack.empty()) {
      const std::int64_t rep = stack.back();
      stack.pop_back();
      if (!seen.insert(rep).second) continue;
      out.push_back(rep);
      if (const auto more = linked_.find(rep); more != linked_.end()) {
        stack.insert(stack.end(), more->second.begin(), more->second.end());
      }
    }
    std::sort(out.begin(), out.end());
    return out;
  }

  // Millimetres per unit of a representation's lengths.
  double RepresentationUnit(const Parsed& rep) const {
    const Record* r =
        rep.records.size() == 1 ? &rep.main() : part21::FindRecord(rep.records, "REPRESENTATION");
    if (!r) return fallback_mm_;
    const Value& context_ref = Param(rep, *r, 2);
    if (context_ref.kind != Value::Kind::kRef) return fallback_mm_;  // no context: the file's unit
    const Parsed context = Get(context_ref.ref, *rep.instance);
    const Record* units = part21::FindRecord(context.records, "GLOBAL_UNIT_ASSIGNED_CONTEXT");
    if (!units) return fallback_mm_;
    for (const Value& u : List(context, Param(context, *units, 0), "units")) {
      const Parsed unit = Get(Ref(context, u, "unit"), *context.instance);
      if (part21::FindRecord(unit.records, "LENGTH_UNIT")) return LengthUnit(unit, 0);
    }
    return fallback_mm_;
  }

  double LengthUnit(const Parsed& unit, int depth) const {
    if (depth > 8) file_.Fail(*unit.instance, "its unit conversions do not end");
    if (const Record* si = part21::FindRecord(unit.records, "SI_UNIT")) {
      const Value& prefix = Param(unit, *si, 0);
      const Value& name = Param(unit, *si, 1);
      if (name.kind != Value::Kind::kEnum || name.text != "METRE") {
        file_.Fail(*unit.instance,
                   fmt::format("a length unit that is not metres ('{}')", name.text));
      }
      if (prefix.kind != Value::Kind::kEnum) return 1000.0;
      const double factor = SiPrefix(prefix.text);
      if (factor == 0.0)
        file_.Fail(*unit.instance, fmt::format("an unknown SI prefix '{}'", prefix.text));
      return factor * 1000.0;
    }
    if (const Record* converted = part21::FindRecord(unit.records, "CONVERSION_BASED_UNIT")) {
      const Parsed measure =
          Get(Ref(unit, Param(unit, *converted, 1), "conversion factor"), *unit.instance);
      const Record* m = measure.records.size() == 1
                            ? &measure.main()
                            : part21::FindRecord(measure.records, "MEASURE_WITH_UNIT");
      if (!m) file_.Fail(*measure.instance, "not a measure with unit");
      const double value = Number(measure, Param(measure, *m, 0), "value");
      const Parsed base = Get(Ref(measure, Param(measure, *m, 1), "unit"), *measure.instance);
      return value * LengthUnit(base, depth + 1);
    }
    file_.Fail(*unit.instance, "a length unit that is neither an SI unit nor converted from one");
  }

  const std::vector<Vec3>& Coordinates(std::int64_t id, const Instance& from) {
    if (const auto it = coordinates_.find(id); it != coordinates_.end()) return it->second;
    const Parsed list = Get(id, from);
    if (list.main().type != "COORDINATES_LIST")
      file_.Fail(from, fmt::format("its coordinates #{} are a {}, not a COORDINATES_LIST", id,
                                   list.main().type));
    std::vector<Vec3> points;
    for (const Value& v : List(list, Param(list, 2), "position coordinates")) {
      points.push_back(Triple(list, v, "position coordinates"));
    }
    return coordinates_.emplace(id, std::move(points)).first->second;
  }

  // Appends one triangulated face or surface set to `mesh` (file units).
  void AddFace(const Parsed& face, TriangleMesh& mesh) {
    const Record& r = face.main();
    const bool is_face = r.type == "TRIANGULATED_FACE" || r.type == "COMPLEX_TRIANGULATED_FACE";
    const bool complex = r.type.starts_with("COMPLEX_");
    const std::size_t pnindex_at = is_face ? 5 : 4;
    const std::vector<Vec3>& points =
        Coordinates(Ref(face, Param(face, 1), "coordinates"), *face.instance);
    std::vector<std::int64_t> pnindex;
    for (const Value& v : List(face, Param(face, pnindex_at), "pnindex")) {
      pnindex.push_back(static_cast<std::int64_t>(Number(face, v, "pnindex")));
    }
    std::unordered_map<std::int64_t, std::uint32_t> vertex_of;  // coordinate index -> mesh vertex
    const auto vertex = [&](const Value& v) -> std::uint32_t {
      const auto i = static_cast<std::int64_t>(Number(face, v, "point index"));
      const std::int64_t limit = pnindex.empty() ? static_cast<std::int64_t>(points.size())
                                                 : static_cast<std::int64_t>(pnindex.size());
      if (i < 1 || i > limit) {
        file_.Fail(*face.instance, fmt::format("a triangle refers to point {} of {}", i, limit));
      }
      const std::int64_t c = pnindex.empty() ? i : pnindex[i - 1];
      if (c < 1 || c > static_cast<std::int64_t>(points.size())) {
        file_.Fail(*face.instance,
                   fmt::format("pnindex refers to coordinate {} of {}", c, points.size()));
      }
      const auto [it, added] =
          vertex_of.try_emplace(c, static_cast<std::uint32_t>(mesh.vertices.size()));
      if (added) mesh.vertices.push_back(points[c - 1]);
      return it->second;
    };
    const auto add = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
      if (a != b && b != c && a != c) mesh.triangles.push_back({a, b, c});
    };
    if (!complex) {
      for (const Value& t : List(face, Param(face, pnindex_at + 1), "triangles")) {
        const std::vector<Value>& abc = List(face, t, "triangle");
        if (abc.size() != 3)
          file_.Fail(*face.instance, fmt::format("a triangle of {} points", abc.size()));
        add(vertex(abc[0]), vertex(abc[1]), vertex(abc[2]));
      }
      return;
    }
    // Strips alternate their orientation. Readers differ on how the first triangle turns; where
    // the face gives normals, each triangle turns to agree with them, else it starts as
    // (1, 3, 2), as OpenCASCADE 7.7 reads strips.
    std::vector<Vec3> normals;
    for (const Value& n : List(face, Param(face, 3), "normals"))
      normals.push_back(Triple(face, n, "normal"));
    for (const Value& s : List(face, Param(face, pnindex_at + 1), "triangle strips")) {
      const std::vector<Value>& points_of_strip = List(face, s, "triangle strip");
      std::vector<std::uint32_t> strip;
      for (const Value& v : points_of_strip) strip.push_back(vertex(v));
      const auto normal_at = [&](std::size_t k) {
        if (normals.size() == 1) return normals[0];
        const auto i = static_cast<std::size_t>(Number(face, points_of_strip[k], "point index"));
        return i <= normals.size() ? normals[i - 1] : Vec3(Vec3::Zero());
      };
      for (std::size_t k = 2; k < strip.size(); ++k) {
        std::uint32_t a = strip[k - 2], b = strip[k], c = strip[k - 1];
        if (k % 2 == 1) std::swap(b, c);
        if (!normals.empty()) {
          const Vec3 given = normal_at(k - 2) + normal_at(k - 1) + normal_at(k);
          const Vec3& pa = mesh.vertices[a];
          if ((mesh.vertices[b] - pa).cross(mesh.vertices[c] - pa).dot(given) < 0) std::swap(b, c);
        }
        add(a, b, c);
      }
    }
    for (const Value& f : List(face, Param(face, pnindex_at + 2), "triangle fans")) {
      std::vector<std::uint32_t> fan;
      for (const Value& v : List(face, f, "triangle fan")) fan.push_back(vertex(v));
      for (std::size_t k = 2; k < fan.size(); ++k) add(fan[0], fan[k - 1], fan[k]);
    }
  }

  // A product definition's bodies in its own frame, mm: one per tessellated solid or shell, and
  // one for the faces its representations hold directly.
  const std::vector<TriangleMesh>& BodiesOf(const Instance& pd) {
    if (const auto it = bodies_.find(pd.id); it != bodies_.end()) return it->second;
    std::vector<TriangleMesh> bodies;
    for (std::int64_t rep_id : RepresentationsOf(pd.id)) {
      for (TriangleMesh& body : BodiesOfRepresentation(Get(rep_id, pd)))
        bodies.push_back(std::move(body));
    }
    return bodies_.emplace(pd.id, std::move(bodies)).first->second;
  }

  std::vector<TriangleMesh> BodiesOfRepresentation(const Parsed& rep) {
    used_representations_.insert(rep.instance->id);
    const Record* r =
        rep.records.size() == 1 ? &rep.main() : part21::FindRecord(rep.records, "REPRESENTATION");
    if (!r || r->params.size() < 3 || r->params[1].kind != Value::Kind::kList) return {};
    std::vector<TriangleMesh> found;
    TriangleMesh loose;
    for (const Value& item_ref : r->params[1].items) {
      if (item_ref.kind != Value::Kind::kRef) continue;
      const Parsed item = Get(item_ref.ref, *rep.instance);
      const std::string& type = item.main().type;
      if (IsTessellatedFaceType(type)) {
        AddFace(item, loose);
      } else if (type == "TESSELLATED_SOLID" || type == "TESSELLATED_SHELL") {
        TriangleMesh body;
        for (const Value& f : List(item, Param(item, 1), "items")) {
          const Parsed face = Get(Ref(item, f, "item"), *item.instance);
          if (IsTessellatedFaceType(face.main().type)) AddFace(face, body);
        }
        if (!body.triangles.empty()) found.push_back(std::move(body));
      }
    }
    if (!loose.triangles.empty()) found.push_back(std::move(loose));
    if (found.empty()) return found;
    const double mm = RepresentationUnit(rep);
    for (TriangleMesh& body : found) {
      kernels::WeldResult welded = kernels::WeldExactVertices(body.vertices, body.triangles);
      body.vertices = std::move(welded.vertices);
      body.triangles = std::move(welded.triangles);
      body.Scale(mm);
    }
    return found;
  }

  // Tessellated shape representations no product refers to (a file of geometry without a
  // product structure): each is a product of its own, named after it.
  void ReadUnusedRepresentations() {
    for (const Instance* i : file_.OfType("TESSELLATED_SHAPE_REPRESENTATION")) {
      if (used_representations_.contains(i->id)) continue;
      const Parsed rep{i, file_.Records(*i)};
      std::vector<TriangleMesh> bodies = BodiesOfRepresentation(rep);
      if (bodies.empty()) continue;
      const Value& name = rep.main().params.empty() ? Value{} : rep.main().params[0];
      const std::string product =
          name.kind == Value::Kind::kString && !name.text.empty() ? name.text : "part";
      for (std::size_t k = 0; k < bodies.size(); ++k) {
        content_.bodies.push_back(
            {product, bodies.size() > 1 ? fmt::format("{}#solid{}", product, k + 1) : product,
             Pose::Identity(), std::move(bodies[k])});
      }
      content_.notes.push_back(
          fmt::format("tessellated shape #{} belongs to no product: {} {} named '{}'", i->id,
                      bodies.size(), bodies.size() == 1 ? "part" : "parts", product));
    }
  }

  Pose Axis(const Parsed& placement, double mm) const {
    if (placement.main().type != "AXIS2_PLACEMENT_3D") {
      file_.Fail(*placement.instance, "a placement that is not an AXIS2_PLACEMENT_3D");
    }
    const Parsed location =
        Get(Ref(placement, Param(placement, 1), "location"), *placement.instance);
    const Vec3 origin = Triple(location, Param(location, 1), "coordinates") * mm;
    const auto direction = [&](std::size_t k, const Vec3& otherwise) {
      const Value& v = Param(placement, k);
      if (v.kind == Value::Kind::kUnset) return otherwise;
      const Parsed d = Get(Ref(placement, v, "direction"), *placement.instance);
      return Triple(d, Param(d, 1), "direction ratios");
    };
    const Vec3 z = direction(2, Vec3::UnitZ());
    const Vec3 reference = direction(3, Vec3::UnitX());
    if (!(z.norm() > 0)) file_.Fail(*placement.instance, "its axis is a zero vector");
    const Vec3 zn = z.normalized();
    Vec3 x = reference - reference.dot(zn) * zn;
    if (!(x.norm() > 1e-12 * reference.norm()))
      file_.Fail(*placement.instance, "its reference direction is parallel to its axis");
    x.normalize();
    Pose pose = Pose::Identity();
    pose.block<3, 1>(0, 0) = x;
    pose.block<3, 1>(0, 1) = zn.cross(x);
    pose.block<3, 1>(0, 2) = zn;
    pose.block<3, 1>(0, 3) = origin;
    return pose;
  }

  // The child's frame in its parent's, from the usage's context-dependent shape representation
  // (identity where the file gives none).
  Pose Placement(const Parsed& usage, std::int64_t child) const {
    const auto pds = pds_of_definition_.find(usage.instance->id);
    if (pds == pds_of_definition_.end()) return Pose::Identity();
    std::int64_t relation_id = 0;
    for (std::int64_t s : pds->second) {
      if (const auto it = relation_of_pds_.find(s); it != relation_of_pds_.end())
        relation_id = it->second;
    }
    if (relation_id == 0) return Pose::Identity();
    const Parsed relation = Get(relation_id, *usage.instance);
    const Record* rr = part21::FindRecord(relation.records, "REPRESENTATION_RELATIONSHIP");
    const Record* with =
        part21::FindRecord(relation.records, "REPRESENTATION_RELATIONSHIP_WITH_TRANSFORMATION");
    if (!rr || !with) file_.Fail(*relation.instance, "places a component without a transformation");
    const Parsed transformation =
        Get(Ref(relation, Param(relation, *with, 0), "transformation"), *relation.instance);
    if (transformation.main().type != "ITEM_DEFINED_TRANSFORMATION") {
      file_.Fail(
          *transformation.instance,
          "a component placement other than an ITEM_DEFINED_TRANSFORMATION is not supported");
    }
    std::int64_t rep_from = Ref(relation, Param(relation, *rr, 2), "first representation");
    std::int64_t rep_to = Ref(relation, Param(relation, *rr, 3), "second representation");
    std::int64_t item_from = Ref(transformation, Param(transformation, 2), "first item");
    std::int64_t item_to = Ref(transformation, Param(transformation, 3), "second item");
    const std::vector<std::int64_t> child_reps = RepresentationsOf(child);
    const auto is_child = [&](std::int64_t rep) {
      return std::binary_search(child_reps.begin(), child_reps.end(), rep);
    };
    if (!is_child(rep_from) && is_child(rep_to)) {
      std::swap(rep_from, rep_to);
      std::swap(item_from, item_to);
    }
    const Pose from = Axis(Get(item_from, *transformation.instance),
                           RepresentationUnit(Get(rep_from, *relation.instance)));
    const Pose to = Axis(Get(item_to, *transformation.instance),
                         RepresentationUnit(Get(rep_to, *relation.instance)));
    return to * RigidInverse(from);
  }

  static Pose RigidInverse(const Pose& pose) {
    Pose inverse = Pose::Identity();
    const Eigen::Matrix3d r = pose.topLeftCorner<3, 3>().transpose();
    inverse.topLeftCorner<3, 3>() = r;
    inverse.topRightCorner<3, 1>() = -r * pose.topRightCorner<3, 1>();
    return inverse;
  }

  void Walk(const Instance& pd, const Pose& pose, const std::string& path, int depth) {
    if (depth > kMaxAssemblyDepth)
      file_.Fail(pd, "its assembly structure nests deeper than 64 levels (a cycle?)");
    const std::vector<TriangleMesh>& bodies = BodiesOf(pd);
    if (!bodies.empty()) {
      const std::string product = ProductName(pd);
      for (std::size_t k = 0; k < bodies.size(); ++k) {
        TessellatedBody body{product, path, pose, bodies[k]};
        if (bodies.size() > 1) body.path += fmt::format("#solid{}", k + 1);
        body.mesh.Transform(pose);
        content_.bodies.push_back(std::move(body));
      }
      if (bodies.size() > 1 && noted_.insert(pd.id).second) {
        content_.notes.push_back(fmt::format(
            "product '{}' holds {} tessellated bodies: one part each", product, bodies.size()));
      }
    }
    const auto children = children_.find(pd.id);
    if (children == children_.end()) return;
    for (std::int64_t usage_id : children->second) {
      const Parsed usage = Get(usage_id, pd);
      const Parsed child =
          Get(Ref(usage, Param(usage, 4), "related product definition"), *usage.instance);
      const Value& name = Param(usage, 1);
      const std::string segment = name.kind == Value::Kind::kString && !name.text.empty()
                                      ? name.text
                                      : ProductName(*child.instance);
      Walk(*child.instance, pose * Placement(usage, child.instance->id), path + "/" + segment,
           depth + 1);
    }
  }

  const File file_;
  const double fallback_mm_;
  std::unordered_map<std::int64_t, std::vector<std::int64_t>> pds_of_definition_;
  std::unordered_map<std::int64_t, std::vector<std::int64_t>> reps_of_pds_;
  std::unordered_map<std::int64_t, std::vector<std::int64_t>> linked_;
  std::unordered_map<std::int64_t, std::vector<std::int64_t>> children_;  // by relating definition
  std::unordered_map<std::int64_t, std::int64_t> relation_of_pds_;
  std::set<std::int64_t> related_;
  std::unordered_map<std::int64_t, std::vector<Vec3>> coordinates_;
  std::unordered_map<std::int64_t, std::vector<TriangleMesh>> bodies_;
  std::set<std::int64_t> noted_;
  std::set<std::int64_t> used_representations_;
  TessellatedContent content_;
};

}  // namespace

bool IsTessellatedFaceType(std::string_view type) {
  return type == "TRIANGULATED_FACE" || type == "COMPLEX_TRIANGULATED_FACE" ||
         type == "TRIANGULATED_SURFACE_SET" || type == "COMPLEX_TRIANGULATED_SURFACE_SET";
}

TessellatedContent ReadTessellatedBodies(std::string text, const std::string& file_name,
                                         double fallback_mm_per_unit) {
  return Reader(std::move(text), file_name, fallback_mm_per_unit).Read();
}

}  // namespace archimedes::io
