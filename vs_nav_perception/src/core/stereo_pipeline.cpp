#include "vs_nav_perception/stereo_pipeline.h"

#include <stdexcept>

namespace vs_nav_perception {

std::string validate(const StereoPipelineParams& p) { return validate(p.vo) + validate(p.trajectory); }

StereoOdometryPipeline::StereoOdometryPipeline(const StereoPipelineParams& p) : p_(p) {
  const std::string err = validate(p_);
  if (!err.empty()) throw std::invalid_argument("bad stereo odometry parameters: " + err);
}

void StereoOdometryPipeline::start(const StereoCamera& camera, const Pose3& T_base_cam) {
  auto vo = std::make_unique<StereoOdometry>(camera, p_.vo, T_base_cam);
  trajectory_ = std::make_unique<StereoTrajectory>(T_base_cam, p_.trajectory);
  vo_ = std::move(vo);
}

StereoOdometryPipeline::Output StereoOdometryPipeline::process(const cv::Mat& left, const cv::Mat& right,
                                                               double stamp) {
  if (!vo_) throw std::logic_error("StereoOdometryPipeline::process before start");
  Output out;
  out.frame = vo_->process(left, right, stamp);
  if (out.frame.refused) {
    out.state = trajectory_->state();
    return out;
  }
  if (p_.heading) out.fix = heading_.stampedAt(stamp);
  out.state = trajectory_->add(out.frame, stamp, p_.bridge ? wheel_.at(stamp) : std::nullopt, out.fix);
  return out;
}

}  // namespace vs_nav_perception
