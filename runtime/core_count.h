// How many cores inference may use: the CPUs this process is allowed to run on (its affinity
// mask, not the machine's total), and of those only the fastest ones where the kernel reports
// per-CPU capacities (big.LITTLE: a little core would hold back every parallel op it shares).
#pragma once

namespace egp {

// At least 1. Computed once; thread-safe.
int available_cores();

}  // namespace egp
