// STEP assemblies (millimetres, one XDE product each) that reproduce what real CAD does to a
// mesh-based planner: curved faces in exact contact tessellated apart, design interference, a
// collision smaller than a raster pixel. Each case's exact relation is stated with it.
#include <fmt/format.h>

#include <BRepBuilderAPI_Transform.hxx>
#include <BRep_Builder.hxx>
#include <TopoDS_Compound.hxx>
#include <BRepPrimAPI_MakeCone.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopLoc_Location.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <cmath>
#include <gp_Ax2.hxx>
#include <gp_Trsf.hxx>
#include <numbers>
#include <stdexcept>
#include <utility>

#include "archimedes/datasets/generators.h"
#include "datasets/step_writing.h"

namespace archimedes::datasets {

namespace fs = std::filesystem;

namespace {

// A frustum along +z from z0 (radius r0) to z1 (radius r1).
TopoDS_Shape Frustum(double z0, double r0, double z1, double r1) {
  return BRepPrimAPI_MakeCone(gp_Ax2(gp_Pnt(0, 0, z0), gp::DZ()), r0, r1, z1 - z0).Shape();
}

// Turned about the z axis: a solid of revolution keeps its shape but its seam, and so its
// tessellation's nodes, move (real CAD puts seams anywhere).
TopoDS_Shape TurnedAboutZ(const TopoDS_Shape& shape, double degrees) {
  gp_Trsf turn;
  turn.SetRotation(gp::OZ(), degrees * std::numbers::pi / 180.0);
  return BRepBuilderAPI_Transform(shape, turn, true).Shape();
}

// Seam offset of the inner parts of the nested cases: not a multiple of any facet angle.
constexpr double kSeamTurnDegrees = 7.3;

}  // namespace

GeneratedAssembly WriteStepProduct(const fs::path& dir, const std::string& product,
                                   const std::vector<NamedShape>& parts) {
  fs::create_directories(dir);
  GeneratedAssembly out{dir / (product + ".stp"), static_cast<int>(parts.size()), {}};
  for (std::size_t i = 0; i < parts.size(); ++i) {
    out.part_names.push_back(fmt::format("{}_{:02d}", parts[i].first, i + 1));
  }
  std::lock_guard<std::mutex> lock(StepWriterMutex());
  PrepareStepTranslator();
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  const TDF_Label root = shapes->NewShape();
  TDataStd_Name::Set(root, TCollection_ExtendedString(product.c_str()));
  for (const auto& [name, shape] : parts) {
    const TDF_Label label = shapes->AddShape(shape, false);
    TDataStd_Name::Set(label, TCollection_ExtendedString(name.c_str()));
    shapes->AddComponent(root, label, TopLoc_Location());
  }
  shapes->UpdateAssemblies();
  WriteStepDocument(doc, out.entry, "MM");
  return out;
}

GeneratedAssembly GenerateConeSleeves(const fs::path& dir) {
  const double slope = std::tan(kConeSleeveHalfAngleDegrees * std::numbers::pi / 180.0);
  const auto radius = [&](double z) { return 10.0 + z * slope; };
  // The outer sleeve's bore is the inner sleeve's cone, made a little longer to cut through.
  const TopoDS_Shape outer =
      Cut(CylinderMm(0, 0, 0, 25, 40), {Frustum(-1, radius(-1), 41, radius(41))});
  const TopoDS_Shape inner =
      Cut(Fuse(Frustum(0, radius(0), 40, radius(40)), CylinderMm(0, 0, 40, 30, 5)),
          {CylinderMm(0, 0, -1, 5, 47)});
  return WriteStepProduct(dir, "cone_sleeves",
               {{"inner_sleeve", TurnedAboutZ(inner, kSeamTurnDegrees)}, {"outer_sleeve", outer}});
}

GeneratedAssembly GenerateMultiBodyProduct(const fs::path& dir) {
  BRep_Builder builder;
  TopoDS_Compound bars;
  builder.MakeCompound(bars);
  for (int k = 0; k < 3; ++k) builder.Add(bars, BoxMm(10 + 30 * k, 10, 10, 30 + 30 * k, 30, 20));
  return WriteStepProduct(dir, "multi body", {{"base plate", BoxMm(0, 0, 0, 100, 40, 10)}, {"bars", bars}});
}

GeneratedAssembly GenerateShaftInBore(const fs::path& dir) {
  const TopoDS_Shape block = Cut(BoxMm(-30, -30, 0, 30, 30, 40), {CylinderMm(0, 0, -1, 10, 42)});
  return WriteStepProduct(
      dir, "shaft_bore",
      {{"shaft", TurnedAboutZ(CylinderMm(0, 0, -20, 10, 80), kSeamTurnDegrees)}, {"block", block}});
}

GeneratedAssembly GenerateLatch(const fs::path& dir) {
  // A channel between two walls on a plate, a stop at x 40-50 and a lip over x 70-100 (on a
  // post at x 90-100). The slider, with a round knob on top, reaches 3.7 mm under the lip: it
  // must slide back (3.7 mm to clear the lip, at most 6.3 mm to the stop) before it can lift.
  TopoDS_Shape base = BoxMm(0, 0, 0, 100, 40, 10);
  for (const TopoDS_Shape& piece :
       {BoxMm(0, 0, 10, 100, 10, 20), BoxMm(0, 30, 10, 100, 40, 20), BoxMm(40, 10, 10, 50, 30, 20),
        BoxMm(90, 10, 10, 100, 30, 20), BoxMm(70, 0, 20, 100, 40, 30)}) {
    base = Fuse(base, piece);
  }
  const TopoDS_Shape slider = Fuse(BoxMm(56.3, 10, 10, 73.7, 30, 20), CylinderMm(62, 20, 20, 4, 6));
  return WriteStepProduct(dir, "latch", {{"base", base}, {"slider", slider}});
}

GeneratedAssembly GenerateSpigotInBore(const fs::path& dir) {
  const TopoDS_Shape base = Cut(BoxMm(-30, -30, 0, 30, 30, 30), {CylinderMm(0, 0, 20, 5, 11)});
  const TopoDS_Shape cap = Fuse(BoxMm(-20, -20, 30, 20, 20, 35), CylinderMm(0, 0, 20, 5, 10));
  return WriteStepProduct(dir, "spigot_bore", {{"cap", TurnedAboutZ(cap, kSeamTurnDegrees)}, {"base", base}});
}

GeneratedAssembly GeneratePressFit(const fs::path& dir) {
  const TopoDS_Shape block = Cut(BoxMm(-30, -30, 0, 30, 30, 20), {CylinderMm(0, 0, -1, 10, 22)});
  return WriteStepProduct(dir, "press_fit", {{"pin", CylinderMm(0, 0, -10, 10.5, 40)}, {"block", block}});
}

GeneratedAssembly GenerateSubPixelCollision(const fs::path& dir, double overlap_z_mm) {
  // d = (-1, 1, 0)/sqrt(2); across it u = (1, 1, 0)/sqrt(2) and z. The obstacle's corner
  // overlaps the mover's projection by 1 mm in u and `overlap_z_mm` in z, 22 mm ahead along d.
  const double root2 = std::sqrt(2.0);
  const double u_min = 100.0 * root2 - 1.0;  // obstacle's least (x + y) / sqrt(2)
  const double ahead = 22.0;                 // obstacle's least (y - x) / sqrt(2)
  const double x0 = (u_min - ahead) / root2, y0 = (u_min + ahead) / root2;
  const double z0 = 100.0 - overlap_z_mm;
  return WriteStepProduct(dir, overlap_z_mm > 2 ? "sub_pixel_strip" : "sub_pixel",
               {{"mover", BoxMm(0, 0, 0, 100, 100, 100)},
                {"obstacle", BoxMm(x0, y0, z0, x0 + 100, y0 + 100, z0 + 100)}});
}

namespace {

// A ring nut (3 mm across, 2 mm high) and a square plate 100 mm thick under it.
TopoDS_Shape RingNut() { return Cut(CylinderMm(0, 0, 0, 1.5, 2), {CylinderMm(0, 0, -1, 0.8, 4)}); }
TopoDS_Shape HugePlate(double side_mm) {
  return BoxMm(-side_mm / 2, -side_mm / 2, -100, side_mm / 2, side_mm / 2, 0);
}

}  // namespace

GeneratedAssembly GenerateTinyOnHuge(const fs::path& dir) {
  return WriteStepProduct(dir, "tiny_on_huge", {{"plate", HugePlate(20000)}, {"nut", RingNut()}});
}

GeneratedAssembly GenerateTinyPairOnHuge(const fs::path& dir) {
  // A 2 mm cap 1 mm above the nut, over one side of it only; the plate 200 m across.
  return WriteStepProduct(dir, "tiny_pair_on_huge",
               {{"plate", HugePlate(200000)}, {"nut", RingNut()}, {"cap", BoxMm(0.5, -1, 3, 2.5, 1, 4)}});
}

}  // namespace archimedes::datasets
