#include "cli/cli_common.h"

#include "core/params/param_table.h"
#include "core/pipeline/pipeline.h"
#include "core/sources/prefetcher.h"

namespace opensf::cli {

void applySkeletonOption(const std::string& skeleton, ParamSet& params) {
  ParamTable(params).setFromText("fitting.skeleton=" + skeleton);
}

long long trackFrames(Source& source, const ParamSet& params, long long frames,
                      const std::function<void(const FrameResult&)>& each) {
  Pipeline pipeline(params, source.info().intrinsics);
  PlaybackParams playback = params.playback;
  if (source.seekable()) playback.speed = 0;
  Prefetcher prefetcher(source, playback);
  FrameResult result;
  long long done = 0;
  while (frames < 0 || done < frames) {
    const auto frame = prefetcher.next();
    if (!frame) break;
    pipeline.process(*frame, result);
    each(result);
    ++done;
  }
  return done;
}

}  // namespace opensf::cli
