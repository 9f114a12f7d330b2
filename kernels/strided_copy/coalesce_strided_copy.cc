// Shape rewriting for strided_copy (plain code, compiled once).
#include "kernels/strided_copy/strided_copy.h"

namespace egp::kernels {

void coalesce_strided_copy(StridedCopyParams* p) {
  StridedCopyParams out;
  out.rank = 0;
  for (int d = 0; d < p->rank; ++d) {
    if (p->dims[d] == 1) continue;
    if (out.rank > 0) {
      const int o = out.rank - 1;
      // Dimension o continues into d when stepping o once equals stepping d dims[d] times.
      if (out.src_strides[o] == p->src_strides[d] * p->dims[d] && out.dst_strides[o] == p->dst_strides[d] * p->dims[d]) {
        out.dims[o] *= p->dims[d];
        out.src_strides[o] = p->src_strides[d];
        out.dst_strides[o] = p->dst_strides[d];
        continue;
      }
    }
    out.dims[out.rank] = p->dims[d];
    out.src_strides[out.rank] = p->src_strides[d];
    out.dst_strides[out.rank] = p->dst_strides[d];
    ++out.rank;
  }
  if (out.rank == 0) {  // a single element
    out.rank = 1;
    out.dims[0] = 1;
    out.src_strides[0] = 1;
    out.dst_strides[0] = 1;
  }
  *p = out;
}

}  // namespace egp::kernels
