#include "runtime/core_count.h"

#include <algorithm>
#include <thread>

#if defined(__linux__)
#include <sched.h>

#include <fstream>
#include <string>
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
#else
int count_cores() { return static_cast<int>(std::thread::hardware_concurrency()); }
#endif

}  // namespace

int available_cores() {
  static const int cores = std::max(1, count_cores());
  return cores;
}

}  // namespace egp
