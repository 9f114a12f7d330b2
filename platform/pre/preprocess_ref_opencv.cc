#include "platform/pre/preprocess_ref_opencv.h"

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include <vector>

namespace egp {

struct OpenCvScratch {
  cv::Mat packed, rgb, roi_f, resized;
};

void OpenCvScratchDeleter::operator()(OpenCvScratch* p) const { delete p; }
OpenCvScratchPtr make_opencv_scratch() { return OpenCvScratchPtr(new OpenCvScratch()); }

namespace {

// OpenCV wants a 4:2:0 image with separate U and V planes as one (H·3/2) x W single-channel
// matrix; a strided frame is packed into that layout first.
void pack_i420(const Frame& f, cv::Mat& m) {
  m.create(f.height * 3 / 2, f.width, CV_8UC1);
  for (int y = 0; y < f.height; ++y)
    std::copy(f.planes[0] + static_cast<size_t>(y) * f.strides[0], f.planes[0] + static_cast<size_t>(y) * f.strides[0] + f.width,
              m.ptr(y));
  uint8_t* u = m.ptr(f.height);
  const int cw = f.width / 2, ch = f.height / 2;
  for (int p = 1; p <= 2; ++p) {
    for (int y = 0; y < ch; ++y) {
      const uint8_t* src = f.planes[p] + static_cast<size_t>(y) * f.strides[p];
      std::copy(src, src + cw, u);
      u += cw;
    }
  }
}

}  // namespace

Status preprocess_ref_opencv(const Frame& frame, const CropRect& crop, int out_size, const Normalization& norm,
                             float* out, OpenCvScratch* scratch) {
  EGP_RETURN_IF_ERROR(check_frame(frame));
  EGP_RETURN_IF_ERROR(check_crop(frame, crop));
  if (out_size < 1 || !out) return invalid_argument("preprocess_ref_opencv: bad output");
  OpenCvScratch local;
  OpenCvScratch& m = scratch ? *scratch : local;
  auto* p0 = const_cast<uint8_t*>(frame.planes[0]);
  cv::Mat& rgb = m.rgb;
  cv::Mat view;  // RGB input is used in place (never through the reused scratch matrix)
  const cv::Mat* src = &rgb;
  switch (frame.format) {
    case PixelFormat::kNv12: {
      cv::Mat y(frame.height, frame.width, CV_8UC1, p0, static_cast<size_t>(frame.strides[0]));
      cv::Mat uv(frame.height / 2, frame.width / 2, CV_8UC2, const_cast<uint8_t*>(frame.planes[1]),
                 static_cast<size_t>(frame.strides[1]));
      cv::cvtColorTwoPlane(y, uv, rgb, cv::COLOR_YUV2RGB_NV12);
      break;
    }
    case PixelFormat::kI420:
      pack_i420(frame, m.packed);
      cv::cvtColor(m.packed, rgb, cv::COLOR_YUV2RGB_I420);
      break;
    case PixelFormat::kBgra8:
      cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC4, p0, static_cast<size_t>(frame.strides[0])), rgb,
                   cv::COLOR_BGRA2RGB);
      break;
    case PixelFormat::kBgr8:
      cv::cvtColor(cv::Mat(frame.height, frame.width, CV_8UC3, p0, static_cast<size_t>(frame.strides[0])), rgb,
                   cv::COLOR_BGR2RGB);
      break;
    case PixelFormat::kRgb8:
      view = cv::Mat(frame.height, frame.width, CV_8UC3, p0, static_cast<size_t>(frame.strides[0]));
      src = &view;
      break;
  }
  cv::Mat& roi_f = m.roi_f;
  (*src)(cv::Rect(crop.x, crop.y, crop.size, crop.size)).convertTo(roi_f, CV_32FC3);
  cv::Mat& resized = m.resized;
  cv::resize(roi_f, resized, cv::Size(out_size, out_size), 0, 0, cv::INTER_LINEAR);
  // (v / 255 - mean) / std, channel by channel.
  resized *= 1.0 / 255.0;
  resized -= cv::Scalar(norm.mean[0], norm.mean[1], norm.mean[2]);
  cv::divide(resized, cv::Scalar(norm.std[0], norm.std[1], norm.std[2]), resized);
  for (int y = 0; y < out_size; ++y) {
    const float* row = resized.ptr<float>(y);
    std::copy(row, row + 3 * out_size, out + static_cast<size_t>(y) * 3 * out_size);
  }
  return Status();
}

}  // namespace egp
