#include "core/io/recording.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <sstream>

#include <opencv2/imgcodecs.hpp>

#include "core/io/depth_png.h"
#include "core/util/error.h"
#include "core/util/file_util.h"

namespace opensf {
namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr const char* kFormat = "opensf-recording";
constexpr int kVersion = 1;

// Typed access to a metadata field; the error names the field and where.
template <class T>
T field(const json& object, const char* name, const std::string& where) {
  if (!object.is_object() || !object.contains(name))
    throw Error(where + ": field '" + name + "' is missing");
  const json& value = object[name];
  const auto wrong = [&](const char* expected) {
    return Error(where + ": field '" + name + "' is " + value.dump() + ", expected " + expected);
  };
  if constexpr (std::is_same_v<T, std::string>) {
    if (!value.is_string()) throw wrong("a string");
  } else if constexpr (std::is_same_v<T, bool>) {
    if (!value.is_boolean()) throw wrong("true or false");
  } else if constexpr (std::is_integral_v<T>) {
    if (!value.is_number_integer()) throw wrong("a whole number");
  } else {
    if (!value.is_number()) throw wrong("a number");
    if (!std::isfinite(value.get<double>())) throw wrong("a finite number");
  }
  return value.get<T>();
}

template <class T>
T optionalField(const json& object, const char* name, const std::string& where, T fallback) {
  return object.contains(name) ? field<T>(object, name, where) : fallback;
}

json intrinsicsToJson(const CameraIntrinsics& c) {
  return {{"width", c.width}, {"height", c.height}, {"fx", c.fx}, {"fy", c.fy}, {"cx", c.cx}, {"cy", c.cy}};
}

CameraIntrinsics intrinsicsFromJson(const json& j, const std::string& where) {
  if (!j.is_object()) throw Error(where + ": field 'intrinsics' is not an object");
  CameraIntrinsics c;
  const std::string w = where + " intrinsics";
  c.width = field<int>(j, "width", w);
  c.height = field<int>(j, "height", w);
  c.fx = field<double>(j, "fx", w);
  c.fy = field<double>(j, "fy", w);
  c.cx = field<double>(j, "cx", w);
  c.cy = field<double>(j, "cy", w);
  if (c.width <= 0 || c.height <= 0 || c.width > 16384 || c.height > 16384)
    throw Error(w + ": size " + std::to_string(c.width) + "x" + std::to_string(c.height) +
                " is not a valid image size");
  if (c.fx <= 0 || c.fy <= 0) throw Error(w + ": focal lengths must be positive");
  return c;
}

json vec(const auto& v) {
  json a = json::array();
  for (int i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

template <int N>
Eigen::Matrix<float, N, 1> vecFromJson(const json& j, const char* name, const std::string& where) {
  if (!j.contains(name) || !j[name].is_array() || j[name].size() != N)
    throw Error(where + ": field '" + name + "' must be an array of " + std::to_string(N) + " numbers");
  Eigen::Matrix<float, N, 1> v;
  for (int i = 0; i < N; ++i) {
    if (!j[name][i].is_number() || !std::isfinite(j[name][i].get<double>()))
      throw Error(where + ": field '" + name + "' must be an array of " + std::to_string(N) + " numbers");
    v[i] = j[name][i].get<float>();
  }
  return v;
}

json jointsToJson(const std::vector<JointTruth>& joints) {
  json a = json::array();
  for (const auto& jt : joints)
    a.push_back({{"name", jt.name}, {"position", vec(jt.position)}, {"pixel", vec(jt.pixel)},
                 {"visible", jt.visible}});
  return a;
}

std::vector<JointTruth> jointsFromJson(const json& a, const std::string& where) {
  if (!a.is_array()) throw Error(where + ": field 'joints' must be an array");
  std::vector<JointTruth> joints;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const std::string w = where + " joint " + std::to_string(i);
    if (!a[i].is_object()) throw Error(w + ": expected an object");
    JointTruth jt;
    jt.name = field<std::string>(a[i], "name", w);
    jt.position = vecFromJson<3>(a[i], "position", w);
    jt.pixel = vecFromJson<2>(a[i], "pixel", w);
    jt.visible = optionalField<bool>(a[i], "visible", w, true);
    joints.push_back(std::move(jt));
  }
  return joints;
}

// A file name from the metadata must stay inside the folder.
std::string relativeFile(const json& j, const char* name, const std::string& where) {
  const auto file = field<std::string>(j, name, where);
  const fs::path p(file);
  if (file.empty() || p.is_absolute() || file.find("..") != std::string::npos)
    throw Error(where + ": field '" + name + "' (" + file + ") must name a file inside the recording");
  return file;
}

bool naturalLess(const std::string& a, const std::string& b) {
  std::size_t i = 0, j = 0;
  while (i < a.size() && j < b.size()) {
    if (std::isdigit(static_cast<unsigned char>(a[i])) && std::isdigit(static_cast<unsigned char>(b[j]))) {
      std::size_t ei = i, ej = j;
      while (ei < a.size() && std::isdigit(static_cast<unsigned char>(a[ei]))) ++ei;
      while (ej < b.size() && std::isdigit(static_cast<unsigned char>(b[ej]))) ++ej;
      std::string na = a.substr(i, ei - i), nb = b.substr(j, ej - j);
      na.erase(0, std::min(na.find_first_not_of('0'), na.size()));
      nb.erase(0, std::min(nb.find_first_not_of('0'), nb.size()));
      if (na.size() != nb.size()) return na.size() < nb.size();
      if (na != nb) return na < nb;
      i = ei;
      j = ej;
    } else {
      if (a[i] != b[j]) return a[i] < b[j];
      ++i;
      ++j;
    }
  }
  return a.size() - i < b.size() - j;
}

RecordingIndex indexPlainFolder(const fs::path& folder) {
  RecordingIndex rec;
  rec.folder = folder;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(folder)) {
    if (!entry.is_regular_file()) continue;
    std::string ext = entry.path().extension().string();
    std::transform(ext.begin(), ext.end(), ext.begin(), [](unsigned char c) { return std::tolower(c); });
    if (ext == ".png") names.push_back(entry.path().filename().string());
  }
  if (names.empty())
    throw Error("recording folder " + folder.string() + " holds no frames (no " +
                kRecordingHeaderFile + " and no .png files)");
  std::sort(names.begin(), names.end(), naturalLess);
  rec.header.source = "folder " + folder.string();
  for (std::size_t i = 0; i < names.size(); ++i) {
    RecordedFrame f;
    f.source_index = static_cast<std::int64_t>(i);
    f.timestamp = static_cast<double>(i) / rec.header.fps;
    f.depth_file = names[i];
    rec.frames.push_back(std::move(f));
  }
  rec.notes.push_back("no metadata: " + std::to_string(names.size()) +
                      " PNG frames sorted by name, Kinect v1 nominal intrinsics, 30 fps");
  return rec;
}

// Every depth file present, 16-bit grayscale, and the same size throughout.
void checkFrameFiles(RecordingIndex& rec) {
  int width = 0, height = 0;
  std::string first;
  for (std::size_t i = 0; i < rec.frames.size(); ++i) {
    const fs::path file = rec.folder / rec.frames[i].depth_file;
    std::error_code ec;
    if (!fs::is_regular_file(file, ec))
      throw Error("recording " + rec.folder.string() + ": frame " + std::to_string(i) + " (" +
                  rec.frames[i].depth_file + ") is missing");
    const PngHeader h = readPngHeader(file);
    checkDepthPngHeader(h, file.string());
    if (i == 0) {
      width = h.width;
      height = h.height;
      first = rec.frames[i].depth_file;
    } else if (h.width != width || h.height != height) {
      throw Error(file.string() + " is " + std::to_string(h.width) + "x" + std::to_string(h.height) +
                  " but the recording's frames are " + std::to_string(width) + "x" +
                  std::to_string(height) + " (as " + first + ")");
    }
  }
  if (!rec.has_metadata) {
    rec.header.intrinsics = CameraIntrinsics::kinectV1(width, height);
  } else if (rec.header.intrinsics.width != width || rec.header.intrinsics.height != height) {
    throw Error("recording " + rec.folder.string() + ": intrinsics say " +
                std::to_string(rec.header.intrinsics.width) + "x" +
                std::to_string(rec.header.intrinsics.height) + " but the frames are " +
                std::to_string(width) + "x" + std::to_string(height));
  }
}

std::string frameName(const char* kind, std::int64_t i) {
  char name[48];
  std::snprintf(name, sizeof name, "%s_%06lld.png", kind, static_cast<long long>(i));
  return name;
}

}  // namespace

bool RecordingIndex::hasColor() const {
  return !frames.empty() && !frames.front().color_file.empty();
}

bool RecordingIndex::hasTruth() const {
  return !frames.empty() && frames.front().joints.has_value();
}

RecordingIndex parseRecordingMetadata(std::string_view header_json, std::string_view frames_jsonl,
                                      const fs::path& folder) {
  RecordingIndex rec;
  rec.folder = folder;
  rec.has_metadata = true;
  const std::string where = (folder / kRecordingHeaderFile).string();
  json header;
  try {
    header = json::parse(header_json);
  } catch (const json::exception& e) {  // parse_error, or out_of_range for a number like 1E999
    throw Error(where + " is not valid JSON: " + e.what());
  }
  if (!header.is_object()) throw Error(where + ": expected a JSON object");
  if (field<std::string>(header, "format", where) != kFormat)
    throw Error(where + ": field 'format' is " + header["format"].dump() + ", expected \"" + kFormat + "\"");
  const int version = field<int>(header, "version", where);
  if (version < 1 || version > kVersion)
    throw Error(where + ": field 'version' is " + std::to_string(version) + ", this build reads version " +
                std::to_string(kVersion));
  rec.header.source = optionalField<std::string>(header, "source", where, "");
  if (!header.contains("intrinsics")) throw Error(where + ": field 'intrinsics' is missing");
  rec.header.intrinsics = intrinsicsFromJson(header["intrinsics"], where);
  rec.header.fps = optionalField<double>(header, "fps", where, 30.0);
  if (rec.header.fps <= 0) throw Error(where + ": field 'fps' must be positive");
  rec.header.preset = header.value("preset", json());
  rec.complete = field<bool>(header, "complete", where);

  const std::string frames_where = (folder / kRecordingFramesFile).string();
  std::size_t line_no = 0, pos = 0;
  while (pos < frames_jsonl.size()) {
    const auto end = frames_jsonl.find('\n', pos);
    const bool terminated = end != std::string_view::npos;
    const std::string_view line = frames_jsonl.substr(pos, terminated ? end - pos : std::string_view::npos);
    pos = terminated ? end + 1 : frames_jsonl.size();
    ++line_no;
    if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
    if (!terminated) {
      // A line without its newline was being written when the writer stopped.
      rec.notes.push_back("the last frame line was cut off (recording interrupted); it is skipped");
      break;
    }
    const std::string lw = frames_where + " line " + std::to_string(line_no);
    json j;
    try {
      j = json::parse(line);
    } catch (const json::exception& e) {
      throw Error(lw + " is not valid JSON: " + e.what());
    }
    RecordedFrame f;
    f.source_index = optionalField<std::int64_t>(j, "source_index", lw, static_cast<std::int64_t>(rec.frames.size()));
    f.timestamp = field<double>(j, "timestamp", lw);
    f.depth_file = relativeFile(j, "depth", lw);
    if (j.contains("color")) f.color_file = relativeFile(j, "color", lw);
    if (j.contains("mask")) f.mask_file = relativeFile(j, "mask", lw);
    if (j.contains("joints")) f.joints = jointsFromJson(j["joints"], lw);
    if (!rec.frames.empty() && f.timestamp < rec.frames.back().timestamp)
      throw Error(lw + ": field 'timestamp' goes backwards");
    rec.frames.push_back(std::move(f));
  }
  if (rec.complete) {
    const auto count = field<std::int64_t>(header, "frame_count", where);
    if (count != static_cast<std::int64_t>(rec.frames.size()))
      throw Error(where + ": field 'frame_count' is " + std::to_string(count) + " but " + frames_where +
                  " lists " + std::to_string(rec.frames.size()) + " frames");
  } else {
    rec.notes.push_back("the recording was not closed (interrupted); " + std::to_string(rec.frames.size()) +
                        " complete frames are readable");
  }
  return rec;
}

RecordingIndex openRecording(const fs::path& folder) {
  std::error_code ec;
  if (!fs::exists(folder, ec)) throw Error("recording folder " + folder.string() + " does not exist");
  RecordingIndex rec;
  if (fs::is_regular_file(folder, ec) && folder.extension() == ".png") {
    // One depth PNG on its own: a one-frame recording.
    rec.folder = folder.parent_path();
    rec.header.source = "file " + folder.string();
    rec.frames.push_back({0, 0.0, folder.filename().string(), "", "", std::nullopt});
    rec.notes.push_back("a single PNG frame, Kinect v1 nominal intrinsics");
  } else if (!fs::is_directory(folder, ec)) {
    throw Error(folder.string() + " is not a recording folder");
  } else if (fs::exists(folder / kRecordingHeaderFile, ec)) {
    const std::string header = readTextFile(folder / kRecordingHeaderFile, "recording header");
    const fs::path frames_path = folder / kRecordingFramesFile;
    const std::string frames = fs::exists(frames_path, ec) ? readTextFile(frames_path, "frame list") : "";
    rec = parseRecordingMetadata(header, frames, folder);
    if (rec.frames.empty()) throw Error("recording " + folder.string() + " holds no frames");
  } else {
    rec = indexPlainFolder(folder);
  }
  checkFrameFiles(rec);
  return rec;
}

Frame loadRecordedFrame(const RecordingIndex& rec, std::int64_t index) {
  if (index < 0 || index >= static_cast<std::int64_t>(rec.frames.size()))
    throw Error("frame " + std::to_string(index) + " is outside the recording (0 to " +
                std::to_string(rec.frames.size() - 1) + ")");
  const RecordedFrame& entry = rec.frames[static_cast<std::size_t>(index)];
  Frame frame;
  frame.index = index;
  frame.timestamp = entry.timestamp;
  frame.depth = readDepthPng(rec.folder / entry.depth_file);
  if (!entry.color_file.empty()) {
    const fs::path file = rec.folder / entry.color_file;
    cv::Mat color = cv::imread(file.string(), cv::IMREAD_COLOR);
    if (color.empty()) throw Error(file.string() + " is missing or not a readable colour PNG");
    frame.color = color;
  }
  if (entry.joints) {
    frame.truth.emplace();
    frame.truth->joints = *entry.joints;
    if (!entry.mask_file.empty()) {
      const fs::path file = rec.folder / entry.mask_file;
      cv::Mat mask = cv::imread(file.string(), cv::IMREAD_GRAYSCALE);
      if (mask.empty()) throw Error(file.string() + " is missing or not a readable mask PNG");
      frame.truth->person_mask = mask;
    }
  }
  return frame;
}

RecordingWriter::RecordingWriter(const fs::path& folder, RecordingHeader header)
    : folder_(folder), header_(std::move(header)) {
  std::error_code ec;
  if (fs::exists(folder_, ec)) {
    if (!fs::is_directory(folder_, ec)) throw Error(folder_.string() + " exists and is not a folder");
    if (!fs::is_empty(folder_, ec))
      throw Error("recording folder " + folder_.string() + " is not empty; choose a new folder");
  } else if (!fs::create_directories(folder_, ec)) {
    throw Error("cannot create recording folder " + folder_.string() + ": " + ec.message());
  }
  writeHeader(false);
  frames_file_ = std::fopen((folder_ / kRecordingFramesFile).string().c_str(), "wb");
  if (!frames_file_)
    throw Error("cannot write " + (folder_ / kRecordingFramesFile).string() + ": " + std::strerror(errno));
}

RecordingWriter::~RecordingWriter() {
  try {
    close();
  } catch (...) {
    // The frames on disk stay readable; the header just says "not closed".
  }
}

void RecordingWriter::writeHeader(bool complete) {
  json header = {{"format", kFormat},
                 {"version", kVersion},
                 {"source", header_.source},
                 {"intrinsics", intrinsicsToJson(header_.intrinsics)},
                 {"fps", header_.fps},
                 {"complete", complete}};
  if (complete) header["frame_count"] = frames_written_;
  if (!header_.preset.is_null()) header["preset"] = header_.preset;
  writeFileAtomically(folder_ / kRecordingHeaderFile, header.dump(2) + "\n");
}

void RecordingWriter::write(const Frame& frame) {
  if (closed_) throw Error("recording " + folder_.string() + " is already closed");
  if (failed_) throw Error("recording " + folder_.string() + " stopped after a write error");
  try {
    writeFrame(frame);
  } catch (const Error&) {
    failed_ = true;  // what is on disk stays readable; nothing more is appended
    throw;
  }
}

void RecordingWriter::writeFrame(const Frame& frame) {
  if (frame.depth.empty() || frame.depth.cols != header_.intrinsics.width ||
      frame.depth.rows != header_.intrinsics.height)
    throw Error("recording " + folder_.string() + ": frame " + std::to_string(frame.index) + " is " +
                std::to_string(frame.depth.cols) + "x" + std::to_string(frame.depth.rows) +
                ", the recording is " + std::to_string(header_.intrinsics.width) + "x" +
                std::to_string(header_.intrinsics.height));
  const std::int64_t i = frames_written_;
  if (i == 0) {
    has_color_ = !frame.color.empty();
    has_truth_ = frame.truth.has_value();
  }
  json line = {{"source_index", frame.index}, {"timestamp", frame.timestamp}};
  line["depth"] = frameName("depth", i);
  writeDepthPng(folder_ / line["depth"].get<std::string>(), frame.depth);
  if (has_color_ && !frame.color.empty()) {
    line["color"] = frameName("color", i);
    writeImagePng(folder_ / line["color"].get<std::string>(), frame.color);
  }
  if (has_truth_ && frame.truth) {
    line["joints"] = jointsToJson(frame.truth->joints);
    if (!frame.truth->person_mask.empty()) {
      line["mask"] = frameName("mask", i);
      writeImagePng(folder_ / line["mask"].get<std::string>(), frame.truth->person_mask);
    }
  }
  const std::string text = line.dump() + "\n";
  if (std::fwrite(text.data(), 1, text.size(), frames_file_) != text.size() || std::fflush(frames_file_) != 0)
    throw Error("cannot write " + (folder_ / kRecordingFramesFile).string() + ": " + std::strerror(errno));
  ++frames_written_;
}

void RecordingWriter::close() {
  if (closed_) return;
  closed_ = true;
  if (frames_file_) std::fclose(frames_file_);
  frames_file_ = nullptr;
  // After a write error (a full disk) the header keeps saying "not closed":
  // fclose may still have flushed the tail of a frame line that failed, so
  // only the reader can count the complete frames, and a frame_count here
  // could contradict frames.jsonl and make the whole recording unreadable.
  if (!failed_) writeHeader(true);
}

}  // namespace opensf
