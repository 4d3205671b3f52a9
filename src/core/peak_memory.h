// Memory the process has used (Stats::peakMemoryBytes) and memory the machine can still give.
#pragma once

#include <cstddef>

namespace pm {

/// Peak resident set size of this process so far, in bytes (getrusage ru_maxrss, which Linux
/// reports in KiB); 0 if the system cannot tell.
size_t peakMemoryBytes();

/// Memory the machine can give this process now without swapping, in bytes: MemAvailable of
/// /proc/meminfo, else the physical memory; 0 if the system cannot tell.
size_t availableMemoryBytes();

}  // namespace pm
