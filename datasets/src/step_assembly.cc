// A small STEP assembly written through OpenCASCADE XDE, in metres: a plate and two instances
// of a subassembly of two pins, one of them turned. It exercises the STEP reader's product
// structure, names, composed placements and unit conversion without external files.
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Interface_Static.hxx>
#include <STEPCAFControl_Writer.hxx>
#include <TDataStd_Name.hxx>
#include <TDocStd_Document.hxx>
#include <TopLoc_Location.hxx>
#include <XCAFApp_Application.hxx>
#include <XCAFDoc_DocumentTool.hxx>
#include <XCAFDoc_ShapeTool.hxx>
#include <fmt/format.h>
#include <gp_Ax2.hxx>
#include <gp_Trsf.hxx>

#include <numbers>
#include <stdexcept>

#include "archimedes/datasets/generators.h"
#include "datasets/step_writing.h"

namespace archimedes::datasets {

namespace {

TopLoc_Location Placement(double x, double y, double z, double degrees_about_z = 0) {
  gp_Trsf rotation, translation;
  rotation.SetRotation(gp::OZ(), degrees_about_z * std::numbers::pi / 180.0);
  translation.SetTranslation(gp_Vec(x, y, z));
  return TopLoc_Location(translation * rotation);
}

void Name(const TDF_Label& label, const char* name) {
  TDataStd_Name::Set(label, TCollection_ExtendedString(name));
}

}  // namespace

void WriteStepDocument(const Handle(TDocStd_Document)& doc, const std::filesystem::path& path,
                       const char* unit) {
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  Interface_Static::SetCVal("write.step.unit", unit);
  STEPCAFControl_Writer writer;
  writer.SetNameMode(true);
  if (!writer.Transfer(doc, STEPControl_AsIs) ||
      writer.Write(path.string().c_str()) != IFSelect_RetDone) {
    throw std::runtime_error(fmt::format("cannot write STEP file '{}'", path.string()));
  }
  XCAFApp_Application::GetApplication()->Close(doc);
}

GeneratedAssembly GenerateStepAssembly(const std::filesystem::path& dir) {
  std::filesystem::create_directories(dir);
  const std::filesystem::path path = dir / "pinned_plate.stp";
  std::lock_guard<std::mutex> lock(StepWriterMutex());
  PrepareStepTranslator();
  Handle(TDocStd_Document) doc;
  XCAFApp_Application::GetApplication()->NewDocument("MDTV-XCAF", doc);
  const Handle(XCAFDoc_ShapeTool) shapes = XCAFDoc_DocumentTool::ShapeTool(doc->Main());
  // Geometry in millimetres (OpenCASCADE's unit); the file is written in metres.
  // Holes of the pins' radius where the pins go: flush cylindrical contacts.
  std::vector<TopoDS_Shape> holes;
  for (const auto& [x, y] : {std::pair{50.0, 50.0}, {80.0, 50.0}, {150.0, 20.0}, {150.0, 50.0}}) {
    holes.push_back(CylinderMm(x, y, -1.0, 5.0, 12.0));
  }
  const TDF_Label plate = shapes->AddShape(
      Cut(BRepPrimAPI_MakeBox(gp_Pnt(0, 0, 0), 200.0, 100.0, 10.0).Shape(), holes), false);
  Name(plate, "plate");
  const TDF_Label pin = shapes->AddShape(
      BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(0, 0, 0), gp::DZ()), 5.0, 40.0).Shape(), false);
  Name(pin, "pin");
  const TDF_Label pair = shapes->NewShape();
  Name(pair, "pin-pair");
  shapes->AddComponent(pair, pin, Placement(0, 0, 0));
  shapes->AddComponent(pair, pin, Placement(30, 0, 0));
  const TDF_Label root = shapes->NewShape();
  Name(root, "pinned-plate");
  shapes->AddComponent(root, plate, Placement(0, 0, 0));
  shapes->AddComponent(root, pair, Placement(50, 50, -10));
  shapes->AddComponent(root, pair, Placement(150, 20, -10, 90));
  shapes->UpdateAssemblies();
  WriteStepDocument(doc, path, "M");
  return GeneratedAssembly{path, 5, {"plate_01", "pin_02", "pin_03", "pin_04", "pin_05"}};
}

}  // namespace archimedes::datasets
