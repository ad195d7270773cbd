// The seed's pattern wheel (Archimedes 2 report, figures 2, 3 and 5), rebuilt from its
// description: two toothed wheels joined by five press-fitted pins, spacers, a lock ring and
// a gear ring on a shaft. Pin positions follow the weld sites of figure 2.
#include <BRepAlgoAPI_Cut.hxx>
#include <BRepAlgoAPI_Fuse.hxx>
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepPrimAPI_MakeBox.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <IFSelect_ReturnStatus.hxx>
#include <Message.hxx>
#include <Message_Messenger.hxx>
#include <Message_PrinterOStream.hxx>
#include <Interface_Static.hxx>
#include <STEPControl_Controller.hxx>
#include <STEPControl_Writer.hxx>
#include <TopTools_ListOfShape.hxx>
#include <TopoDS_Shape.hxx>
#include <fmt/format.h>
#include <gp_Ax2.hxx>
#include <gp_Pnt.hxx>
#include <gp_Vec.hxx>

#include <cmath>
#include <fstream>
#include <mutex>
#include <numbers>
#include <stdexcept>

#include "archimedes/datasets/generators.h"
#include "datasets/step_writing.h"

namespace archimedes::datasets {

namespace fs = std::filesystem;

namespace {

constexpr double kInch = 25.4;  // OpenCASCADE works in millimetres; files are written in inches

struct Hole {
  double x, y, radius;  // inches
};

TopoDS_Shape Cylinder(double x, double y, double z0, double radius, double height) {
  return CylinderMm(x * kInch, y * kInch, z0 * kInch, radius * kInch, height * kInch);
}

// A spur-gear-like disc: trapezoidal teeth between root and tip radius, extruded along z.
TopoDS_Shape ToothedDisc(int teeth, double root, double tip, double z0, double thickness,
                         const std::vector<Hole>& holes) {
  BRepBuilderAPI_MakePolygon polygon;
  const double step = 2.0 * std::numbers::pi / teeth;
  const double fractions[4] = {0.0, 0.2, 0.5, 0.7};
  const double radii[4] = {root, tip, tip, root};
  for (int i = 0; i < teeth; ++i) {
    for (int q = 0; q < 4; ++q) {
      const double a = (i + fractions[q]) * step;
      polygon.Add(gp_Pnt(radii[q] * std::cos(a) * kInch, radii[q] * std::sin(a) * kInch,
                         z0 * kInch));
    }
  }
  polygon.Close();
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(polygon.Wire()).Face();
  const TopoDS_Shape disc = BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, thickness * kInch)).Shape();
  std::vector<TopoDS_Shape> tools;
  for (const Hole& h : holes) tools.push_back(Cylinder(h.x, h.y, z0 - 0.01, h.radius, thickness + 0.02));
  return Cut(disc, tools);
}

TopoDS_Shape Ring(double inner, double outer, double z0, double height) {
  return Cut(Cylinder(0, 0, z0, outer, height), {Cylinder(0, 0, z0 - 0.01, inner, height + 0.02)});
}

void WriteStep(const TopoDS_Shape& shape, const fs::path& path) {
  std::lock_guard<std::mutex> lock(StepWriterMutex());
  PrepareStepTranslator();
  Interface_Static::SetCVal("xstep.cascade.unit", "MM");
  Interface_Static::SetCVal("write.step.unit", "INCH");
  Interface_Static::SetCVal("write.step.product.name", path.stem().string().c_str());
  STEPControl_Writer writer;
  if (writer.Transfer(shape, STEPControl_AsIs) != IFSelect_RetDone ||
      writer.Write(path.string().c_str()) != IFSelect_RetDone) {
    throw std::runtime_error(fmt::format("cannot write STEP file '{}'", path.string()));
  }
}

std::string At(double x, double y, double z) {
  return fmt::format("1 0 0 {:g}  0 1 0 {:g}  0 0 1 {:g}  0 0 0 1", x, y, z);
}

// Figure 2 of the seed report (without its line numbers), then the weld sites of the two pins
// the figure leaves out for brevity.
constexpr const char* kWheelsAnf = R"(# .anf file for pattern-wheels and alignment pins of pattern wheel assembly

units inch 1.0

pressfit alpin a3 0 0 1
pressfit unpin a3 0 0 1
pressfit hipin a3 0 0 1
pressfit alpin a2 0 0 -1
pressfit unpin a2 0 0 -1
pressfit hipin a2 0 0 -1

# 2-part-tool toolname part1_NN part2_NN x y z dx dy dz

# the following weld sites, 3 per pin, have radius .0315
# one right, one up-left, one down-left, at 120-deg spacing

2-part-tool laserspot1 alpin_02 a2_01 .3365 0 0 0 0 1
2-part-tool laserspot1 alpin_02 a2_01 .2893 .0273 0 0 0 1
2-part-tool laserspot1 alpin_02 a2_01 .2893 -.0273 0 0 0 1

2-part-tool laserspot1 alpin_03 a2_01 -.2465 .101 0 0 0 1
2-part-tool laserspot1 alpin_03 a2_01 -.2937 .1283 0 0 0 1
2-part-tool laserspot1 alpin_03 a2_01 -.2937 .0737 0 0 0 1

2-part-tool laserspot1 alpin_04 a2_01 .0315 -.305 0 0 0 1
2-part-tool laserspot1 alpin_04 a2_01 -.0157 -.2777 0 0 0 1
2-part-tool laserspot1 alpin_04 a2_01 -.0157 -.3323 0 0 0 1

# the weld sites of unpin_05 and hipin_06 that figure 2 leaves out
2-part-tool laserspot1 unpin_05 a2_01 .0315 .305 0 0 0 1
2-part-tool laserspot1 unpin_05 a2_01 -.0157 .3323 0 0 0 1
2-part-tool laserspot1 unpin_05 a2_01 -.0157 .2777 0 0 0 1

2-part-tool laserspot1 hipin_06 a2_01 .2472 .2157 0 0 0 1
2-part-tool laserspot1 hipin_06 a2_01 .2000 .2430 0 0 0 1
2-part-tool laserspot1 hipin_06 a2_01 .2000 .1884 0 0 0 1
)";

constexpr const char* kTopAnf = R"(# pattern wheel: grippers, the wheels subassembly, and the gear-ring weld
units inch 1.0

subassembly wheels a2_01 alpin_02 alpin_03 alpin_04 unpin_05 hipin_06 a3_07

gripper vacuum a2 a3 1lockring 1elgearing
gripper parallel_jaw alpin unpin hipin spacer shaft

2-part-tool laserspot1 1elgearing_12 shaft_13 .0625 0 .309 0 0 -1
)";

// Seed section 2.4.6, the workcell representation file.
constexpr const char* kWorkcell = R"(remark robot = adept

parallel_jaw file = ~/cim/projects/public/tools/cgripper.ee
parallel_jaw grip_minimum = .15 cm
parallel_jaw grip_maximum = 7.1 cm

bgripper file = ~/cim/projects/public/tools/smallgripper.ee
bgripper grip_minimum = 3 cm
bgripper grip_maximum = 7 cm

vacuum file = ~/cim/projects/public/tools/vacuum_blue.ee
vacuum grip_minimum = 0 cm (this is irrelevant for vacuum grippers)
vacuum grip_maximum = 100 cm (this is irrelevant for vacuum grippers)

# the wheel fixture is shaped to hold the pins (seed 2.4.6)
fixture holds alpin unpin hipin
)";

// Where things are in the cell (inches): the fixture, the first tray slot, the inverter.
constexpr const char* kLocations = R"(# pattern wheel cell locations (inches, degrees): NAME x y z [theta]
fixture   12.0  0.0  1.0
tray       0.0  8.0  0.5
inverter  16.0  6.0  2.5  90
)";
// How each part is held: pins, spacers and the shaft across their diameters with the parallel
// jaw gripper; the disks and rings with the vacuum gripper, off their holes.
constexpr const char* kGrasps = R"(# pattern wheel grasps: PART parallel_jaw WIDTH | PART vacuum [DX DY] (inches)
alpin      parallel_jaw 0.063
unpin      parallel_jaw 0.063
hipin      parallel_jaw 0.063
spacer     parallel_jaw 0.100
shaft      parallel_jaw 0.125
a2         vacuum 0.19 0.0
a3         vacuum 0.19 0.0
1lockring  vacuum 0.19 0.0
1elgearing vacuum 0.15 0.0
)";

}  // namespace

std::mutex& StepWriterMutex() {
  static std::mutex mutex;
  return mutex;
}

void PrepareStepTranslator() {
  STEPControl_Controller::Init();
  Message::DefaultMessenger()->RemovePrinters(STANDARD_TYPE(Message_PrinterOStream));
}

TopoDS_Shape CylinderMm(double x, double y, double z0, double radius, double height) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(gp_Pnt(x, y, z0), gp::DZ()), radius, height).Shape();
}

TopoDS_Shape BoxMm(double x0, double y0, double z0, double x1, double y1, double z1) {
  return BRepPrimAPI_MakeBox(gp_Pnt(x0, y0, z0), gp_Pnt(x1, y1, z1)).Shape();
}

TopoDS_Shape Fuse(const TopoDS_Shape& a, const TopoDS_Shape& b) {
  BRepAlgoAPI_Fuse fuse(a, b);
  if (!fuse.IsDone()) throw std::runtime_error("OpenCASCADE boolean fuse failed");
  return fuse.Shape();
}

TopoDS_Shape Cut(const TopoDS_Shape& body, const std::vector<TopoDS_Shape>& tools) {
  if (tools.empty()) return body;
  BRepAlgoAPI_Cut cut;
  TopTools_ListOfShape arguments, tool_list;
  arguments.Append(body);
  for (const TopoDS_Shape& t : tools) tool_list.Append(t);
  cut.SetArguments(arguments);
  cut.SetTools(tool_list);
  cut.Build();
  if (!cut.IsDone()) throw std::runtime_error("OpenCASCADE boolean cut failed");
  return cut.Shape();
}

GeneratedAssembly GeneratePatternWheel(const fs::path& dir) {
  fs::create_directories(dir);
  // Pin centres (inches) from the weld sites of figure 2, plus the two pins it omits.
  const Hole pins[5] = {{0.305, 0.0, 0.0315},   // alpin_02
                        {-0.278, 0.101, 0.0315},  // alpin_03
                        {0.0, -0.305, 0.0315},  // alpin_04
                        {0.0, 0.305, 0.0315},   // unpin_05
                        {0.2157, 0.2157, 0.0315}};  // hipin_06
  // Holes are 0.002 in under the pin radius: the press fit is modelled as interference.
  std::vector<Hole> wheel_holes = {{0, 0, 0.09}};
  for (const Hole& p : pins) wheel_holes.push_back({p.x, p.y, p.radius - 0.002});
  const double shaft_radius = 0.0625;

  WriteStep(ToothedDisc(48, 0.42, 0.46, 0.0, 0.05, wheel_holes), dir / "a2.stp");
  WriteStep(ToothedDisc(40, 0.42, 0.465, 0.129, 0.05, wheel_holes), dir / "a3.stp");
  WriteStep(Cylinder(0, 0, 0, 0.0315, 0.179), dir / "alpin.stp");
  WriteStep(Cylinder(0, 0, 0, 0.0315, 0.179), dir / "unpin.stp");
  WriteStep(Cylinder(0, 0, 0, 0.0315, 0.229), dir / "hipin.stp");
  WriteStep(Cylinder(0, 0, 0, 0.05, 0.05), dir / "spacer.stp");
  WriteStep(Ring(shaft_radius, 0.32, 0.229, 0.03), dir / "1lockring.stp");
  WriteStep(ToothedDisc(24, 0.2, 0.23, 0.259, 0.05, {{0, 0, shaft_radius}}), dir / "1elgearing.stp");
  WriteStep(Cylinder(0, 0, -0.2, shaft_radius, 0.509), dir / "shaft.stp");

  std::string wheels = "# the wheels subassembly: a2, five pins, a3 (poses in inches)\n";
  wheels += fmt::format("a2.stp     {}\n", At(0, 0, 0));
  for (int i = 0; i < 3; ++i) wheels += fmt::format("alpin.stp  {}\n", At(pins[i].x, pins[i].y, 0));
  wheels += fmt::format("unpin.stp  {}\n", At(pins[3].x, pins[3].y, 0));
  wheels += fmt::format("hipin.stp  {}\n", At(pins[4].x, pins[4].y, 0));
  wheels += fmt::format("a3.stp     {}\n", At(0, 0, 0));
  WriteText(dir / "wheels.asm", wheels);
  WriteText(dir / "wheels.anf", kWheelsAnf);

  std::string top = "# the seed's pattern wheel (13 parts, inches)\n";
  top += fmt::format("wheels.asm      {}\n", At(0, 0, 0));
  const double spacer_angles[3] = {110.0, 230.0, 350.0};
  for (double degrees : spacer_angles) {
    const double a = degrees * std::numbers::pi / 180.0;
    top += fmt::format("spacer.stp      {}\n", At(0.19 * std::cos(a), 0.19 * std::sin(a), 0.179));
  }
  top += fmt::format("1lockring.stp   {}\n", At(0, 0, 0));
  top += fmt::format("1elgearing.stp  {}\n", At(0, 0, 0));
  top += fmt::format("shaft.stp       {}\n", At(0, 0, 0));
  WriteText(dir / "pattern_wheel.asm", top);
  WriteText(dir / "pattern_wheel.anf", kTopAnf);
  WriteText(dir / "pattern_wheel.workcell", kWorkcell);
  WriteText(dir / "pattern_wheel.locations", kLocations);
  WriteText(dir / "pattern_wheel.grasps", kGrasps);

  return GeneratedAssembly{dir / "pattern_wheel.asm", 13,
                           {"a2_01", "alpin_02", "alpin_03", "alpin_04", "unpin_05", "hipin_06",
                            "a3_07", "spacer_08", "spacer_09", "spacer_10", "1lockring_11",
                            "1elgearing_12", "shaft_13"}};
}

}  // namespace archimedes::datasets
