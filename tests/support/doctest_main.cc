// The one doctest main shared by every test binary. The seed is printed up front so any failure can be replayed, except
// when doctest only lists the test cases: doctest_discover_tests parses that listing from stdout,
// and an extra line would become a bogus (always passing) ctest entry.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstring>

#include "tests/support/test_random.h"

int main(int argc, char** argv) {
  bool listing = false;
  for (int i = 1; i < argc; ++i) {
    if (std::strstr(argv[i], "list") != nullptr || std::strncmp(argv[i], "-l", 2) == 0) listing = true;
  }
  if (!listing) (void)egp::test::test_seed();
  doctest::Context context(argc, argv);
  return context.run();
}
