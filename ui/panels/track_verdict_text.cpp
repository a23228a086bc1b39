#include "ui/panels/track_verdict_text.h"

#include <cstdarg>
#include <cstdio>

namespace opensf::ui {
namespace {

__attribute__((format(printf, 1, 2))) std::string format(const char* pattern, ...) {
  char buffer[160];
  va_list args;
  va_start(args, pattern);
  std::vsnprintf(buffer, sizeof buffer, pattern, args);
  va_end(args);
  return buffer;
}

std::string reasonText(const RoleCheck& c) {
  const double v = c.value, l = c.limit;
  using R = VerdictReason;
  using K = VerdictRanking;
  switch (c.reason) {
    case R::NotChecked: return {};
    case R::RoleTaken: return format("taken by track %d", c.other);
    case R::NoTorso: return "no torso this frame";
    case R::LabelledOther: return "holds another role";
    case R::Extrapolated: return "extrapolated (no feature this frame)";
    case R::Protrusion: return "a protrusion's tip: a hand only, where no extremum qualifies and facing the camera";
    case R::WaitsForHead:
      if (l > 0) return format("hands wait for the head (a young one: %.0f of %.0f frames)", v, l);
      return "hands wait for the head";
    case R::TooYoung: return format("too young: %.0f of %.0f frames", v, l);
    case R::TooFast: return format("too fast: mean speed %.3f m/frame, at most %.3f", v, l);
    case R::NotAboveTorso: return format("not high enough: %.2f m above the torso, needs more than %.2f", v, l);
    case R::TooFarXZ: return format("%.2f m from the torso in XZ, at most %.2f", v, l);
    case R::TooLow: return format("too low: %.2f m below the torso, at most %.2f", v, l);
    case R::NotBelowTorso: return format("not beneath the torso: %.2f m below it, needs %.2f", v, l);
    case R::WrongSide: return format("wrong side: %.2f m to the person's %s", v < 0 ? -v : v, v < 0 ? "left" : "right");
    case R::NearCentre: return format("%.2f m from the centre along the body, needs %.2f", v, l);
    case R::AtShoulder: return format("a shoulder's bump: %.2f m from a fitted shoulder, needs %.2f", v, l);
    case R::TooSlow: return format("too still: summed speed %.3f, needs %.3f", v, l);
    case R::TooSlowNow: return format("too slow now: %.3f m/frame, needs %.3f", v, l);
    case R::Kept: return "kept (a label stays until its track is lost)";
    case R::Outranked:
      switch (c.ranking) {
        case K::HighestAboveTorso: return format("track %d is higher (%.2f vs %.2f m above the torso)", c.other, l, v);
        case K::NearestInXZ: return format("track %d is nearer in XZ (%.2f vs %.2f m)", c.other, l, v);
        case K::FarthestAlongBody: return format("track %d is farther along the body (%.2f vs %.2f m)", c.other, l, v);
        case K::Lowest: return format("track %d is lower (%.2f vs %.2f m below the torso)", c.other, l, v);
        case K::TookLostLabel:
        case K::None: break;
      }
      return format("track %d ranked first", c.other);
    case R::Chosen:
      switch (c.ranking) {
        case K::HighestAboveTorso: return format("highest track above the torso (%.2f m) within %.2f m XZ", v, l);
        case K::NearestInXZ: return format("nearest track above the torso in XZ (%.2f m, within %.2f)", v, l);
        case K::FarthestAlongBody: return format("farthest along the body on its side (%.2f m, needs %.2f)", v, l);
        case K::Lowest: return format("lowest beneath the torso on its side (%.2f m below it)", v);
        case K::TookLostLabel:
          return format("took lost track %d's label: born since, clearly on its side, %.2f m along the body (needs %.2f)",
                        c.other, v, l);
        case K::None: break;
      }
      return "chosen";
  }
  return {};
}

}  // namespace

std::string roleCheckText(FeatureRole role, const RoleCheck& check) {
  const std::string reason = reasonText(check);
  if (reason.empty()) return {};
  return std::string(featureRoleName(role)) + ": " + reason;
}

std::string verdictSummary(const TrackVerdict& verdict) {
  const FeatureRole role = verdict.summaryRole();
  if (role == FeatureRole::None) return "not classified";
  // Nothing but taken roles: say so once, not for the first role.
  const VerdictReason reason = verdict.check(role).reason;
  if (reason == VerdictReason::RoleTaken) return "every role is taken";
  // Reasons that stopped every role alike need no role.
  if (reason == VerdictReason::NoTorso || reason == VerdictReason::Extrapolated ||
      reason == VerdictReason::WaitsForHead)
    return reasonText(verdict.check(role));
  return roleCheckText(role, verdict.check(role));
}

}  // namespace opensf::ui
