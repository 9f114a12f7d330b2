// The reference twin of Preprocessor, built from stock OpenCV calls: cvtColor to 8-bit RGB over
// the whole frame, crop, convertTo float, resize INTER_LINEAR, then the normalize arithmetic.
// It makes full-frame intermediates on purpose (it is the readable definition, and the baseline
// the pre-processing benchmark compares against); tests check Preprocessor against it per element.
// Lives in its own library (egp_pre_opencv_ref) so the device build never links it.
#pragma once

#include <memory>

#include "base/status.h"
#include "platform/pre/frame.h"
#include "platform/pre/preprocess.h"

namespace egp {

// The twin's intermediates; pass the same one on every call to reuse its buffers (the benchmark
// does, so that the comparison is not about allocation).
struct OpenCvScratch;
struct OpenCvScratchDeleter {
  void operator()(OpenCvScratch* p) const;
};
using OpenCvScratchPtr = std::unique_ptr<OpenCvScratch, OpenCvScratchDeleter>;
OpenCvScratchPtr make_opencv_scratch();

Status preprocess_ref_opencv(const Frame& frame, const CropRect& crop, int out_size, const Normalization& norm,
                             float* out, OpenCvScratch* scratch = nullptr);

}  // namespace egp
