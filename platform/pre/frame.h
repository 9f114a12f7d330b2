// Camera frames as they arrive on the device: NV12 (PV camera, MediaFrameReader), I420 (WebRTC),
// BGRA8 (SoftwareBitmap) and packed BGR/RGB, any size, with explicit row strides.
//
// A Frame only points at the caller's pixels; it owns nothing. Plane layout per format:
//   kNv12  planes[0] = Y  (width bytes per row, height rows)
//          planes[1] = UV (interleaved U,V; width bytes per row, height/2 rows)
//   kI420  planes[0] = Y, planes[1] = U, planes[2] = V (U and V: width/2 bytes, height/2 rows)
//   kBgra8 planes[0]: B,G,R,A per pixel (4·width bytes per row); alpha is ignored
//   kBgr8  planes[0]: B,G,R;  kRgb8 planes[0]: R,G,B (3·width bytes per row)
// The 4:2:0 formats need an even width and height. Every stride is in bytes and must be at least
// the row's byte width. plane_bytes[i], when non-zero, is how many bytes the caller can read at
// planes[i]; check_frame() then verifies the plane fits (a frame of the wrong size is an error,
// not a read past the end).
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

#include "base/status.h"

namespace egp {

enum class PixelFormat : int32_t { kNv12 = 0, kI420 = 1, kBgra8 = 2, kBgr8 = 3, kRgb8 = 4 };

// "nv12", "i420", "bgra", "bgr", "rgb".
const char* pixel_format_name(PixelFormat format);
// Accepts the names above (case-sensitive); false for anything else.
bool parse_pixel_format(const std::string& name, PixelFormat* out);
int plane_count(PixelFormat format);

struct Frame {
  PixelFormat format = PixelFormat::kNv12;
  int width = 0;
  int height = 0;
  const uint8_t* planes[3] = {nullptr, nullptr, nullptr};
  int strides[3] = {0, 0, 0};        // bytes per row
  size_t plane_bytes[3] = {0, 0, 0};  // readable bytes per plane; 0 = not checked
  int64_t timestamp_ns = 0;           // the caller's clock; carried through to the result
};

// Largest frame side accepted (guards the size arithmetic; 8K is 7680).
constexpr int kMaxFrameSide = 16384;

// Bytes of one row of `plane` (no padding) and number of rows.
size_t plane_row_bytes(PixelFormat format, int width, int plane);
int plane_rows(PixelFormat format, int height, int plane);
// Bytes a tightly packed frame with this luma/packed stride occupies when its planes follow each
// other in one buffer (the layout make_frame() assumes). stride 0 = the minimum.
Status contiguous_frame_bytes(PixelFormat format, int width, int height, int stride, size_t* bytes_out);

// Describes a frame stored in one buffer, planes back to back: NV12 = Y (stride·H) then UV
// (stride·H/2); I420 = Y (stride·H), U ((stride/2)·H/2), V (same); packed = one plane.
// stride 0 = tightly packed. Fails when `size` is smaller than the layout needs.
Status make_frame(PixelFormat format, int width, int height, int stride, const void* data, size_t size,
                  Frame* out);

// Everything about the frame that can be checked without reading pixels: format, dimensions
// (even for 4:2:0), non-null planes, strides, and plane sizes where given. The message names the
// plane and the expected and actual values.
Status check_frame(const Frame& frame);

}  // namespace egp
