#include "platform/post/decoder.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "platform/post/box_iou.h"

namespace egp {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxDetectionsLimit = 1000;

bool all_finite(const float* v, int n) {
  for (int i = 0; i < n; ++i)
    if (!std::isfinite(v[i])) return false;
  return true;
}

// Clamp that sends NaN to the lower bound.
double clip(double v, double lo, double hi) { return std::fmin(std::fmax(v, lo), hi); }

void decode_box(const float* anchor, const float* reg, double limit, double* box) {
  const double wa = static_cast<double>(anchor[2]) - anchor[0];
  const double ha = static_cast<double>(anchor[3]) - anchor[1];
  const double cxa = 0.5 * (static_cast<double>(anchor[0]) + anchor[2]);
  const double cya = 0.5 * (static_cast<double>(anchor[1]) + anchor[3]);
  const double ty = reg[0], tx = reg[1], th = reg[2], tw = reg[3];
  const double cx = cxa + tx * wa, cy = cya + ty * ha;
  const double w = std::exp(tw) * wa, h = std::exp(th) * ha;
  box[0] = clip(cx - 0.5 * w, 0.0, limit);
  box[1] = clip(cy - 0.5 * h, 0.0, limit);
  box[2] = clip(cx + 0.5 * w, 0.0, limit);
  box[3] = clip(cy + 0.5 * h, 0.0, limit);
}

}  // namespace

Status check_post_options(const PostOptions& o) {
  if (!std::isfinite(o.score_threshold) || o.score_threshold < 0.0f || o.score_threshold >= 1.0f)
    return invalid_argument("score threshold must be in [0, 1), got " + std::to_string(o.score_threshold));
  if (!std::isfinite(o.nms_iou) || o.nms_iou <= 0.0f || o.nms_iou > 1.0f)
    return invalid_argument("NMS IoU threshold must be in (0, 1], got " + std::to_string(o.nms_iou));
  if (o.max_detections < 1 || o.max_detections > kMaxDetectionsLimit)
    return invalid_argument("max detections must be 1.." + std::to_string(kMaxDetectionsLimit) + ", got " +
                            std::to_string(o.max_detections));
  if (o.mode != DecodeMode::kConsistent && o.mode != DecodeMode::kOriginal)
    return invalid_argument("unknown decode mode " + std::to_string(static_cast<int>(o.mode)));
  return Status();
}

Eigen::Matrix3d rodrigues_to_matrix(const Eigen::Vector3d& r) {
  const double angle = r.norm();
  if (!(angle > 1e-12)) {
    Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
    m(0, 1) = -r.z();
    m(0, 2) = r.y();
    m(1, 0) = r.z();
    m(1, 2) = -r.x();
    m(2, 0) = -r.y();
    m(2, 1) = r.x();
    return m;
  }
  return Eigen::AngleAxisd(angle, r / angle).toRotationMatrix();
}

Eigen::Vector3d matrix_to_rodrigues(const Eigen::Matrix3d& m) {
  const Eigen::AngleAxisd aa(m);
  return aa.angle() * aa.axis();
}

Status PoseDecoder::create(int input_size, const PostOptions& options, std::unique_ptr<PoseDecoder>* out) {
  if (!out) return invalid_argument("PoseDecoder::create: output is null");
  EGP_RETURN_IF_ERROR(check_post_options(options));
  std::unique_ptr<PoseDecoder> d(new PoseDecoder());
  EGP_RETURN_IF_ERROR(make_anchors(input_size, &d->anchors_));
  d->options_ = options;
  d->candidates_.reserve(d->anchors_.count);
  d->kept_boxes_.reserve(4 * kMaxDetectionsLimit);
  *out = std::move(d);
  return Status();
}

Status PoseDecoder::set_options(const PostOptions& options) {
  EGP_RETURN_IF_ERROR(check_post_options(options));
  options_ = options;
  return Status();
}

Status PoseDecoder::decode(const RawOutputs& raw, const DecodeParams& params, std::vector<Detection>* out) {
  if (!out) return invalid_argument("decode: output is null");
  out->clear();
  if (!raw.regression || !raw.classification || !raw.rotation || !raw.translation || !raw.hand)
    return invalid_argument("decode: a raw output pointer is null");
  if (raw.count != anchors_.count)
    return invalid_argument("decode: " + std::to_string(raw.count) + " raw anchors, the " +
                            std::to_string(anchors_.input_size) + "x" + std::to_string(anchors_.input_size) + " input has " +
                            std::to_string(anchors_.count));
  const float threshold = options_.score_threshold;
  const float* scores = raw.classification;
  candidates_.clear();
  for (size_t i = 0; i < raw.count; ++i) {
    const float v = scores[i];
    if (v > threshold && std::isfinite(v)) candidates_.push_back(static_cast<int>(i));
  }
  // Visit candidates best first (score descending, index ascending on ties) through a heap:
  // only as many as NMS needs are ever ordered.
  const auto worse = [scores](int a, int b) { return scores[a] < scores[b] || (scores[a] == scores[b] && a > b); };
  std::make_heap(candidates_.begin(), candidates_.end(), worse);

  const double limit = params.input_size - 1;
  const size_t max_keep = static_cast<size_t>(options_.max_detections);
  kept_boxes_.clear();
  auto heap_end = candidates_.end();
  while (heap_end != candidates_.begin() && out->size() < max_keep) {
    std::pop_heap(candidates_.begin(), heap_end, worse);
    --heap_end;
    const int idx = *heap_end;
    const size_t i = static_cast<size_t>(idx);
    // A candidate with any non-finite raw value is skipped as if it were absent.
    if (!all_finite(raw.regression + 4 * i, 4) || !all_finite(raw.rotation + 3 * i, 3) ||
        !all_finite(raw.translation + 3 * i, 3) || !all_finite(raw.hand + kHandValues * i, kHandValues))
      continue;
    double box[4];
    decode_box(&anchors_.boxes[4 * i], raw.regression + 4 * i, limit, box);
    bool suppressed = false;
    for (size_t k = 0; k < out->size() && !suppressed; ++k) suppressed = box_iou(box, &kept_boxes_[4 * k]) > options_.nms_iou;
    if (suppressed) continue;

    out->emplace_back();
    Detection& d = out->back();
    d.anchor = idx;
    d.score = scores[i];
    for (int c = 0; c < 4; ++c) {
      d.box_input[c] = static_cast<float>(box[c]);
      kept_boxes_.push_back(box[c]);
    }
    for (int c = 0; c < 4; ++c) {
      const double offset = c % 2 == 0 ? params.crop_x : params.crop_y;
      d.box[c] = static_cast<float>(box[c] / params.box_scale + offset);
      d.box_frame[c] = static_cast<float>(box[c] / params.crop_scale + offset);
    }

    const float* rot = raw.rotation + 3 * i;
    d.rotation = Eigen::Vector3d(rot[0], rot[1], rot[2]) * kPi;
    d.rotation_matrix = rodrigues_to_matrix(d.rotation);

    const float* anchor_t = &anchors_.translation[3 * i];
    const float* tr = raw.translation + 3 * i;
    const double u = anchor_t[0] + static_cast<double>(tr[0]) * anchor_t[2];
    const double v = anchor_t[1] + static_cast<double>(tr[1]) * anchor_t[2];
    const double tz = static_cast<double>(tr[2]) * params.tz_scale * params.depth_scale;  // mm
    const double tx = (u / params.image_scale - params.px) * tz / params.fx;
    const double ty = (v / params.image_scale - params.py) * tz / params.fy;
    d.translation = Eigen::Vector3d(tx, ty, tz) / 1000.0;

    const float* hand = raw.hand + kHandValues * i;
    for (int j = 0; j < kHandJoints; ++j) {
      const double x = hand[3 * j], y = hand[3 * j + 1], z = hand[3 * j + 2];
      d.hand[3 * j + 0] = static_cast<float>(params.hx_x * x + params.hx_z * z);
      d.hand[3 * j + 1] = static_cast<float>(params.hy_y * y + params.hy_z * z);
      d.hand[3 * j + 2] = static_cast<float>(params.hz_z * z);
    }
  }
  return Status();
}

}  // namespace egp
