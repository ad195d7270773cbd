// Shared by the generators that write STEP files. Private to datasets.
#pragma once

#include <TDocStd_Document.hxx>
#include <TopoDS_Shape.hxx>

#include <filesystem>

#include <mutex>
#include <string>
#include <utility>
#include <vector>

#include "archimedes/datasets/generators.h"

namespace archimedes::datasets {

// OpenCASCADE's STEP translator keeps its settings in process-wide statics.
std::mutex& StepWriterMutex();

// Initialises the STEP translator (its settings exist only after that) and removes
// OpenCASCADE's default printer so translation does not write to stdout.
void PrepareStepTranslator();

// A cylinder along +z from (x, y, z0), in OpenCASCADE's millimetres.
TopoDS_Shape CylinderMm(double x, double y, double z0, double radius, double height);

// Writes an XDE document (geometry in millimetres) as a STEP file in `unit` ("MM", "M",
// "INCH") with product names, then closes the document. The caller holds StepWriterMutex()
// and has called PrepareStepTranslator(). Throws std::runtime_error if writing fails.
void WriteStepDocument(const Handle(TDocStd_Document)& doc, const std::filesystem::path& path,
                       const char* unit);

// DIR/PRODUCT.stp (millimetres): one XDE product named PRODUCT of the named parts, each in
// place (identity placements), with the instance names the loader gives them.
using NamedShape = std::pair<std::string, TopoDS_Shape>;
GeneratedAssembly WriteStepProduct(const std::filesystem::path& dir, const std::string& product,
                                   const std::vector<NamedShape>& parts);

// The box between two corners, in millimetres.
TopoDS_Shape BoxMm(double x0, double y0, double z0, double x1, double y1, double z1);

// a and b as one solid; throws std::runtime_error if the boolean fails.
TopoDS_Shape Fuse(const TopoDS_Shape& a, const TopoDS_Shape& b);

// body minus every tool; throws std::runtime_error if the boolean fails.
TopoDS_Shape Cut(const TopoDS_Shape& body, const std::vector<TopoDS_Shape>& tools);

}  // namespace archimedes::datasets
