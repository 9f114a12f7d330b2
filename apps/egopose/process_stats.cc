#include "apps/egopose/process_stats.h"

#include <cstdio>
#include <cstring>

#if defined(_WIN32)
#include <windows.h>
#include <psapi.h>
#endif

namespace egp {

#if defined(_WIN32) && !(defined(WINAPI_FAMILY) && WINAPI_FAMILY == WINAPI_FAMILY_APP)
// The working set is Windows' resident set (K32GetProcessMemoryInfo lives in kernel32).
size_t peak_rss_bytes() {
  PROCESS_MEMORY_COUNTERS c{};
  return K32GetProcessMemoryInfo(GetCurrentProcess(), &c, sizeof(c)) ? c.PeakWorkingSetSize : 0;
}
size_t current_rss_bytes() {
  PROCESS_MEMORY_COUNTERS c{};
  return K32GetProcessMemoryInfo(GetCurrentProcess(), &c, sizeof(c)) ? c.WorkingSetSize : 0;
}
#else
namespace {

size_t read_status_kb(const char* key) {
#if defined(__linux__)
  std::FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  size_t kb = 0;
  const size_t key_len = std::strlen(key);
  while (std::fgets(line, sizeof(line), f)) {
    if (std::strncmp(line, key, key_len) == 0) {
      std::sscanf(line + key_len, " %zu", &kb);
      break;
    }
  }
  std::fclose(f);
  return kb;
#else
  (void)key;
  return 0;
#endif
}

}  // namespace

size_t peak_rss_bytes() { return read_status_kb("VmHWM:") * 1024; }
size_t current_rss_bytes() { return read_status_kb("VmRSS:") * 1024; }
#endif

}  // namespace egp
