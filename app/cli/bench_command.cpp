// opensf bench: what a frame costs, per stage, on a real source. The frames
// are read on the measuring thread (no prefetch), so "input" is the read and
// decode (or the synthetic render) and the pipeline's own stage timings are
// FrameResult::times. Allocations are counted around Pipeline::process only;
// a second set of stage objects, fed the same frames, splits them per stage.
#include <sys/resource.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/allocation_counter.h"
#include "cli/cli_common.h"
#include "cli/stage_allocations.h"
#include "core/pipeline/pipeline.h"
#include "core/sources/source_factory.h"
#include "core/util/error.h"
#include "core/util/median.h"

namespace opensf::cli {
namespace {

using Clock = std::chrono::steady_clock;

struct Summary {
  double median = 0, p95 = 0, max = 0, mean = 0;
};

Summary summarise(std::vector<double> samples) {
  Summary s;
  if (samples.empty()) return s;
  std::sort(samples.begin(), samples.end());
  const std::size_t n = samples.size();
  s.median = median(samples);
  // Nearest rank: the smallest sample with at least 95% of the samples at or below it.
  const auto rank = static_cast<std::size_t>(std::ceil(0.95 * static_cast<double>(n)));
  s.p95 = samples[std::clamp<std::size_t>(rank, 1, n) - 1];
  s.max = samples.back();
  for (double v : samples) s.mean += v;
  s.mean /= static_cast<double>(n);
  return s;
}

struct StageSamples {
  const char* name;
  const char* what;
  std::vector<double> ms;
  std::vector<double> allocations;  // per frame; empty when not split
};

double peakResidentMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux: KiB
}

nlohmann::json toJson(const Summary& s) {
  return {{"median", s.median}, {"p95", s.p95}, {"max", s.max}, {"mean", s.mean}};
}

struct BenchOptions {
  std::string input;
  long long frames = 300;
  long long warmup = 30;
  std::string format = "text";
  bool empty_background = false;
  ParamOptions params;
};

void runBench(const BenchOptions& options) {
  if (options.frames < 1) throw Error("--frames must be at least 1 (got " + std::to_string(options.frames) + ")");
  if (options.warmup < 0) throw Error("--warmup must be 0 or more (got " + std::to_string(options.warmup) + ")");
  const ParamSet params = options.params.resolve();
  const auto source = openSource(options.input, params);
  const SourceInfo info = source->info();
  auto* recorded = dynamic_cast<RecordedSource*>(source.get());

  Pipeline pipeline(params, info.intrinsics);
  StageAllocations split(params, info.intrinsics);
  const bool counting = allocationCountingEnabled();

  std::vector<StageSamples> stages = {
      {"input", "read and decode (or render) one frame", {}, {}},
      {"segmentation", "background, threshold, erode, median, contours, user map", {}, {}},
      {"geodesic", "geodesic distance map (Dijkstra)", {}, {}},
      {"features", "iso-patches and extrema", {}, {}},
      {"tracking", "assignment, Kalman", {}, {}},
      {"fitting", "skeleton fitting", {}, {}},
      {"pipeline", "Pipeline::process: segmentation through fitting", {}, {}},
      {"total", "input + pipeline", {}, {}},
  };
  std::vector<double> pipeline_allocations;
  Frame frame;
  FrameResult result;
  if (options.empty_background) {
    // Background-removed frames (zeros everywhere but the person) need a
    // background that masks nothing: a frame with no readings, learnt first.
    Frame empty;
    empty.depth = cv::Mat1w(info.intrinsics.height, info.intrinsics.width, std::uint16_t{0});
    pipeline.process(empty, result);
    split.process(empty.depth);
  }
  long long rewinds = 0, seen = 0, user_frames = 0;
  const long long wanted = options.warmup + options.frames;
  while (seen < wanted) {
    const auto t0 = Clock::now();
    bool got = source->read(frame);
    if (!got && recorded && recorded->frameCount() > 0 && seen > 0) {
      // A short recording is played again until enough frames are measured;
      // the pipeline keeps its state (background, tracks) across the wrap.
      recorded->seek(0);
      ++rewinds;
      got = source->read(frame);
    }
    if (!got) break;
    const double input_ms = std::chrono::duration<double, std::milli>(Clock::now() - t0).count();
    const std::uint64_t before = threadAllocations();
    pipeline.process(frame, result);
    const std::uint64_t allocations = threadAllocations() - before;
    const auto per_stage = counting ? split.process(frame.depth) : std::array<std::uint64_t, 4>{};
    if (seen++ < options.warmup) continue;
    const StageTimes& t = result.times;
    const double values[] = {input_ms,      t.segmentation_ms, t.geodesic_ms, t.features_ms,
                             t.tracking_ms, t.fitting_ms,      t.total_ms,    input_ms + t.total_ms};
    for (std::size_t k = 0; k < stages.size(); ++k) stages[k].ms.push_back(values[k]);
    if (counting) {
      for (std::size_t k = 0; k < 4; ++k) stages[k + 1].allocations.push_back(static_cast<double>(per_stage[k]));
      pipeline_allocations.push_back(static_cast<double>(allocations));
    }
    user_frames += result.segment.user_pixels > 0;
  }
  const long long measured = seen - std::min(seen, options.warmup);
  if (measured == 0)
    throw Error("'" + options.input + "' gave " + std::to_string(seen) + " frames, all of them warm-up (--warmup " +
                std::to_string(options.warmup) + "); nothing was measured");

  const Summary pipeline_ms = summarise(stages[6].ms), total_ms = summarise(stages[7].ms);
  const Summary allocs = summarise(pipeline_allocations);
  const double fps_pipeline = pipeline_ms.mean > 0 ? 1000.0 / pipeline_ms.mean : 0;
  const double fps_total = total_ms.mean > 0 ? 1000.0 / total_ms.mean : 0;
  const double rss = peakResidentMiB();
  const char* no_count = "not counted in this build (no glibc malloc to interpose, no sanitizer hook)";

  if (options.format == "json") {
    nlohmann::json j = {{"input", options.input},
                        {"kind", info.kind},
                        {"width", info.intrinsics.width},
                        {"height", info.intrinsics.height},
                        {"frames_measured", measured},
                        {"warmup_frames_excluded", std::min(seen, options.warmup)},
                        {"recording_rewinds", rewinds},
                        {"frames_with_user", user_frames},
                        {"empty_background", options.empty_background},
                        {"fps", {{"pipeline", fps_pipeline}, {"with_input", fps_total}}},
                        {"peak_resident_mib", rss},
                        {"allocation_counting", counting}};
    nlohmann::json js = nlohmann::json::object();
    for (const auto& s : stages) {
      nlohmann::json e = toJson(summarise(s.ms));
      e["what"] = s.what;
      if (!s.allocations.empty()) e["allocations_per_frame"] = toJson(summarise(s.allocations));
      js[s.name] = e;
    }
    j["stages_ms"] = js;
    if (counting)
      j["pipeline_allocations_per_frame"] = toJson(allocs);
    else
      j["pipeline_allocations_per_frame"] = no_count;
    std::cout << j.dump(2) << "\n";
    return;
  }

  std::printf("opensf bench: %s (%s, %dx%d)\n", options.input.c_str(), info.kind.c_str(), info.intrinsics.width,
              info.intrinsics.height);
  std::printf("%lld frames measured; the first %lld frames were warm-up, excluded", measured,
              std::min(seen, options.warmup));
  if (rewinds > 0) std::printf("; the recording was played %lld times", rewinds + 1);
  std::printf("; %lld measured frames had a user", user_frames);
  if (options.empty_background) std::printf("; the background was an empty frame");
  std::printf("\n\n");
  std::printf("%-13s %9s %9s %9s %14s  %s\n", "stage", "median ms", "p95 ms", "max ms", "allocs/frame", "what");
  for (const auto& s : stages) {
    const Summary m = summarise(s.ms);
    char allocs_text[32] = "";
    if (!s.allocations.empty()) std::snprintf(allocs_text, sizeof allocs_text, "%.0f", summarise(s.allocations).median);
    if (std::string(s.name) == "pipeline" && counting) std::snprintf(allocs_text, sizeof allocs_text, "%.0f", allocs.median);
    std::printf("%-13s %9.3f %9.3f %9.3f %14s  %s\n", s.name, m.median, m.p95, m.max, allocs_text, s.what);
  }
  std::printf("\nframes per second: %.1f (pipeline), %.1f (with input)\n", fps_pipeline, fps_total);
  if (counting)
    std::printf("heap allocations per frame in Pipeline::process: median %.0f, max %.0f (stages: median, counted "
                "on a second set of stage objects fed the same frames)\n",
                allocs.median, allocs.max);
  else
    std::printf("heap allocations per frame: %s\n", no_count);
  std::printf("peak resident memory: %.1f MiB\n", rss);
}

}  // namespace

void addCommandBench(CLI::App& app) {
  auto* cmd = app.add_subcommand("bench", "Time every stage on a source: median, p95, max ms, allocations, memory");
  auto options = std::make_shared<BenchOptions>();
  cmd->add_option("--input,-i", options->input, "the source")->required();
  cmd->add_option("--frames", options->frames, "frames to measure after the warm-up (default 300; a short "
                                               "recording is played again until there are enough)");
  cmd->add_option("--warmup", options->warmup, "frames processed first and not measured (default 30)");
  cmd->add_option("--format", options->format, "text or json")->check(CLI::IsMember({"text", "json"}));
  cmd->add_flag("--empty-background", options->empty_background,
                "learn an empty frame as the background first (for background-removed recordings)");
  options->params.addTo(*cmd);
  cmd->callback([options] { runBench(*options); });
}

}  // namespace opensf::cli
