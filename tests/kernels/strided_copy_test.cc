// strided_copy: the reference against hand-written cases, then every ISA table (all share the
// scalar twin) and the coalesced form against the reference on random transposes, slices
// (negative steps too), broadcasts and concat-style destinations. Exact (a copy).
#include <algorithm>
#include <numeric>

#include "kernels/kernel_table.h"
#include "tests/kernels/kernel_test_util.h"

namespace egp::test {
namespace {

using kernels::StridedCopyParams;

StridedCopyParams params_of(const std::vector<int64_t>& dims, const std::vector<int64_t>& src,
                            const std::vector<int64_t>& dst) {
  StridedCopyParams p;
  p.rank = static_cast<int>(dims.size());
  for (int d = 0; d < p.rank; ++d) {
    p.dims[d] = dims[d];
    p.src_strides[d] = src[d];
    p.dst_strides[d] = dst[d];
  }
  return p;
}

std::vector<int64_t> row_major(const std::vector<int64_t>& dims) {
  std::vector<int64_t> s(dims.size(), 1);
  for (size_t d = dims.size(); d-- > 1;) s[d - 1] = s[d] * dims[d];
  return s;
}

TEST_CASE("strided_copy: the reference transposes, slices and broadcasts as written out by hand") {
  const std::vector<float> x = {0, 1, 2, 3, 4, 5};  // [2,3]
  std::vector<float> y(6, -1.0f);
  kernels::strided_copy_ref(params_of({3, 2}, {1, 3}, {2, 1}), x.data(), y.data(), 0, 3);  // transpose
  CHECK(y == std::vector<float>{0, 3, 1, 4, 2, 5});
  std::vector<float> r(3, -1.0f);
  kernels::strided_copy_ref(params_of({3}, {-2}, {1}), x.data() + 4, r.data(), 0, 3);  // x.flat[4::-2]
  CHECK(r == std::vector<float>{4, 2, 0});
  std::vector<float> b(6, -1.0f);
  kernels::strided_copy_ref(params_of({2, 3}, {1, 0}, {3, 1}), x.data(), b.data(), 0, 2);  // expand [2,1]->[2,3]
  CHECK(b == std::vector<float>{0, 0, 0, 1, 1, 1});
}

// A random source tensor, a random permutation of it, random slicing (step +-1..3) and maybe a
// broadcast dimension, written into a random slab of a wider destination (as a concat input).
struct RandomCase {
  StridedCopyParams params;
  int64_t src_offset = 0, dst_offset = 0;
  size_t src_size = 0, dst_size = 0;
};

RandomCase random_case(std::mt19937_64& rng) {
  RandomCase c;
  const int rank = random_int(rng, 1, kernels::kMaxCopyRank);
  std::vector<int64_t> src_dims(rank);
  for (auto& d : src_dims) d = random_int(rng, 1, rank <= 2 ? 70 : 6);
  const std::vector<int64_t> src_strides = row_major(src_dims);
  std::vector<int> perm(rank);
  std::iota(perm.begin(), perm.end(), 0);
  std::shuffle(perm.begin(), perm.end(), rng);
  std::vector<int64_t> dims(rank), sstr(rank);
  int64_t offset = 0;
  for (int d = 0; d < rank; ++d) {
    const int a = perm[d];
    const int64_t n = src_dims[a];
    const int step = random_int(rng, 1, 3) * (random_int(rng, 0, 3) == 0 ? -1 : 1);
    const bool broadcast = n == 1 && random_int(rng, 0, 1) == 1;
    if (broadcast) {
      dims[d] = random_int(rng, 1, 5);
      sstr[d] = 0;
      continue;
    }
    const int64_t count = (n - 1) / std::abs(step) + 1;
    dims[d] = count;
    sstr[d] = step * src_strides[a];
    if (step < 0) offset += (n - 1) * src_strides[a];
  }
  // Destination: row-major dims with the outermost (or a random) axis widened, as one concat input.
  std::vector<int64_t> dst_dims = dims;
  const int axis = random_int(rng, 0, rank - 1);
  const int64_t before = random_int(rng, 0, 3), after = random_int(rng, 0, 3);
  dst_dims[axis] += before + after;
  const std::vector<int64_t> dstr = row_major(dst_dims);
  c.params = params_of(dims, sstr, dstr);
  c.src_offset = offset;
  c.dst_offset = before * dstr[axis];
  c.src_size = static_cast<size_t>(std::accumulate(src_dims.begin(), src_dims.end(), int64_t{1}, std::multiplies<>()));
  c.dst_size = static_cast<size_t>(std::accumulate(dst_dims.begin(), dst_dims.end(), int64_t{1}, std::multiplies<>()));
  return c;
}

TEST_CASE("strided_copy: every ISA and the coalesced form match the reference on random cases") {
  auto rng = make_rng(1701);
  for (int iteration = 0; iteration < 400; ++iteration) {
    const RandomCase c = random_case(rng);
    CAPTURE(iteration);
    CAPTURE(c.params.rank);
    const std::vector<float> x = random_floats(rng, c.src_size);
    std::vector<float> want(c.dst_size, GuardedBuffer::kSentinel);
    kernels::strided_copy_ref(c.params, x.data() + c.src_offset, want.data() + c.dst_offset, 0, c.params.dims[0]);
    StridedCopyParams coalesced = c.params;
    kernels::coalesce_strided_copy(&coalesced);
    CHECK(coalesced.rank <= c.params.rank);
    for (const kernels::KernelTable* t : available_tables()) {
      INFO("isa " << std::string(t->name));
      const StridedCopyParams* variants[] = {&c.params, &coalesced};
      for (const StridedCopyParams* p : variants) {
        GuardedBuffer in(x), out(c.dst_size);
        for_random_ranges(rng, static_cast<size_t>(p->dims[0]), [&](size_t b, size_t e) {
          t->strided_copy(*p, in.data() + c.src_offset, out.data() + c.dst_offset, static_cast<int64_t>(b),
                          static_cast<int64_t>(e));
        });
        expect_close(out.to_vector(), want, kExact, p == &coalesced ? "coalesced" : "as given");
      }
    }
  }
}

TEST_CASE("f16: strided copy of halves matches the float copy's pattern, bit for bit") {
  // The float reference on the same index pattern says where each half must land; halves
  // with random bits (NaN and infinity patterns included) must arrive unchanged, and nothing
  // outside the copied elements may change.
  auto rng = make_rng(1702);
  const kernels::HalfKernelTable* tables[] = {&kernels::half_reference_kernel_table(), &kernels::best_half_kernel_table()};
  constexpr uint16_t kUntouched = 0xBEEF;
  for (int iteration = 0; iteration < 300; ++iteration) {
    RandomCase c = random_case(rng);
    if (iteration % 10 == 0) {  // now and then a transpose large enough for the tiled path
      const int64_t rows = random_int(rng, 33, 70), cols = random_int(rng, 33, 70);
      c.params = params_of({rows, cols}, {1, rows}, {cols, 1});
      c.src_offset = c.dst_offset = 0;
      c.src_size = c.dst_size = static_cast<size_t>(rows * cols);
    }
    CAPTURE(iteration);
    CAPTURE(c.params.rank);
    std::vector<uint16_t> x(c.src_size);
    for (uint16_t& h : x) h = static_cast<uint16_t>(rng());
    std::vector<float> index_of(c.src_size), landed(c.dst_size, -1.0f);
    std::iota(index_of.begin(), index_of.end(), 0.0f);
    kernels::strided_copy_ref(c.params, index_of.data() + c.src_offset, landed.data() + c.dst_offset, 0, c.params.dims[0]);
    std::vector<uint16_t> want(c.dst_size, kUntouched);
    for (size_t i = 0; i < c.dst_size; ++i)
      if (landed[i] >= 0.0f) want[i] = x[static_cast<size_t>(landed[i])];
    for (const kernels::HalfKernelTable* t : tables) {
      INFO("table " << std::string(t->name));
      std::vector<uint16_t> out(c.dst_size, kUntouched);
      for_random_ranges(rng, static_cast<size_t>(c.params.dims[0]), [&](size_t b, size_t e) {
        t->strided_copy(c.params, x.data() + c.src_offset, out.data() + c.dst_offset, static_cast<int64_t>(b),
                        static_cast<int64_t>(e));
      });
      CHECK(out == want);
    }
  }
}

TEST_CASE("strided_copy: large 2-D and 4-D transposes take the tiled path and stay exact") {
  auto rng = make_rng(1702);
  // [1,C,H,W] NCHW -> NHWC and back, sizes around the tile edge.
  for (int64_t c : {31, 32, 33, 64, 100}) {
    for (int64_t hw : {1, 31, 33, 64}) {
      CAPTURE(c);
      CAPTURE(hw);
      const std::vector<float> x = random_floats(rng, static_cast<size_t>(c * hw));
      for (bool to_nhwc : {true, false}) {
        const StridedCopyParams p = to_nhwc ? params_of({hw, c}, {1, hw}, {c, 1}) : params_of({c, hw}, {1, c}, {hw, 1});
        std::vector<float> want(x.size());
        kernels::strided_copy_ref(p, x.data(), want.data(), 0, p.dims[0]);
        for (const kernels::KernelTable* t : available_tables()) {
          GuardedBuffer in(x), out(x.size());
          t->strided_copy(p, in.data(), out.data(), 0, p.dims[0]);
          expect_close(out.to_vector(), want, kExact, t->name);
        }
      }
    }
  }
}

}  // namespace
}  // namespace egp::test
