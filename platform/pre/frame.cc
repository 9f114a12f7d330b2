#include "platform/pre/frame.h"

namespace egp {
namespace {

bool is_yuv420(PixelFormat f) { return f == PixelFormat::kNv12 || f == PixelFormat::kI420; }

bool known_format(PixelFormat f) {
  switch (f) {
    case PixelFormat::kNv12:
    case PixelFormat::kI420:
    case PixelFormat::kBgra8:
    case PixelFormat::kBgr8:
    case PixelFormat::kRgb8:
      return true;
  }
  return false;
}

const char* plane_name(PixelFormat f, int plane) {
  static const char* const kNv12Names[] = {"Y", "UV"};
  static const char* const kI420Names[] = {"Y", "U", "V"};
  if (f == PixelFormat::kNv12) return kNv12Names[plane];
  if (f == PixelFormat::kI420) return kI420Names[plane];
  return "pixel";
}

std::string frame_label(const Frame& f) {
  return std::string(pixel_format_name(f.format)) + " frame " + std::to_string(f.width) + "x" +
         std::to_string(f.height);
}

Status check_dimensions(PixelFormat format, int width, int height) {
  if (!known_format(format)) return invalid_argument("unknown pixel format " + std::to_string(static_cast<int>(format)));
  if (width < 1 || height < 1 || width > kMaxFrameSide || height > kMaxFrameSide)
    return invalid_argument(std::string(pixel_format_name(format)) + " frame " + std::to_string(width) + "x" +
                            std::to_string(height) + ": width and height must be 1.." + std::to_string(kMaxFrameSide));
  if (is_yuv420(format) && ((width & 1) || (height & 1)))
    return invalid_argument(std::string(pixel_format_name(format)) + " frame " + std::to_string(width) + "x" +
                            std::to_string(height) + ": 4:2:0 chroma needs an even width and height");
  return Status();
}

}  // namespace

const char* pixel_format_name(PixelFormat format) {
  switch (format) {
    case PixelFormat::kNv12: return "nv12";
    case PixelFormat::kI420: return "i420";
    case PixelFormat::kBgra8: return "bgra";
    case PixelFormat::kBgr8: return "bgr";
    case PixelFormat::kRgb8: return "rgb";
  }
  return "unknown";
}

bool parse_pixel_format(const std::string& name, PixelFormat* out) {
  static const PixelFormat kAll[] = {PixelFormat::kNv12, PixelFormat::kI420, PixelFormat::kBgra8, PixelFormat::kBgr8,
                                     PixelFormat::kRgb8};
  for (PixelFormat f : kAll) {
    if (name == pixel_format_name(f)) {
      *out = f;
      return true;
    }
  }
  return false;
}

int plane_count(PixelFormat format) {
  switch (format) {
    case PixelFormat::kNv12: return 2;
    case PixelFormat::kI420: return 3;
    default: return 1;
  }
}

size_t plane_row_bytes(PixelFormat format, int width, int plane) {
  const size_t w = static_cast<size_t>(width);
  switch (format) {
    case PixelFormat::kNv12: return w;  // Y, or UV pairs for width/2 chroma samples
    case PixelFormat::kI420: return plane == 0 ? w : w / 2;
    case PixelFormat::kBgra8: return 4 * w;
    case PixelFormat::kBgr8:
    case PixelFormat::kRgb8: return 3 * w;
  }
  return 0;
}

int plane_rows(PixelFormat format, int height, int plane) {
  return is_yuv420(format) && plane > 0 ? height / 2 : height;
}

Status contiguous_frame_bytes(PixelFormat format, int width, int height, int stride, size_t* bytes_out) {
  EGP_RETURN_IF_ERROR(check_dimensions(format, width, height));
  const size_t row = plane_row_bytes(format, width, 0);
  if (stride < 0 || (stride > 0 && static_cast<size_t>(stride) < row))
    return invalid_argument(std::string(pixel_format_name(format)) + " frame " + std::to_string(width) + "x" +
                            std::to_string(height) + ": stride " + std::to_string(stride) + " is less than the row's " +
                            std::to_string(row) + " bytes");
  const size_t s = stride ? static_cast<size_t>(stride) : row;
  if (format == PixelFormat::kI420 && (s & 1))
    return invalid_argument("i420 frame: a contiguous I420 buffer needs an even luma stride (chroma rows are stride/2), got " +
                            std::to_string(s));
  const size_t h = static_cast<size_t>(height);
  switch (format) {
    case PixelFormat::kNv12: *bytes_out = s * h + s * (h / 2); break;
    case PixelFormat::kI420: *bytes_out = s * h + 2 * (s / 2) * (h / 2); break;
    default: *bytes_out = s * h; break;
  }
  return Status();
}

Status make_frame(PixelFormat format, int width, int height, int stride, const void* data, size_t size, Frame* out) {
  if (!out) return invalid_argument("make_frame: the output frame is null");
  size_t need = 0;
  EGP_RETURN_IF_ERROR(contiguous_frame_bytes(format, width, height, stride, &need));
  if (!data) return invalid_argument(std::string(pixel_format_name(format)) + " frame: the pixel buffer is null");
  if (size < need)
    return invalid_argument(std::string(pixel_format_name(format)) + " frame " + std::to_string(width) + "x" +
                            std::to_string(height) + (stride ? " stride " + std::to_string(stride) : std::string()) +
                            " needs " + std::to_string(need) + " bytes, the buffer has " + std::to_string(size));
  Frame f;
  f.format = format;
  f.width = width;
  f.height = height;
  const int s = stride ? stride : static_cast<int>(plane_row_bytes(format, width, 0));
  const auto* base = static_cast<const uint8_t*>(data);
  const size_t luma = static_cast<size_t>(s) * static_cast<size_t>(height);
  f.planes[0] = base;
  f.strides[0] = s;
  f.plane_bytes[0] = luma;
  if (format == PixelFormat::kNv12) {
    f.planes[1] = base + luma;
    f.strides[1] = s;
    f.plane_bytes[1] = static_cast<size_t>(s) * static_cast<size_t>(height / 2);
  } else if (format == PixelFormat::kI420) {
    const size_t chroma = static_cast<size_t>(s / 2) * static_cast<size_t>(height / 2);
    f.planes[1] = base + luma;
    f.planes[2] = base + luma + chroma;
    f.strides[1] = f.strides[2] = s / 2;
    f.plane_bytes[1] = f.plane_bytes[2] = chroma;
  }
  *out = f;
  return Status();
}

Status check_frame(const Frame& frame) {
  EGP_RETURN_IF_ERROR(check_dimensions(frame.format, frame.width, frame.height));
  for (int p = 0; p < plane_count(frame.format); ++p) {
    // The message is built only on failure: this runs per frame and must not allocate.
    const auto where = [&] { return frame_label(frame) + ", " + plane_name(frame.format, p) + " plane"; };
    if (!frame.planes[p]) return invalid_argument(where() + ": the pointer is null");
    const size_t row = plane_row_bytes(frame.format, frame.width, p);
    if (frame.strides[p] <= 0 || static_cast<size_t>(frame.strides[p]) < row)
      return invalid_argument(where() + ": stride " + std::to_string(frame.strides[p]) + " is less than the row's " +
                              std::to_string(row) + " bytes");
    if (frame.plane_bytes[p]) {
      const size_t rows = static_cast<size_t>(plane_rows(frame.format, frame.height, p));
      const size_t need = static_cast<size_t>(frame.strides[p]) * (rows - 1) + row;
      if (frame.plane_bytes[p] < need)
        return invalid_argument(where() + ": needs " + std::to_string(need) + " bytes (stride " +
                                std::to_string(frame.strides[p]) + " x " + std::to_string(rows) + " rows), has " +
                                std::to_string(frame.plane_bytes[p]));
    }
  }
  return Status();
}

}  // namespace egp
