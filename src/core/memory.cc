#include "archimedes/core/memory.h"

#include <malloc.h>

namespace archimedes {

void KeepFreedMemoryForReuse() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace archimedes
