#include "archimedes/io/step_file.h"

#include <fmt/format.h>

#include <BRepAdaptor_Surface.hxx>
#include <BRepBndLib.hxx>
#include <BRepMesh_IncrementalMesh.hxx>
#include <BRep_Tool.hxx>
#include <Bnd_Box.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Check.hxx>
#include <Interface_CheckIterator.hxx>
#include <Interface_Static.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <OSD.hxx>
#include <Poly_Triangulation.hxx>
#include <STEPCAFControl_Reader.hxx>
#include <STEPControl_Reader.hxx>
#include <StepData_StepModel.hxx>
#include <StepData_UndefinedEntity.hxx>
#include <Standard_ErrorHandler.hxx>
#include <Standard_Failure.hxx>
#include <TColStd_SequenceOfAsciiString.hxx>
#include <TDF_Label.hxx>
#include <TDF_LabelSequence.hxx>
#include <TDF_Tool.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopExp_Explorer.hxx>
#include <TopLoc_Location.hxx>
#include <TopoDS.hxx>
#include <TopoDS_Face.hxx>
#include <TopoDS_Shape.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <XSControl_WorkSession.hxx>
#include <algorithm>
#include <array>
#include <cctype>
#include <csignal>
#include <map>
#include <mutex>
#include <set>

#include "archimedes/core/error.h"
#include "archimedes/kernels/mesh_topology.h"
#include "archimedes/model/units.h"
#include "io/step_tessellated.h"
#include "io/text_lines.h"

namespace archimedes::io {

namespace {

// OpenCASCADE's STEP translator keeps its settings in process-wide statics.
std::mutex& StepMutex() {
  static std::mutex mutex;
  return mutex;
}

void SilenceOpenCascade() {
  static std::once_flag once;
  std::call_once(once, [] {
    const Handle(Message_Messenger)& messenger = Message::DefaultMessenger();
    messenger->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
  });
}

Pose ToPose(const gp_Trsf& trsf) {
  Pose pose = Pose::Identity();
  for (int r = 1; r <= 3; ++r) {
    for (int c = 1; c <= 4; ++c) pose(r - 1, c - 1) = trsf.Value(r, c);
  }
  return pose;
}

std::string LabelName(const TDF_Label& label) {
  Handle(TDataStd_Name) name;
  if (label.FindAttribute(TDataStd_Name::GetID(), name)) {
    TCollection_AsciiString ascii(name->Get(), '?');
    return ascii.ToCString();
  }
  return {};
}

std::string LabelKey(const TDF_Label& label) {
  TCollection_AsciiString entry;
  TDF_Tool::Entry(label, entry);
  return entry.ToCString();
}

// Tessellated faces of a shape in its own frame; reversed faces are flipped so every triangle
// winds counter-clockwise seen from outside.
Vec3 ToVec(const gp_XYZ& p) { return Vec3(p.X(), p.Y(), p.Z()); }

// The analytic surface a face lies on (kOther for B-splines and the rest).
AnalyticSurface SurfaceOf(const TopoDS_Face& face) {
  AnalyticSurface s;
  const BRepAdaptor_Surface surface(face);
  switch (surface.GetType()) {
    case GeomAbs_Plane: {
      const gp_Pln plane = surface.Plane();
      s.kind = AnalyticSurface::Kind::kPlane;
      s.origin = ToVec(plane.Location().XYZ());
      s.axis = ToVec(plane.Axis().Direction().XYZ());
      break;
    }
    case GeomAbs_Cylinder: {
      const gp_Cylinder cylinder = surface.Cylinder();
      s.kind = AnalyticSurface::Kind::kCylinder;
      s.origin = ToVec(cylinder.Location().XYZ());
      s.axis = ToVec(cylinder.Axis().Direction().XYZ());
      s.radius = cylinder.Radius();
      break;
    }
    case GeomAbs_Cone: {
      const gp_Cone cone = surface.Cone();
      s.kind = AnalyticSurface::Kind::kCone;
      s.origin = ToVec(cone.Location().XYZ());
      s.axis = ToVec(cone.Axis().Direction().XYZ());
      s.radius = cone.RefRadius();
      s.half_angle = cone.SemiAngle();
      if (s.half_angle < 0) {  // the radius grows along -axis: say it along +axis
        s.axis = -s.axis;
        s.half_angle = -s.half_angle;
      }
      break;
    }
    case GeomAbs_Sphere: {
      const gp_Sphere sphere = surface.Sphere();
      s.kind = AnalyticSurface::Kind::kSphere;
      s.origin = ToVec(sphere.Location().XYZ());
      s.radius = sphere.Radius();
      break;
    }
    case GeomAbs_Torus: {
      const gp_Torus torus = surface.Torus();
      s.kind = AnalyticSurface::Kind::kTorus;
      s.origin = ToVec(torus.Location().XYZ());
      s.axis = ToVec(torus.Axis().Direction().XYZ());
      s.radius = torus.MajorRadius();
      s.minor_radius = torus.MinorRadius();
      break;
    }
    default:
      break;
  }
  return s;
}

// The faces' triangulations as one mesh, each triangle knowing its face's analytic surface.
TriangleMesh TessellatedFaces(const TopoDS_Shape& shape, long long& untessellated_faces) {
  TriangleMesh mesh;
  for (TopExp_Explorer it(shape, TopAbs_FACE); it.More(); it.Next()) {
    const TopoDS_Face& face = TopoDS::Face(it.Current());
    TopLoc_Location location;
    const Handle(Poly_Triangulation) tri = BRep_Tool::Triangulation(face, location);
    if (tri.IsNull() || tri->NbTriangles() == 0) {
      ++untessellated_faces;
      continue;
    }
    const gp_Trsf trsf = location.Transformation();
    const auto base = static_cast<std::uint32_t>(mesh.vertices.size());
    for (int i = 1; i <= tri->NbNodes(); ++i) {
      const gp_Pnt p = tri->Node(i).Transformed(trsf);
      mesh.vertices.emplace_back(p.X(), p.Y(), p.Z());
    }
    const bool reversed = face.Orientation() == TopAbs_REVERSED;
    const auto surface = static_cast<std::int32_t>(mesh.surfaces.size());
    mesh.surfaces.push_back(SurfaceOf(face));
    mesh.triangle_surface.insert(mesh.triangle_surface.end(), tri->NbTriangles(), surface);
    for (int i = 1; i <= tri->NbTriangles(); ++i) {
      int n1, n2, n3;
      tri->Triangle(i).Get(n1, n2, n3);
      if (reversed) std::swap(n2, n3);
      mesh.triangles.push_back({base + std::uint32_t(n1 - 1), base + std::uint32_t(n2 - 1),
                                base + std::uint32_t(n3 - 1)});
    }
  }
  kernels::WeldResult welded = kernels::WeldExactVertices(mesh.vertices, mesh.triangles);
  mesh.vertices = std::move(welded.vertices);
  mesh.triangles = std::move(welded.triangles);
  return mesh;
}

struct Prototype {
  TriangleMesh mesh;
  double deflection = 0.0;
};

Bounds BoxBounds(const Bnd_Box& box) {
  Bounds b;
  if (box.IsVoid()) return b;
  double xmin, ymin, zmin, xmax, ymax, zmax;
  box.Get(xmin, ymin, zmin, xmax, ymax, zmax);
  b.Extend(Vec3(xmin, ymin, zmin));
  b.Extend(Vec3(xmax, ymax, zmax));
  return b;
}

// The leaves of the product structure first (names, placements, world boxes), then one mesh
// per product definition at the deflection its instances allow.
struct Walker {
  struct Occurrence {
    TDF_Label label;
    std::string key;  // the label's entry (and solid): one prototype per product definition
    Bounds world;     // the B-rep's box where this occurrence is
    int solid = -1;   // of a product holding several solids: which (TopExp order), else -1
  };
  std::vector<StepLeaf> leaves;
  std::vector<Occurrence> occurrences;  // one per leaf
  std::vector<std::string> notes;       // products split into their solids

  void Visit(const TDF_Label& label, const TopLoc_Location& location, const std::string& path) {
    if (XCAFDoc_ShapeTool::IsAssembly(label)) {
      TDF_LabelSequence components;
      XCAFDoc_ShapeTool::GetComponents(label, components);
      for (int i = 1; i <= components.Length(); ++i) {
        const TDF_Label& component = components.Value(i);
        TDF_Label referred;
        if (!XCAFDoc_ShapeTool::GetReferredShape(component, referred)) continue;
        std::string name = LabelName(component);
        if (name.empty()) name = LabelName(referred);
        Visit(referred, location * XCAFDoc_ShapeTool::GetLocation(component), path + "/" + name);
      }
      return;
    }
    const TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(label);
    if (shape.IsNull()) return;
    // A product's own shape may carry a location relative to its definition.
    const TopLoc_Location full = location * shape.Location();
    StepLeaf leaf;
    leaf.product = LabelName(label);
    if (leaf.product.empty()) leaf.product = "part";
    leaf.path = path;
    leaf.pose = ToPose(full.Transformation());
    // A product of several solids (a multi-body part file) is one part per solid.
    const std::vector<TopoDS_Shape> solids = Solids(shape);
    if (solids.size() > 1) {
      for (std::size_t k = 0; k < solids.size(); ++k) {
        Bnd_Box box;
        BRepBndLib::Add(solids[k].Moved(location), box);
        occurrences.push_back(
            {label, fmt::format("{}#{}", LabelKey(label), k), BoxBounds(box), static_cast<int>(k)});
        leaves.push_back(leaf);
        leaves.back().path += fmt::format("#solid{}", k + 1);
      }
      notes.push_back(
          fmt::format("product '{}' holds {} solids: one part each", leaf.product, solids.size()));
      return;
    }
    Bnd_Box box;
    BRepBndLib::Add(shape.Located(full), box);
    occurrences.push_back({label, LabelKey(label), BoxBounds(box)});
    leaves.push_back(std::move(leaf));
  }

  static std::vector<TopoDS_Shape> Solids(const TopoDS_Shape& shape) {
    std::vector<TopoDS_Shape> solids;
    for (TopExp_Explorer e(shape, TopAbs_SOLID); e.More(); e.Next()) solids.push_back(e.Current());
    return solids;
  }

  // Each part's deflection: the file's, but never more than `part_relative` of the part's own
  // diagonal nor of any part within `reach` of it (so a pair's meshes deviate by a fraction of
  // its smaller part); a product definition meshed once, at the least of its instances'.
  void Tessellate(double deflection, double part_relative, double angular, double reach,
                  long long& untessellated_faces) {
    const std::size_t n = occurrences.size();
    std::vector<double> smallest(n);
    for (std::size_t i = 0; i < n; ++i) smallest[i] = occurrences[i].world.diagonal();
    std::vector<std::size_t> order(n);
    for (std::size_t i = 0; i < n; ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) {
      return occurrences[x].world.min.x() < occurrences[y].world.min.x();
    });
    for (std::size_t i = 0; i < n; ++i) {
      const Bounds& bi = occurrences[order[i]].world;
      for (std::size_t j = i + 1; j < n; ++j) {
        const Bounds& bj = occurrences[order[j]].world;
        if (bj.min.x() > bi.max.x() + reach) break;
        if (!bi.Overlaps(bj, reach)) continue;
        smallest[order[i]] = std::min(smallest[order[i]], bj.diagonal());
        smallest[order[j]] = std::min(smallest[order[j]], bi.diagonal());
      }
    }
    std::map<std::string, double> wanted;  // by prototype
    for (std::size_t i = 0; i < n; ++i) {
      const double own =
          smallest[i] > 0 ? std::min(deflection, part_relative * smallest[i]) : deflection;
      auto [it, inserted] = wanted.try_emplace(occurrences[i].key, own);
      if (!inserted) it->second = std::min(it->second, own);
    }
    std::map<std::string, Prototype> prototypes;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string& key = occurrences[i].key;
      auto it = prototypes.find(key);
      if (it == prototypes.end()) {
        TopoDS_Shape shape = XCAFDoc_ShapeTool::GetShape(occurrences[i].label);
        shape.Location(TopLoc_Location());  // mesh in the product's own frame
        if (occurrences[i].solid >= 0) shape = Solids(shape)[occurrences[i].solid];
        const double used = wanted.at(key);
        BRepMesh_IncrementalMesh mesher(shape, used, Standard_False, angular, Standard_True);
        it = prototypes.emplace(key, Prototype{TessellatedFaces(shape, untessellated_faces), used})
                 .first;
      }
      leaves[i].mesh = it->second.mesh;
      leaves[i].deflection_mm = it->second.deflection;
      leaves[i].mesh.Transform(leaves[i].pose);
    }
  }
};

std::string FileLengthUnit(STEPCAFControl_Reader& reader) {
  TColStd_SequenceOfAsciiString lengths, angles, solid_angles;
  reader.ChangeReader().FileUnits(lengths, angles, solid_angles);
  if (lengths.IsEmpty()) return "mm";
  std::string name = lengths.First().ToCString();
  std::transform(name.begin(), name.end(), name.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (name == "millimetre" || name == "millimeter") return "mm";
  return CanonicalUnitName(name);
}

// OpenCASCADE's reader can crash on a damaged file (an entity deleted, a reference left
// dangling). With its signal handlers installed (OSD::SetSignal; the library and this file are
// built with OCC_CONVERT_SIGNALS), a fault inside OCC_CATCH_SIGNALS's scope jumps back to it as
// a Standard_Failure. The process's own handlers come back when the read is over.
class OpenCascadeSignals {
 public:
  OpenCascadeSignals() {
    for (int s = 1; s < NSIG; ++s) sigaction(s, nullptr, &saved_[s]);
    OSD::SetSignal(Standard_False);
  }
  ~OpenCascadeSignals() {
    for (int s = 1; s < NSIG; ++s) {
      if (s != SIGKILL && s != SIGSTOP) sigaction(s, &saved_[s], nullptr);
    }
  }
  OpenCascadeSignals(const OpenCascadeSignals&) = delete;
  OpenCascadeSignals& operator=(const OpenCascadeSignals&) = delete;

 private:
  std::array<struct sigaction, NSIG> saved_{};
};

// A file that refers to entities it never defines (lines deleted, or cut short and closed
// again) or does not parse reads as a smaller product: an input error, never a silent loss.
// Other load messages (an optional parameter left out) are not damage.
void RequireIntactModel(STEPCAFControl_Reader& reader, const std::string& name) {
  const Interface_CheckIterator checks = reader.ChangeReader().WS()->ModelCheckList();
  int damaged = 0;
  std::string first;
  for (checks.Start(); checks.More(); checks.Next()) {
    const Handle(Interface_Check)& check = checks.Value();
    for (int i = 1; i <= check->NbFails(); ++i) {
      const std::string message = check->CFail(i);
      if (!message.starts_with("Unresolved Reference") && !message.starts_with("Undefined Parsing"))
        continue;
      if (first.empty()) first = message;
      ++damaged;
    }
  }
  if (damaged > 0) {
    throw InputError(
        name, 0,
        fmt::format("the STEP file is damaged or cut short: {} {} to entities it does not "
                    "define or {} not parse (the first: '{}'); its parts would be lost",
                    damaged, damaged == 1 ? "entity refers" : "entities refer",
                    damaged == 1 ? "does" : "do", first));
  }
}

// Every leaf occurrence of the transferred B-rep products, tessellated at the deflections the
// options and the parts' sizes allow (the file's bounding box is `box`).
StepContent ReadBrepLeaves(const TDF_LabelSequence& roots, const Bnd_Box& box,
                           const TessellationOptions& options, Diagnostics& diagnostics,
                           const std::string& name) {
  StepContent content;
  double xmin, ymin, zmin, xmax, ymax, zmax;
  box.Get(xmin, ymin, zmin, xmax, ymax, zmax);
  const double diagonal = Vec3(xmax - xmin, ymax - ymin, zmax - zmin).norm();
  const double deflection = options.linear_deflection_mm > 0
                                ? options.linear_deflection_mm
                                : options.relative_deflection * diagonal;
  Walker walker;
  for (int i = 1; i <= roots.Length(); ++i) {
    const TDF_Label& root = roots.Value(i);
    walker.Visit(root, TopLoc_Location(), LabelName(root));
  }
  // Parts this close may touch: about the contact tolerance the run will use.
  const double reach = 2 * deflection + 1e-4 * diagonal;
  long long untessellated_faces = 0;
  walker.Tessellate(deflection, options.part_relative_deflection, options.angular_deflection, reach,
                    untessellated_faces);
  if (untessellated_faces > 0) {
    diagnostics.Warn("untessellated-faces",
                     fmt::format("{}: {} faces could not be tessellated and are missing from "
                                 "the meshes",
                                 name, untessellated_faces),
                     untessellated_faces);
  }
  content.leaves = std::move(walker.leaves);
  content.notes = std::move(walker.notes);
  for (const StepLeaf& leaf : content.leaves) {
    content.deflection_mm = std::max(content.deflection_mm, leaf.deflection_mm);
  }
  return content;
}

// Whether OpenCASCADE's model holds a triangulated face or surface set: 7.6 recognises none of
// them, so they are its undefined entities (of a complex instance, any of its parts).
bool HoldsTessellatedFaces(STEPCAFControl_Reader& reader) {
  const Handle(StepData_StepModel) model = reader.ChangeReader().StepModel();
  for (int i = 1; i <= model->NbEntities(); ++i) {
    for (Handle(StepData_UndefinedEntity) e = Handle(StepData_UndefinedEntity)::DownCast(model->Value(i));
         !e.IsNull(); e = e->Next()) {
      if (IsTessellatedFaceType(e->StepType())) return true;
    }
  }
  return false;
}

// AP242 tessellated bodies (OpenCASCADE 7.6 does not translate them) of the products that have
// no B-rep; a product with both keeps its exact B-rep. The file is read again, as text, only
// when OpenCASCADE's model holds such faces.
void AddTessellatedBodies(const std::filesystem::path& path, const std::string& name,
                          StepContent& content) {
  std::string text = ReadTextFile(path);
  const double mm_per_unit = MillimetresPerUnit(content.file_unit).value_or(1.0);
  TessellatedContent tessellated = ReadTessellatedBodies(std::move(text), name, mm_per_unit);
  std::set<std::string> with_brep;
  for (const StepLeaf& leaf : content.leaves) {
    if (!leaf.mesh.empty()) with_brep.insert(leaf.product);
  }
  int added = 0, left = 0;
  for (TessellatedBody& body : tessellated.bodies) {
    if (with_brep.contains(body.product)) {
      ++left;
      continue;
    }
    StepLeaf leaf;
    leaf.product = std::move(body.product);
    leaf.path = std::move(body.path);
    leaf.pose = body.pose;
    leaf.mesh = std::move(body.mesh);
    content.leaves.push_back(std::move(leaf));
    ++added;
  }
  if (added > 0) {
    content.notes.push_back(
        fmt::format("{} {} from AP242 tessellated geometry (as the file's triangles)", added,
                    added == 1 ? "part" : "parts"));
  }
  if (left > 0) {
    content.notes.push_back(
        fmt::format("{} tessellated {} of products that also have a B-rep: the B-rep is used", left,
                    left == 1 ? "body" : "bodies"));
  }
  content.notes.insert(content.notes.end(), tessellated.notes.begin(), tessellated.notes.end());
}

// Occurrences of products with no solid (a skeleton or layout product, or a shape the file
// lost) are not parts; a warning names them and counts what was left out.
void DropShapelessLeaves(const std::string& name, StepContent& content, Diagnostics& diagnostics) {
  std::map<std::string, int> dropped;
  std::erase_if(content.leaves, [&](const StepLeaf& leaf) {
    if (!leaf.mesh.empty()) return false;
    ++dropped[leaf.product];
    return true;
  });
  if (dropped.empty() || content.leaves.empty()) return;
  int count = 0;
  std::string list;
  for (const auto& [product, n] : dropped) {
    count += n;
    list += fmt::format("{}'{}'{}", list.empty() ? "" : ", ", product, n > 1 ? fmt::format(" x{}", n) : "");
  }
  diagnostics.Warn("missing-shape",
                   fmt::format("{}: {} product {} no solid and {}: {}", name, count,
                               count == 1 ? "occurrence has" : "occurrences have", count == 1 ? "is not a part" : "are not parts",
                               list),
                   count);
}

}  // namespace

bool IsStepFile(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext == ".stp" || ext == ".step";
}

StepContent ReadStepFile(const std::filesystem::path& path, const TessellationOptions& options,
                         Diagnostics& diagnostics) {
  RequireReadableFile(path);
  const std::string name = DisplayPath(path);
  SilenceOpenCascade();
  std::lock_guard<std::mutex> lock(StepMutex());
  StepContent content;
  bool tessellated = false;
  const OpenCascadeSignals signals;  // under the lock: one reader at a time
  try {
    OCC_CATCH_SIGNALS
    STEPCAFControl_Reader reader;
    reader.SetNameMode(true);
    reader.SetColorMode(false);
    reader.SetLayerMode(false);
    Interface_Static::SetCVal("xstep.cascade.unit", "MM");
    if (reader.ReadFile(path.string().c_str()) != IFSelect_RetDone) {
      throw InputError(name, 0, "not a readable STEP file (OpenCASCADE could not parse it)");
    }
    RequireIntactModel(reader, name);
    tessellated = HoldsTessellatedFaces(reader);
    Handle(TDocStd_Document) doc;
    XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
    XCAFDoc_DocumentTool::SetLengthUnit(doc, 1.0, UnitsMethods_LengthUnit_Millimeter);
    // Tessellated products are not OpenCASCADE 7.6's to transfer: the file may have no others.
    const bool transferred = reader.Transfer(doc);
    const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
    TDF_LabelSequence roots;
    if (transferred) shapes->GetFreeShapes(roots);
    Bnd_Box box;
    for (int i = 1; i <= roots.Length(); ++i) {
      BRepBndLib::Add(XCAFDoc_ShapeTool::GetShape(roots.Value(i)), box);
    }
    // A file of tessellated geometry only has no B-rep for OpenCASCADE 7.6 to bound.
    if (!box.IsVoid()) content = ReadBrepLeaves(roots, box, options, diagnostics, name);
    content.file_unit = FileLengthUnit(reader);
    XCAFApp_Application::GetApplication()->Close(doc);
  } catch (const Standard_Failure& failure) {
    throw InputError(name, 0,
                     fmt::format("OpenCASCADE failed reading the STEP file ({}: {}): the file is "
                                 "damaged or cut short",
                                 failure.DynamicType()->Name(), failure.GetMessageString()));
  }
  if (tessellated) AddTessellatedBodies(path, name, content);
  DropShapelessLeaves(name, content, diagnostics);
  if (content.leaves.empty()) {
    throw InputError(name, 0, "the STEP file contains no solids (neither B-rep nor tessellated)");
  }
  return content;
}

}  // namespace archimedes::io
