#pragma once
// OpenNI2 (Debian's libopenni2): PS1080 devices (Asus Xtion, PrimeSense),
// any device with an OpenNI2 driver (including its "Dummy" test device), and
// .oni recordings through OpenNI2's file device.
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "core/sources/device_params.h"
#include "core/sources/source.h"

namespace opensf {

struct OpenNIDeviceInfo {
  int index = 0;
  std::string uri;
  std::string name;
  std::string vendor;
};

// The devices OpenNI2 sees now (the Dummy device is never listed: open it by URI).
std::vector<OpenNIDeviceInfo> listOpenNIDevices();

class OpenNIStreams;  // the OpenNI2 objects, kept out of this header

// A live OpenNI2 device, opened by index ("openni:0"), URI ("openni:Dummy")
// or the first device ("openni").
class OpenNIDeviceSource final : public Source {
 public:
  OpenNIDeviceSource(const std::string& index_or_uri, const OpenNIParams& params);
  ~OpenNIDeviceSource() override;
  const SourceInfo& info() const override { return info_; }
  bool read(Frame& frame) override;

  // The manual's startRecording/stopRecording: OpenNI2's own .oni recorder,
  // recording while tracking continues.
  void startOniRecording(const std::filesystem::path& file);
  void stopOniRecording();
  bool isRecordingOni() const;

 private:
  std::unique_ptr<OpenNIStreams> streams_;
  SourceInfo info_;
};

// A .oni file played through OpenNI2's PlaybackControl, frame by frame.
class OniFileSource final : public RecordedSource {
 public:
  explicit OniFileSource(const std::filesystem::path& file);
  ~OniFileSource() override;
  const SourceInfo& info() const override { return info_; }
  bool read(Frame& frame) override;
  void seek(std::int64_t index) override;
  std::int64_t position() const override { return position_; }

 private:
  std::unique_ptr<OpenNIStreams> streams_;
  SourceInfo info_;
  std::int64_t position_ = 0;
};

}  // namespace opensf
