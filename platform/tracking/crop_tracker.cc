#include "platform/tracking/crop_tracker.h"

#include <algorithm>
#include <cmath>

namespace egp {

Status check_tracking_options(const TrackingOptions& o) {
  if (!(o.smoothing > 0.0f && o.smoothing <= 1.0f))
    return invalid_argument("tracking smoothing must be in (0, 1], got " + std::to_string(o.smoothing));
  if (!(o.margin >= 0.0f && o.margin <= 0.45f))
    return invalid_argument("tracking margin must be in [0, 0.45], got " + std::to_string(o.margin));
  if (!(o.min_score >= 0.0f && o.min_score <= 1.0f))
    return invalid_argument("tracking min score must be in [0, 1], got " + std::to_string(o.min_score));
  if (o.lost_frames < 1 || o.lost_frames > 1000)
    return invalid_argument("tracking lost_frames must be 1..1000, got " + std::to_string(o.lost_frames));
  if (o.min_size < 1) return invalid_argument("tracking min_size must be >= 1, got " + std::to_string(o.min_size));
  return Status();
}

void CropTracker::set_options(const TrackingOptions& options) {
  options_ = options;
  if (!options_.enabled) reset();
}

void CropTracker::reset() {
  drop_track();
  has_lost_crop_ = false;
}

void CropTracker::drop_track() {
  active_ = false;
  misses_ = 0;
  scan_step_ = 0;
}

int CropTracker::cover_length(int width, int height) const {
  if (!options_.enabled || !options_.scan) return 1;
  const int shorter = std::min(width, height), longer = std::max(width, height);
  // ceil(longer / shorter) squares cover the frame; one more makes them overlap by a margin.
  const int squares = longer > shorter ? (longer + shorter - 1) / shorter + 1 : 1;
  return 1 + squares;
}

int CropTracker::scan_length(int width, int height) const { return with_revisits(cover_length(width, height)); }

int CropTracker::with_revisits(int cover) const { return has_lost_crop_ && cover > 1 ? 2 * cover : cover; }

CropRect CropTracker::search_crop(int width, int height, int base_size) const {
  const int n = cover_length(width, height);
  int step = scan_step_ % with_revisits(n);
  if (has_lost_crop_ && n > 1) {  // odd steps revisit the lost crop, even ones walk the cover
    if (step % 2 == 1) return lost_crop_;
    step /= 2;
  }
  if (step == 0) return centre_crop(width, height, base_size);
  const int shorter = std::min(width, height), longer = std::max(width, height);
  const int squares = n - 1;
  const int offset = squares > 1 ? static_cast<int>(std::lround(double(longer - shorter) * (step - 1) / (squares - 1))) : 0;
  CropRect c;
  c.size = shorter;
  c.x = width >= height ? offset : 0;
  c.y = width >= height ? 0 : offset;
  return c;
}

CropRect CropTracker::next_crop(int width, int height, int base_size) const {
  if (!options_.enabled) return centre_crop(width, height, base_size);
  if (!active_) return search_crop(width, height, base_size);
  const int shorter = std::min(width, height);
  const int side = std::clamp(static_cast<int>(std::lround(options_.adapt_size ? side_ : base_size)), 1, shorter);
  CropRect c;
  c.size = side;
  c.x = std::clamp(static_cast<int>(std::lround(cx_ - 0.5 * side)), 0, width - side);
  c.y = std::clamp(static_cast<int>(std::lround(cy_ - 0.5 * side)), 0, height - side);
  return c;
}

void CropTracker::update(bool detected, float score, const float box[4], int width, int height, int base_size) {
  if (!options_.enabled) return;
  const bool hit = detected && score >= options_.min_score && box && std::isfinite(box[0]) && std::isfinite(box[1]) &&
                   std::isfinite(box[2]) && std::isfinite(box[3]);
  if (!hit) {
    if (!active_) {
      scan_step_ = (scan_step_ + 1) % scan_length(width, height);
    } else if (++misses_ >= options_.lost_frames) {
      // Where the drill was lost is where it most likely comes back: the scan revisits it.
      lost_crop_ = next_crop(width, height, base_size);
      drop_track();
      has_lost_crop_ = true;
    }
    return;
  }
  misses_ = 0;
  const double bx = 0.5 * (box[0] + box[2]), by = 0.5 * (box[1] + box[3]);
  const double bw = std::max(0.0f, box[2] - box[0]), bh = std::max(0.0f, box[3] - box[1]);
  const double shorter = std::min(width, height);
  const double margin = options_.margin;
  const double wanted_side = std::clamp(std::max(bw, bh) / (1.0 - 2.0 * margin),
                                        std::min<double>(options_.min_size, shorter), shorter);
  if (!active_) {
    // A new track starts where the crop that found it is, so the first step is smoothed too.
    const CropRect c = search_crop(width, height, base_size);
    cx_ = c.x + 0.5 * c.size;
    cy_ = c.y + 0.5 * c.size;
    side_ = c.size;
    active_ = true;
    scan_step_ = 0;
    has_lost_crop_ = false;
  }
  const double a = options_.smoothing;
  cx_ += a * (bx - cx_);
  cy_ += a * (by - cy_);
  if (options_.adapt_size) side_ += a * (wanted_side - side_);
  const double side = options_.adapt_size ? side_ : std::min<double>(base_size, shorter);
  // Keep the box margin·side inside each edge where it fits; otherwise centre on it.
  const double keep = margin * side;
  const auto pull = [&](double centre, double lo, double hi) {
    const double min_c = hi + keep - 0.5 * side;  // box's far edge stays inside
    const double max_c = lo - keep + 0.5 * side;  // box's near edge stays inside
    if (min_c > max_c) return 0.5 * (lo + hi);
    return std::clamp(centre, min_c, max_c);
  };
  cx_ = pull(cx_, box[0], box[2]);
  cy_ = pull(cy_, box[1], box[3]);
}

}  // namespace egp
