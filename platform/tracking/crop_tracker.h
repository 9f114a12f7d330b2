// Tracking crop: the original always took the centre 256 x 256 of the frame and lost the drill
// as soon as it left it. CropTracker centres each next crop on the last detection instead.
//
// Per frame: next_crop() gives the crop to run the network on; update() is told what was found.
//  - No track (start, or after losing it): the centre crop of the base size, and with `scan`
//    (the default) a scan of the whole frame in turn: frame by frame the crops cycle through the
//    centre crop, then squares of the frame's shorter side stepped across its longer side so that
//    together they cover every pixel (896 x 504: x = 0, 196, 392). A drill that enters at the
//    border, outside the centre crop, is found within one cycle. The network sees a wider crop
//    as a farther drill (consistent decoding scales depth back), within the trained range.
//  - A detection with score >= min_score: the crop centre moves towards the box centre by
//    `smoothing` (1 = jump to it, 0.5 = halfway per frame), then is pulled further if needed so
//    that the box stays `margin`·side away from every crop edge (as far as the box fits).
//    With adapt_size the side follows the box: side = max(w, h) / (1 - 2·margin), smoothed the
//    same way, within [min_size, the frame's shorter side]; otherwise it stays the base size.
//  - A miss (nothing detected, or a lower score): the crop stays where it is; after
//    `lost_frames` consecutive misses the track is dropped and the next crop is the centre one
//    (then the scan), so a lost track stops following whatever scored last. With `scan`, the
//    crop the track was lost in comes back every other frame of the scan (centre, lost, first
//    square, lost, ...): a drill that left the view mostly re-enters where it left.
//  - A hit without a track starts one from the crop that found it.
// The crop is always clamped inside the frame.
#pragma once

#include "base/status.h"
#include "platform/post/decoder.h"
#include "platform/pre/preprocess.h"

namespace egp {

struct TrackingOptions {
  bool enabled = true;
  float smoothing = 0.6f;   // (0, 1]
  float margin = 0.1f;      // [0, 0.45]
  float min_score = kDefaultScoreThreshold;  // [0, 1]
  int lost_frames = 3;      // >= 1
  bool adapt_size = false;
  int min_size = 64;        // only with adapt_size
  bool scan = true;         // without a track, cycle the centre crop and a scan of the whole frame
};

Status check_tracking_options(const TrackingOptions& options);

class CropTracker {
 public:
  explicit CropTracker(const TrackingOptions& options = TrackingOptions()) : options_(options) {}

  void set_options(const TrackingOptions& options);
  const TrackingOptions& options() const { return options_; }

  // The crop for the next frame of this size; base_size is the side without tracking.
  CropRect next_crop(int width, int height, int base_size) const;
  // What the network found in the frame that used next_crop(width, height, base_size).
  // box: x1, y1, x2, y2 in frame pixels (ignored when !detected).
  void update(bool detected, float score, const float box[4], int width, int height, int base_size);
  void reset();

  bool tracking() const { return active_; }
  int misses() const { return misses_; }
  // How many crops one scan cycle has for this frame (1 without scan: the centre crop alone;
  // twice the covering crops while the crop a track was lost in is revisited).
  int scan_length(int width, int height) const;

 private:
  TrackingOptions options_;
  bool active_ = false;
  double cx_ = 0, cy_ = 0, side_ = 0;
  int misses_ = 0;
  int scan_step_ = 0;  // which crop of the scan cycle comes next while there is no track
  bool has_lost_crop_ = false;  // a track was lost since the last reset() or new track
  CropRect lost_crop_;          // the crop it was lost in

  // The centre crop and the squares that cover the frame (1 without scan).
  int cover_length(int width, int height) const;
  // The scan's length for that cover: doubled while the lost crop is revisited.
  int with_revisits(int cover) const;
  CropRect search_crop(int width, int height, int base_size) const;
  void drop_track();  // no track; the lost crop is kept
};

}  // namespace egp
