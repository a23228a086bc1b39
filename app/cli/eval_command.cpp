#include <algorithm>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "cli/cli_common.h"
#include "core/eval/feature_scoring.h"
#include "core/eval/joint_scoring.h"
#include "core/sources/source_factory.h"
#include "core/synthetic/motion_clip.h"
#include "core/util/error.h"
#include "core/util/median.h"

namespace opensf::cli {
namespace {

// Every frame's per-joint error against visible ground truth, for plots.
void writeErrors(std::ostream& out, const FrameResult& r) {
  for (const auto& j : r.skeleton.joints) {
    for (const auto& gt : r.truth->joints) {
      if (gt.name != j.name || !gt.visible) continue;
      out << r.index << ',' << j.name << ',' << jointStateName(r.skeleton.fitted ? j.state : JointState::NotTracked)
          << ',' << (j.position - gt.position).norm() << ',' << j.position.x() - gt.position.x() << ','
          << j.position.y() - gt.position.y() << ',' << j.position.z() - gt.position.z() << '\n';
    }
  }
}

struct Evaluation {
  EvalSummary summary;
  FeatureEvalSummary features;
  FeatureEvalSummary features_after_entry;  // frames after a clip's entrance (walk in, turn); all when none
  double fitting_ms = 0;  // median over frames with a fitted skeleton
};

Evaluation evaluate(const std::string& input, const ParamSet& params, long long frames,
                    std::ostream* errors = nullptr) {
  const auto source = openSource(input, params);
  JointScorer scorer;
  FeatureScorer feature_scorer, after_entry_scorer;
  // A built-in clip's entrance (walking in sideways, turning) apart: the
  // clip's own motion is scored on the frames after it too.
  double entry_end = 0;
  for (const auto& clip : builtinClips())
    if (input == "synthetic:" + clip.name || (input == "synthetic" && clip.name == "demo")) entry_end = clip.entry_end;
  bool any_truth = false;
  std::vector<double> fitting_ms;
  trackFrames(*source, params, frames, [&](const FrameResult& r) {
    if (r.skeleton.fitted) fitting_ms.push_back(r.times.fitting_ms);
    if (!r.truth) return;
    any_truth = true;
    scorer.add(r.index, r.skeleton, *r.truth);
    feature_scorer.add(r.index, r.features, r.tracks, *r.truth);
    if (r.timestamp >= entry_end) after_entry_scorer.add(r.index, r.features, r.tracks, *r.truth);
    if (errors) writeErrors(*errors, r);
  });
  if (!any_truth)
    throw Error("'" + input + "' has no ground truth: eval needs a synthetic clip or a recording made from one");
  return {scorer.summary(), feature_scorer.summary(), after_entry_scorer.summary(), median(std::move(fitting_ms))};
}

// --- feature points against the extremities (issue 5) ---

constexpr double kFeatureTarget = 0.95;  // issue 5: in at least 95% of visible frames

nlohmann::json toJson(const ExtremityScore& s) {
  return {{"extremity", s.name}, {"visible_frames", s.visible}, {"within_10cm", s.withinRate()},
          {"median_nearest_m", s.medianNearest()}, {"visible_runs", s.runs}, {"distinct_track_ids", s.distinct_ids},
          {"track_id_changes", s.id_changes}};
}

nlohmann::json toJson(const FeatureEvalSummary& e) {
  nlohmann::json extremities = nlohmann::json::array();
  for (const auto& s : e.extremities) {
    nlohmann::json j = toJson(s);
    j["missed_frames"] = s.missed;
    extremities.push_back(j);
  }
  return {{"frames", e.frames}, {"extremities", extremities}, {"overall", toJson(e.overall)}};
}

// "3-7, 12, 20-21": consecutive frame indices as ranges, at most `limit` of them.
std::string frameRanges(const std::vector<std::int64_t>& frames, std::size_t limit = 12) {
  std::string out;
  std::size_t ranges = 0;
  for (std::size_t i = 0; i < frames.size();) {
    std::size_t j = i;
    while (j + 1 < frames.size() && frames[j + 1] == frames[j] + 1) ++j;
    if (ranges++ == limit) return out + ", ...";
    if (!out.empty()) out += ", ";
    out += std::to_string(frames[i]);
    if (j > i) out += "-" + std::to_string(frames[j]);
    i = j + 1;
  }
  return out;
}

void printFeatureHeader() {
  std::printf("%-16s %7s %8s %8s %5s %5s %8s %12s\n", "extremity", "visible", "<10cm", "med cm", "runs", "ids",
              "changes", "after entry");
}

// `after`: the same extremity over the frames after the clip's entrance.
void printFeatureRow(const ExtremityScore& s, const ExtremityScore& after) {
  std::printf("%-16s %7d %7.1f%% %8.1f %5d %5d %8d %11.1f%%\n", s.name.c_str(), s.visible, 100 * s.withinRate(),
              100 * s.medianNearest(), s.runs, s.distinct_ids, s.id_changes, 100 * after.withinRate());
}

// One row per clip: the share within 10 cm per extremity, then the ids
// pooled over the extremities.
void printClipFeatureHeader(const FeatureEvalSummary& e) {
  std::printf("%-14s", "clip");
  for (const auto& s : e.extremities) std::printf(" %14s", s.name.c_str());
  std::printf(" %7s %5s %5s %8s\n", "all", "runs", "ids", "changes");
}

void printClipFeatureRow(const std::string& clip, const FeatureEvalSummary& e) {
  std::printf("%-14s", clip.c_str());
  for (const auto& s : e.extremities) std::printf(" %13.1f%%", 100 * s.withinRate());
  std::printf(" %6.1f%% %5d %5d %8d\n", 100 * e.overall.withinRate(), e.overall.runs, e.overall.distinct_ids,
              e.overall.id_changes);
}

int belowTarget(const FeatureEvalSummary& e) {
  return static_cast<int>(std::count_if(e.extremities.begin(), e.extremities.end(), [](const ExtremityScore& s) {
    return s.visible > 0 && s.withinRate() < kFeatureTarget;
  }));
}

nlohmann::json toJson(const JointScore& s) {
  return {{"joint", s.name}, {"visible_frames", s.visible}, {"detection_rate", s.detectionRate()},
          {"mean_error_m", s.meanError()}, {"median_error_m", s.medianError()}, {"within_5cm", s.within5()},
          {"within_10cm", s.within10()}, {"swaps", s.swaps}};
}

nlohmann::json toJson(const EvalSummary& e) {
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& s : e.joints) joints.push_back(toJson(s));
  return {{"frames", e.frames}, {"frames_with_person", e.frames_with_person},
          {"first_full_skeleton", e.first_full_skeleton}, {"joints", joints}, {"overall", toJson(e.overall)}};
}

void printRow(const JointScore& s) {
  std::printf("%-16s %7d %8.1f%% %8.1f %8.1f %7.1f%% %7.1f%% %6d\n", s.name.c_str(), s.visible,
              100 * s.detectionRate(), 100 * s.meanError(), 100 * s.medianError(), 100 * s.within5(),
              100 * s.within10(), s.swaps);
}

void printHeader(const char* first) {
  std::printf("%-16s %7s %9s %8s %8s %8s %8s %6s\n", first, "visible", "detected", "mean cm", "med cm", "<5cm",
              "<10cm", "swaps");
}

std::string summaryLine(const std::string& input, const EvalSummary& e) {
  char line[320];
  std::snprintf(line, sizeof line,
                "%s: mean error %.1f cm, median %.1f cm, %.1f%% within 10 cm, %.1f%% detected, %d swaps, "
                "first full skeleton at frame %d",
                input.c_str(), 100 * e.overall.meanError(), 100 * e.overall.medianError(), 100 * e.overall.within10(),
                100 * e.overall.detectionRate(), e.overall.swaps, e.first_full_skeleton);
  return line;
}

}  // namespace

void addCommandEval(CLI::App& app) {
  auto* cmd = app.add_subcommand("eval", "Score the tracker against a source's ground truth");
  auto input = std::make_shared<std::string>();
  auto frames = std::make_shared<long long>(-1);
  auto skeleton = std::make_shared<std::string>();
  auto format = std::make_shared<std::string>("text");
  auto all_clips = std::make_shared<bool>(false);
  auto features = std::make_shared<bool>(false);
  auto errors_file = std::make_shared<std::string>();
  auto options = std::make_shared<ParamOptions>();
  cmd->add_option("--input,-i", *input, "a source with ground truth (synthetic:CLIP or a recording of one)");
  cmd->add_flag("--all-clips", *all_clips, "score every built-in synthetic clip and print a table");
  cmd->add_flag("--features", *features,
                "score the feature points against the head top, hand tips and toes instead of the joints");
  cmd->add_option("--frames", *frames, "stop after this many frames (default: all)");
  cmd->add_option("--skeleton", *skeleton, "upper, lower, full, simple or manipulator (sets fitting.skeleton)");
  cmd->add_option("--errors", *errors_file, "also write every frame's joint errors to this CSV (--input only)");
  cmd->add_option("--format", *format, "text or json")->check(CLI::IsMember({"text", "json"}));
  options->addTo(*cmd);
  cmd->callback([=] {
    if (input->empty() == !*all_clips) throw Error("eval: give either --input SOURCE or --all-clips");
    ParamSet params = options->resolve();
    if (!skeleton->empty()) applySkeletonOption(*skeleton, params);
    const bool json = *format == "json";
    if (!*all_clips) {
      std::ofstream errors;
      if (!errors_file->empty()) {
        errors.open(*errors_file);
        if (!errors) throw Error("cannot write '" + *errors_file + "'");
        errors << "frame,joint,state,error_m,dx_m,dy_m,dz_m\n";
      }
      const Evaluation ev = evaluate(*input, params, *frames, errors_file->empty() ? nullptr : &errors);
      const EvalSummary& e = ev.summary;
      if (*features) {
        const FeatureEvalSummary& f = ev.features;
        if (f.extremities.empty())
          throw Error("'" + *input + "' has no extremities in its ground truth (only synthetic clips have them)");
        if (json) {
          nlohmann::json doc = toJson(f);
          doc["after_entry"] = toJson(ev.features_after_entry);
          doc["input"] = *input;
          std::cout << doc.dump(1) << "\n";
          return;
        }
        const FeatureEvalSummary& after = ev.features_after_entry;
        std::printf("feature points, %d frames (%d after the entrance)\n", f.frames, after.frames);
        printFeatureHeader();
        for (std::size_t k = 0; k < f.extremities.size(); ++k)
          printFeatureRow(f.extremities[k], k < after.extremities.size() ? after.extremities[k] : ExtremityScore{});
        printFeatureRow(f.overall, after.overall);
        for (const auto& s : f.extremities)
          if (!s.missed.empty()) std::printf("missed %s: frames %s\n", s.name.c_str(), frameRanges(s.missed).c_str());
        std::printf("%s: %.1f%% of visible extremity frames with a feature within 10 cm, %d of %zu extremities "
                    "below 95%%; %d track ids over %d visible runs, %d id changes\n",
                    input->c_str(), 100 * f.overall.withinRate(), belowTarget(f), f.extremities.size(),
                    f.overall.distinct_ids, f.overall.runs, f.overall.id_changes);
        return;
      }
      if (json) {
        nlohmann::json doc = toJson(e);
        doc["input"] = *input;
        doc["skeleton"] = params.fitting.skeleton;
        doc["fitting_ms_median"] = ev.fitting_ms;
        std::cout << doc.dump(1) << "\n";
        return;
      }
      std::printf("skeleton %s, %d frames, %d with a person\n", params.fitting.skeleton.c_str(), e.frames,
                  e.frames_with_person);
      printHeader("joint");
      for (const auto& s : e.joints) printRow(s);
      printRow(e.overall);
      std::printf("%s, fitting %.2f ms/frame (median)\n", summaryLine(*input, e).c_str(), ev.fitting_ms);
      return;
    }
    nlohmann::json doc = {{"skeleton", params.fitting.skeleton}, {"clips", nlohmann::json::array()}};
    JointScore pooled{.name = "all clips"};
    ExtremityScore pooled_features{.name = "all clips"};
    std::vector<std::pair<std::string, FeatureEvalSummary>> after_entry;  // printed as a second table
    int clips_below = 0;
    std::vector<double> clip_fitting_ms;
    if (!json && !*features) printHeader("clip");
    bool first_clip = true;
    for (const auto& clip : syntheticClips()) {
      const std::string name = "synthetic:" + clip.name;
      const Evaluation ev = evaluate(name, params, *frames);
      const EvalSummary& e = ev.summary;
      if (*features) {
        const FeatureEvalSummary& f = ev.features;
        clips_below += belowTarget(f) > 0;
        pooled_features.visible += f.overall.visible;
        pooled_features.within += f.overall.within;
        pooled_features.runs += f.overall.runs;
        pooled_features.distinct_ids += f.overall.distinct_ids;
        pooled_features.id_changes += f.overall.id_changes;
        after_entry.emplace_back(clip.name, ev.features_after_entry);
        if (json) {
          nlohmann::json c = toJson(f);
          c["after_entry"] = toJson(ev.features_after_entry);
          c["input"] = name;
          doc["clips"].push_back(c);
        } else {
          if (first_clip) printClipFeatureHeader(f);
          printClipFeatureRow(clip.name, f);
        }
        first_clip = false;
        continue;
      }
      clip_fitting_ms.push_back(ev.fitting_ms);
      JointScore row = e.overall;
      row.name = clip.name;
      if (json) {
        nlohmann::json c = toJson(e);
        c["input"] = name;
        c["fitting_ms_median"] = ev.fitting_ms;
        doc["clips"].push_back(c);
      } else {
        printRow(row);
      }
      pooled.visible += row.visible;
      pooled.detected += row.detected;
      pooled.within_5cm += row.within_5cm;
      pooled.within_10cm += row.within_10cm;
      pooled.swaps += row.swaps;
      pooled.errors.insert(pooled.errors.end(), row.errors.begin(), row.errors.end());
    }
    if (*features) {
      if (json) {
        doc.erase("skeleton");
        doc["overall"] = toJson(pooled_features);
        std::cout << doc.dump(1) << "\n";
        return;
      }
      std::printf("all clips: %.1f%% of visible extremity frames with a feature within 10 cm, %d of %zu clips "
                  "with an extremity below 95%%; %d track ids over %d visible runs, %d id changes\n",
                  100 * pooled_features.withinRate(), clips_below, syntheticClips().size(),
                  pooled_features.distinct_ids, pooled_features.runs, pooled_features.id_changes);
      // The same after each clip's entrance (walking in sideways, turning).
      std::printf("\nafter the entrance (walking in sideways and turning to the camera):\n");
      ExtremityScore pooled_after;
      for (const auto& [clip_name, f] : after_entry) {
        if (&f == &after_entry.front().second) printClipFeatureHeader(f);
        printClipFeatureRow(clip_name, f);
        pooled_after.visible += f.overall.visible;
        pooled_after.within += f.overall.within;
        pooled_after.runs += f.overall.runs;
        pooled_after.distinct_ids += f.overall.distinct_ids;
        pooled_after.id_changes += f.overall.id_changes;
      }
      std::printf("all clips after the entrance: %.1f%% within 10 cm; %d track ids over %d visible runs, %d id "
                  "changes\n",
                  100 * pooled_after.withinRate(), pooled_after.distinct_ids, pooled_after.runs,
                  pooled_after.id_changes);
      return;
    }
    if (json) {
      doc["overall"] = toJson(pooled);
      std::cout << doc.dump(1) << "\n";
      return;
    }
    printRow(pooled);
    std::printf("all clips (%s): mean error %.1f cm, median %.1f cm, %.1f%% within 10 cm, %.1f%% detected, %d swaps, "
                "fitting %.2f ms/frame (median of the clips' medians)\n",
                params.fitting.skeleton.c_str(), 100 * pooled.meanError(), 100 * pooled.medianError(),
                100 * pooled.within10(), 100 * pooled.detectionRate(), pooled.swaps, median(clip_fitting_ms));
  });
}

}  // namespace opensf::cli
