// One-Euro filter (Casiez, Roussel, Vogel, CHI 2012) for the pose: a low-pass whose cutoff rises
// with the signal's speed, so a still drill stops jittering and a moving one does not lag much.
//   alpha(fc, dt) = 1 / (1 + 1 / (2π·fc·dt));  dx̂ = lowpass(dx/dt, d_cutoff);
//   fc = min_cutoff + beta·|dx̂|;  x̂ = x̂_prev + alpha(fc, dt)·(x - x̂_prev).
// PoseFilter applies it to the translation (per component, metres) and to the rotation as a
// quaternion: the speed is the angle between the last estimate and the new rotation per second,
// and the update is slerp(q̂_prev, q, alpha). The first sample, a non-increasing timestamp or a
// gap longer than max_gap_s restarts the filter at the new sample.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>

#include "base/status.h"

namespace egp {

struct OneEuroOptions {
  bool enabled = false;
  double min_cutoff = 1.0;         // Hz
  double beta_translation = 4.0;   // per (m/s)
  double beta_rotation = 0.3;      // per (rad/s)
  double d_cutoff = 1.0;           // Hz, for the speed estimate
  double max_gap_s = 0.5;          // longer gaps restart the filter
};

Status check_one_euro_options(const OneEuroOptions& options);

// Smoothing factor of an exponential low-pass with cutoff fc (Hz) sampled every dt seconds.
double one_euro_alpha(double cutoff_hz, double dt_s);

// Scalar One-Euro filter.
class OneEuroFilter {
 public:
  OneEuroFilter() = default;
  OneEuroFilter(double min_cutoff, double beta, double d_cutoff) : min_cutoff_(min_cutoff), beta_(beta), d_cutoff_(d_cutoff) {}

  // dt_s <= 0 or the first call restarts at x.
  double filter(double x, double dt_s);
  void reset() { primed_ = false; }

 private:
  double min_cutoff_ = 1.0, beta_ = 0.0, d_cutoff_ = 1.0;
  bool primed_ = false;
  double x_ = 0, dx_ = 0;
};

class PoseFilter {
 public:
  explicit PoseFilter(const OneEuroOptions& options = OneEuroOptions()) { set_options(options); }
  void set_options(const OneEuroOptions& options);
  const OneEuroOptions& options() const { return options_; }

  // Filters in place; rotation is a Rodrigues vector (rad), translation metres.
  void filter(int64_t timestamp_ns, Eigen::Vector3d* rotation, Eigen::Vector3d* translation);
  void reset();

 private:
  OneEuroOptions options_;
  OneEuroFilter t_[3];
  bool primed_ = false;
  int64_t last_ns_ = 0;
  Eigen::Quaterniond q_ = Eigen::Quaterniond::Identity();
  double speed_ = 0;  // filtered angular speed, rad/s
};

}  // namespace egp
