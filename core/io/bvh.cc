#include "core/io/bvh.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <sstream>

#include "core/geometry/rotation.h"
#include "core/io/text_file.h"

namespace sfsat {
namespace {

// ---------------------------------------------------------------------------
// Tokenizer: whitespace-separated tokens with their 1-based line numbers. The
// hierarchy is free-form (tokens), the MOTION block is line-based (one frame per
// line), so the tokenizer keeps lines and hands out tokens across them.
class Tokens {
 public:
  Tokens(const std::string& text, std::string source) : source_(std::move(source)) {
    std::string line;
    for (size_t i = 0; i <= text.size(); ++i) {
      const char c = i < text.size() ? text[i] : '\n';
      if (c == '\n' || c == '\r') {
        lines_.push_back(Split(line));
        line.clear();
        // A "\r\n" pair ends one line only.
        if (c == '\r' && i + 1 < text.size() && text[i + 1] == '\n') ++i;
      } else {
        line.push_back(c);
      }
    }
    // The loop adds one extra empty line when the text ends with a newline; harmless.
  }

  // Next token, or false at the end of the text.
  bool Next(std::string* token, int* line_number) {
    SkipEmpty();
    if (line_ >= lines_.size()) return false;
    *token = lines_[line_][token_++];
    *line_number = static_cast<int>(line_) + 1;
    return true;
  }
  // Peeks without consuming.
  bool Peek(std::string* token, int* line_number) {
    SkipEmpty();
    if (line_ >= lines_.size()) return false;
    *token = lines_[line_][token_];
    *line_number = static_cast<int>(line_) + 1;
    return true;
  }
  // The tokens left on the line of the last token returned, consumed.
  std::vector<std::string> RestOfLine() {
    std::vector<std::string> rest;
    if (line_ >= lines_.size()) return rest;
    while (token_ < lines_[line_].size()) rest.push_back(lines_[line_][token_++]);
    return rest;
  }
  // Moves to the start of the next line (after the last token returned).
  void FinishLine() {
    if (line_ < lines_.size() && token_ > 0) {
      ++line_;
      token_ = 0;
    }
  }
  // Whole lines from the current position on: (line number, tokens).
  size_t current_line_index() const { return line_; }
  const std::vector<std::vector<std::string>>& lines() const { return lines_; }
  int last_line_number() const { return static_cast<int>(lines_.size()); }
  const std::string& source() const { return source_; }

 private:
  static std::vector<std::string> Split(const std::string& line) {
    std::vector<std::string> out;
    std::string cur;
    for (char c : line) {
      if (c == ' ' || c == '\t' || c == '\v' || c == '\f') {
        if (!cur.empty()) out.push_back(std::move(cur));
        cur.clear();
      } else {
        cur.push_back(c);
      }
    }
    if (!cur.empty()) out.push_back(std::move(cur));
    return out;
  }
  void SkipEmpty() {
    while (line_ < lines_.size() && token_ >= lines_[line_].size()) {
      ++line_;
      token_ = 0;
    }
  }

  std::string source_;
  std::vector<std::vector<std::string>> lines_;
  size_t line_ = 0;
  size_t token_ = 0;
};

bool ParseDouble(const std::string& s, double* value) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const double v = std::strtod(s.c_str(), &end);
  if (end != s.c_str() + s.size() || errno == ERANGE || !std::isfinite(v)) return false;
  *value = v;
  return true;
}

bool ParseInt(const std::string& s, long* value) {
  if (s.empty()) return false;
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(s.c_str(), &end, 10);
  if (end != s.c_str() + s.size() || errno == ERANGE) return false;
  *value = v;
  return true;
}

class Parser {
 public:
  Parser(const std::string& text, const std::string& source) : tokens_(text, source) {}

  StatusOr<BvhMotion> Parse() {
    std::string tok;
    int line = 0;
    SFSAT_RETURN_IF_ERROR(Expect("HIERARCHY", "the keyword HIERARCHY at the start of the file"));
    SFSAT_RETURN_IF_ERROR(Expect("ROOT", "ROOT after HIERARCHY"));
    SFSAT_RETURN_IF_ERROR(ParseJoint(-1, "ROOT", 1));
    if (!tokens_.Next(&tok, &line)) return EndError("MOTION after the hierarchy");
    if (tok == "ROOT") {
      return Error(line, "a second ROOT: files with several root joints are not supported");
    }
    if (tok != "MOTION")
      return Error(line, "expected MOTION after the hierarchy, found '" + tok + "'");

    // Frames: <n>
    if (!tokens_.Next(&tok, &line)) return EndError("'Frames:' after MOTION");
    if (tok != "Frames:")
      return Error(line, "expected 'Frames:' after MOTION, found '" + tok + "'");
    if (!tokens_.Next(&tok, &line)) return EndError("the frame count after 'Frames:'");
    long num_frames = 0;
    if (!ParseInt(tok, &num_frames) || num_frames < 0) {
      return Error(
          line, "expected a non-negative integer frame count after 'Frames:', found '" + tok + "'");
    }
    // Frame Time: <seconds>
    if (!tokens_.Next(&tok, &line)) return EndError("'Frame Time:' after the frame count");
    std::string tok2;
    int line2 = line;
    if (tok != "Frame" || !tokens_.Next(&tok2, &line2) || tok2 != "Time:") {
      return Error(line, "expected 'Frame Time:' after the frame count, found '" + tok + "'");
    }
    if (!tokens_.Next(&tok, &line)) return EndError("the frame time after 'Frame Time:'");
    if (!ParseDouble(tok, &motion_.frame_time_s) || !(motion_.frame_time_s > 0.0)) {
      return Error(
          line, "expected a positive number of seconds after 'Frame Time:', found '" + tok + "'");
    }
    const std::vector<std::string> rest = tokens_.RestOfLine();
    if (!rest.empty()) {
      return Error(line, "unexpected '" + rest[0] +
                             "' after the frame time (frame values start "
                             "on the next line)");
    }
    tokens_.FinishLine();
    const long frame_lines = CountFrameLines();
    if (num_frames > frame_lines) {
      return Error(tokens_.last_line_number(),
                   "unexpected end of file (truncated?): 'Frames: " + std::to_string(num_frames) +
                       "' but only " + std::to_string(frame_lines) + " frame lines");
    }
    return ParseFrames(static_cast<int>(num_frames));
  }

 private:
  Status Error(int line, const std::string& what) const {
    return Status::Error(tokens_.source() + ":" + std::to_string(line) + ": " + what);
  }
  Status EndError(const std::string& expected) const {
    return Status::Error(tokens_.source() + ":" + std::to_string(tokens_.last_line_number()) +
                         ": unexpected end of file (truncated?), expected " + expected);
  }
  Status Expect(const std::string& keyword, const std::string& what) {
    std::string tok;
    int line = 0;
    if (!tokens_.Next(&tok, &line)) return EndError(what);
    if (tok != keyword) return Error(line, "expected " + what + ", found '" + tok + "'");
    return Status::Ok();
  }
  Status ParseOffset(const std::string& joint_name, Eigen::Vector3d* offset) {
    std::string tok;
    int line = 0;
    SFSAT_RETURN_IF_ERROR(Expect("OFFSET", "OFFSET in joint '" + joint_name + "'"));
    for (int k = 0; k < 3; ++k) {
      if (!tokens_.Next(&tok, &line)) return EndError("3 numbers after OFFSET");
      if (!ParseDouble(tok, &(*offset)[k])) {
        return Error(line, "OFFSET of joint '" + joint_name + "': expected 3 numbers, value " +
                               std::to_string(k + 1) + " is '" + tok + "'");
      }
    }
    return Status::Ok();
  }

  // The non-empty lines after the frame time: the frame lines there are.
  long CountFrameLines() const {
    const auto& lines = tokens_.lines();
    long count = 0;
    for (size_t i = tokens_.current_line_index(); i < lines.size(); ++i) {
      if (!lines[i].empty()) ++count;
    }
    return count;
  }

  // After ROOT / JOINT: the name, then "{ OFFSET CHANNELS children }". `depth` is
  // the joint's nesting depth (the root's is 1), bounded by kMaxBvhHierarchyDepth.
  Status ParseJoint(int parent, const std::string& keyword, int depth) {
    std::string tok;
    int line = 0;
    if (depth > kMaxBvhHierarchyDepth) {
      tokens_.Peek(&tok, &line);
      return Error(line, "the hierarchy is nested deeper than " +
                             std::to_string(kMaxBvhHierarchyDepth) + " joints");
    }
    std::vector<std::string> name_tokens = tokens_.RestOfLine();
    bool brace_seen = false;
    if (!name_tokens.empty() && name_tokens.back() == "{") {
      brace_seen = true;
      name_tokens.pop_back();
    }
    if (name_tokens.empty()) {
      int l = 0;
      tokens_.Peek(&tok, &l);
      return Error(l, "expected a joint name after " + keyword);
    }
    std::string name = name_tokens[0];
    for (size_t k = 1; k < name_tokens.size(); ++k) name += " " + name_tokens[k];
    if (!brace_seen) SFSAT_RETURN_IF_ERROR(Expect("{", "'{' after " + keyword + " " + name));

    BvhJoint joint;
    joint.name = name;
    joint.parent = parent;
    SFSAT_RETURN_IF_ERROR(ParseOffset(name, &joint.offset));

    SFSAT_RETURN_IF_ERROR(Expect("CHANNELS", "CHANNELS after the OFFSET of joint '" + name + "'"));
    if (!tokens_.Next(&tok, &line)) return EndError("a channel count after CHANNELS");
    long count = 0;
    if (!ParseInt(tok, &count) || count < 0 || count > 6) {
      return Error(line, "CHANNELS of joint '" + name +
                             "': expected a channel count from 0 to 6, found '" + tok + "'");
    }
    for (long k = 0; k < count; ++k) {
      if (!tokens_.Next(&tok, &line)) return EndError("channel names after CHANNELS");
      BvhChannel channel;
      if (!ParseBvhChannel(tok, &channel)) {
        return Error(line, "CHANNELS " + std::to_string(count) + " of joint '" + name +
                               "': expected " + std::to_string(count) +
                               " channel names (Xposition ... Zrotation), channel " +
                               std::to_string(k + 1) + " is '" + tok + "'");
      }
      if (std::find(joint.channels.begin(), joint.channels.end(), channel) !=
          joint.channels.end()) {
        return Error(line, "CHANNELS of joint '" + name + "': channel '" + tok + "' is repeated");
      }
      joint.channels.push_back(channel);
    }
    const int index = static_cast<int>(motion_.joints.size());
    motion_.joints.push_back(joint);

    while (true) {
      if (!tokens_.Next(&tok, &line)) return EndError("'}' closing joint '" + name + "'");
      if (tok == "}") return Status::Ok();
      if (tok == "JOINT") {
        SFSAT_RETURN_IF_ERROR(ParseJoint(index, "JOINT", depth + 1));
      } else if (tok == "End") {
        std::string site;
        if (!tokens_.Next(&site, &line) || site != "Site") {
          return Error(line, "expected 'End Site' in joint '" + name + "'");
        }
        SFSAT_RETURN_IF_ERROR(Expect("{", "'{' after End Site"));
        BvhJoint end;
        end.name = name + "_end_site";
        end.parent = index;
        end.is_end_site = true;
        SFSAT_RETURN_IF_ERROR(ParseOffset(end.name, &end.offset));
        SFSAT_RETURN_IF_ERROR(Expect("}", "'}' closing the End Site of joint '" + name + "'"));
        motion_.joints.push_back(end);
      } else {
        return Error(
            line, "expected JOINT, End Site or '}' in joint '" + name + "', found '" + tok + "'");
      }
    }
  }

  StatusOr<BvhMotion> ParseFrames(int num_frames) {
    const int num_channels = motion_.num_channels();
    const auto& lines = tokens_.lines();
    motion_.frames.reserve(num_frames);  // at most the frame lines present (Parse)
    size_t i = tokens_.current_line_index();
    for (; i < lines.size(); ++i) {
      const std::vector<std::string>& values = lines[i];
      if (values.empty()) continue;
      const int line = static_cast<int>(i) + 1;
      if (motion_.num_frames() == num_frames) {
        return Error(line, "more frame lines than 'Frames: " + std::to_string(num_frames) + "'");
      }
      if (static_cast<int>(values.size()) != num_channels) {
        return Error(line, "frame " + std::to_string(motion_.num_frames()) + ": expected " +
                               std::to_string(num_channels) + " values (one per channel), found " +
                               std::to_string(values.size()));
      }
      std::vector<double> frame(num_channels);
      for (int k = 0; k < num_channels; ++k) {
        if (!ParseDouble(values[k], &frame[k])) {
          return Error(line, "frame " + std::to_string(motion_.num_frames()) + ", value " +
                                 std::to_string(k + 1) + ": expected a number, found '" +
                                 values[k] + "'");
        }
      }
      motion_.frames.push_back(std::move(frame));
    }
    if (motion_.num_frames() < num_frames) {
      return Error(tokens_.last_line_number(),
                   "unexpected end of file (truncated?): 'Frames: " + std::to_string(num_frames) +
                       "' but only " + std::to_string(motion_.num_frames()) + " frame lines");
    }
    return std::move(motion_);
  }

  Tokens tokens_;
  BvhMotion motion_;
};

std::string FormatNumber(double v) {
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.8f", v + 0.0);
  std::string s(buf);
  if (s == "-0.00000000") s = "0.00000000";
  return s;
}

Eigen::Vector3d Axis(int axis) { return Eigen::Vector3d::Unit(axis); }

}  // namespace

const char* BvhChannelName(BvhChannel channel) {
  switch (channel) {
    case BvhChannel::kXposition:
      return "Xposition";
    case BvhChannel::kYposition:
      return "Yposition";
    case BvhChannel::kZposition:
      return "Zposition";
    case BvhChannel::kXrotation:
      return "Xrotation";
    case BvhChannel::kYrotation:
      return "Yrotation";
    case BvhChannel::kZrotation:
      return "Zrotation";
  }
  return "?";
}

bool ParseBvhChannel(const std::string& name, BvhChannel* channel) {
  static const std::pair<const char*, BvhChannel> kNames[] = {
      {"Xposition", BvhChannel::kXposition}, {"Yposition", BvhChannel::kYposition},
      {"Zposition", BvhChannel::kZposition}, {"Xrotation", BvhChannel::kXrotation},
      {"Yrotation", BvhChannel::kYrotation}, {"Zrotation", BvhChannel::kZrotation}};
  for (const auto& [n, c] : kNames) {
    if (name == n) {
      *channel = c;
      return true;
    }
  }
  return false;
}

bool IsRotationChannel(BvhChannel channel) {
  return channel == BvhChannel::kXrotation || channel == BvhChannel::kYrotation ||
         channel == BvhChannel::kZrotation;
}

int BvhMotion::num_channels() const {
  int n = 0;
  for (const BvhJoint& j : joints) n += static_cast<int>(j.channels.size());
  return n;
}

std::vector<int> BvhMotion::ChannelOffsets() const {
  std::vector<int> offsets(joints.size());
  int n = 0;
  for (size_t i = 0; i < joints.size(); ++i) {
    offsets[i] = n;
    n += static_cast<int>(joints[i].channels.size());
  }
  return offsets;
}

int BvhMotion::FindJoint(const std::string& name) const {
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

std::vector<int> BvhMotion::Children(int joint) const {
  std::vector<int> children;
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i].parent == joint) children.push_back(static_cast<int>(i));
  }
  return children;
}

int BvhMotion::num_non_end_site_joints() const {
  return static_cast<int>(std::count_if(joints.begin(), joints.end(),
                                        [](const BvhJoint& j) { return !j.is_end_site; }));
}

StatusOr<BvhMotion> ParseBvh(const std::string& text, const std::string& source_name) {
  Parser parser(text, source_name);
  return parser.Parse();
}

StatusOr<BvhMotion> ReadBvh(const std::string& path) {
  SFSAT_RETURN_IF_ERROR(CheckNotSpecialFile(path));
  std::ifstream in(path, std::ios::binary);
  if (!in) return Status::Error(path + ": cannot open the BVH file");
  std::stringstream buffer;
  buffer << in.rdbuf();
  if (in.bad()) return Status::Error(path + ": read error");
  return ParseBvh(buffer.str(), path);
}

StatusOr<std::string> FormatBvh(const BvhMotion& motion) {
  if (motion.joints.empty()) return Status::Error("BVH motion has no joints");
  if (!(motion.frame_time_s > 0.0)) return Status::Error("BVH frame_time_s must be positive");
  const int num_channels = motion.num_channels();
  std::ostringstream out;
  out << "HIERARCHY\n";
  std::vector<int> stack;  // open joints
  auto indent = [&](size_t depth) { return std::string(depth, '\t'); };
  for (size_t i = 0; i < motion.joints.size(); ++i) {
    const BvhJoint& j = motion.joints[i];
    if (i == 0) {
      if (j.parent != -1 || j.is_end_site) {
        return Status::Error("BVH joint 0 ('" + j.name + "') must be the root (parent -1)");
      }
    } else {
      if (j.parent < 0) {
        return Status::Error("BVH joint '" + j.name + "': a second root is not supported");
      }
      while (!stack.empty() && stack.back() != j.parent) {
        stack.pop_back();
        out << indent(stack.size()) << "}\n";
      }
      if (stack.empty()) {
        return Status::Error("BVH joint '" + j.name +
                             "': joints must be in depth-first order with parents first");
      }
      if (motion.joints[j.parent].is_end_site) {
        return Status::Error("BVH joint '" + j.name + "': its parent is an End Site");
      }
    }
    if (j.name.empty() || j.name.find_first_of(" \t\r\n{}") != std::string::npos) {
      if (!j.is_end_site) {
        return Status::Error("BVH joint " + std::to_string(i) + " ('" + j.name +
                             "'): names must be non-empty without whitespace or braces");
      }
    }
    const std::string ind = indent(stack.size());
    if (j.is_end_site) {
      if (!j.channels.empty()) {
        return Status::Error("BVH End Site '" + j.name + "' must have no channels");
      }
      out << ind << "End Site\n" << ind << "{\n";
    } else {
      out << ind << (i == 0 ? "ROOT " : "JOINT ") << j.name << "\n" << ind << "{\n";
    }
    out << ind << "\tOFFSET " << FormatNumber(j.offset.x()) << " " << FormatNumber(j.offset.y())
        << " " << FormatNumber(j.offset.z()) << "\n";
    if (!j.is_end_site) {
      out << ind << "\tCHANNELS " << j.channels.size();
      for (BvhChannel c : j.channels) out << " " << BvhChannelName(c);
      out << "\n";
    }
    stack.push_back(static_cast<int>(i));
  }
  while (!stack.empty()) {
    stack.pop_back();
    out << indent(stack.size()) << "}\n";
  }
  out << "MOTION\n";
  out << "Frames: " << motion.frames.size() << "\n";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.10g", motion.frame_time_s);
  out << "Frame Time: " << buf << "\n";
  for (size_t f = 0; f < motion.frames.size(); ++f) {
    const std::vector<double>& frame = motion.frames[f];
    if (static_cast<int>(frame.size()) != num_channels) {
      return Status::Error("BVH frame " + std::to_string(f) + " has " +
                           std::to_string(frame.size()) + " values, expected " +
                           std::to_string(num_channels));
    }
    for (int k = 0; k < num_channels; ++k) {
      if (!std::isfinite(frame[k])) {
        return Status::Error("BVH frame " + std::to_string(f) + " value " + std::to_string(k) +
                             " is not finite");
      }
      if (k > 0) out << ' ';
      out << FormatNumber(frame[k]);
    }
    out << "\n";
  }
  return out.str();
}

Status WriteBvh(const std::string& path, const BvhMotion& motion) {
  StatusOr<std::string> text = FormatBvh(motion);
  if (!text.ok()) return text.status().WithContext(path);
  std::ofstream out(path, std::ios::binary);
  if (!out) return Status::Error(path + ": cannot open for writing");
  out << *text;
  out.close();
  if (!out) return Status::Error(path + ": write error");
  return Status::Ok();
}

Eigen::Quaterniond BvhRotationFromChannels(const std::vector<BvhChannel>& channels,
                                           const double* values) {
  Eigen::Quaterniond r = Eigen::Quaterniond::Identity();
  for (size_t k = 0; k < channels.size(); ++k) {
    int axis = -1;
    switch (channels[k]) {
      case BvhChannel::kXrotation:
        axis = 0;
        break;
      case BvhChannel::kYrotation:
        axis = 1;
        break;
      case BvhChannel::kZrotation:
        axis = 2;
        break;
      default:
        break;
    }
    if (axis < 0) continue;
    r = r * Eigen::Quaterniond(Eigen::AngleAxisd(DegToRad(values[k]), Axis(axis)));
  }
  return r.normalized();
}

Eigen::Quaterniond BvhLocalRotation(const BvhMotion& motion, int joint, int frame) {
  const BvhJoint& j = motion.joints[joint];
  if (frame < 0 || j.channels.empty()) return Eigen::Quaterniond::Identity();
  int offset = 0;
  for (int i = 0; i < joint; ++i) offset += static_cast<int>(motion.joints[i].channels.size());
  return BvhRotationFromChannels(j.channels, motion.frames[frame].data() + offset);
}

namespace {
Eigen::Vector3d LocalTranslationAt(const BvhJoint& j, const double* values) {
  Eigen::Vector3d t = j.offset;
  if (values == nullptr) return t;
  for (size_t k = 0; k < j.channels.size(); ++k) {
    switch (j.channels[k]) {
      case BvhChannel::kXposition:
        t.x() += values[k];
        break;
      case BvhChannel::kYposition:
        t.y() += values[k];
        break;
      case BvhChannel::kZposition:
        t.z() += values[k];
        break;
      default:
        break;
    }
  }
  return t;
}
}  // namespace

Eigen::Vector3d BvhLocalTranslation(const BvhMotion& motion, int joint, int frame) {
  const BvhJoint& j = motion.joints[joint];
  if (frame < 0) return j.offset;
  int offset = 0;
  for (int i = 0; i < joint; ++i) offset += static_cast<int>(motion.joints[i].channels.size());
  return LocalTranslationAt(j, motion.frames[frame].data() + offset);
}

std::vector<Rigid3d> BvhWorldFromJoint(const BvhMotion& motion, int frame) {
  std::vector<Rigid3d> world(motion.joints.size());
  const double* values = frame >= 0 ? motion.frames[frame].data() : nullptr;
  int offset = 0;
  for (size_t i = 0; i < motion.joints.size(); ++i) {
    const BvhJoint& j = motion.joints[i];
    const double* v = values ? values + offset : nullptr;
    const Rigid3d local(v ? BvhRotationFromChannels(j.channels, v) : Eigen::Quaterniond::Identity(),
                        LocalTranslationAt(j, v));
    world[i] = j.parent >= 0 ? world[j.parent] * local : local;
    offset += static_cast<int>(j.channels.size());
  }
  return world;
}

Eigen::Vector3d EulerAnglesFromRotation(const Eigen::Matrix3d& r, const int axes[3]) {
  const int i = axes[0], j = axes[1], k = axes[2];
  // Cyclic orders (xyz, yzx, zxy) and their mirrors differ only by signs.
  const bool cyclic = (j - i + 3) % 3 == 1;
  const double s = cyclic ? 1.0 : -1.0;
  const double cos_b = std::hypot(r(i, i), r(i, j));
  double a, b, c;
  // atan2 rather than asin: well conditioned near the lock (|b| -> pi/2).
  b = std::atan2(s * r(i, k), cos_b);
  if (cos_b > 1e-9) {
    a = std::atan2(-s * r(j, k), r(k, k));
    c = std::atan2(-s * r(i, j), r(i, i));
  } else {  // gimbal lock: R = R_i(a) R_j(b)
    c = 0.0;
    a = std::atan2(s * r(k, j), r(j, j));
  }
  return Eigen::Vector3d(a, b, c);
}

Eigen::Matrix3d BvhYUpFromSfsatZUp() {
  Eigen::Matrix3d m;
  m << 1, 0, 0,  //
      0, 0, 1,   //
      0, -1, 0;
  return m;
}

StatusOr<BvhMotion> SkeletonMotionToBvh(const Skeleton& skeleton,
                                        const std::vector<SkeletonPose>& poses, double fps) {
  const int n = skeleton.num_joints();
  if (n == 0) return Status::Error("SkeletonMotionToBvh: the skeleton has no joints");
  if (!(fps > 0.0)) return Status::Error("SkeletonMotionToBvh: fps must be positive");
  for (int i = 0; i < n; ++i) {
    const int p = skeleton.joint(i).parent;
    if ((i == 0) != (p < 0) || p >= i) {
      return Status::Error("SkeletonMotionToBvh: joint '" + skeleton.joint(i).name +
                           "': expected one root at index 0 and parents before children");
    }
  }
  for (size_t f = 0; f < poses.size(); ++f) {
    if (static_cast<int>(poses[f].local_rotations.size()) != n) {
      return Status::Error("SkeletonMotionToBvh: pose " + std::to_string(f) + " has " +
                           std::to_string(poses[f].local_rotations.size()) +
                           " rotations, expected " + std::to_string(n));
    }
  }
  const Eigen::Matrix3d c = BvhYUpFromSfsatZUp();
  const std::vector<Rigid3d> rest = skeleton.WorldFromJointRest();

  // BVH order: depth-first pre-order (children by index), which sfsat's
  // parents-first order need not be.
  std::vector<std::vector<int>> children(n);
  for (int i = 1; i < n; ++i) children[skeleton.joint(i).parent].push_back(i);
  std::vector<int> order;  // BVH joint (non End Site) -> skeleton joint
  BvhMotion motion;
  motion.frame_time_s = 1.0 / fps;
  std::vector<int> bvh_index(n, -1);
  std::function<void(int)> visit = [&](int i) {
    BvhJoint j;
    j.name = skeleton.joint(i).name;
    for (char& ch : j.name) {
      if (ch == ' ' || ch == '\t' || ch == '\r' || ch == '\n' || ch == '{' || ch == '}') ch = '_';
    }
    if (j.name.empty()) j.name = "joint" + std::to_string(i);
    const int p = skeleton.joint(i).parent;
    j.parent = p >= 0 ? bvh_index[p] : -1;
    j.offset = p >= 0 ? Eigen::Vector3d(c * (rest[i].translation - rest[p].translation))
                      : Eigen::Vector3d::Zero();
    if (p < 0) {
      j.channels = {BvhChannel::kXposition, BvhChannel::kYposition, BvhChannel::kZposition,
                    BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation};
    } else {
      j.channels = {BvhChannel::kZrotation, BvhChannel::kXrotation, BvhChannel::kYrotation};
    }
    bvh_index[i] = static_cast<int>(motion.joints.size());
    motion.joints.push_back(j);
    order.push_back(i);
    for (int ch : children[i]) visit(ch);
    if (children[i].empty()) {
      // An End Site gives the leaf bone a tail (Blender draws it): half the parent
      // bone, continued; straight up (5 cm) when there is no parent bone.
      BvhJoint end;
      end.name = j.name + "_end_site";
      end.parent = bvh_index[i];
      end.is_end_site = true;
      end.offset = Eigen::Vector3d(0.0, 0.05, 0.0);
      if (p >= 0) {
        const Eigen::Vector3d bone = c * (rest[i].translation - rest[p].translation);
        if (bone.norm() > 1e-6) end.offset = 0.5 * bone;
      }
      motion.joints.push_back(end);
    }
  };
  visit(0);

  const int kZxy[3] = {2, 0, 1};
  const int num_channels = motion.num_channels();
  std::vector<double> previous;
  motion.frames.reserve(poses.size());
  for (const SkeletonPose& pose : poses) {
    const std::vector<Rigid3d> world = skeleton.WorldFromJoint(pose);
    // Rotation of each joint's world-aligned-at-rest frame, in BVH axes.
    std::vector<Eigen::Matrix3d> bvh_world(n);
    for (int i = 0; i < n; ++i) {
      bvh_world[i] =
          c * world[i].RotationMatrix() * rest[i].RotationMatrix().transpose() * c.transpose();
    }
    std::vector<double> frame;
    frame.reserve(num_channels);
    for (int i : order) {
      const int p = skeleton.joint(i).parent;
      const Eigen::Matrix3d local =
          p >= 0 ? Eigen::Matrix3d(bvh_world[p].transpose() * bvh_world[i]) : bvh_world[i];
      if (p < 0) {
        const Eigen::Vector3d pos = c * world[i].translation;
        frame.insert(frame.end(), {pos.x(), pos.y(), pos.z()});
      }
      const Eigen::Vector3d euler = EulerAnglesFromRotation(local, kZxy);
      for (int k = 0; k < 3; ++k) frame.push_back(RadToDeg(euler[k]));
    }
    if (!previous.empty()) {
      // Unwrap rotation channels by whole turns towards the previous frame.
      for (int k = 3; k < num_channels; ++k) {
        frame[k] += 360.0 * std::round((previous[k] - frame[k]) / 360.0);
      }
    }
    previous = frame;
    motion.frames.push_back(std::move(frame));
  }
  return motion;
}

}  // namespace sfsat
