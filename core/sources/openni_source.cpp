#include "core/sources/openni_source.h"

#include <chrono>
#include <cmath>
#include <cstring>
#include <thread>

#include <OpenNI.h>
#include <opencv2/imgproc.hpp>

#include "core/util/error.h"

namespace opensf {
namespace {

constexpr int kFrameTimeoutMs = 3000;

// OpenNI2 is process-wide and started once. It is never shut down: its
// drivers run threads that outlive Device::close (the Dummy driver's does), and
// OpenNI::shutdown unloads the driver under them, which crashes the process.
void ensureOpenNI() {
  static const std::string failure = [] {
    return openni::OpenNI::initialize() == openni::STATUS_OK
               ? std::string()
               : std::string("OpenNI2 could not start: ") + openni::OpenNI::getExtendedError();
  }();
  if (!failure.empty()) throw Error(failure);
}

std::string lastError() {
  const char* e = openni::OpenNI::getExtendedError();
  return e && *e ? std::string(": ") + e : std::string();
}

std::string deviceList() {
  const auto devices = listOpenNIDevices();
  if (devices.empty()) return "OpenNI2 sees no device";
  std::string out = "OpenNI2 sees";
  for (const auto& d : devices) out += " [" + std::to_string(d.index) + "] " + d.name + " (" + d.uri + ")";
  return out;
}

CameraIntrinsics intrinsicsFor(const openni::VideoStream& depth, int width, int height,
                               std::vector<std::string>& notes) {
  const double hfov = depth.getHorizontalFieldOfView();
  const double vfov = depth.getVerticalFieldOfView();
  if (!(hfov > 0.1 && hfov < 3.0 && vfov > 0.1 && vfov < 3.0)) {
    notes.push_back("the device reports no field of view: Kinect v1 nominal intrinsics");
    return CameraIntrinsics::kinectV1(width, height);
  }
  CameraIntrinsics c;
  c.width = width;
  c.height = height;
  c.fx = width / (2.0 * std::tan(hfov / 2.0));
  c.fy = height / (2.0 * std::tan(vfov / 2.0));
  c.cx = (width - 1) / 2.0;
  c.cy = (height - 1) / 2.0;
  return c;
}

// Depth frames in millimetres whatever the device's depth unit.
cv::Mat1w depthMillimetres(const openni::VideoFrameRef& f) {
  const cv::Mat1w view(f.getHeight(), f.getWidth(), const_cast<std::uint16_t*>(static_cast<const std::uint16_t*>(f.getData())),
                       static_cast<std::size_t>(f.getStrideInBytes()));
  const auto format = f.getVideoMode().getPixelFormat();
  if (format == openni::PIXEL_FORMAT_DEPTH_1_MM) return view.clone();
  if (format == openni::PIXEL_FORMAT_DEPTH_100_UM) {
    cv::Mat1w mm;
    view.convertTo(mm, CV_16U, 0.1);
    return mm;
  }
  throw Error("OpenNI2 depth stream has pixel format " + std::to_string(static_cast<int>(format)) +
              ", expected depth in 1 mm or 100 um units");
}

}  // namespace

std::vector<OpenNIDeviceInfo> listOpenNIDevices() {
  ensureOpenNI();
  openni::Array<openni::DeviceInfo> list;
  openni::OpenNI::enumerateDevices(&list);
  std::vector<OpenNIDeviceInfo> out;
  for (int i = 0; i < list.getSize(); ++i)
    out.push_back({i, list[i].getUri(), list[i].getName(), list[i].getVendor()});
  return out;
}

// Owns the OpenNI2 objects in the order they must be torn down: recorder,
// then streams, then the device.
class OpenNIStreams {
 public:
  OpenNIStreams() { ensureOpenNI(); }
  ~OpenNIStreams() {
    if (recorder.isValid()) {
      recorder.stop();
      recorder.destroy();
    }
    bool stopped = false;
    for (auto* s : {&color, &depth}) {
      if (s->isValid()) {
        s->stop();
        stopped = true;
      }
    }
    // Debian's Dummy driver (OpenNI2 2.2) stops a stream by clearing a flag
    // and never joins its thread, which wakes up to a freed stream if it is
    // destroyed at once (a crash, seen in Release builds). Two frame periods
    // let the thread see the flag and end.
    if (stopped) std::this_thread::sleep_for(std::chrono::milliseconds(70));
    for (auto* s : {&color, &depth})
      if (s->isValid()) s->destroy();
    if (device.isValid()) device.close();
  }

  void openDepth(const std::string& what) {
    if (depth.create(device, openni::SENSOR_DEPTH) != openni::STATUS_OK)
      throw Error(what + " has no depth stream" + lastError());
  }
  void start(const std::string& what) {
    if (depth.start() != openni::STATUS_OK) throw Error(what + ": depth stream does not start" + lastError());
    if (color.isValid() && color.start() != openni::STATUS_OK)
      throw Error(what + ": colour stream does not start" + lastError());
  }
  // Waits for the next depth frame (and takes the newest colour frame).
  bool readInto(Frame& frame, const std::string& what) {
    openni::VideoStream* streams[] = {&depth};
    int ready = -1;
    const auto rc = openni::OpenNI::waitForAnyStream(streams, 1, &ready, kFrameTimeoutMs);
    if (rc != openni::STATUS_OK)
      throw Error(what + ": no depth frame for " + std::to_string(kFrameTimeoutMs / 1000) + " s (unplugged?)");
    openni::VideoFrameRef f;
    if (depth.readFrame(&f) != openni::STATUS_OK || !f.isValid())
      throw Error(what + ": reading a depth frame failed" + lastError());
    frame.depth = depthMillimetres(f);
    frame.index = f.getFrameIndex();
    frame.timestamp = static_cast<double>(f.getTimestamp()) * 1e-6;
    frame.truth.reset();
    frame.color.release();
    if (color.isValid()) {
      openni::VideoFrameRef c;
      openni::VideoStream* cs[] = {&color};
      if (openni::OpenNI::waitForAnyStream(cs, 1, &ready, 0) == openni::STATUS_OK &&
          color.readFrame(&c) == openni::STATUS_OK && c.getVideoMode().getPixelFormat() == openni::PIXEL_FORMAT_RGB888) {
        const cv::Mat rgb(c.getHeight(), c.getWidth(), CV_8UC3, const_cast<void*>(c.getData()),
                          static_cast<std::size_t>(c.getStrideInBytes()));
        cv::cvtColor(rgb, frame.color, cv::COLOR_RGB2BGR);
      }
    }
    return true;
  }

  openni::Device device;
  openni::VideoStream depth;
  openni::VideoStream color;
  openni::Recorder recorder;
};

OpenNIDeviceSource::OpenNIDeviceSource(const std::string& index_or_uri, const OpenNIParams& params)
    : streams_(std::make_unique<OpenNIStreams>()) {
  std::string uri = index_or_uri;
  const bool numeric = !uri.empty() && uri.find_first_not_of("0123456789") == std::string::npos;
  if (uri.empty() || numeric) {
    const auto devices = listOpenNIDevices();
    const int index = numeric ? std::stoi(uri) : 0;
    if (devices.empty())
      throw Error("openni: no OpenNI2 device found (plugged in, and may this user access USB?); "
                  "openni:Dummy opens OpenNI2's test device");
    if (index >= static_cast<int>(devices.size()))
      throw Error("openni: device index " + std::to_string(index) + " is out of range; " + deviceList());
    uri = devices[static_cast<std::size_t>(index)].uri;
  }
  const std::string what = "openni:" + uri;
  if (streams_->device.open(uri.c_str()) != openni::STATUS_OK)
    throw Error(what + " cannot be opened (unplugged or busy?)" + lastError() + "; " + deviceList());
  streams_->openDepth(what);

  // The nearest depth mode to the one asked for, in mm.
  int want_w = 640, want_h = 480;
  std::sscanf(params.resolution.c_str(), "%dx%d", &want_w, &want_h);
  const auto& modes = streams_->device.getSensorInfo(openni::SENSOR_DEPTH)->getSupportedVideoModes();
  int best = -1;
  long best_cost = 0;
  for (int i = 0; i < modes.getSize(); ++i) {
    const auto f = modes[i].getPixelFormat();
    if (f != openni::PIXEL_FORMAT_DEPTH_1_MM && f != openni::PIXEL_FORMAT_DEPTH_100_UM) continue;
    const long cost = std::labs(modes[i].getResolutionX() - want_w) * 1000L + std::labs(modes[i].getFps() - params.fps) +
                      (f == openni::PIXEL_FORMAT_DEPTH_1_MM ? 0 : 1);
    if (best < 0 || cost < best_cost) {
      best = i;
      best_cost = cost;
    }
  }
  if (best < 0) throw Error(what + " offers no depth mode in millimetres");
  streams_->depth.setVideoMode(modes[best]);
  const auto mode = streams_->depth.getVideoMode();
  if (mode.getResolutionX() != want_w || mode.getFps() != params.fps)
    info_.notes.push_back("asked for " + params.resolution + " at " + std::to_string(params.fps) + " fps; the device gives " +
                          std::to_string(mode.getResolutionX()) + "x" + std::to_string(mode.getResolutionY()) +
                          " at " + std::to_string(mode.getFps()) + " fps");
  streams_->depth.setMirroringEnabled(params.mirror);

  if (params.color || params.register_depth) {
    if (!streams_->device.hasSensor(openni::SENSOR_COLOR) ||
        streams_->color.create(streams_->device, openni::SENSOR_COLOR) != openni::STATUS_OK) {
      info_.notes.push_back("the device has no colour stream");
    } else {
      streams_->color.setMirroringEnabled(params.mirror);
    }
  }
  if (params.register_depth) {
    if (streams_->device.isImageRegistrationModeSupported(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR))
      streams_->device.setImageRegistrationMode(openni::IMAGE_REGISTRATION_DEPTH_TO_COLOR);
    else
      info_.notes.push_back("the device cannot register depth to colour");
  }
  if (!params.color && streams_->color.isValid()) streams_->color.destroy();
  streams_->start(what);

  const openni::DeviceInfo& device_info = streams_->device.getDeviceInfo();
  info_.kind = "openni";
  info_.name = what;
  info_.description = std::string(device_info.getVendor()) + " " + device_info.getName() + " through OpenNI2";
  info_.intrinsics = intrinsicsFor(streams_->depth, mode.getResolutionX(), mode.getResolutionY(), info_.notes);
  info_.fps = mode.getFps();
  info_.has_color = streams_->color.isValid();
}

OpenNIDeviceSource::~OpenNIDeviceSource() = default;

bool OpenNIDeviceSource::read(Frame& frame) { return streams_->readInto(frame, info_.name); }

void OpenNIDeviceSource::startOniRecording(const std::filesystem::path& file) {
  if (streams_->recorder.isValid()) throw Error(info_.name + " is already recording to .oni");
  if (file.extension() != ".oni") throw Error(file.string() + ": an OpenNI2 recording must end in .oni");
  std::error_code ec;
  if (std::filesystem::exists(file, ec)) throw Error(file.string() + " exists; choose a new file");
  if (streams_->recorder.create(file.string().c_str()) != openni::STATUS_OK)
    throw Error("cannot create " + file.string() + lastError());
  streams_->recorder.attach(streams_->depth, false);
  if (streams_->color.isValid()) streams_->recorder.attach(streams_->color, true);
  if (streams_->recorder.start() != openni::STATUS_OK) {
    streams_->recorder.destroy();
    throw Error("cannot start recording to " + file.string() + lastError());
  }
}

void OpenNIDeviceSource::stopOniRecording() {
  if (!streams_->recorder.isValid()) return;
  streams_->recorder.stop();
  streams_->recorder.destroy();
}

bool OpenNIDeviceSource::isRecordingOni() const { return streams_->recorder.isValid(); }

OniFileSource::OniFileSource(const std::filesystem::path& file) : streams_(std::make_unique<OpenNIStreams>()) {
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) throw Error(file.string() + " does not exist");
  if (!std::filesystem::is_regular_file(file, ec)) throw Error(file.string() + " is not a file");
  {
    // OpenNI2 accepts anything; check the file's own signature first.
    std::FILE* f = std::fopen(file.string().c_str(), "rb");
    char magic[4] = {};
    const bool ok = f && std::fread(magic, 1, 4, f) == 4 && std::memcmp(magic, "NI10", 4) == 0;
    if (f) std::fclose(f);
    if (!ok) throw Error(file.string() + " is not an OpenNI recording (.oni)");
  }
  const std::string what = file.string();
  if (streams_->device.open(what.c_str()) != openni::STATUS_OK)
    throw Error(what + " cannot be played (truncated or corrupt .oni?)" + lastError());
  streams_->openDepth(what);
  auto* playback = streams_->device.getPlaybackControl();
  if (!playback) throw Error(what + " has no playback control");
  playback->setRepeatEnabled(false);
  // Manual speed: every read() yields the next frame, as fast as the caller
  // reads; pacing and repeat are done by the Prefetcher like any recording.
  playback->setSpeed(-1.0f);
  const int count = playback->getNumberOfFrames(streams_->depth);
  if (count <= 0) throw Error(what + " holds no depth frames");
  streams_->start(what);
  const auto mode = streams_->depth.getVideoMode();
  info_.kind = "oni";
  info_.name = what;
  info_.description = "OpenNI2 recording";
  info_.intrinsics = intrinsicsFor(streams_->depth, mode.getResolutionX(), mode.getResolutionY(), info_.notes);
  info_.fps = mode.getFps() > 0 ? mode.getFps() : 30;
  info_.frame_count = count;
}

OniFileSource::~OniFileSource() = default;

bool OniFileSource::read(Frame& frame) {
  if (position_ >= info_.frame_count) return false;
  streams_->readInto(frame, info_.name);
  frame.index = position_++;
  return true;
}

void OniFileSource::seek(std::int64_t index) {
  checkFrameIndex(index);
  // OpenNI2 numbers recorded frames from 1.
  if (streams_->device.getPlaybackControl()->seek(streams_->depth, static_cast<int>(index) + 1) != openni::STATUS_OK)
    throw Error(info_.name + ": seeking to frame " + std::to_string(index) + " failed" + lastError());
  position_ = index;
}

}  // namespace opensf
