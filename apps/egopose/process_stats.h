// What the OS says about this process, for benchmarks.
#pragma once

#include <cstddef>

namespace egp {

// Peak resident set size so far (VmHWM on Linux, the peak working set on Windows); 0 where the
// OS does not tell.
size_t peak_rss_bytes();
// Current resident set size; 0 where unknown.
size_t current_rss_bytes();

}  // namespace egp
