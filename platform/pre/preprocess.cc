#include "platform/pre/preprocess.h"

#include <algorithm>
#include <cmath>
#include <cstring>

// GCC and Clang vector extensions: 4-lane int32/float arithmetic that maps to SSE2 on x86-64 and
// NEON on ARM64 without per-ISA code. Other compilers take the scalar loops, which compute the
// same values.
#if defined(__GNUC__) || defined(__clang__)
#define EGP_PRE_VECTOR 1
#define EGP_PRE_INLINE inline __attribute__((always_inline))  // inlined into each clone below
#else
#define EGP_PRE_INLINE inline
#endif
// x86-64's baseline (SSE2) has no 32-bit vector multiply; where the toolchain can, the colour
// conversion is also compiled for AVX2 and picked at load time (ifunc). ARM64 NEON has it.
#if defined(__x86_64__) && defined(__linux__) && defined(__GNUC__) && !defined(__clang__)
#define EGP_PRE_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define EGP_PRE_CLONES
#endif

namespace egp {
namespace {

// BT.601 video range, coefficients x 2^20 rounded to integers (1.164, 1.596, -0.813, -0.391, 2.018).
constexpr int kYuvShift = 20;
constexpr int kYuvHalf = 1 << (kYuvShift - 1);
constexpr int kCoefY = 1220542;
constexpr int kCoefVR = 1673527;
constexpr int kCoefVG = -852492;
constexpr int kCoefUG = -409993;
constexpr int kCoefUB = 2116026;

EGP_PRE_INLINE float yuv_channel(int32_t luma, int32_t term) {
  const int32_t v = (luma + term) >> kYuvShift;
  return static_cast<float>(v < 0 ? 0 : (v > 255 ? 255 : v));
}

// One pixel: luma byte y, chroma bytes u, v -> 3 floats (the 8-bit results, 0..255).
EGP_PRE_INLINE void yuv_pixel(int y, int u, int v, float* rgb) {
  const int32_t luma = std::max(y - 16, 0) * kCoefY;
  const int du = u - 128, dv = v - 128;
  rgb[0] = yuv_channel(luma, kYuvHalf + kCoefVR * dv);
  rgb[1] = yuv_channel(luma, kYuvHalf + kCoefVG * dv + kCoefUG * du);
  rgb[2] = yuv_channel(luma, kYuvHalf + kCoefUB * du);
}

#ifdef EGP_PRE_VECTOR
// 32-byte vectors cross only internal (anonymous-namespace, inlined) functions here, so the
// "ABI changes with AVX" note GCC gives for passing them by value does not apply.
#if defined(__clang__)
#if __has_warning("-Wpsabi")
#pragma clang diagnostic ignored "-Wpsabi"
#endif
#elif defined(__GNUC__)
#pragma GCC diagnostic ignored "-Wpsabi"
#endif
typedef int32_t V8i __attribute__((vector_size(32)));
typedef float V8f __attribute__((vector_size(32)));
typedef uint8_t V8b __attribute__((vector_size(8)));
typedef float V4f __attribute__((vector_size(16)));

EGP_PRE_INLINE V8i clamp_u8(V8i v) {
  v &= (v >= 0);  // max(v, 0): compares give all-ones lanes where true
  const V8i over = v > 255;
  return (v & ~over) | (over & 255);
}

// Eight pixels starting at an even column: luma bytes y[0..7] and the chroma of their four
// pairs, already repeated per pixel (u[2i] == u[2i+1]) -> 24 interleaved floats.
EGP_PRE_INLINE void yuv_oct(const uint8_t* y, V8i u, V8i v, float* rgb) {
  V8b yb;
  std::memcpy(&yb, y, 8);
  V8i luma = __builtin_convertvector(yb, V8i) - 16;
  luma = (luma & (luma >= 0)) * kCoefY;
  const V8i du = u - 128, dv = v - 128;
  const V8f r = __builtin_convertvector(clamp_u8((luma + kYuvHalf + kCoefVR * dv) >> kYuvShift), V8f);
  const V8f g = __builtin_convertvector(clamp_u8((luma + kYuvHalf + kCoefVG * dv + kCoefUG * du) >> kYuvShift), V8f);
  const V8f b = __builtin_convertvector(clamp_u8((luma + kYuvHalf + kCoefUB * du) >> kYuvShift), V8f);
  const V4f o[6] = {{r[0], g[0], b[0], r[1]}, {g[1], b[1], r[2], g[2]}, {b[2], r[3], g[3], b[3]},
                    {r[4], g[4], b[4], r[5]}, {g[5], b[5], r[6], g[6]}, {b[6], r[7], g[7], b[7]}};
  std::memcpy(rgb, o, sizeof o);
}

// Chroma of the four pairs starting at pair k, each repeated for both pixels of its pair.
struct Nv12Chroma {
  const uint8_t* uv;
  EGP_PRE_INLINE void scalar(int k, int* u, int* v) const {
    *u = uv[2 * k];
    *v = uv[2 * k + 1];
  }
  EGP_PRE_INLINE void pairs(int k, V8i* u, V8i* v) const {
    V8b b;
    std::memcpy(&b, uv + 2 * k, 8);  // u0 v0 u1 v1 u2 v2 u3 v3
    const V8i x = __builtin_convertvector(b, V8i);
#if defined(__has_builtin) && __has_builtin(__builtin_shufflevector)
    *u = __builtin_shufflevector(x, x, 0, 0, 2, 2, 4, 4, 6, 6);
    *v = __builtin_shufflevector(x, x, 1, 1, 3, 3, 5, 5, 7, 7);
#else
    *u = V8i{x[0], x[0], x[2], x[2], x[4], x[4], x[6], x[6]};
    *v = V8i{x[1], x[1], x[3], x[3], x[5], x[5], x[7], x[7]};
#endif
  }
};
struct I420Chroma {
  const uint8_t* up;
  const uint8_t* vp;
  EGP_PRE_INLINE void scalar(int k, int* u, int* v) const {
    *u = up[k];
    *v = vp[k];
  }
  EGP_PRE_INLINE void pairs(int k, V8i* u, V8i* v) const {
    const uint8_t* a = up + k;
    const uint8_t* b = vp + k;
    *u = V8i{a[0], a[0], a[1], a[1], a[2], a[2], a[3], a[3]};
    *v = V8i{b[0], b[0], b[1], b[1], b[2], b[2], b[3], b[3]};
  }
};
#else
struct Nv12Chroma {
  const uint8_t* uv;
  EGP_PRE_INLINE void scalar(int k, int* u, int* v) const {
    *u = uv[2 * k];
    *v = uv[2 * k + 1];
  }
};
struct I420Chroma {
  const uint8_t* up;
  const uint8_t* vp;
  EGP_PRE_INLINE void scalar(int k, int* u, int* v) const {
    *u = up[k];
    *v = vp[k];
  }
};
#endif

// Frame columns [xb, xe) of a 4:2:0 row.
template <typename Chroma>
EGP_PRE_INLINE void convert_yuv420_row(const uint8_t* yrow, int xb, int xe, const Chroma& chroma, float* rgb) {
  int x = xb;
  int u, v;
  if ((x & 1) && x < xe) {  // odd start: the second pixel of a pair
    chroma.scalar(x >> 1, &u, &v);
    yuv_pixel(yrow[x], u, v, rgb);
    rgb += 3;
    ++x;
  }
#ifdef EGP_PRE_VECTOR
  for (; x + 7 < xe; x += 8, rgb += 24) {
    V8i uu, vv;
    chroma.pairs(x >> 1, &uu, &vv);
    yuv_oct(yrow + x, uu, vv, rgb);
  }
#endif
  for (; x < xe; ++x, rgb += 3) {
    chroma.scalar(x >> 1, &u, &v);
    yuv_pixel(yrow[x], u, v, rgb);
  }
}

// Frame row `fy`, columns [xb, xe) -> interleaved float R, G, B (the 8-bit conversion's values)
// at rgb[0 .. 3·(xe-xb)).
EGP_PRE_CLONES void convert_row(const Frame& f, int fy, int xb, int xe, float* rgb) {
  const uint8_t* row0 = f.planes[0] + static_cast<size_t>(fy) * static_cast<size_t>(f.strides[0]);
  const size_t crow = static_cast<size_t>(fy >> 1);
  switch (f.format) {
    case PixelFormat::kNv12: {
      convert_yuv420_row(row0, xb, xe, Nv12Chroma{f.planes[1] + crow * static_cast<size_t>(f.strides[1])}, rgb);
      return;
    }
    case PixelFormat::kI420: {
      const I420Chroma chroma{f.planes[1] + crow * static_cast<size_t>(f.strides[1]),
                              f.planes[2] + crow * static_cast<size_t>(f.strides[2])};
      convert_yuv420_row(row0, xb, xe, chroma, rgb);
      return;
    }
    case PixelFormat::kBgra8: {
      const uint8_t* p = row0 + 4 * static_cast<size_t>(xb);
      for (int i = 0, n = xe - xb; i < n; ++i) {
        rgb[3 * i + 0] = p[4 * i + 2];
        rgb[3 * i + 1] = p[4 * i + 1];
        rgb[3 * i + 2] = p[4 * i + 0];
      }
      return;
    }
    case PixelFormat::kBgr8:
    case PixelFormat::kRgb8: {
      const uint8_t* p = row0 + 3 * static_cast<size_t>(xb);
      const int ri = f.format == PixelFormat::kRgb8 ? 0 : 2;
      for (int i = 0, n = xe - xb; i < n; ++i) {
        rgb[3 * i + 0] = p[3 * i + ri];
        rgb[3 * i + 1] = p[3 * i + 1];
        rgb[3 * i + 2] = p[3 * i + 2 - ri];
      }
      return;
    }
  }
}

}  // namespace

CropRect centre_crop(int width, int height, int size) {
  CropRect c;
  c.size = std::max(1, std::min({size, width, height}));
  c.x = (width - c.size) / 2;
  c.y = (height - c.size) / 2;
  return c;
}

Status check_crop(const Frame& frame, const CropRect& crop) {
  if (crop.size < 1 || crop.x < 0 || crop.y < 0 || crop.x > frame.width - crop.size ||
      crop.y > frame.height - crop.size)
    return invalid_argument("crop " + std::to_string(crop.size) + "x" + std::to_string(crop.size) + " at (" +
                            std::to_string(crop.x) + "," + std::to_string(crop.y) + ") does not lie inside the " +
                            std::to_string(frame.width) + "x" + std::to_string(frame.height) + " frame");
  return Status();
}

Preprocessor::Preprocessor(const Normalization& norm) {
  for (int c = 0; c < 3; ++c) {
    scale_[c] = 1.0f / (255.0f * norm.std[c]);
    bias_[c] = -norm.mean[c] / norm.std[c];
  }
}

void Preprocessor::plan_axis(int crop_size, int out_size, Axis* axis) {
  const size_t n = static_cast<size_t>(out_size);
  axis->index.resize(n);
  axis->next.resize(n);
  axis->keep.resize(n);
  axis->frac.resize(n);
  const double ratio = static_cast<double>(crop_size) / out_size;
  for (size_t j = 0; j < n; ++j) {
    float u = static_cast<float>((static_cast<double>(j) + 0.5) * ratio - 0.5);
    int i0 = static_cast<int>(std::floor(u));
    u -= static_cast<float>(i0);
    if (i0 < 0) {
      i0 = 0;
      u = 0.0f;
    }
    if (i0 >= crop_size - 1) {
      i0 = crop_size - 1;
      u = 0.0f;
    }
    axis->index[j] = i0;
    axis->next[j] = std::min(i0 + 1, crop_size - 1);
    axis->keep[j] = 1.0f - u;
    axis->frac[j] = u;
  }
}

void Preprocessor::convert_source_row(const Frame& frame, const CropRect& crop, int row, float* rgb) {
  const int fy = crop.y + row;
  // Up to 2x reduction nearly every crop column is a tap: convert the whole span at once.
  // Beyond that convert only the tap pairs.
  if (crop.size <= 2 * static_cast<int>(x_.index.size())) {
    const int lb = x_.index.front();
    const int le = x_.next.back() + 1;
    convert_row(frame, fy, crop.x + lb, crop.x + le, rgb + 3 * lb);
  } else {
    for (size_t j = 0; j < x_.index.size(); ++j) {
      const int l0 = x_.index[j];
      convert_row(frame, fy, crop.x + l0, crop.x + x_.next[j] + 1, rgb + 3 * l0);
    }
  }
}

Status Preprocessor::run(const Frame& frame, const CropRect& crop, int out_size, float* out) {
  EGP_RETURN_IF_ERROR(check_frame(frame));
  EGP_RETURN_IF_ERROR(check_crop(frame, crop));
  if (out_size < 1 || out_size > kMaxFrameSide)
    return invalid_argument("network input size " + std::to_string(out_size) + " is out of range 1.." +
                            std::to_string(kMaxFrameSide));
  if (!out) return invalid_argument("pre-processing output is null");

  plan_axis(crop.size, out_size, &x_);
  plan_axis(crop.size, out_size, &y_);
  // Rows hold 3 floats per crop column plus one float of slack: the 4-lane horizontal pass
  // reads one float past a tap pixel.
  const size_t row_floats = 3 * static_cast<size_t>(crop.size) + 4;
  for (auto& r : rows_)
    if (r.size() < row_floats) r.resize(row_floats, 0.0f);
  if (blend_.size() < row_floats) blend_.resize(row_floats, 0.0f);
  row_src_[0] = row_src_[1] = -1;

  const auto slot_of = [this](int r) { return row_src_[0] == r ? 0 : (row_src_[1] == r ? 1 : -1); };
  const auto fetch = [&](int r, int keep) {
    int s = slot_of(r);
    if (s < 0) {
      s = keep == 0 ? 1 : 0;
      convert_source_row(frame, crop, r, rows_[s].data());
      row_src_[s] = r;
    }
    return s;
  };

  const size_t n = static_cast<size_t>(out_size);
  const size_t span_begin = 3 * static_cast<size_t>(x_.index.front());
  const size_t span_end = 3 * static_cast<size_t>(x_.next.back() + 1);
  const int* i0 = x_.index.data();
  const int* i1 = x_.next.data();
  const float* w0 = x_.keep.data();
  const float* w1 = x_.frac.data();
  for (size_t i = 0; i < n; ++i) {
    // Vertical pass over the tap span of the two source rows, then the horizontal one.
    const int r0 = y_.index[i];
    const float f = y_.frac[i];
    const float g = y_.keep[i];
    const int r1 = f != 0.0f ? y_.next[i] : r0;
    const int slot0 = fetch(r0, slot_of(r1));
    const float* t = rows_[slot0].data();
    if (r1 != r0) {
      const int slot1 = fetch(r1, slot0);
      const float* a = rows_[slot0].data();
      const float* b = rows_[slot1].data();
      float* m = blend_.data();
      for (size_t k = span_begin; k < span_end; ++k) m[k] = a[k] * g + b[k] * f;
      t = m;
    }
    float* o = out + i * 3 * n;
    size_t j = 0;
#ifdef EGP_PRE_VECTOR
    const V4f scale = {scale_[0], scale_[1], scale_[2], scale_[0]};
    const V4f bias = {bias_[0], bias_[1], bias_[2], bias_[0]};
    for (; j + 1 < n; ++j) {  // a 4-lane store spills one float into the next pixel: not the last
      V4f p0, p1;
      std::memcpy(&p0, t + 3 * i0[j], 16);
      std::memcpy(&p1, t + 3 * i1[j], 16);
      const V4f v = (p0 * w0[j] + p1 * w1[j]) * scale + bias;
      std::memcpy(o + 3 * j, &v, 16);
    }
#endif
    for (; j < n; ++j) {
      const float* p0 = t + 3 * i0[j];
      const float* p1 = t + 3 * i1[j];
      for (int c = 0; c < 3; ++c) o[3 * j + c] = (p0[c] * w0[j] + p1[c] * w1[j]) * scale_[c] + bias_[c];
    }
  }
  return Status();
}

}  // namespace egp
