#include "core/eval/feature_scoring.h"

#include <algorithm>
#include <limits>

#include "core/util/median.h"

namespace opensf {

double ExtremityScore::medianNearest() const { return median(nearest); }

FeatureScorer::Extremity& FeatureScorer::extremity(const std::string& name) {
  for (auto& e : extremities_)
    if (e.score.name == name) return e;
  extremities_.push_back({});
  extremities_.back().score.name = name;
  return extremities_.back();
}

void FeatureScorer::add(std::int64_t frame_index, const FeatureSet& features, const std::vector<Track>& tracks,
                        const GroundTruth& truth) {
  ++frames_;
  for (const JointTruth& gt : truth.extremities) {
    Extremity& e = extremity(gt.name);
    ExtremityScore& s = e.score;
    if (!gt.visible) {
      e.visible_last_frame = false;
      continue;
    }
    if (!e.visible_last_frame) {  // a new run: after an occlusion any id may take over
      ++s.runs;
      e.last_id = -1;
    }
    e.visible_last_frame = true;
    ++s.visible;
    int nearest = -1;
    float best = std::numeric_limits<float>::max();
    for (std::size_t k = 0; k < features.points.size(); ++k) {
      const float d = (features.points[k].position - gt.position).norm();
      if (d < best) {
        best = d;
        nearest = static_cast<int>(k);
      }
    }
    if (nearest >= 0) s.nearest.push_back(best);
    if (nearest < 0 || best > ExtremityScore::kRadius) {
      s.missed.push_back(frame_index);
      continue;
    }
    ++s.within;
    const auto track = std::find_if(tracks.begin(), tracks.end(), [&](const Track& t) {
      return t.state == TrackState::Measured && t.feature == nearest;
    });
    if (track == tracks.end()) continue;  // every feature starts or continues a track; kept safe
    if (e.last_id >= 0 && track->id != e.last_id) ++s.id_changes;
    e.last_id = track->id;
    if (std::find(e.ids.begin(), e.ids.end(), track->id) == e.ids.end()) e.ids.push_back(track->id);
  }
}

FeatureEvalSummary FeatureScorer::summary() const {
  FeatureEvalSummary out;
  out.frames = frames_;
  out.overall.name = "all";
  for (const Extremity& e : extremities_) {
    ExtremityScore s = e.score;
    s.distinct_ids = static_cast<int>(e.ids.size());
    out.overall.visible += s.visible;
    out.overall.within += s.within;
    out.overall.runs += s.runs;
    out.overall.distinct_ids += s.distinct_ids;
    out.overall.id_changes += s.id_changes;
    out.overall.nearest.insert(out.overall.nearest.end(), s.nearest.begin(), s.nearest.end());
    out.extremities.push_back(std::move(s));
  }
  return out;
}

}  // namespace opensf
