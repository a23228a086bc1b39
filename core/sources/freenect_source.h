#pragma once
// A live Kinect v1 through libfreenect (the Linux route for the original
// Kinect). Tested without a camera through libfreenect's fakenect replay
// library (LD_LIBRARY_PATH=.../fakenect, FAKENECT_PATH=dump folder).
#include <array>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include "core/sources/device_params.h"
#include "core/sources/source.h"

struct _freenect_context;
struct _freenect_device;

namespace opensf {

class FreenectSource final : public Source {
 public:
  // Throws Error when libfreenect finds no device at `index`.
  FreenectSource(int index, const FreenectParams& params);
  ~FreenectSource() override;
  FreenectSource(const FreenectSource&) = delete;
  FreenectSource& operator=(const FreenectSource&) = delete;

  const SourceInfo& info() const override { return info_; }
  bool read(Frame& frame) override;
  void setTilt(double degrees);

  // Kinect v1 raw 11-bit disparity to millimetres (0 = no reading).
  static std::uint16_t rawToMillimetres(std::uint16_t raw);

  // libfreenect's C callbacks land here.
  void onDepth(const void* data);
  void onVideo(const void* data);

 private:
  void eventLoop();

  SourceInfo info_;
  FreenectParams params_;
  _freenect_context* context_ = nullptr;
  _freenect_device* device_ = nullptr;
  std::thread events_;
  std::mutex mutex_;
  std::condition_variable frame_ready_;
  cv::Mat1w latest_depth_;
  cv::Mat3b latest_color_;
  std::chrono::steady_clock::time_point first_arrival_, latest_arrival_;
  std::uint64_t frames_received_ = 0;
  std::uint64_t frames_read_ = 0;
  bool running_ = true;
  bool failed_ = false;
};

}  // namespace opensf
