#include "runtime/core_count.h"

#include <algorithm>
#include <thread>

#if defined(__linux__)
#include <sched.h>

#include <fstream>
#include <string>
#include <vector>
#elif defined(_WIN32)
#include <windows.h>

#include <cstddef>
#include <cstring>
#include <vector>
#endif

namespace egp {
namespace {

#if defined(__linux__)
// cpu_capacity is 1024 for the biggest cores and less for the others; absent on symmetric machines.
int capacity_of(int cpu) {
  std::ifstream f("/sys/devices/system/cpu/cpu" + std::to_string(cpu) + "/cpu_capacity");
  int capacity = -1;
  if (!(f >> capacity)) return -1;
  return capacity;
}

int count_cores() {
  cpu_set_t set;
  CPU_ZERO(&set);
  if (sched_getaffinity(0, sizeof set, &set) != 0) return static_cast<int>(std::thread::hardware_concurrency());
  std::vector<int> capacities;
  for (int cpu = 0; cpu < CPU_SETSIZE; ++cpu)
    if (CPU_ISSET(cpu, &set)) capacities.push_back(capacity_of(cpu));
  const int best = capacities.empty() ? -1 : *std::max_element(capacities.begin(), capacities.end());
  if (best <= 0) return static_cast<int>(capacities.size());
  return static_cast<int>(std::count(capacities.begin(), capacities.end(), best));
}
#elif defined(_WIN32)
// EfficiencyClass is the byte after Flags; mingw's winnt.h (zig's) still calls it Reserved[0].
static_assert(offsetof(PROCESSOR_RELATIONSHIP, GroupCount) == 22, "PROCESSOR_RELATIONSHIP layout");
int efficiency_class(const PROCESSOR_RELATIONSHIP& core) {
  return reinterpret_cast<const BYTE*>(&core)[offsetof(PROCESSOR_RELATIONSHIP, Flags) + 1];
}

int count_cores() {
  const int fallback = static_cast<int>(std::thread::hardware_concurrency());
  DWORD bytes = 0;
  if (GetLogicalProcessorInformationEx(RelationProcessorCore, nullptr, &bytes) || GetLastError() != ERROR_INSUFFICIENT_BUFFER)
    return fallback;
  std::vector<unsigned char> buffer(bytes);
  if (!GetLogicalProcessorInformationEx(RelationProcessorCore,
                                        reinterpret_cast<SYSTEM_LOGICAL_PROCESSOR_INFORMATION_EX*>(buffer.data()), &bytes))
    return fallback;
  const int fastest = fastest_class_processors(buffer.data(), bytes);
  return fastest > 0 ? fastest : fallback;
}
#else
int count_cores() { return static_cast<int>(std::thread::hardware_concurrency()); }
#endif

}  // namespace

#if defined(_WIN32)
int fastest_class_processors(const unsigned char* entries, unsigned long bytes) {
  int best_class = -1, best_count = 0;
  // Entries are as long as their Size says (a core's 48 bytes, less than the whole union).
  constexpr unsigned long kCoreEntryBytes =
      offsetof(SYSTEM_LOGICAL_PROCESSOR_INFORMATION_EX, Processor) + sizeof(PROCESSOR_RELATIONSHIP);
  for (unsigned long at = 0; bytes - at >= kCoreEntryBytes;) {
    SYSTEM_LOGICAL_PROCESSOR_INFORMATION_EX info;
    std::memcpy(&info, entries + at, kCoreEntryBytes);  // entries need not be aligned
    if (info.Size < kCoreEntryBytes || info.Size > bytes - at) break;
    at += info.Size;
    if (info.Relationship != RelationProcessorCore) continue;
    int logical = 0;
    for (KAFFINITY m = info.Processor.GroupMask[0].Mask; m; m &= m - 1) ++logical;  // group 0: ours
    const int cls = efficiency_class(info.Processor);
    if (cls > best_class) {
      best_class = cls;
      best_count = 0;
    }
    if (cls == best_class) best_count += logical;
  }
  return best_count;
}
#endif

int available_cores() {
  static const int cores = std::max(1, count_cores());
  return cores;
}

}  // namespace egp
