// STEP products (millimetres) of fastened joints as real CAD models them, with no .anf: bolts
// and a threaded rod with hex nuts, a round washer, a screw in a tapped blind hole, pins
// pressed or slid into hubs, and a pump-like rotor on a ball bearing. Names hold spaces, as
// real STEP names do. The fits a designer would declare are stated with each generator.
#include <BRepBuilderAPI_MakeFace.hxx>
#include <BRepBuilderAPI_MakePolygon.hxx>
#include <BRepPrimAPI_MakeCylinder.hxx>
#include <BRepPrimAPI_MakePrism.hxx>
#include <BRepPrimAPI_MakeSphere.hxx>
#include <BRepPrimAPI_MakeTorus.hxx>
#include <cmath>
#include <gp_Ax2.hxx>
#include <numbers>
#include <stdexcept>

#include "archimedes/datasets/generators.h"
#include "datasets/step_writing.h"

namespace archimedes::datasets {

namespace fs = std::filesystem;

namespace {

// A hexagonal prism about the vertical line through (x, y), `flats` across its flats.
TopoDS_Shape HexPrism(double x, double y, double z0, double flats, double height) {
  BRepBuilderAPI_MakePolygon polygon;
  const double corner = flats / std::sqrt(3.0);
  for (int i = 0; i < 6; ++i) {
    const double a = std::numbers::pi / 3 * i;
    polygon.Add(gp_Pnt(x + corner * std::cos(a), y + corner * std::sin(a), z0));
  }
  polygon.Close();
  const TopoDS_Face face = BRepBuilderAPI_MakeFace(polygon.Wire()).Face();
  return BRepPrimAPI_MakePrism(face, gp_Vec(0, 0, height)).Shape();
}

// A hex nut: the prism with a bore of `bore` radius through it.
TopoDS_Shape HexNut(double x, double y, double z0, double bore, double height) {
  return Cut(HexPrism(x, y, z0, 3.2 * bore, height), {CylinderMm(x, y, z0 - 1, bore, height + 2)});
}

TopoDS_Shape Tube(double x, double y, double z0, double inner, double outer, double height) {
  return Cut(CylinderMm(x, y, z0, outer, height), {CylinderMm(x, y, z0 - 1, inner, height + 2)});
}

// A cylinder from `base` along the unit axis `axis` (mm).
TopoDS_Shape CylinderAlong(const gp_Pnt& base, const gp_Dir& axis, double radius, double length) {
  return BRepPrimAPI_MakeCylinder(gp_Ax2(base, axis), radius, length).Shape();
}

TopoDS_Shape Torus(double z, double major, double minor) {
  return BRepPrimAPI_MakeTorus(gp_Ax2(gp_Pnt(0, 0, z), gp::DZ()), major, minor).Shape();
}

}  // namespace

GeneratedAssembly GenerateBoltedPlates(const fs::path& dir) {
  constexpr double kShank = 5.0;  // every bore and shank, flush (threads not modelled)
  const auto plate = [&](double z0) {
    return Cut(BoxMm(0, 0, z0, 80, 40, z0 + 10),
               {CylinderMm(20, 20, z0 - 1, kShank, 12), CylinderMm(60, 20, z0 - 1, kShank, 12)});
  };
  const TopoDS_Shape bolt = Fuse(HexPrism(20, 20, 20, 16, 6), CylinderMm(20, 20, -12, kShank, 32.5));
  // Against the plates' end, a block with a tapped hole (radius 4, 20 deep, flat-bottomed) and
  // the cap screw in it, 2 mm short of the bottom.
  const TopoDS_Shape block = Cut(BoxMm(80, 0, 0, 120, 40, 30), {CylinderMm(100, 20, 10, 4, 21)});
  const TopoDS_Shape screw = Fuse(HexPrism(100, 20, 30, 13, 5), CylinderMm(100, 20, 12, 4, 18.5));
  return WriteStepProduct(dir, "bolted plates",
                          {{"bottom plate", plate(0)},
                           {"top plate", plate(10)},
                           {"hex bolt", bolt},
                           {"washer", Tube(20, 20, -2, kShank, 10, 2)},
                           {"hex nut", HexNut(20, 20, -10, kShank, 8)},
                           {"threaded rod", CylinderMm(60, 20, -12, kShank, 44)},
                           {"rod nut top", HexNut(60, 20, 20, kShank, 8)},
                           {"rod nut bottom", HexNut(60, 20, -8, kShank, 8)},
                           {"tapped block", block},
                           {"cap screw", screw}});
}

GeneratedAssembly GeneratePinsInHubs(const fs::path& dir) {
  return WriteStepProduct(
      dir, "pins in hubs",
      {{"base", BoxMm(-30, -30, -5, 90, 30, 0)},
       {"press hub", Tube(0, 0, 0, 6, 20, 20)},
       {"press pin", CylinderMm(0, 0, 2, 6.1, 23)},
       {"loose hub", Tube(60, 0, 0, 6, 20, 20)},
       {"loose pin", Fuse(CylinderMm(60, 0, 2, 5.8, 18.5), CylinderMm(60, 0, 20, 9, 3))}});
}

GeneratedAssembly GenerateBearingPump(const fs::path& dir) {
  constexpr double kShaft = 16.0, kPress = 0.49, kBall = 3.0, kBallCircle = 18.0, kBearingZ = 60.0;
  constexpr double kGroove = kBall + 0.1;  // the races' grooves: 0.1 mm clearance round the balls
  constexpr int kBalls = 18;
  std::vector<NamedShape> parts = {
      {"Product 1.1.3.1", Tube(0, 0, 0, kShaft - kPress, 60, 25)},
      {"Rotor.Assembly 1.2.2", Cut(CylinderMm(0, 0, -10, kShaft, 110), {Torus(kBearingZ, kBallCircle, kGroove)})},
      {"outer ring", Cut(Tube(0, 0, kBearingZ - 5, kBallCircle + 2, 26, 10), {Torus(kBearingZ, kBallCircle, kGroove)})},
      {"housing tube", Tube(0, 0, 25, 40, 50, 45)},
      {"cover", Tube(0, 0, 70, 30 - kPress, 60, 10)},
      {"gland", Tube(0, 0, 70, kShaft + 1, 30, 15)}};
  for (int i = 0; i < kBalls; ++i) {
    const double a = 2 * std::numbers::pi * (i + 0.5) / kBalls;
    parts.push_back({"ball 1.1", BRepPrimAPI_MakeSphere(gp_Pnt(kBallCircle * std::cos(a),
                                                               kBallCircle * std::sin(a), kBearingZ),
                                                        kBall)
                                     .Shape()});
  }
  return WriteStepProduct(dir, "bearing pump", parts);
}

GeneratedAssembly GenerateMixedScaleMotor(const fs::path& dir) {
  // Along z: the housing's bore holds the stator; the shaft (through both caps' bores) carries
  // the rotor core; 8 cap screws (M4, 2 mm short of their holes' bottoms) hold each cap. On
  // the housing's +x face, a terminal box (5 mm walls, open towards +x) with 6 pins 1.2 mm
  // across standing in blind holes of its floor, and a lid held by 4 M2 screws.
  constexpr double kBore = 100, kHalf = 120, kLength = 400, kShaft = 20, kCapScrew = 2,
                   kLidScrew = 1, kPin = 0.6;
  constexpr int kCapScrews = 8;
  std::vector<std::pair<double, double>> screws;  // (x, y) of the cap screws
  for (int i = 0; i < kCapScrews; ++i) {
    const double a = std::numbers::pi / 4 * i + std::numbers::pi / 8;
    screws.emplace_back(110 * std::cos(a), 110 * std::sin(a));
  }
  std::vector<TopoDS_Shape> housing_cuts = {CylinderMm(0, 0, -1, kBore, kLength + 2)};
  std::vector<TopoDS_Shape> front_cap_cuts = {CylinderMm(0, 0, -21, kShaft, 22)};
  std::vector<TopoDS_Shape> back_cap_cuts = {CylinderMm(0, 0, kLength - 1, kShaft, 22)};
  for (const auto& [x, y] : screws) {
    housing_cuts.push_back(CylinderMm(x, y, -1, kCapScrew, 13));            // to z = 12
    housing_cuts.push_back(CylinderMm(x, y, kLength - 12, kCapScrew, 13));  // from 388
    front_cap_cuts.push_back(CylinderMm(x, y, -21, kCapScrew, 22));
    back_cap_cuts.push_back(CylinderMm(x, y, kLength - 1, kCapScrew, 22));
  }
  // The lid screws at the box's corners (y = +-37.5, z = 152.5 and 247.5), along x.
  const std::vector<std::pair<double, double>> lid_screws = {
      {-37.5, 152.5}, {37.5, 152.5}, {-37.5, 247.5}, {37.5, 247.5}};
  std::vector<TopoDS_Shape> box_cuts = {BoxMm(125, -35, 155, 181, 35, 245)};
  std::vector<TopoDS_Shape> lid_cuts;
  for (const auto& [y, z] : lid_screws) {
    box_cuts.push_back(CylinderAlong(gp_Pnt(172, y, z), gp::DX(), kLidScrew, 9));  // to x = 181
    lid_cuts.push_back(CylinderAlong(gp_Pnt(179, y, z), gp::DX(), kLidScrew, 8));
  }
  std::vector<std::pair<double, double>> pins;  // (y, z)
  for (int i = 0; i < 6; ++i) {
    pins.emplace_back(-20.0 + 8.0 * i, 200.0);
    box_cuts.push_back(CylinderAlong(gp_Pnt(122, pins.back().first, 200.0), gp::DX(), kPin, 4));
  }
  std::vector<NamedShape> parts = {
      {"motor housing", Cut(BoxMm(-kHalf, -kHalf, 0, kHalf, kHalf, kLength), housing_cuts)},
      {"stator", Tube(0, 0, 50, 60, kBore, 300)},
      {"rotor core", Tube(0, 0, 60, kShaft, 58, 280)},
      {"shaft", CylinderMm(0, 0, -60, kShaft, 520)},
      {"front cap", Cut(BoxMm(-kHalf, -kHalf, -20, kHalf, kHalf, 0), front_cap_cuts)},
      {"back cap", Cut(BoxMm(-kHalf, -kHalf, kLength, kHalf, kHalf, kLength + 20), back_cap_cuts)},
      {"terminal box", Cut(BoxMm(kHalf, -40, 150, 180, 40, 250), box_cuts)},
      {"box lid", Cut(BoxMm(180, -40, 150, 186, 40, 250), lid_cuts)}};
  // The front cap's screws (heads below it), then the back cap's (heads above).
  for (const double head_z : {-26.0, kLength + 20}) {
    const double shank_z = head_z < 0 ? -20.0 : kLength - 10;
    for (const auto& [x, y] : screws) {
      parts.push_back({"cap screw M4", Fuse(HexPrism(x, y, head_z, 7, 6),
                                            CylinderMm(x, y, shank_z, kCapScrew, 30))});
    }
  }
  for (const auto& [y, z] : lid_screws) {
    parts.push_back(
        {"lid screw M2", Fuse(CylinderAlong(gp_Pnt(186, y, z), gp::DX(), 2, 2),
                              CylinderAlong(gp_Pnt(174, y, z), gp::DX(), kLidScrew, 12))});
  }
  for (const auto& [y, z] : pins) {
    parts.push_back({"terminal pin", CylinderAlong(gp_Pnt(122, y, z), gp::DX(), kPin, 15)});
  }
  return WriteStepProduct(dir, "mixed scale motor", parts);
}

}  // namespace archimedes::datasets
