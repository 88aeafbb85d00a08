// vs_nav_perception/LandmarkDetector: detects the poster when asked (at start, and whenever
// the tracker or the navigator publishes on detector/request), on a worker thread so that
// the image callback never waits; publishes vs_nav_msgs/Detection on `detection`, with the
// goal's poster size when it is given. The reference is the launch's (~reference_image, or
// the simulator's render) or a goal's (landmark/goal from the navigator's action, answered
// on landmark/goal_status); without either it waits for a goal.
#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>

#include <image_transport/image_transport.h>
#include <nodelet/nodelet.h>
#include <opencv2/imgcodecs.hpp>
#include <pluginlib/class_list_macros.hpp>
#include <ros/ros.h>
#include <std_msgs/Empty.h>
#include <vs_nav_msgs/GoalReference.h>
#include <vs_nav_msgs/GoalReferenceStatus.h>
#include <vs_nav_common/ros/node_health.h>
#include <vs_nav_msgs/RenderCamera.h>

#include "conversions.h"
#include "image_subscriber.h"
#include "vs_nav_common/reference_format.h"
#include "vs_nav_common/ros/param_reader.h"

namespace vs_nav_perception {

class LandmarkDetectorNodelet : public nodelet::Nodelet {
 public:
  ~LandmarkDetectorNodelet() override {
    {
      std::lock_guard<std::mutex> lock(mutex_);  // else the wake-up can be lost (up to 100 ms)
      stop_ = true;
    }
    cv_.notify_all();
    if (!worker_.joinable()) return;
    // a detection that never ended would keep the manager at 100 % of a core for good,
    // orphaned (issue 22): after 10 s, a crash with the stuck stack is the better outcome
    std::unique_lock<std::mutex> lock(mutex_);
    if (!cv_.wait_for(lock, std::chrono::seconds(10), [this] { return finished_; })) {
      std::fprintf(stderr, "LandmarkDetector: the detection thread did not stop within 10 s of the unload: aborting\n");
      std::abort();
    }
    lock.unlock();
    worker_.join();
  }

 private:
  void onInit() override {
    ros::NodeHandle& pnh = getPrivateNodeHandle();
    vs_nav_common::ParamReader p(pnh);
    reference_file_ = p.text("reference_image", "");
    from_sim_ = p.flag("reference_from_simulator", reference_file_.empty());
    goal_ = p.list("reference_pose", 3, {0, 0, 0});
    // the launch's reference's printed size (a goal's comes with the goal)
    const auto size = p.list("poster_size", 2, {});
    const auto region = p.list("region", 8, {});
    for (const std::string& why : {vs_nav_common::checkPosterSize(size), vs_nav_common::checkReferenceRegion(region)})
      if (!why.empty()) p.error("~" + why);
    if (size.size() == 2) poster_size_ = Vec2(size[0], size[1]);
    region_ = quadOf(region);
    render_service_ = p.text("render_service", "/simulator/render_camera");
    method_name_ = p.text("method", "2pt");
    bool ok;
    params_.ransac.method = parseMethod(method_name_, &ok);
    if (!ok) p.error("~method must be 2pt or 4pt (got '" + method_name_ + "')");
    p.read("feature", params_.feature);
    p.read("max_features", params_.max_features);
    p.read("keypoint_grid", params_.keypoint_grid);
    p.read("ratio", params_.ratio);
    p.read("ransac/max_iterations", params_.ransac.max_iterations);
    p.read("ransac/confidence", params_.ransac.confidence);
    p.read("ransac/threshold", params_.ransac.threshold);
    p.read("min_inliers", params_.min_inliers);
    p.read("verify/min_inliers", params_.verified_min_inliers);
    p.read("verify/min_ncc", params_.min_ncc);
    p.read("refine/enabled", params_.refine);
    p.read("refine/max_shift", params_.refine_max_shift);
    p.read("coarse_first", params_.coarse_first);
    p.read("min_area", params_.min_area);
    continuous_ = p.flag("continuous", false);
    camera_rectified_ = p.flag("camera_rectified", false);
    std::string errors = p.errors() + validate(params_);
    ros::NodeHandle& nh = getNodeHandle();
    health_ = std::make_unique<vs_nav_common::NodeHealth>(nh, pnh, getName());
    health_->addInput("camera image", 1.0);
    health_->addInput("camera_info", 1.0);
    health_->setState([this](vs_nav_common::NodeHealth::Status& s) { state(s); });
    if (!errors.empty()) {
      NODELET_FATAL("LandmarkDetector: bad parameters, not started: %s", errors.c_str());
      // every goal is answered with why, so that it fails at once instead of searching
      std::lock_guard<std::mutex> lock(mutex_);
      start_problem_ = "the landmark detector did not start (bad parameters: " + errors + ")";
      goal_status_pub_ = nh.advertise<vs_nav_msgs::GoalReferenceStatus>("landmark/goal_status", 5, true);
      goal_sub_ = nh.subscribe("landmark/goal", 2, &LandmarkDetectorNodelet::onGoal, this);
      return;
    }
    pub_ = nh.advertise<vs_nav_msgs::Detection>("detection", 5);
    reference_pub_ = nh.advertise<sensor_msgs::Image>("landmark/reference_image", 1, true);
    info_sub_ = nh.subscribe("camera/camera_info", 1, &LandmarkDetectorNodelet::onInfo, this);
    image_transport_ = std::make_unique<image_transport::ImageTransport>(nh);
    std::string no_images;
    image_sub_ = subscribeImage(*image_transport_, nh, pnh, "camera/image_raw", 1, &LandmarkDetectorNodelet::onImage,
                                this, &no_images);
    if (!no_images.empty()) {
      NODELET_FATAL("LandmarkDetector: %s", no_images.c_str());
      std::lock_guard<std::mutex> lock(mutex_);  // no images: every goal is refused with why
      start_problem_ = "the landmark detector has no camera (" + no_images + ")";
    }
    request_sub_ = nh.subscribe("detector/request", 5, &LandmarkDetectorNodelet::onRequest, this);
    goal_status_pub_ = nh.advertise<vs_nav_msgs::GoalReferenceStatus>("landmark/goal_status", 5, true);
    goal_sub_ = nh.subscribe("landmark/goal", 2, &LandmarkDetectorNodelet::onGoal, this);
    if (!from_sim_ && reference_file_.empty())
      NODELET_INFO("LandmarkDetector: no reference at start: waiting for a goal (landmark/goal)");
    requested_ = true;  // at start
    worker_ = std::thread([this] {
      try {
        run();
      } catch (const std::exception& e) {  // the detector stops, not std::terminate of the whole manager
        NODELET_FATAL("LandmarkDetector: the detection thread stopped: %s", e.what());
        std::lock_guard<std::mutex> lock(mutex_);
        start_problem_ = std::string("the detection thread stopped: ") + e.what();
      }
      std::lock_guard<std::mutex> lock(mutex_);
      finished_ = true;
      cv_.notify_all();
    });
  }

  /// /diagnostics: what the detector can do now, and why not.
  void state(vs_nav_common::NodeHealth::Status& s) {
    using diagnostic_msgs::DiagnosticStatus;
    std::lock_guard<std::mutex> lock(mutex_);
    s.add("goal", goal_id_);
    s.add("camera", rectifier_ ? rectifier_->describe() : camera_problem_.empty() ? "no camera_info yet" : camera_problem_);
    s.add("reference features", detector_ ? detector_->referenceKeypoints() : 0);
    s.add("last detection", last_result_);
    s.add("last refusal", last_refusal_);
    if (!start_problem_.empty()) s.summary(DiagnosticStatus::ERROR, start_problem_);
    else if (!rectifier_ && !camera_problem_.empty()) s.summary(DiagnosticStatus::ERROR, "camera_info refused: " + camera_problem_);
    else if (!detector_ && !reference_problem_.empty()) s.summary(DiagnosticStatus::ERROR, reference_problem_);
    else if (!detector_) s.summary(DiagnosticStatus::OK, "waiting for a goal");
    else s.summaryf(DiagnosticStatus::OK, "goal %u: %s", goal_id_, last_result_.empty() ? "no image yet" : last_result_.c_str());
  }

  /// (mutex held)
  void refuse(std::uint32_t goal_id, const std::string& reason) {
    vs_nav_msgs::GoalReferenceStatus st;
    st.header.stamp = ros::Time::now();
    st.goal_id = goal_id;
    st.accepted = false;
    st.reason = reason;
    NODELET_ERROR("LandmarkDetector: goal %u refused: %s", goal_id, reason.c_str());
    last_refusal_ = "goal " + std::to_string(goal_id) + ": " + reason;
    goal_status_pub_.publish(st);
  }

  /// The reference of a goal (worker thread): the detector rebuilt on it, or the reason not.
  void useGoal(const vs_nav_msgs::GoalReference& g) {
    vs_nav_msgs::GoalReferenceStatus st;
    st.header.stamp = ros::Time::now();
    st.goal_id = g.goal_id;
    std::string why;
    const cv::Mat ref = toMat(g.reference, &why);
    const Quad region = quadOf(g.region);
    std::unique_ptr<LandmarkDetector> det;
    std::string camera_problem;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      if (!rectifier_) camera_problem = camera_problem_;  // a camera_info was refused
    }
    if (!camera_problem.empty()) {
      st.reason = "the camera is unusable: " + camera_problem;
    } else if (ref.empty()) {
      st.reason = "the reference image is unusable: " + why;
    } else if (!vs_nav_common::checkReferenceRegion(g.region).empty()) {
      st.reason = vs_nav_common::checkReferenceRegion(g.region);
    } else if (!vs_nav_common::checkPosterSize(g.poster_size).empty()) {
      st.reason = vs_nav_common::checkPosterSize(g.poster_size);
    } else {
      try {
        det = std::make_unique<LandmarkDetector>(ref, region, params_);
      } catch (const std::invalid_argument& e) {
        st.reason = e.what();
      }
    }
    if (!det) {
      std::lock_guard<std::mutex> lock(mutex_);
      refuse(g.goal_id, st.reason);
      return;
    }
    st.accepted = true;
    st.features = static_cast<std::uint32_t>(det->referenceKeypoints());
    {
      std::lock_guard<std::mutex> lock(mutex_);
      detector_ = std::move(det);
      reference_problem_.clear();
      region_ = detector_->region();
      poster_size_.reset();
      if (g.poster_size.size() == 2) poster_size_ = Vec2(g.poster_size[0], g.poster_size[1]);
      goal_id_ = g.goal_id;
      requested_ = true;  // look at once
    }
    NODELET_INFO("LandmarkDetector: goal %u: reference %dx%d with %u SIFT features in its region", g.goal_id, ref.cols,
                 ref.rows, st.features);
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = "reference";
    reference_pub_.publish(toImageMsg(ref, h));
    goal_status_pub_.publish(st);
  }

  void onGoal(const vs_nav_msgs::GoalReference::ConstPtr& m) {
    std::lock_guard<std::mutex> lock(mutex_);
    if (!start_problem_.empty()) {
      refuse(m->goal_id, start_problem_);
      return;
    }
    pending_goal_ = m;
    cv_.notify_all();
  }

  bool loadReference() {
    cv::Mat ref;
    if (!from_sim_) {
      ref = cv::imread(reference_file_, cv::IMREAD_COLOR);
      if (ref.empty()) {
        NODELET_FATAL("LandmarkDetector: cannot read the reference image '%s'", reference_file_.c_str());
        return false;
      }
    } else {
      // the goal's reference image: the simulator renders the camera at the goal pose
      ros::NodeHandle nh;
      // waiting for the simulator, but not past an unload (stop_)
      const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(30.0);
      while (!stop_ && ros::ok() && !ros::service::exists(render_service_, false) && ros::WallTime::now() < give_up)
        ros::WallDuration(0.1).sleep();
      if (stop_ || !ros::service::exists(render_service_, false)) {
        NODELET_FATAL("LandmarkDetector: no service %s to render the reference image", render_service_.c_str());
        return false;
      }
      vs_nav_msgs::RenderCamera srv;
      srv.request.pose.x = goal_[0];
      srv.request.pose.y = goal_[1];
      srv.request.pose.theta = goal_[2];
      if (!ros::service::call(render_service_, srv) || !srv.response.success) {
        NODELET_FATAL("LandmarkDetector: rendering the reference failed: %s", srv.response.message.c_str());
        return false;
      }
      std::string why;
      ref = toMat(srv.response.image, &why);
      if (ref.empty()) {
        NODELET_FATAL("LandmarkDetector: the rendered reference is unusable: %s", why.c_str());
        return false;
      }
      // the region: the largest poster wholly in the reference view, unless given
      if (region_.empty()) region_ = largestQuad(srv.response.poster_corners);
    }
    std::unique_ptr<LandmarkDetector> det;
    try {
      det = std::make_unique<LandmarkDetector>(ref, region_, params_);
    } catch (const std::invalid_argument& e) {
      NODELET_FATAL("LandmarkDetector: bad reference: %s", e.what());
      return false;
    }
    const int features = det->referenceKeypoints();
    {
      std::lock_guard<std::mutex> lock(mutex_);  // (/diagnostics reads it)
      detector_ = std::move(det);
    }
    char size[64] = "not given (measured from the motion)";
    if (poster_size_) std::snprintf(size, sizeof size, "%.3f x %.3f m", poster_size_->x(), poster_size_->y());
    NODELET_INFO("LandmarkDetector: reference %dx%d with %d SIFT features in its region, method %s, poster size %s",
                 ref.cols, ref.rows, features, method_name_.c_str(), size);
    std_msgs::Header h;
    h.stamp = ros::Time::now();
    h.frame_id = "reference";
    reference_pub_.publish(toImageMsg(ref, h));
    return true;
  }

  void onInfo(const sensor_msgs::CameraInfo::ConstPtr& m) {
    health_->tick("camera_info");
    std::lock_guard<std::mutex> lock(mutex_);
    const auto before = rectifier_;
    rectifier_ = updateRectifier(rectifier_, toCalibration(*m), camera_rectified_, &camera_problem_);
    if (!rectifier_)
      NODELET_ERROR_THROTTLE(10.0, "LandmarkDetector: camera_info refused, no detection: %s", camera_problem_.c_str());
    else if (rectifier_ != before)
      NODELET_INFO("LandmarkDetector: camera %s", rectifier_->describe().c_str());
  }

  void onImage(const sensor_msgs::Image::ConstPtr& m) {
    health_->tick("camera image");
    std::lock_guard<std::mutex> lock(mutex_);
    latest_ = m;
    cv_.notify_all();
  }

  void onRequest(const std_msgs::Empty::ConstPtr&) {
    std::lock_guard<std::mutex> lock(mutex_);
    requested_ = true;
    cv_.notify_all();
  }

  void run() {
    // the launch's reference, if it has one (a failure leaves the detector waiting for a goal)
    if ((from_sim_ || !reference_file_.empty()) && !loadReference()) {
      NODELET_ERROR("LandmarkDetector: no usable reference at start: waiting for a goal (landmark/goal)");
      std::lock_guard<std::mutex> lock(mutex_);
      reference_problem_ = "the launch's reference is unusable (see the log): waiting for a goal";
    }
    ros::Time last;
    while (!stop_ && ros::ok()) {
      sensor_msgs::Image::ConstPtr img;
      std::shared_ptr<const Rectifier> rectifier;
      vs_nav_msgs::GoalReference::ConstPtr goal;
      {
        std::unique_lock<std::mutex> lock(mutex_);
        cv_.wait_for(lock, std::chrono::milliseconds(100), [&] {
          return stop_ || pending_goal_ ||
                 (detector_ && (requested_ || continuous_) && latest_ && latest_->header.stamp != last);
        });
        if (stop_) return;
        goal.swap(pending_goal_);
      }
      if (goal) {
        useGoal(*goal);
        continue;
      }
      {
        std::unique_lock<std::mutex> lock(mutex_);
        if (!(detector_ && (requested_ || continuous_) && latest_ && latest_->header.stamp != last)) continue;
        img = latest_;
        rectifier = rectifier_;
        if (!rectifier) {
          NODELET_WARN_THROTTLE(5.0, "LandmarkDetector: %s",
                                camera_problem_.empty() ? "waiting for camera_info" : camera_problem_.c_str());
          last = img->header.stamp;  // this image is spent: else the wait above returns at once (100 % CPU)
          continue;
        }
        requested_ = false;
      }
      last = img->header.stamp;
      std::string why;
      cv::Mat frame = toMat(*img, &why);
      if (!frame.empty()) {
        try {
          frame = rectifier->rectify(frame);
        } catch (const std::invalid_argument& e) {
          why = e.what();
          frame = cv::Mat();
        }
      }
      if (frame.empty()) {
        NODELET_WARN_THROTTLE(2.0, "LandmarkDetector: image skipped: %s", why.c_str());
        std::lock_guard<std::mutex> lock(mutex_);
        last_result_ = "image skipped: " + why;
        requested_ = true;  // try the next one
        continue;
      }
      const Detection d = detector_->detect(frame, rectifier->intrinsics());  // (only this thread replaces detector_)
      auto msg = toMsg(d, detector_->region(), img->header, method_name_, poster_size_);
      msg.goal_id = goal_id_;
      pub_.publish(msg);
      {
        char r[160];
        if (d.found)
          std::snprintf(r, sizeof r, "found, %d inliers of %d matches%s, %.0f ms", d.inliers, d.matches,
                        d.verified ? " (few: the appearance confirmed)" : "", d.ms_total);
        else std::snprintf(r, sizeof r, "not found: %.120s", d.reason.c_str());
        std::lock_guard<std::mutex> lock(mutex_);
        last_result_ = r;
      }
      if (d.found)
        NODELET_INFO("LandmarkDetector: found, %d inliers of %d matches%s (NCC %.2f), %.0f ms", d.inliers, d.matches,
                     d.verified ? ", few: the appearance confirmed" : "", d.ncc, d.ms_total);
      else
        NODELET_INFO_THROTTLE(2.0, "LandmarkDetector: not found: %s (%.0f ms)", d.reason.c_str(), d.ms_total);
    }
  }

  std::string reference_file_, render_service_, method_name_;
  bool from_sim_ = false, continuous_ = false;
  std::vector<double> goal_;
  Quad region_;
  std::optional<Vec2> poster_size_;
  DetectorParams params_;
  std::unique_ptr<LandmarkDetector> detector_;
  ros::Publisher pub_, reference_pub_, goal_status_pub_;
  std::unique_ptr<image_transport::ImageTransport> image_transport_;
  image_transport::Subscriber image_sub_;
  ros::Subscriber info_sub_, request_sub_, goal_sub_;
  vs_nav_msgs::GoalReference::ConstPtr pending_goal_;  ///< a goal's reference not yet used
  std::uint32_t goal_id_ = 0;                          ///< the reference's goal (0: the launch's)
  std::mutex mutex_;
  std::condition_variable cv_;
  sensor_msgs::Image::ConstPtr latest_;
  std::shared_ptr<const Rectifier> rectifier_;  ///< from camera_info (null: none usable yet)
  std::string camera_problem_;                 ///< why the last camera_info was refused
  std::string start_problem_;                  ///< why the detector did not start ("" = it did)
  std::string last_result_, last_refusal_;     ///< for /diagnostics
  std::string reference_problem_;              ///< why the launch's reference was not usable
  std::unique_ptr<vs_nav_common::NodeHealth> health_;
  bool camera_rectified_ = false;              ///< the camera topic is image_rect (P used as it comes)
  bool requested_ = false;
  bool finished_ = false;  ///< the worker has returned (mutex_)
  std::atomic<bool> stop_{false};
  std::thread worker_;
};

}  // namespace vs_nav_perception

PLUGINLIB_EXPORT_CLASS(vs_nav_perception::LandmarkDetectorNodelet, nodelet::Nodelet)
