#include "core/sources/freenect_source.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>

#include <libfreenect.h>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace opensf {
namespace {

constexpr int kWidth = 640;
constexpr int kHeight = 480;
constexpr auto kFrameTimeout = std::chrono::seconds(3);

FreenectSource* owner(freenect_device* device) {
  return static_cast<FreenectSource*>(freenect_get_user(device));
}

void depthCallback(freenect_device* device, void* data, std::uint32_t /*timestamp*/) {
  owner(device)->onDepth(data);
}

void videoCallback(freenect_device* device, void* data, std::uint32_t /*timestamp*/) {
  owner(device)->onVideo(data);
}

freenect_depth_format depthFormat(const std::string& name) {
  if (name == "raw11") return FREENECT_DEPTH_11BIT;
  if (name == "registered") return FREENECT_DEPTH_REGISTERED;
  return FREENECT_DEPTH_MM;
}

}  // namespace

std::uint16_t FreenectSource::rawToMillimetres(std::uint16_t raw) {
  // The widely used fit of Kinect v1 disparity to metres (OpenKinect):
  // z = 0.1236 tan(raw / 2842.5 + 1.1863); 2047 means "no reading".
  static const std::array<std::uint16_t, 2048> table = [] {
    std::array<std::uint16_t, 2048> t{};
    for (int raw_value = 0; raw_value < 2047; ++raw_value) {
      const double metres = 0.1236 * std::tan(raw_value / 2842.5 + 1.1863);
      t[static_cast<std::size_t>(raw_value)] =
          metres > 0.3 && metres < 10.0 ? static_cast<std::uint16_t>(std::lround(metres * 1000.0)) : 0;
    }
    return t;
  }();
  return raw < 2047 ? table[raw] : 0;
}

FreenectSource::FreenectSource(int index, const FreenectParams& params) : params_(params) {
  if (params_.depth_format != "raw11" && std::getenv("FAKENECT_PATH"))
    throw Error("freenect: FAKENECT_PATH is set, and fakenect replays raw 11-bit dumps only; use "
                "--set freenect.depth_format=raw11");
  if (freenect_init(&context_, nullptr) < 0) throw Error("freenect: libfreenect could not start (USB)");
  freenect_set_log_level(context_, FREENECT_LOG_FATAL);
  freenect_select_subdevices(context_, static_cast<freenect_device_flags>(FREENECT_DEVICE_CAMERA | FREENECT_DEVICE_MOTOR));
  const int count = freenect_num_devices(context_);
  if (index < 0 || index >= count) {
    freenect_shutdown(context_);
    throw Error(count == 0 ? "freenect: no Kinect v1 found (libfreenect sees no device; is it plugged in and "
                             "powered, and may this user access USB?)"
                           : "freenect: device index " + std::to_string(index) + " is out of range (" +
                                 std::to_string(count) + " Kinect found, indices 0 to " + std::to_string(count - 1) + ")");
  }
  if (freenect_open_device(context_, &device_, index) < 0) {
    freenect_shutdown(context_);
    throw Error("freenect: cannot open Kinect " + std::to_string(index) + " (busy in another program?)");
  }
  freenect_set_user(device_, this);
  freenect_set_depth_mode(device_, freenect_find_depth_mode(FREENECT_RESOLUTION_MEDIUM, depthFormat(params_.depth_format)));
  freenect_set_depth_callback(device_, depthCallback);
  if (params_.color) {
    freenect_set_video_mode(device_, freenect_find_video_mode(FREENECT_RESOLUTION_MEDIUM, FREENECT_VIDEO_RGB));
    freenect_set_video_callback(device_, videoCallback);
    freenect_start_video(device_);
  }
  freenect_set_tilt_degs(device_, params_.tilt_degrees);
  if (freenect_start_depth(device_) < 0) {
    freenect_close_device(device_);
    freenect_shutdown(context_);
    throw Error("freenect: Kinect " + std::to_string(index) + " does not stream depth");
  }
  info_.kind = "freenect";
  info_.name = "freenect:" + std::to_string(index);
  info_.description = "Kinect v1 " + std::to_string(index) + " through libfreenect (" + params_.depth_format + ")";
  info_.intrinsics = CameraIntrinsics::kinectV1();
  info_.fps = 30;
  info_.has_color = params_.color;
  events_ = std::thread([this] { eventLoop(); });
}

FreenectSource::~FreenectSource() {
  {
    std::lock_guard lock(mutex_);
    running_ = false;
  }
  if (events_.joinable()) events_.join();
  freenect_stop_depth(device_);
  if (params_.color) freenect_stop_video(device_);
  freenect_close_device(device_);
  freenect_shutdown(context_);
}

void FreenectSource::eventLoop() {
  while (true) {
    {
      std::lock_guard lock(mutex_);
      if (!running_) return;
    }
    timeval timeout{0, 100000};
    if (freenect_process_events_timeout(context_, &timeout) < 0) {
      std::lock_guard lock(mutex_);
      failed_ = true;
      frame_ready_.notify_all();
      return;
    }
  }
}

void FreenectSource::onDepth(const void* data) {
  std::lock_guard lock(mutex_);
  latest_depth_.create(kHeight, kWidth);
  // Copied byte-wise first: fakenect hands over a buffer at an odd address.
  std::memcpy(latest_depth_.ptr(), data, sizeof(std::uint16_t) * kWidth * kHeight);
  if (params_.depth_format == "raw11")
    for (auto& d : latest_depth_) d = rawToMillimetres(d);
  // Frame times come from the host clock at arrival: the device counter's
  // units are not documented, and fakenect replays its own.
  const auto now = std::chrono::steady_clock::now();
  if (frames_received_ == 0) first_arrival_ = now;
  latest_arrival_ = now;
  ++frames_received_;
  frame_ready_.notify_all();
}

void FreenectSource::onVideo(const void* data) {
  const cv::Mat rgb(kHeight, kWidth, CV_8UC3, const_cast<void*>(data));
  std::lock_guard lock(mutex_);
  cv::cvtColor(rgb, latest_color_, cv::COLOR_RGB2BGR);
}

bool FreenectSource::read(Frame& frame) {
  std::unique_lock lock(mutex_);
  const std::uint64_t want = frames_read_ + 1;
  if (!frame_ready_.wait_for(lock, kFrameTimeout, [&] { return failed_ || frames_received_ >= want; }))
    throw Error(info_.name + ": no depth frame for 3 s (unplugged?)");
  if (frames_received_ < want) throw Error(info_.name + ": the device stopped streaming (unplugged?)");
  frames_read_ = frames_received_;  // a slow reader gets the newest frame; the device drops the rest
  frame.depth = latest_depth_.clone();
  frame.color = params_.color ? latest_color_.clone() : cv::Mat3b();
  frame.index = static_cast<std::int64_t>(frames_received_ - 1);
  frame.timestamp = std::chrono::duration<double>(latest_arrival_ - first_arrival_).count();
  frame.truth.reset();
  return true;
}

void FreenectSource::setTilt(double degrees) {
  params_.tilt_degrees = degrees;
  freenect_set_tilt_degs(device_, degrees);
}

}  // namespace opensf
