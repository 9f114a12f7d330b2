// Global average pool, written once over the SIMD vocabulary. Channels are walked in slices of
// kPoolVectors vectors, then one, then a partial one; each slice makes one pass over the pixels. Each
// block of kPixelBlock pixels is summed into two partial sums (even / odd pixels) and the block
// sums are added to the total with Kahan compensation, so the error does not grow with h * w.
// Sums are Acc (float; fp32 for the fp16 build, whose halves would lose the small terms).
#include "kernels/global_average_pool/global_average_pool.h"
#include "kernels/simd/simd.h"

namespace egp::kernels {
namespace {

using namespace simd;

constexpr size_t kPixelBlock = 64;  // pixels summed in plain float before the compensated add

template <int kVecs, bool kPartial>
inline Acc load_acc(const Elem* p, int v, Tail t) {
  return widen(kPartial ? load(p, t) : load(p + kWidth * static_cast<size_t>(v)));
}

// Means of kVecs vectors of channels at x (one partial vector when kPartial).
template <int kVecs, bool kPartial = false>
void pool_slice(const Elem* x, size_t pixels, size_t c_count, Elem* out, Tail t = tail(0)) {
  Acc total[kVecs], comp[kVecs];
  for (int v = 0; v < kVecs; ++v) total[v] = comp[v] = widen(zero());
  const Elem* xp = x;
  for (size_t p0 = 0; p0 < pixels; p0 += kPixelBlock) {
    const size_t p_end = p0 + kPixelBlock < pixels ? p0 + kPixelBlock : pixels;
    Acc even[kVecs], odd[kVecs];
    for (int v = 0; v < kVecs; ++v) even[v] = odd[v] = widen(zero());
    size_t p = p0;
    for (; p + 2 <= p_end; p += 2, xp += 2 * c_count) {
      for (int v = 0; v < kVecs; ++v) {
        even[v] = add(even[v], load_acc<kVecs, kPartial>(xp, v, t));
        odd[v] = add(odd[v], load_acc<kVecs, kPartial>(xp + c_count, v, t));
      }
    }
    if (p < p_end) {
      for (int v = 0; v < kVecs; ++v) even[v] = add(even[v], load_acc<kVecs, kPartial>(xp, v, t));
      xp += c_count;
    }
    for (int v = 0; v < kVecs; ++v) {
      const Acc y = sub(add(even[v], odd[v]), comp[v]);
      const Acc sum = add(total[v], y);
      comp[v] = sub(sub(sum, total[v]), y);
      total[v] = sum;
    }
  }
  for (int v = 0; v < kVecs; ++v) {
    const Vec mean = mean_of(total[v], static_cast<float>(pixels));
    if (kPartial) {
      store(out, mean, t);
    } else {
      store(out + kWidth * static_cast<size_t>(v), mean);
    }
  }
}

}  // namespace

void EGP_KERNEL(global_average_pool)(const Elem* x, size_t pixels, int channels, Elem* out, int channel_begin,
                                 int channel_end) {
  const size_t c_count = static_cast<size_t>(channels);
  size_t c = static_cast<size_t>(channel_begin);
  const size_t c_end = static_cast<size_t>(channel_end);
  for (; c + kPoolVectors * kWidth <= c_end; c += kPoolVectors * kWidth) {
    pool_slice<kPoolVectors>(x + c, pixels, c_count, out + c);
  }
  for (; c + kWidth <= c_end; c += kWidth) pool_slice<1>(x + c, pixels, c_count, out + c);
  if (c < c_end) pool_slice<1, true>(x + c, pixels, c_count, out + c, tail(c_end - c));
}

}  // namespace egp::kernels
