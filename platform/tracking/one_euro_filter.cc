#include "platform/tracking/one_euro_filter.h"

#include <cmath>
#include <string>

#include "platform/post/decoder.h"

namespace egp {
namespace {

constexpr double kTwoPi = 6.28318530717958647692;

Eigen::Quaterniond to_quaternion(const Eigen::Vector3d& r) { return Eigen::Quaterniond(rodrigues_to_matrix(r)); }

}  // namespace

Status check_one_euro_options(const OneEuroOptions& o) {
  const auto bad = [](double v) { return !std::isfinite(v); };
  if (bad(o.min_cutoff) || o.min_cutoff <= 0)
    return invalid_argument("filter min_cutoff must be a positive number of Hz, got " + std::to_string(o.min_cutoff));
  if (bad(o.d_cutoff) || o.d_cutoff <= 0)
    return invalid_argument("filter d_cutoff must be a positive number of Hz, got " + std::to_string(o.d_cutoff));
  if (bad(o.beta_translation) || o.beta_translation < 0 || bad(o.beta_rotation) || o.beta_rotation < 0)
    return invalid_argument("filter beta must be finite and >= 0");
  if (bad(o.max_gap_s) || o.max_gap_s <= 0) return invalid_argument("filter max_gap_s must be positive");
  return Status();
}

double one_euro_alpha(double cutoff_hz, double dt_s) {
  const double tau = 1.0 / (kTwoPi * cutoff_hz);
  return 1.0 / (1.0 + tau / dt_s);
}

double OneEuroFilter::filter(double x, double dt_s) {
  if (!primed_ || !(dt_s > 0)) {
    primed_ = true;
    x_ = x;
    dx_ = 0;
    return x;
  }
  const double dx = (x - x_) / dt_s;
  dx_ += one_euro_alpha(d_cutoff_, dt_s) * (dx - dx_);
  const double cutoff = min_cutoff_ + beta_ * std::fabs(dx_);
  x_ += one_euro_alpha(cutoff, dt_s) * (x - x_);
  return x_;
}

void PoseFilter::set_options(const OneEuroOptions& options) {
  options_ = options;
  for (auto& f : t_) f = OneEuroFilter(options.min_cutoff, options.beta_translation, options.d_cutoff);
  primed_ = false;
}

void PoseFilter::reset() {
  for (auto& f : t_) f.reset();
  primed_ = false;
}

void PoseFilter::filter(int64_t timestamp_ns, Eigen::Vector3d* rotation, Eigen::Vector3d* translation) {
  if (!options_.enabled) return;
  const double dt = primed_ ? static_cast<double>(timestamp_ns - last_ns_) * 1e-9 : 0.0;
  if (!primed_ || !(dt > 0) || dt > options_.max_gap_s) {
    reset();
    primed_ = true;
    last_ns_ = timestamp_ns;
    q_ = to_quaternion(*rotation);
    speed_ = 0;
    for (int i = 0; i < 3; ++i) t_[i].filter((*translation)[i], 0.0);
    return;
  }
  last_ns_ = timestamp_ns;
  for (int i = 0; i < 3; ++i) (*translation)[i] = t_[i].filter((*translation)[i], dt);

  const Eigen::Quaterniond q = to_quaternion(*rotation);
  const double step = q_.angularDistance(q);
  speed_ += one_euro_alpha(options_.d_cutoff, dt) * (step / dt - speed_);
  const double cutoff = options_.min_cutoff + options_.beta_rotation * std::fabs(speed_);
  q_ = q_.slerp(one_euro_alpha(cutoff, dt), q).normalized();
  *rotation = matrix_to_rodrigues(q_.toRotationMatrix());
}

}  // namespace egp
