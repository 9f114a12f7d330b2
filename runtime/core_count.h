// How many cores inference may use: the CPUs this process is allowed to run on (its affinity
// mask, not the machine's total), and of those only the fastest ones where the kernel reports
// per-CPU capacities (big.LITTLE: a little core would hold back every parallel op it shares) or
// efficiency classes (Windows).
#pragma once

namespace egp {

// At least 1. Computed once; thread-safe.
int available_cores();

#if defined(_WIN32)
// Windows ranks cores by EfficiencyClass (higher is faster; the HoloLens 2's Snapdragon 850 has
// four A75 above four A55). The logical processors in processor group 0 of the fastest class,
// from GetLogicalProcessorInformationEx(RelationProcessorCore) entries; 0 when there are none.
// Allowed in UWP app containers.
int fastest_class_processors(const unsigned char* entries, unsigned long bytes);
#endif

}  // namespace egp
