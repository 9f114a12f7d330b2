#include "kernels/strided_copy/strided_copy.h"

namespace egp::kernels {

namespace {

template <typename Element>
void copy_each(const StridedCopyParams& params, const Element* src, Element* dst, int64_t begin, int64_t end) {
  // Every element on its own: decompose the flat index of the inner dimensions.
  int64_t inner = 1;
  for (int d = 1; d < params.rank; ++d) inner *= params.dims[d];
  for (int64_t outer = begin; outer < end; ++outer) {
    for (int64_t flat = 0; flat < inner; ++flat) {
      int64_t rest = flat, s = outer * params.src_strides[0], t = outer * params.dst_strides[0];
      for (int d = params.rank - 1; d >= 1; --d) {
        const int64_t i = rest % params.dims[d];
        rest /= params.dims[d];
        s += i * params.src_strides[d];
        t += i * params.dst_strides[d];
      }
      dst[t] = src[s];
    }
  }
}

}  // namespace

void strided_copy_ref(const StridedCopyParams& params, const float* src, float* dst, int64_t begin, int64_t end) {
  copy_each(params, src, dst, begin, end);
}

void strided_copy_ref_f16(const StridedCopyParams& params, const uint16_t* src, uint16_t* dst, int64_t begin,
                          int64_t end) {
  copy_each(params, src, dst, begin, end);
}

}  // namespace egp::kernels
