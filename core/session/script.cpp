#include "core/session/script.h"

#include <cmath>
#include <sstream>

#include "core/params/param_table.h"
#include "core/pipeline/param_set.h"
#include "core/session/tracking_session.h"
#include "core/util/error.h"
#include "core/util/file_util.h"

namespace opensf {
namespace {

std::string trim(std::string_view s) {
  const auto begin = s.find_first_not_of(" \t\r");
  if (begin == std::string_view::npos) return {};
  const auto end = s.find_last_not_of(" \t\r");
  return std::string(s.substr(begin, end - begin + 1));
}

// "verb rest of line" -> {verb, rest}
std::pair<std::string, std::string> splitVerb(const std::string& line) {
  const auto space = line.find_first_of(" \t");
  if (space == std::string::npos) return {line, {}};
  return {line.substr(0, space), trim(std::string_view(line).substr(space))};
}

std::int64_t parseInteger(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  std::int64_t value = 0;
  try {
    value = std::stoll(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw Error("expected " + what + " (an integer), got '" + text + "'");
  return value;
}

double parseNumber(const std::string& text, const std::string& what) {
  std::size_t used = 0;
  double value = 0;
  try {
    value = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used == 0 || used != text.size()) throw Error("expected " + what + " (a number), got '" + text + "'");
  return value;
}

void requireArgument(const std::string& verb, const std::string& rest, const char* what) {
  if (rest.empty()) throw Error("'" + verb + "' needs " + what);
}

void requireNoArgument(const std::string& verb, const std::string& rest) {
  if (!rest.empty()) throw Error("'" + verb + "' takes no argument, got '" + rest + "'");
}

// The value `text` means for parameter `key`, checked against the registry.
ParamValue checkedParamValue(const std::string& key, const std::string& text) {
  ParamSet defaults;
  const ParamTable registry(defaults);
  const ParamSpec& spec = registry.at(key).spec;
  ParamValue value = parseParamValue(spec, text);
  checkParamValue(spec, value);
  return value;
}

ScriptStep parseLine(const std::string& line) {
  const auto [verb, rest] = splitVerb(line);
  ScriptStep step;
  const auto command = [&](SessionCommand c) {
    step.kind = ScriptStep::Kind::Command;
    step.command = std::move(c);
  };
  if (verb == "open") {
    requireArgument(verb, rest, "a source name");
    command(command::Open{rest});
  } else if (verb == "play") {
    requireNoArgument(verb, rest);
    command(command::Play{});
  } else if (verb == "pause") {
    requireNoArgument(verb, rest);
    command(command::Pause{});
  } else if (verb == "step") {
    command(command::Step{rest.empty() ? 1 : parseInteger(rest, "a frame count")});
  } else if (verb == "seek") {
    command(command::Seek{parseInteger(rest, "a frame index")});
  } else if (verb == "first") {
    requireNoArgument(verb, rest);
    command(command::First{});
  } else if (verb == "last") {
    requireNoArgument(verb, rest);
    command(command::Last{});
  } else if (verb == "speed") {
    command(command::SetSpeed{parseNumber(rest, "a speed")});
  } else if (verb == "repeat") {
    if (rest != "on" && rest != "off") throw Error("'repeat' takes on or off, got '" + rest + "'");
    command(command::SetRepeat{rest == "on"});
  } else if (verb == "set") {
    const auto eq = rest.find('=');
    if (eq == std::string::npos) throw Error("'set' needs key=value, got '" + rest + "'");
    const std::string key = trim(std::string_view(rest).substr(0, eq));
    command(command::SetParam{key, checkedParamValue(key, trim(std::string_view(rest).substr(eq + 1)))});
  } else if (verb == "preset") {
    const auto [what, file] = splitVerb(rest);
    requireArgument(verb + " " + what, file, "a file");
    if (what == "load")
      command(command::LoadPreset{file});
    else if (what == "save")
      command(command::SavePreset{file});
    else
      throw Error("'preset' takes load FILE or save FILE, got '" + rest + "'");
  } else if (verb == "record") {
    const auto [what, folder] = splitVerb(rest);
    if (what == "start") {
      requireArgument("record start", folder, "a new folder");
      command(command::StartRecording{folder});
    } else if (what == "stop") {
      requireNoArgument("record stop", folder);
      command(command::StopRecording{});
    } else {
      throw Error("'record' takes start FOLDER or stop, got '" + rest + "'");
    }
  } else if (verb == "wait") {
    requireArgument(verb, rest, "a number of frames or milliseconds (wait 3, wait 200ms)");
    if (rest.size() > 2 && rest.ends_with("ms")) {
      step.kind = ScriptStep::Kind::WaitTime;
      step.number = parseInteger(trim(std::string_view(rest).substr(0, rest.size() - 2)), "milliseconds");
    } else {
      step.kind = ScriptStep::Kind::WaitFrames;
      step.number = parseInteger(rest, "a number of frames");
    }
    if (step.number < 0) throw Error("'wait' needs a count >= 0");
  } else if (verb == "screenshot") {
    requireArgument(verb, rest, "a PNG file");
    step.kind = ScriptStep::Kind::Screenshot;
    step.text = rest;
  } else if (verb == "layout") {
    if (rest != "reset") throw Error("'layout' takes reset, got '" + rest + "'");
    step.kind = ScriptStep::Kind::ResetLayout;
  } else if (verb == "view3d") {
    const auto [what, arg] = splitVerb(rest);
    step.kind = ScriptStep::Kind::ViewOption;
    step.text = what;
    if (what == "colour" && (arg == "depth" || arg == "user"))
      step.number = arg == "user";
    else if (what == "limits" && (arg == "on" || arg == "off"))
      step.number = arg == "on";
    else
      throw Error("'view3d' takes colour depth|user or limits on|off, got '" + rest + "'");
  } else if (verb == "expect") {
    const auto [what, arg] = splitVerb(rest);
    if (what == "frame") {
      step.kind = ScriptStep::Kind::ExpectFrame;
      step.number = parseInteger(arg, "a frame index");
    } else if (what == "param") {
      const auto [key, value] = splitVerb(arg);
      requireArgument("expect param " + key, value, "a value");
      step.kind = ScriptStep::Kind::ExpectParam;
      step.text = key;
      step.value = checkedParamValue(key, value);
    } else if (what == "error") {
      requireArgument("expect error", arg, "a text");
      step.kind = ScriptStep::Kind::ExpectError;
      step.text = arg;
    } else {
      throw Error("'expect' takes frame I, param KEY VALUE or error TEXT, got '" + rest + "'");
    }
  } else if (verb == "quit") {
    requireNoArgument(verb, rest);
    step.kind = ScriptStep::Kind::Quit;
  } else {
    throw Error("unknown command '" + verb +
                "' (expected open, play, pause, step, seek, first, last, speed, repeat, set, preset, record, wait, "
                "screenshot, layout, view3d, expect, quit)");
  }
  return step;
}

bool sameValue(const ParamValue& a, const ParamValue& b) {
  if (const double* x = std::get_if<double>(&a))
    if (const double* y = std::get_if<double>(&b)) return std::abs(*x - *y) <= 1e-9 * std::max(1.0, std::abs(*y));
  return a == b;
}

}  // namespace

std::vector<ScriptStep> parseScript(std::string_view text, const std::string& origin) {
  std::vector<ScriptStep> steps;
  std::istringstream in{std::string(text)};
  std::string raw;
  for (int line = 1; std::getline(in, raw); ++line) {
    const std::string content = trim(std::string_view(raw).substr(0, raw.find('#')));
    if (content.empty()) continue;
    try {
      ScriptStep step = parseLine(content);
      step.line = line;
      steps.push_back(std::move(step));
    } catch (const Error& e) {
      throw Error(origin + ":" + std::to_string(line) + ": " + e.what());
    }
  }
  return steps;
}

std::vector<ScriptStep> loadScript(const std::filesystem::path& file) {
  return parseScript(readTextFile(file, "script"), file.string());
}

ScriptRunner::ScriptRunner(std::vector<ScriptStep> steps, std::string origin)
    : steps_(std::move(steps)), origin_(std::move(origin)) {}

void ScriptRunner::update(TrackingSession& session, ScriptHost& host) {
  while (!finished() && ready(session)) {
    execute(steps_[next_++], session, host);
  }
}

// Every command waits for the session to have handled it, so the next line
// (an expect, a screenshot) sees its effect; waits count UI frames or time.
bool ScriptRunner::ready(const TrackingSession& session) {
  if (awaited_serial_ > session.status().commands_done) return false;
  if (frames_to_wait_ > 0) {
    --frames_to_wait_;
    return false;
  }
  if (wait_until_) {
    if (std::chrono::steady_clock::now() < *wait_until_) return false;
    wait_until_.reset();
  }
  return true;
}

void ScriptRunner::execute(const ScriptStep& step, TrackingSession& session, ScriptHost& host) {
  using Kind = ScriptStep::Kind;
  switch (step.kind) {
    case Kind::Command:
      awaited_serial_ = session.post(step.command);
      break;
    case Kind::WaitFrames:
      frames_to_wait_ = step.number;
      break;
    case Kind::WaitTime:
      wait_until_ = std::chrono::steady_clock::now() + std::chrono::milliseconds(step.number);
      break;
    case Kind::ResetLayout:
      host.requestLayoutReset();
      frames_to_wait_ = 1;  // applied when the next frame is drawn
      break;
    case Kind::ViewOption:
      host.setViewOption(step.text, static_cast<int>(step.number));
      frames_to_wait_ = 1;  // drawn with it on the next frame
      break;
    case Kind::Screenshot:
      host.requestScreenshot(step.text);
      frames_to_wait_ = 1;  // the host saves it after this frame is drawn
      break;
    case Kind::ExpectFrame: {
      const std::int64_t shown = session.status().frame_index;
      if (shown != step.number)
        fail(step, "expected frame " + std::to_string(step.number) + ", frame " + std::to_string(shown) + " is on show");
      break;
    }
    case Kind::ExpectParam: {
      ParamSet params = session.params();
      const ParamValue actual = ParamTable(params).get(step.text);
      if (!sameValue(actual, step.value))
        fail(step, "expected " + step.text + " = " + formatParamValue(step.value) + ", it is " +
                       formatParamValue(actual));
      break;
    }
    case Kind::ExpectError: {
      const std::string error = session.status().error;
      if (error.find(step.text) == std::string::npos)
        fail(step, "expected an error containing '" + step.text + "', the latest error is '" + error + "'");
      break;
    }
    case Kind::Quit:
      quit_ = true;
      break;
  }
}

void ScriptRunner::fail(const ScriptStep& step, const std::string& message) {
  failure_ = origin_ + ":" + std::to_string(step.line) + ": " + message;
}

}  // namespace opensf
