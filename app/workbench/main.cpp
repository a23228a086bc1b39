// opensf-workbench: the GUI. Interactive by default; --screenshot, --script
// and --measure-frames drive the same session commands the buttons post and
// exit, which is how the GUI tests and the docs' screenshots run it.
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <numeric>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include <CLI/CLI.hpp>
#include <imgui.h>
#include <nlohmann/json.hpp>

#include "core/params/param_table.h"
#include "core/params/preset.h"
#include "core/session/script.h"
#include "core/session/tracking_session.h"
#include "core/util/error.h"
#include "core/util/file_util.h"
#include "ui/app_window.h"
#include "ui/gl/gl.h"
#include "ui/gl/screenshot.h"
#include "ui/workbench.h"

namespace opensf {
namespace {

// The built-in synthetic scene (another issue). Until it is built,
// openSource() says so and the window shows that error; nothing else changes.
constexpr const char* kDefaultSource = "synthetic:demo";
constexpr double kIdleFrameSeconds = 1.0 / 60.0;

struct Options {
  std::string source = kDefaultSource;
  std::string preset;
  std::vector<std::string> sets;
  std::string screenshot;
  int frames = 1;
  std::string script;
  std::string size = "1280x800";
  std::string shaders;
  std::string state_file;
  int measure_frames = 0;
  bool list_windows = false;
  bool paused = false;
};

std::pair<int, int> parseSize(const std::string& text) {
  int w = 0, h = 0;
  char x = 0;
  if (std::sscanf(text.c_str(), "%d%c%d", &w, &x, &h) != 3 || x != 'x' || w < 320 || h < 240 || w > 8192 || h > 8192)
    throw Error("--size '" + text + "': expected WIDTHxHEIGHT, at least 320x240 (e.g. 1280x800)");
  return {w, h};
}

// --shaders DIR, else shaders/ beside the binary (installed), else the
// source tree's (a build that is not installed).
std::filesystem::path findShaderDir(const std::string& override_dir) {
  if (!override_dir.empty()) return override_dir;
  std::error_code ec;
  const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec && std::filesystem::is_directory(exe.parent_path() / "shaders", ec)) return exe.parent_path() / "shaders";
  return OPENSF_SHADER_SOURCE_DIR;
}

ParamSet initialParams(const Options& options) {
  ParamSet params;
  if (!options.preset.empty()) loadPreset(options.preset, params);
  ParamTable table(params);
  for (const std::string& assignment : options.sets) table.setFromText(assignment);
  // Scripted runs must be deterministic: nothing moves unless a line says so.
  if (options.paused || !options.script.empty() || !options.screenshot.empty()) params.playback.pause = true;
  return params;
}

// The script that --screenshot FILE --frames N stands for: frames 0..N-1
// are processed one by one (not by wall clock), then the window is saved.
std::string screenshotScript(const Options& options) {
  std::string text;
  if (options.frames > 1) text += "step " + std::to_string(options.frames - 1) + "\n";
  text += "wait 3\nscreenshot " + options.screenshot + "\nquit\n";
  return text;
}

class StateFile {
 public:
  explicit StateFile(std::filesystem::path file) : file_(std::move(file)) {}
  // Rewritten when what it reports changes; for tests that drive the window.
  void update(const SessionStatus& status) {
    if (file_.empty()) return;
    nlohmann::json state = {{"source", status.source_name}, {"frame", status.frame_index},
                            {"playing", status.playing},    {"frames_processed", status.frames_processed},
                            {"error", status.error},        {"recording", status.recording},
                            {"recording_folder", status.recording_folder}};
    const std::string text = state.dump() + "\n";
    if (text == last_) return;
    writeFileAtomically(file_, text);
    last_ = text;
  }

 private:
  std::filesystem::path file_;
  std::string last_;
};

class ScreenshotRequest final : public ScriptHost {
 public:
  void requestScreenshot(const std::filesystem::path& file) override { file_ = file; }
  void requestLayoutReset() override { layout_reset_ = true; }
  bool takeLayoutReset() { return std::exchange(layout_reset_, false); }
  void setViewOption(const std::string& option, int value) override { view_options_.emplace_back(option, value); }
  std::vector<std::pair<std::string, int>> takeViewOptions() { return std::exchange(view_options_, {}); }
  std::optional<std::filesystem::path> take() {
    auto file = std::move(file_);
    file_.reset();
    return file;
  }

 private:
  std::optional<std::filesystem::path> file_;
  bool layout_reset_ = false;
  std::vector<std::pair<std::string, int>> view_options_;
};

class FrameTimer {
 public:
  void add(double ms) {
    recent_.push_back(ms);
    if (recent_.size() > 60) recent_.erase(recent_.begin());
  }
  double meanMs() const {
    return recent_.empty() ? 0.0 : std::accumulate(recent_.begin(), recent_.end(), 0.0) / static_cast<double>(recent_.size());
  }

 private:
  std::vector<double> recent_;
};

// One UI frame's time, split where the work is: building the windows (ImGui
// and the panels' CPU images and texture uploads), submitting the draw
// lists, and the swap (where a software renderer finishes rasterising).
struct FrameSplit {
  double total = 0, build = 0, render = 0, swap = 0;
};

double medianOf(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

void printMeasurement(const std::vector<FrameSplit>& frames, int width, int height, const ui::Workbench& workbench) {
  std::vector<double> ms, build, render, swap;
  for (const FrameSplit& f : frames) {
    ms.push_back(f.total);
    build.push_back(f.build);
    render.push_back(f.render);
    swap.push_back(f.swap);
  }
  std::sort(ms.begin(), ms.end());
  const double mean = std::accumulate(ms.begin(), ms.end(), 0.0) / static_cast<double>(ms.size());
  const auto* renderer = reinterpret_cast<const char*>(glGetString(GL_RENDERER));
  std::printf("ui frame time over %zu frames at %dx%d, all panels open: mean %.2f ms, median %.2f ms, "
              "p95 %.2f ms, max %.2f ms (OpenGL renderer: %s)\n",
              ms.size(), width, height, mean, ms[ms.size() / 2], ms[ms.size() * 95 / 100], ms.back(),
              renderer != nullptr ? renderer : "unknown");
  std::printf("median split: build %.2f ms (windows, panel images, uploads), render %.2f ms (draw lists), "
              "swap %.2f ms (rasterising, present)\n",
              medianOf(build), medianOf(render), medianOf(swap));
  std::printf("panels' CPU build, mean / max ms:");
  for (const auto& [title, all] : workbench.panelTimes()) {
    if (all.size() < frames.size()) continue;
    const std::vector<double> last(all.end() - static_cast<std::ptrdiff_t>(frames.size()), all.end());
    const double sum = std::accumulate(last.begin(), last.end(), 0.0);
    std::printf("  %s %.2f / %.1f", title.c_str(), sum / static_cast<double>(last.size()),
                *std::max_element(last.begin(), last.end()));
  }
  std::printf("\n");
}

int runWorkbench(const Options& options) {
  const auto [width, height] = parseSize(options.size);
  std::optional<ScriptRunner> script;
  if (!options.script.empty() && !options.screenshot.empty())
    throw Error("--script and --screenshot do not combine: put 'screenshot FILE' in the script");
  if (!options.script.empty()) script.emplace(loadScript(options.script), options.script);
  if (!options.screenshot.empty()) script.emplace(parseScript(screenshotScript(options), "--screenshot"), "--screenshot");

  TrackingSession session(initialParams(options));
  const std::filesystem::path config = ui::userConfigDir();
  const bool measuring = options.measure_frames > 0;
  // The window (GL context, ImGui) outlives the workbench, whose panels own
  // GL objects; keys reach the workbench once it exists.
  ui::Workbench* key_target = nullptr;
  ui::AppWindow window(width, height, "OpenSF Workbench", config.empty() ? config : config / "workbench.ini",
                       [&key_target](int key, int mods) {
                         if (key_target != nullptr) key_target->queueKey(key, mods);
                       },
                       !measuring);
  ui::Workbench workbench(session, findShaderDir(options.shaders));
  key_target = &workbench;
  workbench.installSettingsHandler();
  if (config.empty()) workbench.statusLine().show("no config folder (HOME unset): the layout is not saved");
  // The script's first 'open' would replace this one; open it anyway so
  // a script can start with a step.
  session.post(command::Open{options.source});
  if (measuring) {
    workbench.showAllPanels();
    session.post(command::SetRepeat{true});
    if (!options.paused) session.post(command::Play{});
  }

  ScreenshotRequest screenshots;
  StateFile state(options.state_file);
  FrameTimer timer;
  std::vector<FrameSplit> measured;
  int frame = 0;
  int exit_code = 0;
  while (!window.shouldClose() && !workbench.quitRequested()) {
    const auto start = std::chrono::steady_clock::now();
    const auto since = [](std::chrono::steady_clock::time_point t) {
      return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t).count();
    };
    if (screenshots.takeLayoutReset()) workbench.resetLayout();
    for (const auto& [option, value] : screenshots.takeViewOptions()) workbench.setViewOption(option, value);
    window.beginFrame();
    workbench.drawFrame(timer.meanMs());
    FrameSplit split;
    split.build = since(start);
    const auto render_start = std::chrono::steady_clock::now();
    window.render();
    split.render = since(render_start);
    if (auto file = screenshots.take()) ui::saveWindowScreenshot(*file, window.framebufferWidth(), window.framebufferHeight());
    const auto swap_start = std::chrono::steady_clock::now();
    window.swap();
    split.swap = since(swap_start);
    const double ms = since(start);
    split.total = ms;
    timer.add(ms);
    state.update(session.status());
    ++frame;

    if (script) {
      script->update(session, screenshots);
      if (script->failed()) {
        std::fprintf(stderr, "opensf-workbench: %s\n", script->failure().c_str());
        exit_code = 1;
        break;
      }
      if (script->quitRequested()) break;
    }
    if (measuring) {
      if (frame > 20) measured.push_back(split);  // the first frames build fonts and layout
      if (static_cast<int>(measured.size()) >= options.measure_frames) {
        printMeasurement(measured, width, height, workbench);
        break;
      }
    } else if (ms < kIdleFrameSeconds * 1000.0) {
      // No vsync under Xvfb: do not spin a core drawing identical frames.
      std::this_thread::sleep_for(std::chrono::duration<double, std::milli>(kIdleFrameSeconds * 1000.0 - ms));
    }
  }
  state.update(session.status());
  if (options.list_windows)
    for (const std::string& title : ui::Workbench::drawnWindowTitles()) std::printf("window: %s\n", title.c_str());
  key_target = nullptr;
  return exit_code;
}

}  // namespace
}  // namespace opensf

int main(int argc, char** argv) {
  opensf::Options options;
  CLI::App app{"OpenSF Workbench: tune and watch skeleton tracking on a depth source"};
  app.add_option("source", options.source,
                 "a recording folder, a depth .png, FILE.oni, openni[:URI], freenect[:N] or synthetic[:CLIP] "
                 "(default: synthetic:demo)");
  app.add_option("--preset", options.preset, "start with the parameters of this JSON preset")->check(CLI::ExistingFile);
  app.add_option("--set", options.sets, "key=value: set a parameter (repeatable, after --preset)");
  auto* screenshot = app.add_option("--screenshot", options.screenshot,
                                    "process --frames frames one by one, save the window as this PNG and exit");
  app.add_option("--frames", options.frames, "frames to process before --screenshot (default 1)")
      ->needs(screenshot)
      ->check(CLI::Range(1, 1000000));
  app.add_option("--script", options.script, "run this command script (see docs/user-guide.md)")
      ->check(CLI::ExistingFile);
  app.add_option("--size", options.size, "window size WIDTHxHEIGHT (default 1280x800)");
  app.add_option("--shaders", options.shaders, "the GLSL folder (default: shaders/ beside the binary)");
  app.add_option("--state-file", options.state_file, "keep the frame index and play state in this JSON file");
  app.add_option("--measure-frames", options.measure_frames,
                 "open every panel, play (unless --paused), time this many UI frames, print the statistics and exit")
      ->check(CLI::Range(1, 100000));
  app.add_flag("--list-windows", options.list_windows, "print the windows of the last frame at exit");
  app.add_flag("--paused", options.paused, "open the source paused");
  CLI11_PARSE(app, argc, argv);
  try {
    return opensf::runWorkbench(options);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "opensf-workbench: %s\n", e.what());
    return 1;
  }
}
