#include "archimedes/model/assembly.h"

#include <algorithm>

namespace archimedes {

const char* InputFormatName(InputFormat format) {
  switch (format) {
    case InputFormat::kAssemblyFile: return "asm";
    case InputFormat::kStep: return "step";
    case InputFormat::kMeshDirectory: return "mesh-directory";
    case InputFormat::kAsap: return "asap";
    case InputFormat::kSingleMesh: return "mesh";
  }
  return "?";
}

double Assembly::tessellation_tolerance() const {
  double largest = 0.0;
  for (const Part& p : parts) largest = std::max(largest, p.deflection);
  return largest;
}

Bounds Assembly::bounds() const {
  Bounds b;
  for (const Part& p : parts) b.Extend(p.bounds);
  return b;
}

int Assembly::FindPart(const std::string& name) const {
  for (std::size_t i = 0; i < parts.size(); ++i) {
    if (parts[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

}  // namespace archimedes
