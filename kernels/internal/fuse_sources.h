// Where each weighted_sum input reads for one output pixel, shared by the optimized twins:
// identity and upsample read one cell, the pool reads the in-bounds part of its 3x3 window.
// `static inline` for the same reason as the math headers (included by ISA-flagged files).
#pragma once

#include <cstddef>

#include "kernels/simd/exp_constants.h"
#include "kernels/internal/window.h"
#include "kernels/maxpool2d_zero/maxpool2d_zero.h"
#include "kernels/weighted_sum/weighted_sum.h"

namespace egp::kernels::internal {

// One input at one output pixel: max over `cells` pointers (1 for identity / upsample), and over a
// zero cell too if `padded`. A pool window never lies fully in the padding for valid shapes; if it
// did, cells == 0 and padded == true give 0.
struct FuseSource {
  const float* cell[9];
  int cells;
  bool padded;
};

// Per-call constants.
struct FusePlan {
  int count;
  size_t c_count;
  float weight[kMaxWeightedSumInputs];
  int pad_top[kMaxWeightedSumInputs];
  int pad_left[kMaxWeightedSumInputs];
};

// Per-output-row state of each input: its first row read, and for the pool the rows of the window.
// Element is float, or uint16_t for the fp16 twin.
template <typename Element>
struct FuseRowOf {
  const Element* row[kMaxWeightedSumInputs];
  WindowSpan wy[kMaxWeightedSumInputs];
};
using FuseRow = FuseRowOf<float>;

template <typename Element>
static inline FusePlan make_fuse_plan(const WeightedSumParamsOf<Element>& p) {
  FusePlan plan{};
  plan.count = p.count;
  plan.c_count = static_cast<size_t>(p.channels);
  for (int i = 0; i < p.count; ++i) {
    plan.weight[i] = p.inputs[i].weight;
    if (p.inputs[i].transform == FuseTransform::kMaxPool3x3s2) {
      plan.pad_top[i] = same_pad_before(p.inputs[i].h, p.out_h, 3, 2);
      plan.pad_left[i] = same_pad_before(p.inputs[i].w, p.out_w, 3, 2);
    }
  }
  return plan;
}

template <typename Element>
static inline FuseRowOf<Element> make_fuse_row(const WeightedSumParamsOf<Element>& p, const FusePlan& plan, int y) {
  FuseRowOf<Element> r{};
  for (int i = 0; i < plan.count; ++i) {
    const WeightedSumInputOf<Element>& in = p.inputs[i];
    const size_t in_row = static_cast<size_t>(in.w) * plan.c_count;
    switch (in.transform) {
      case FuseTransform::kIdentity:
        r.row[i] = in.data + static_cast<size_t>(y) * in_row;
        break;
      case FuseTransform::kUpsample2x:
        r.row[i] = in.data + static_cast<size_t>(y / 2) * in_row;
        break;
      case FuseTransform::kMaxPool3x3s2:
        r.wy[i] = clip_window(2 * y - plan.pad_top[i], 3, in.h);
        r.row[i] = r.wy[i].count == 0 ? in.data : in.data + static_cast<size_t>(r.wy[i].begin) * in_row;
        break;
    }
  }
  return r;
}

// One input of one channel slice as the vector twins walk an output row.
template <typename Element>
struct FuseInputSlice {
  FuseTransform transform;
  const Element* base;     // identity / upsample: the input row at the slice
  const Element* rows[3];  // pool: the window's three input rows (out-of-range rows repeat one in range)
  float floor;             // pool: 0 if the window rows reach into the padding, else -inf
  int pad_left, w;         // pool
};

// Input i's slice at channel c0 of the row.
template <typename Element>
static inline FuseInputSlice<Element> make_fuse_input_slice(const WeightedSumParamsOf<Element>& p, const FusePlan& plan,
                                                            const FuseRowOf<Element>& row, int i, size_t c0) {
  const WeightedSumInputOf<Element>& in = p.inputs[i];
  FuseInputSlice<Element> s{};
  s.transform = in.transform;
  if (in.transform != FuseTransform::kMaxPool3x3s2) {
    s.base = row.row[i] + c0;
    return s;
  }
  const WindowSpan& wy = row.wy[i];
  const size_t in_row = static_cast<size_t>(in.w) * plan.c_count;
  for (int r = 0; r < 3; ++r) {
    const int rr = r < wy.count ? r : wy.count - 1;  // wy.count >= 1 for valid shapes
    s.rows[r] = row.row[i] + static_cast<size_t>(rr > 0 ? rr : 0) * in_row + c0;
  }
  s.floor = wy.padded || wy.count == 0 ? 0.0f : -simd::kPosInf;
  s.pad_left = plan.pad_left[i];
  s.w = in.w;
  return s;
}

static inline void make_fuse_sources(const WeightedSumParams& p, const FusePlan& plan, const FuseRow& r, int x,
                                     FuseSource* src) {
  for (int i = 0; i < plan.count; ++i) {
    const WeightedSumInput& in = p.inputs[i];
    FuseSource& s = src[i];
    switch (in.transform) {
      case FuseTransform::kIdentity:
        s.cell[0] = r.row[i] + static_cast<size_t>(x) * plan.c_count;
        s.cells = 1;
        s.padded = false;
        break;
      case FuseTransform::kUpsample2x:
        s.cell[0] = r.row[i] + static_cast<size_t>(x / 2) * plan.c_count;
        s.cells = 1;
        s.padded = false;
        break;
      case FuseTransform::kMaxPool3x3s2: {
        const WindowSpan wx = clip_window(2 * x - plan.pad_left[i], 3, in.w);
        const size_t in_row = static_cast<size_t>(in.w) * plan.c_count;
        int n = 0;
        for (int ry = 0; ry < r.wy[i].count; ++ry) {
          for (int k = 0; k < wx.count; ++k) {
            s.cell[n++] = r.row[i] + static_cast<size_t>(ry) * in_row + static_cast<size_t>(wx.begin + k) * plan.c_count;
          }
        }
        s.cells = n;
        s.padded = r.wy[i].padded || wx.padded;
        break;
      }
    }
  }
}

}  // namespace egp::kernels::internal
