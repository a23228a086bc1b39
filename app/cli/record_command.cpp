#include <atomic>
#include <chrono>
#include <csignal>
#include <iostream>

#include "cli/cli_common.h"
#include "core/io/background_recorder.h"
#include "core/params/preset.h"
#include "core/sources/openni_source.h"
#include "core/sources/prefetcher.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"

namespace opensf::cli {
namespace {

std::atomic<bool> interrupted{false};

void onInterrupt(int) { interrupted = true; }

}  // namespace

void addCommandRecord(CLI::App& app) {
  auto* cmd = app.add_subcommand("record", "Record a source to a recording folder (or .oni from an OpenNI2 device)");
  auto input = std::make_shared<std::string>();
  auto out = std::make_shared<std::string>();
  auto frames = std::make_shared<long long>(-1);
  auto seconds = std::make_shared<double>(-1);
  auto options = std::make_shared<ParamOptions>();
  cmd->add_option("--input,-i", *input, "the source to record")->required();
  cmd->add_option("--out,-o", *out, "a new recording folder, or FILE.oni (OpenNI2 devices only)")->required();
  auto* frames_opt = cmd->add_option("--frames", *frames, "stop after this many frames");
  cmd->add_option("--seconds", *seconds, "stop after this many seconds")->excludes(frames_opt);
  options->addTo(*cmd);
  cmd->callback([=] {
    ParamSet params = options->resolve();
    const auto source = openSource(*input, params);
    const SourceInfo& info = source->info();
    if (info.frame_count < 0 && *frames < 0 && *seconds < 0)
      std::cerr << "opensf: recording a live source until Ctrl-C\n";
    std::signal(SIGINT, onInterrupt);
    const auto start = std::chrono::steady_clock::now();
    const auto done = [&](long long count) {
      if (interrupted) return true;
      if (*frames >= 0 && count >= *frames) return true;
      return *seconds >= 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= *seconds;
    };

    if (std::filesystem::path(*out).extension() == ".oni") {
      auto* device = dynamic_cast<OpenNIDeviceSource*>(source.get());
      if (!device)
        throw Error(".oni files are recorded by OpenNI2 from an OpenNI2 device (openni[:URI]); '" + *input +
                    "' is not one: record to a folder instead");
      device->startOniRecording(*out);
      Frame frame;
      long long count = 0;
      while (!done(count) && device->read(frame)) ++count;
      device->stopOniRecording();
      std::cout << "recorded " << count << " frames to " << *out << "\n";
      return;
    }

    PlaybackParams playback = params.playback;
    if (info.frame_count >= 0) {
      playback.speed = 0;         // a recording is copied as fast as the disk allows,
      playback.repeat = false;    // once (a repeat would send the timestamps backwards)
    }
    BackgroundRecorder recorder(*out, {info.name, info.intrinsics, info.fps, presetToJson(params)});
    Prefetcher prefetcher(*source, playback);
    long long count = 0;
    std::string stopped_by;
    try {
      while (!done(count)) {
        auto frame = prefetcher.next();
        if (!frame) break;
        // A recording is copied whole; a live camera is never held up by the disk.
        if (info.frame_count >= 0) recorder.recordWaiting(*frame);
        else recorder.record(*frame);
        ++count;
      }
    } catch (const Error& e) {
      stopped_by = e.what();  // the source failed: keep what was recorded
    }
    prefetcher.stop();
    const auto stats = recorder.stop();
    // Every frame the camera delivered is written or counted: the capture
    // queue drops for a slow reader, the recorder for a slow disk.
    const auto not_read = static_cast<long long>(prefetcher.dropped());
    std::cout << "recorded " << stats.written << " frames to " << *out;
    if (stats.dropped > 0 || not_read > 0) {
      std::cout << " (" << stats.dropped + not_read << " dropped:";
      if (stats.dropped > 0)
        std::cout << " " << stats.dropped << (stats.error.empty() ? " while the disk was behind" : " after the write error");
      if (stats.dropped > 0 && not_read > 0) std::cout << ",";
      if (not_read > 0) std::cout << " " << not_read << " not read from the camera in time";
      std::cout << ")";
    }
    std::cout << "\n";
    if (!stats.error.empty()) throw Error("recording stopped early: " + stats.error);
    if (!stopped_by.empty()) throw Error("the source stopped: " + stopped_by + " (the recording keeps what came before)");
  });
}

void addCommandDevices(CLI::App& app) {
  auto* cmd = app.add_subcommand("devices", "List the depth cameras this machine sees");
  cmd->callback([] {
    const auto devices = listOpenNIDevices();
    std::cout << "OpenNI2: " << devices.size() << " device(s)\n";
    for (const auto& d : devices)
      std::cout << "  openni:" << d.index << "  " << d.vendor << " " << d.name << "  (" << d.uri << ")\n";
    std::cout << "  openni:Dummy  OpenNI2's test device (no camera needed)\n";
    std::cout << "libfreenect: Kinect v1 devices open as freenect:0, freenect:1, ...\n";
  });
}

}  // namespace opensf::cli
