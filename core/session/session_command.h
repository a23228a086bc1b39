#pragma once
// What the workbench (buttons, keys, scripts) asks the tracking session to
// do. Plain values posted through a queue: the UI never calls into the
// source or the pipeline, so it never waits on tracking or disk.
#include <cstdint>
#include <filesystem>
#include <string>
#include <variant>

#include "core/params/param_table.h"

namespace opensf {

namespace command {
struct Open { std::string name; };           // a source name as openSource() takes it
struct Play {};
struct Pause {};
struct TogglePlay {};
struct Step { std::int64_t count = 1; };     // negative steps back
struct Seek { std::int64_t index = 0; };
struct First {};
struct Last {};
struct SetParam { std::string key; ParamValue value; };
struct LoadPreset { std::filesystem::path file; };
struct SavePreset { std::filesystem::path file; };
struct SetSpeed { double speed = 1.0; };     // <= 0: as fast as possible
struct SetRepeat { bool repeat = false; };
// Records every new frame shown from now on into `folder` (a new or empty
// folder; the parameters in use are saved in its recording.json).
struct StartRecording { std::filesystem::path folder; };
struct StopRecording {};
}  // namespace command

using SessionCommand =
    std::variant<command::Open, command::Play, command::Pause, command::TogglePlay, command::Step,
                 command::Seek, command::First, command::Last, command::SetParam, command::LoadPreset,
                 command::SavePreset, command::SetSpeed, command::SetRepeat, command::StartRecording,
                 command::StopRecording>;

}  // namespace opensf
