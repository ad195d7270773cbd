#include "archimedes/core/memory.h"

#include <malloc.h>
#include <sys/resource.h>

#include <algorithm>

namespace archimedes {

unsigned long long BoundProcessMemory(unsigned long long bytes) {
  struct rlimit limit {};
  if (getrlimit(RLIMIT_DATA, &limit) != 0) return 0;
  if (limit.rlim_cur != RLIM_INFINITY && limit.rlim_cur <= bytes) return limit.rlim_cur;
  limit.rlim_cur = limit.rlim_max == RLIM_INFINITY ? bytes : std::min<rlim_t>(bytes, limit.rlim_max);
  return setrlimit(RLIMIT_DATA, &limit) == 0 ? limit.rlim_cur : 0;
}


void KeepFreedMemoryForReuse() {
  mallopt(M_MMAP_THRESHOLD, 256 << 20);
  mallopt(M_TRIM_THRESHOLD, 512 << 20);
}

}  // namespace archimedes
