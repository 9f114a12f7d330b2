// The one doctest main shared by every test binary. The seed is printed up front so any failure can be replayed, except
// when doctest only lists the test cases: doctest_discover_tests parses that listing from stdout,
// and an extra line would become a bogus (always passing) ctest entry.
//
// A run whose filters select no test case fails: a ctest entry whose name no longer matches a
// case (a renamed case, or a name ctest split at a ';') would otherwise pass having run nothing.
#define DOCTEST_CONFIG_IMPLEMENT
#include <doctest/doctest.h>

#include <cstdio>
#include <cstring>

#include "tests/support/test_random.h"

namespace {

// Counts the test cases that actually started (doctest's own count includes filtered-out ones).
unsigned g_cases_started = 0;

struct CaseCounter : doctest::IReporter {
  explicit CaseCounter(const doctest::ContextOptions&) {}
  void report_query(const doctest::QueryData&) override {}
  void test_run_start() override {}
  void test_run_end(const doctest::TestRunStats&) override {}
  void test_case_start(const doctest::TestCaseData&) override { ++g_cases_started; }
  void test_case_reenter(const doctest::TestCaseData&) override {}
  void test_case_end(const doctest::CurrentTestCaseStats&) override {}
  void test_case_exception(const doctest::TestCaseException&) override {}
  void subcase_start(const doctest::SubcaseSignature&) override {}
  void subcase_end() override {}
  void log_assert(const doctest::AssertData&) override {}
  void log_message(const doctest::MessageData&) override {}
  void test_case_skipped(const doctest::TestCaseData&) override {}
};

REGISTER_LISTENER("egp_case_counter", 1, CaseCounter);

bool is_query(int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const char* a = argv[i];
    if (std::strstr(a, "list") != nullptr || std::strncmp(a, "-l", 2) == 0 || std::strstr(a, "help") != nullptr ||
        std::strcmp(a, "-h") == 0 || std::strstr(a, "version") != nullptr || std::strstr(a, "count") != nullptr)
      return true;
  }
  return false;
}

}  // namespace

int main(int argc, char** argv) {
  const bool query = is_query(argc, argv);
  if (!query) (void)egp::test::test_seed();
  doctest::Context context(argc, argv);
  const int failures = context.run();
  if (context.shouldExit() || query) return failures;
  if (g_cases_started == 0) {
    std::fprintf(stderr, "[egp] no test case matched the filters: this run tested nothing\n");
    return failures != 0 ? failures : 1;
  }
  return failures;
}
