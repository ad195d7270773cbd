// Base64 (RFC 4648, with padding): binary data inside text files (the report's meshes, a
// glTF's embedded buffer).
#pragma once

#include <cstddef>
#include <string>

namespace archimedes {

std::string Base64(const void* data, std::size_t size);

}  // namespace archimedes
