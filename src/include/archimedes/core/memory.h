// Process-wide allocator settings for the planner's executables.
#pragma once

namespace archimedes {

// The stages allocate and free large per-item buffers (depth images, contact samples, HDF5
// write buffers): keep freed memory for reuse instead of returning it to the kernel and
// faulting it in again. Called once, first thing in main.
void KeepFreedMemoryForReuse();

// Bounds the process's data (heap and private writable mappings, RLIMIT_DATA) to `bytes`, or
// leaves a lower limit already set; past it allocations fail (std::bad_alloc) instead of the
// machine swapping. Returns the bound in force (0: none could be set).
unsigned long long BoundProcessMemory(unsigned long long bytes);

}  // namespace archimedes
