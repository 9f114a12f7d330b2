// A counting replacement of every form of the global operator new/delete, for the tests that
// prove a hot path allocates nothing. Link counting_allocator.cc into that test binary only.
#pragma once

#include <cstdint>

namespace egp::test {

// Allocations through operator new since the process started: all threads, and this thread.
uint64_t allocation_count();
uint64_t thread_allocation_count();

}  // namespace egp::test
