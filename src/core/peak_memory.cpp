#include "core/peak_memory.h"

#include <sys/resource.h>

namespace pm {

size_t peakMemoryBytes() {
    rusage usage{};
    if (getrusage(RUSAGE_SELF, &usage) != 0) return 0;
    return static_cast<size_t>(usage.ru_maxrss) * 1024;
}

}  // namespace pm
