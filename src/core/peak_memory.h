// The process's peak resident memory, for Stats::peakMemoryBytes.
#pragma once

#include <cstddef>

namespace pm {

/// Peak resident set size of this process so far, in bytes (getrusage ru_maxrss, which Linux
/// reports in KiB); 0 if the system cannot tell.
size_t peakMemoryBytes();

}  // namespace pm
