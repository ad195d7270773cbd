#include "archimedes/model/assembly.h"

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
