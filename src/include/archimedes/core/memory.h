// Process-wide allocator settings for the planner's executables.
#pragma once

namespace archimedes {

// The stages allocate and free large per-item buffers (depth images, contact samples, HDF5
// write buffers): keep freed memory for reuse instead of returning it to the kernel and
// faulting it in again. Called once, first thing in main.
void KeepFreedMemoryForReuse();

}  // namespace archimedes
