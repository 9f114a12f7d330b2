// Frame -> network input in one pass: crop a square region of interest, resize it bilinearly to
// the network's S x S, convert to RGB and normalize with the ImageNet mean/std, writing NHWC
// float [1,S,S,3] straight into the session's input. No full-frame RGB image is ever made: the
// state is two converted source rows (cached while consecutive output rows share them) and
// their vertical blend, each one crop row wide.
//
// The exact definition (what the OpenCV twin in preprocess_ref_opencv.h reproduces):
//  1. Colour: every source pixel becomes 8-bit RGB first.
//     NV12/I420: BT.601 video range in 20-bit fixed point, each 2x2 block sharing its chroma
//     sample (nearest, no chroma interpolation), i.e. what cv::cvtColor(COLOR_YUV2RGB_NV12/_I420)
//     produces: R = sat((1.164·2^20·max(Y-16,0) + 1.596·2^20·(V-128) + 2^19) >> 20), likewise
//     G (-0.813 V, -0.391 U) and B (2.018 U), coefficients rounded to integers at 2^20.
//     BGRA/BGR: channels reordered, alpha dropped.
//  2. Resize: OpenCV INTER_LINEAR with half-pixel centres, in float, on the 8-bit RGB values.
//     Output column j samples crop column u = (j + 0.5)·size/S - 0.5 (computed in float);
//     x0 = floor(u), f = u - x0; when x0 < 0 the sample is column 0; when x0 >= size-1 it is
//     column size-1; otherwise (1-f)·p[x0] + f·p[x0+1]. Rows likewise. (The twin runs the
//     horizontal pass first, this code the vertical one: the same weights, different rounding,
//     well inside 1e-3.)
//  3. Normalize: (v/255 - mean_c)/std_c, mean (0.485, 0.456, 0.406), std (0.229, 0.224, 0.225),
//     in R,G,B order.
// Everything is computed per output pixel from source pixels inside the crop only.
#pragma once

#include <cstdint>
#include <vector>

#include "base/status.h"
#include "platform/pre/frame.h"

namespace egp {

// A square region of interest in frame pixels; must lie inside the frame.
struct CropRect {
  int x = 0;
  int y = 0;
  int size = 0;
};

// The largest square of side `size` centred in a width x height frame (size clamped to the
// shorter side; offset rounded down, as the original's (W-256)/2).
CropRect centre_crop(int width, int height, int size);

// Checks that the crop is non-empty and inside the frame; the message names both.
Status check_crop(const Frame& frame, const CropRect& crop);

struct Normalization {
  float mean[3] = {0.485f, 0.456f, 0.406f};
  float std[3] = {0.229f, 0.224f, 0.225f};
};

// Holds the per-frame tables and row buffers so that run() does not allocate once it has seen
// the largest crop and output size (the buffers only grow). Not thread-safe: one per thread.
class Preprocessor {
 public:
  explicit Preprocessor(const Normalization& norm = Normalization());

  // Writes S·S·3 floats to `out` (NHWC, row-major, R,G,B per pixel). Validates the frame and
  // the crop first; nothing is written on error.
  Status run(const Frame& frame, const CropRect& crop, int out_size, float* out);

 private:
  // Per output column (or row): taps index/next (crop-local) with weights keep = 1-f and frac = f.
  struct Axis {
    std::vector<int> index, next;
    std::vector<float> keep, frac;
  };
  static void plan_axis(int crop_size, int out_size, Axis* axis);
  // Converts the tap columns of crop row `row` to interleaved float RGB at rgb[3·column].
  void convert_source_row(const Frame& frame, const CropRect& crop, int row, float* rgb);

  float scale_[3];  // 1/(255·std)
  float bias_[3];   // -mean/std
  Axis x_, y_;
  std::vector<float> rows_[2];  // two converted source rows, interleaved RGB floats
  int row_src_[2] = {-1, -1};   // crop row held by each of rows_
  std::vector<float> blend_;    // their vertical blend
};

}  // namespace egp
