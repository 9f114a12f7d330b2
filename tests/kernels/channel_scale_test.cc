// channel_scale (SE gate): every available ISA against channel_scale_ref. Exact (one multiply).
#include <limits>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::KernelTable;

TEST_CASE("channel_scale: every ISA matches the reference for every edge channel count") {
  auto rng = make_rng(301);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (int c : edge_channels()) {
      for (size_t pixels : {size_t{1}, size_t{2}, size_t{7}, size_t{64}}) {
        INFO("c " << c << " pixels " << pixels);
        const size_t n = pixels * static_cast<size_t>(c);
        const std::vector<float> x = random_floats(rng, n);
        const std::vector<float> s = random_floats(rng, static_cast<size_t>(c), 0.0f, 1.0f);
        GuardedBuffer gx(x), gs(s), out(n);
        t->channel_scale(gx.data(), gs.data(), out.data(), c, 0, pixels);
        std::vector<float> want(n);
        kernels::channel_scale_ref(x.data(), s.data(), want.data(), c, 0, pixels);
        expect_close(out.data(), want.data(), n, kExact, "channel_scale");
      }
    }
  }
}

TEST_CASE("channel_scale: pixel ranges write only their pixels and stitch to the full call") {
  auto rng = make_rng(302);
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    for (int c : {1, 3, 16, 17, 96, 240}) {
      const size_t pixels = 33;
      const size_t n = pixels * static_cast<size_t>(c);
      const std::vector<float> x = random_floats(rng, n);
      const std::vector<float> s = random_floats(rng, static_cast<size_t>(c));
      GuardedBuffer gx(x), gs(s), part(n), stitched(n), inplace(x);
      const size_t begin = static_cast<size_t>(random_int(rng, 0, 32));
      const size_t end = static_cast<size_t>(random_int(rng, static_cast<int>(begin), 33));
      t->channel_scale(gx.data(), gs.data(), part.data(), c, begin, end);
      std::vector<float> want(n, GuardedBuffer::kSentinel);
      kernels::channel_scale_ref(x.data(), s.data(), want.data(), c, begin, end);
      expect_close(part.to_vector(), want, kExact, "channel_scale sub-range");
      kernels::channel_scale_ref(x.data(), s.data(), want.data(), c, 0, pixels);
      for_random_ranges(rng, pixels, [&](size_t b, size_t e) {
        t->channel_scale(gx.data(), gs.data(), stitched.data(), c, b, e);
      });
      expect_close(stitched.to_vector(), want, kExact, "channel_scale stitched");
      t->channel_scale(inplace.data(), gs.data(), inplace.data(), c, 0, pixels);
      expect_close(inplace.to_vector(), want, kExact, "channel_scale in place");
    }
  }
}

TEST_CASE("channel_scale: special values") {
  const float inf = std::numeric_limits<float>::infinity();
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const std::vector<float> x = {nan, 1.0f, inf, 0.0f, -inf, 2.0f, 3e38f, -0.0f, 1.0f};
  const std::vector<float> s = {1.0f, nan, 0.0f, inf, -1.0f, 0.5f, 10.0f, 1.0f, 1e-45f};
  for (const KernelTable* t : available_tables()) {
    INFO("isa " << std::string(t->name));
    GuardedBuffer gx(x), gs(s), out(x.size());
    t->channel_scale(gx.data(), gs.data(), out.data(), static_cast<int>(x.size()), 0, 1);
    std::vector<float> want(x.size());
    kernels::channel_scale_ref(x.data(), s.data(), want.data(), static_cast<int>(x.size()), 0, 1);
    expect_close(out.data(), want.data(), x.size(), kExact, "channel_scale special");
    CHECK(std::isnan(out[0]));
    CHECK(std::isnan(out[1]));
    CHECK(std::isnan(out[2]));  // inf * 0
    CHECK(out[4] == inf);
    CHECK(out[6] == inf);
  }
}

}  // namespace
}  // namespace egp::test
