// ISA detection, the kernel tables and EGP_FORCE_ISA.
#include <cstdlib>
#include <cstring>
#include <vector>

#include "kernels/isa.h"
#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::Isa;
using kernels::KernelTable;

void check_complete(const KernelTable& t) {
  INFO("table " << std::string(t.name));
  CHECK((t.name != nullptr));
  CHECK((t.swish != nullptr));
  CHECK((t.sigmoid != nullptr));
  CHECK((t.add != nullptr));
  CHECK((t.channel_scale != nullptr));
  CHECK((t.global_average_pool != nullptr));
  CHECK((t.maxpool2d_zero != nullptr));
  CHECK((t.upsample2x_nearest != nullptr));
  CHECK((t.weighted_sum != nullptr));
}

TEST_CASE("isa: names round-trip and unknown names are rejected") {
  for (Isa isa : kernels::kAllIsas) {
    Isa parsed = Isa::kScalar;
    REQUIRE(kernels::parse_isa(kernels::isa_name(isa), &parsed));
    CHECK(parsed == isa);
  }
  Isa unused = Isa::kNeon;
  CHECK_FALSE(kernels::parse_isa("AVX2", &unused));
  CHECK_FALSE(kernels::parse_isa("", &unused));
  CHECK_FALSE(kernels::parse_isa(nullptr, &unused));
  CHECK(unused == Isa::kNeon);
}

TEST_CASE("isa: scalar is always available and the best ISA is available") {
  CHECK(kernels::isa_available(Isa::kScalar));
  CHECK(kernels::isa_available(kernels::detect_best_isa()));
  MESSAGE("best ISA on this machine: " << std::string(kernels::isa_name(kernels::detect_best_isa())));
#if defined(__aarch64__)
  CHECK(kernels::detect_best_isa() == Isa::kNeon);
  CHECK_FALSE(kernels::isa_available(Isa::kAvx2));
#elif defined(__x86_64__)
  CHECK_FALSE(kernels::isa_available(Isa::kNeon));
  if (kernels::isa_available(Isa::kAvx512)) CHECK(kernels::detect_best_isa() == Isa::kAvx512);
#endif
}

TEST_CASE("isa: kernel_table gives the requested ISA when available and scalar otherwise") {
  for (Isa isa : kernels::kAllIsas) {
    const KernelTable& t = kernels::kernel_table(isa);
    check_complete(t);
    if (kernels::isa_available(isa)) {
      CHECK(t.isa == isa);
      CHECK(std::strcmp(t.name, kernels::isa_name(isa)) == 0);
    } else {
      CHECK(t.isa == Isa::kScalar);
    }
  }
  const KernelTable& ref = kernels::reference_kernel_table();
  check_complete(ref);
  CHECK(std::strcmp(ref.name, "ref") == 0);
  CHECK((ref.swish == &kernels::swish_ref));
  CHECK(std::strcmp(kernels::kernel_table(Isa::kScalar).name, "scalar") == 0);
  // The tables are generated from one list of (op, ISA): each available ISA must have its own
  // build of every op, distinct from the reference's and from every other ISA's.
  std::vector<const KernelTable*> tables = {&ref};
  for (Isa isa : kernels::kAllIsas) {
    if (kernels::isa_available(isa)) tables.push_back(&kernels::kernel_table(isa));
  }
  for (size_t i = 0; i < tables.size(); ++i) {
    for (size_t j = i + 1; j < tables.size(); ++j) {
      INFO(tables[i]->name << " vs " << tables[j]->name);
      CHECK((tables[i]->swish != tables[j]->swish));
      CHECK((tables[i]->add != tables[j]->add));
      CHECK((tables[i]->weighted_sum != tables[j]->weighted_sum));
      CHECK((tables[i]->strided_copy != tables[j]->strided_copy));
    }
  }
}

// Also run by ctest with EGP_FORCE_ISA=scalar|avx2|avx512|neon|bogus (tests/kernels/CMakeLists.txt).
TEST_CASE("isa: best_kernel_table honours EGP_FORCE_ISA") {
  const char* forced_name = std::getenv("EGP_FORCE_ISA");
  Isa expected = kernels::detect_best_isa();
  Isa forced = Isa::kScalar;
  if (kernels::parse_isa(forced_name, &forced) && kernels::isa_available(forced)) expected = forced;
  INFO("EGP_FORCE_ISA=" << std::string(forced_name ? forced_name : "(unset)"));
  const KernelTable& best = kernels::best_kernel_table();
  check_complete(best);
  CHECK(best.isa == expected);
  CHECK(&kernels::best_kernel_table() == &best);  // chosen once
  // Whatever was chosen must work.
  float x[3] = {-1.0f, 0.0f, 1.0f};
  float y[3] = {};
  best.swish(x, y, 0, 3);
  CHECK(y[1] == 0.0f);
  CHECK(y[2] == doctest::Approx(0.7310585786).epsilon(1e-6));
}

}  // namespace
}  // namespace egp::test
