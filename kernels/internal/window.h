// Clipping of a pooling window against the input, shared by the optimized pooling twins.
// `static inline` for the same reason as the math headers (included by ISA-flagged files).
#pragma once

namespace egp::kernels::internal {

// The part of [start, start + kernel) that lies inside [0, size).
struct WindowSpan {
  int begin;    // first input index inside
  int count;    // number of input indices inside (0 if none)
  bool padded;  // some of the window lies outside (those cells are zeros)
};

static inline WindowSpan clip_window(int start, int kernel, int size) {
  const int lo = start < 0 ? -start : 0;
  const int hi = start + kernel > size ? size - start : kernel;
  WindowSpan span;
  span.begin = start + lo;
  span.count = hi > lo ? hi - lo : 0;
  span.padded = lo > 0 || hi < kernel;
  return span;
}

}  // namespace egp::kernels::internal
