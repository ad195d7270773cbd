// An AP242 STEP file whose products carry only tessellated geometry (tessellated solids of
// triangulated faces, with and without point index lists, and of triangle strips and fans), in
// inches, in a product structure of nested placements; and the same assembly as B-rep, in mm.
#include <fmt/format.h>

#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Eigen/Geometry>
#include <Poly_Triangulation.hxx>
#include <TopExp_Explorer.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <array>
#include <fstream>
#include <numbers>
#include <stdexcept>

#include "archimedes/datasets/generators.h"
#include "datasets/step_writing.h"

namespace archimedes::datasets {

namespace fs = std::filesystem;

namespace {

constexpr double kMmPerInch = 25.4;

struct Face {
  std::vector<std::array<double, 3>> points;  // mm
  std::vector<std::array<int, 3>> triangles;  // into points, counter-clockwise from outside
};

std::vector<Face> Triangulate(const TopoDS_Shape& shape) {
  BRepMesh_IncrementalMesh mesher(shape, 0.1, Standard_False, 0.5, Standard_True);
  std::vector<Face> faces;
  for (TopExp_Explorer it(shape, TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Face& face = TopoDS::Face(it.Current());
    TopLoc_Location location;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull()) throw std::runtime_error("a face could not be triangulated");
    Face out;
    for (int i = 1; i <= tri->NbNodes(); ++i) {
      const gp_Pnt p = tri->Node(i).Transformed(location.Transformation());
      out.points.push_back({p.X(), p.Y(), p.Z()});
    }
    for (int i = 1; i <= tri->NbTriangles(); ++i) {
      int a, b, c;
      tri->Triangle(i).Get(a, b, c);
      if (face.Orientation() == TopAbs_REVERSED) std::swap(b, c);
      out.triangles.push_back({a - 1, b - 1, c - 1});
    }
    faces.push_back(std::move(out));
  }
  return faces;
}

// Entities written with increasing ids; text in the order of writing.
class Part21Writer {
 public:
  int Add(const std::string& body) {
    text_ += fmt::format("#{}={};\n", next_, body);
    return next_++;
  }
  int Reserve() { return next_++; }
  void Define(int id, const std::string& body) { text_ += fmt::format("#{}={};\n", id, body); }
  const std::string& text() const { return text_; }

 private:
  std::string text_;
  int next_ = 1;
};

// A real as Part 21 spells it: shortest round trip, a decimal point, an upper-case exponent.
std::string Real(double v) {
  std::string s = fmt::format("{}", v);
  for (char& c : s) {
    if (c == 'e') c = 'E';
  }
  const std::size_t exponent = s.find('E');
  if (s.find('.') == std::string::npos) s.insert(exponent == std::string::npos ? s.size() : exponent, ".");
  return s;
}
std::string Inches(double mm) { return Real(mm / kMmPerInch); }
std::string Triple(double x, double y, double z) {
  return fmt::format("({},{},{})", Real(x), Real(y), Real(z));
}
std::string IndexList(const std::vector<int>& indices) {
  std::string s = "(";
  for (std::size_t i = 0; i < indices.size(); ++i) s += (i ? "," : "") + std::to_string(indices[i]);
  return s + ")";
}
std::string RefList(const std::vector<int>& ids) {
  std::string s = "(";
  for (std::size_t i = 0; i < ids.size(); ++i) s += fmt::format("{}#{}", i ? "," : "", ids[i]);
  return s + ")";
}
std::string Lists(const std::vector<std::vector<int>>& lists) {
  std::string s = "(";
  for (std::size_t i = 0; i < lists.size(); ++i) s += (i ? "," : "") + IndexList(lists[i]);
  return s + ")";
}

// The face's triangles as strips of two (a strip [a, c, b, x] is (a, b, c) then (c, b, x)) where
// consecutive triangles share an edge that way, the rest as fans of one.
void StripsAndFans(const std::vector<std::array<int, 3>>& triangles,
                   std::vector<std::vector<int>>& strips, std::vector<std::vector<int>>& fans) {
  std::size_t i = 0;
  while (i < triangles.size()) {
    bool paired = false;
    if (i + 1 < triangles.size()) {
      const auto& t0 = triangles[i];
      const auto& t1 = triangles[i + 1];
      for (int r0 = 0; r0 < 3 && !paired; ++r0) {
        const int a = t0[r0], b = t0[(r0 + 1) % 3], c = t0[(r0 + 2) % 3];
        for (int r1 = 0; r1 < 3 && !paired; ++r1) {
          if (t1[r1] == c && t1[(r1 + 1) % 3] == b) {
            strips.push_back({a, c, b, t1[(r1 + 2) % 3]});
            paired = true;
          }
        }
      }
    }
    if (paired) {
      i += 2;
    } else {
      fans.push_back({triangles[i][0], triangles[i][1], triangles[i][2]});
      i += 1;
    }
  }
}

struct ProductSpec {
  std::string name;
  TopoDS_Shape shape;  // null for an assembly
};

struct UsageSpec {
  int parent, child;       // into the products
  Eigen::Vector3d origin;  // mm, in the parent's frame
  double degrees_about_z;
};

// Writes the products' tessellated solids and their usages as an AP242 file in inches.
void WriteTessellated(const fs::path& path, const std::vector<ProductSpec>& products,
                      const std::vector<UsageSpec>& usages) {
  Part21Writer w;
  const int app = w.Add("APPLICATION_CONTEXT('managed model based 3d engineering')");
  const int product_context = w.Add(fmt::format("PRODUCT_CONTEXT('',#{},'mechanical')", app));
  const int definition_context =
      w.Add(fmt::format("PRODUCT_DEFINITION_CONTEXT('part definition',#{},'design')", app));
  const int mm = w.Add("(LENGTH_UNIT()NAMED_UNIT(*)SI_UNIT(.MILLI.,.METRE.))");
  const int inch_factor =
      w.Add(fmt::format("LENGTH_MEASURE_WITH_UNIT(LENGTH_MEASURE({}),#{})", Real(kMmPerInch), mm));
  const int exponents = w.Add("DIMENSIONAL_EXPONENTS(1.,0.,0.,0.,0.,0.,0.)");
  const int inch = w.Add(fmt::format(
      "(CONVERSION_BASED_UNIT('INCH',#{})LENGTH_UNIT()NAMED_UNIT(#{}))", inch_factor, exponents));
  const int radian = w.Add("(NAMED_UNIT(*)PLANE_ANGLE_UNIT()SI_UNIT($,.RADIAN.))");
  const int steradian = w.Add("(NAMED_UNIT(*)SI_UNIT($,.STERADIAN.)SOLID_ANGLE_UNIT())");
  const int uncertainty = w.Add(fmt::format(
      "UNCERTAINTY_MEASURE_WITH_UNIT(LENGTH_MEASURE(1.E-06),#{},'distance_accuracy_value','')",
      inch));
  const int context = w.Add(
      fmt::format("(GEOMETRIC_REPRESENTATION_CONTEXT(3)GLOBAL_UNCERTAINTY_ASSIGNED_CONTEXT((#{}))"
                  "GLOBAL_UNIT_ASSIGNED_CONTEXT((#{},#{},#{}))REPRESENTATION_CONTEXT('',''))",
                  uncertainty, inch, radian, steradian));
  const auto axis = [&](const Eigen::Vector3d& origin_mm, double degrees) {
    const double a = degrees * std::numbers::pi / 180.0;
    const int p = w.Add(fmt::format("CARTESIAN_POINT('',({},{},{}))", Inches(origin_mm.x()),
                                    Inches(origin_mm.y()), Inches(origin_mm.z())));
    const int z = w.Add("DIRECTION('',(0.,0.,1.))");
    const int x = w.Add(fmt::format("DIRECTION('',{})", Triple(std::cos(a), std::sin(a), 0.0)));
    return w.Add(fmt::format("AXIS2_PLACEMENT_3D('',#{},#{},#{})", p, z, x));
  };
  // Each product: its definition and a shape representation whose items are its origin and the
  // placements of its components.
  std::vector<int> definitions, representations, origins;
  std::vector<std::vector<int>> items(products.size());
  for (std::size_t k = 0; k < products.size(); ++k) {
    const int product =
        w.Add(fmt::format("PRODUCT('{0}','{0}','',(#{1}))", products[k].name, product_context));
    const int formation = w.Add(fmt::format("PRODUCT_DEFINITION_FORMATION('','',#{})", product));
    definitions.push_back(w.Add(
        fmt::format("PRODUCT_DEFINITION('design','',#{},#{})", formation, definition_context)));
    const int shape = w.Add(fmt::format("PRODUCT_DEFINITION_SHAPE('','',#{})", definitions.back()));
    origins.push_back(axis(Eigen::Vector3d::Zero(), 0.0));
    items[k].push_back(origins.back());
    representations.push_back(w.Reserve());
    w.Add(fmt::format("SHAPE_DEFINITION_REPRESENTATION(#{},#{})", shape, representations.back()));
  }
  for (const UsageSpec& u : usages) {
    const int usage =
        w.Add(fmt::format("NEXT_ASSEMBLY_USAGE_OCCURRENCE('{0}','{0}','',#{1},#{2},$)",
                          products[u.child].name, definitions[u.parent], definitions[u.child]));
    const int shape = w.Add(fmt::format("PRODUCT_DEFINITION_SHAPE('','',#{})", usage));
    const int placement = axis(u.origin, u.degrees_about_z);
    items[u.parent].push_back(placement);
    const int transformation = w.Add(
        fmt::format("ITEM_DEFINED_TRANSFORMATION('','',#{},#{})", origins[u.child], placement));
    const int relation =
        w.Add(fmt::format("(REPRESENTATION_RELATIONSHIP('','',#{},#{})REPRESENTATION_RELATIONSHIP_"
                          "WITH_TRANSFORMATION(#{})"
                          "SHAPE_REPRESENTATION_RELATIONSHIP())",
                          representations[u.child], representations[u.parent], transformation));
    w.Add(fmt::format("CONTEXT_DEPENDENT_SHAPE_REPRESENTATION(#{},#{})", relation, shape));
  }
  for (std::size_t k = 0; k < products.size(); ++k) {
    w.Define(representations[k],
             fmt::format("SHAPE_REPRESENTATION('',{},#{})", RefList(items[k]), context));
    if (products[k].shape.IsNull()) continue;
    const std::vector<Face> faces = Triangulate(products[k].shape);
    std::string coordinates;
    int count = 0;
    std::vector<int> first;  // each face's first coordinate (1-based)
    for (const Face& f : faces) {
      first.push_back(count + 1);
      for (const auto& p : f.points) {
        coordinates += (count++ ? "," : "") +
                       fmt::format("({},{},{})", Inches(p[0]), Inches(p[1]), Inches(p[2]));
      }
    }
    const int list = w.Add(fmt::format("COORDINATES_LIST('',{},({}))", count, coordinates));
    std::vector<int> face_ids;
    for (std::size_t f = 0; f < faces.size(); ++f) {
      const Face& face = faces[f];
      const auto& t0 = face.triangles.front();
      const Eigen::Vector3d p0(face.points[t0[0]].data()), p1(face.points[t0[1]].data()),
          p2(face.points[t0[2]].data());
      const Eigen::Vector3d n = (p1 - p0).cross(p2 - p0).normalized();
      const std::string normal = "(" + Triple(n.x(), n.y(), n.z()) + ")";
      std::vector<int> pnindex;  // the face's points in the list, 1-based
      for (std::size_t i = 0; i < face.points.size(); ++i)
        pnindex.push_back(first[f] + static_cast<int>(i));
      std::vector<std::vector<int>> local, global;  // triangles 1-based into pnindex, or the list
      for (const auto& t : face.triangles) {
        local.push_back({t[0] + 1, t[1] + 1, t[2] + 1});
        global.push_back({first[f] + t[0], first[f] + t[1], first[f] + t[2]});
      }
      if (f % 3 == 0) {
        face_ids.push_back(w.Add(fmt::format("TRIANGULATED_FACE('',#{},{},{},$,(),{})", list, count,
                                             normal, Lists(global))));
      } else if (f % 3 == 1) {
        face_ids.push_back(
            w.Add(fmt::format("TRIANGULATED_FACE('',#{},{},{},$,{},{})", list, pnindex.size(),
                              normal, IndexList(pnindex), Lists(local))));
      } else {
        std::vector<std::array<int, 3>> one_based;
        for (const auto& t : face.triangles) one_based.push_back({t[0] + 1, t[1] + 1, t[2] + 1});
        std::vector<std::vector<int>> strips, fans;
        StripsAndFans(one_based, strips, fans);
        face_ids.push_back(w.Add(fmt::format("COMPLEX_TRIANGULATED_FACE('',#{},{},{},$,{},{},{})",
                                             list, pnindex.size(), normal, IndexList(pnindex),
                                             Lists(strips), Lists(fans))));
      }
    }
    const int solid =
        w.Add(fmt::format("TESSELLATED_SOLID('{}',{},$)", products[k].name, RefList(face_ids)));
    const int tessellated =
        w.Add(fmt::format("TESSELLATED_SHAPE_REPRESENTATION('',(#{}),#{})", solid, context));
    w.Add(fmt::format("SHAPE_REPRESENTATION_RELATIONSHIP('','',#{},#{})", representations[k],
                      tessellated));
  }
  std::ofstream out(path, std::ios::binary);
  out << "ISO-10303-21;\nHEADER;\nFILE_DESCRIPTION(('tessellated geometry only'),'2;1');\n"
      << "FILE_NAME('" << path.filename().string()
      << "','2026-12-15T00:00:00',(''),(''),'archimedes-datasets','','');\n"
      << "FILE_SCHEMA(('AP242_MANAGED_MODEL_BASED_3D_ENGINEERING_MIM_LF { 1 0 10303 442 1 1 4 "
         "}'));\n"
      << "ENDSEC;\nDATA;\n"
      << w.text() << "ENDSEC;\nEND-ISO-10303-21;\n";
  if (!out) throw std::runtime_error(fmt::format("cannot write {}", path.string()));
}

}  // namespace

GeneratedAssembly GenerateTessellatedStep(const fs::path& dir) {
  fs::create_directories(dir);
  // A block with two square pockets, a peg in each (one product placed twice, the second turned
  // a quarter about z, both through a subassembly), and a bar lying across the pegs' tops.
  const TopoDS_Shape block =
      Cut(BoxMm(0, 0, 0, 60, 20, 20), {BoxMm(10, 5, 10, 20, 15, 21), BoxMm(40, 5, 10, 50, 15, 21)});
  const TopoDS_Shape peg = BoxMm(0, 0, 0, 10, 10, 15);
  const TopoDS_Shape bar = BoxMm(5, 0, 25, 55, 20, 30);
  WriteTessellated(
      dir / "pegged_block.stp",
      {{"pegged block", {}}, {"block", block}, {"peg pair", {}}, {"peg", peg}, {"bar", bar}},
      {{0, 1, Eigen::Vector3d::Zero(), 0.0},
       {0, 2, Eigen::Vector3d(0, 0, 10), 0.0},
       {2, 3, Eigen::Vector3d(10, 5, 0), 0.0},
       {2, 3, Eigen::Vector3d(50, 5, 0), 90.0},
       {0, 4, Eigen::Vector3d::Zero(), 0.0}});
  // The same solids as B-rep, where they are.
  WriteStepProduct(dir / "brep", "pegged_block",
                   {{"block", block},
                    {"peg", BoxMm(10, 5, 10, 20, 15, 25)},
                    {"peg", BoxMm(40, 5, 10, 50, 15, 25)},
                    {"bar", bar}});
  return {dir / "pegged_block.stp", 4, {"block_01", "peg_02", "peg_03", "bar_04"}};
}

}  // namespace archimedes::datasets
