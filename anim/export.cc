#include "anim/export.h"

#include <cmath>
#include <cstdio>
#include <glm/gtc/matrix_transform.hpp>
#include <sstream>

#include "models/kinematics.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace {

constexpr double kCm = 100;  // BVH in centimetres

// A rigid frame's rotation, with the shape's uniform scale divided out.
glm::dmat3 RotationOf(const glm::dmat4& m) {
  glm::dmat3 r(m);
  for (int c = 0; c < 3; ++c) r[c] = glm::normalize(r[c]);
  return r;
}

struct Skeleton {
  std::array<glm::dmat3, kNumJoints> rotation;  // world, rigid
  std::array<glm::dvec3, kNumJoints> position;
};
Skeleton Posed(const HandRig& rig, const HandShape& shape, const HandPose& pose) {
  const PosedSkeleton s = PoseSkeleton(rig, shape, pose);
  Skeleton out;
  for (int j = 0; j < kNumJoints; ++j) {
    out.rotation[j] = RotationOf(s.world_from_joint[j]);
    out.position[j] = s.joint_in_world(j);
  }
  return out;
}

bool HasChildren(int joint) {
  for (int j = 0; j < kNumJoints; ++j)
    if (JointParent(j) == joint) return true;
  return false;
}

}  // namespace

int BvhMotion::channel_count() const {
  int n = 0;
  for (const BvhJoint& j : joints) n += int(j.channels.size());
  return n;
}

// A joint's BVH rotation is G_parent^T G_j, with G_j = R_posed(j) R_rest(j)^T
// the turn from rest in world axes: the rest skeleton's offsets, turned by
// the ancestors' G, land the joints where the rig's kinematics put them.
BvhMotion MakeBvh(const HandRig& rig, const HandShape& shape,
                  const std::vector<HandPose>& poses, double fps) {
  BvhMotion m;
  m.frame_time = 1.0 / fps;
  const Skeleton rest = Posed(rig, shape, HandPose{});
  for (int j = 0; j < kNumJoints; ++j) {
    BvhJoint joint;
    joint.name = JointName(j);
    joint.parent = JointParent(j);
    if (joint.parent >= 0)
      joint.offset = kCm * (rest.position[j] - rest.position[joint.parent]);
    if (joint.parent < 0) joint.channels = {"Xposition", "Yposition", "Zposition"};
    for (const char* c : {"Zrotation", "Xrotation", "Yrotation"})
      joint.channels.push_back(c);
    joint.end_site = !HasChildren(j);
    if (joint.end_site)
      joint.end_offset = 0.25 * joint.offset;  // a short nub past the tip
    m.joints.push_back(joint);
  }
  for (const HandPose& pose : poses) {
    const Skeleton s = Posed(rig, shape, pose);
    std::array<glm::dmat3, kNumJoints> g;
    std::vector<double> values;
    for (int j = 0; j < kNumJoints; ++j) {
      g[j] = s.rotation[j] * glm::transpose(rest.rotation[j]);
      const int parent = JointParent(j);
      if (parent < 0) {
        const glm::dvec3 p = kCm * s.position[j];
        values.insert(values.end(), {p.x, p.y, p.z});
      }
      const glm::dvec3 zxy =
          EulerZxyDeg(parent < 0 ? g[j] : glm::transpose(g[parent]) * g[j]);
      values.insert(values.end(), {zxy.x, zxy.y, zxy.z});
    }
    m.frames.push_back(values);
  }
  return m;
}

std::string BvhText(const BvhMotion& m) {
  std::ostringstream o;
  o.precision(9);
  o << "HIERARCHY\n";
  std::function<void(int, int)> write = [&](int index, int depth) {
    const BvhJoint& j = m.joints[index];
    const std::string pad(2 * depth, ' ');
    o << pad << (j.parent < 0 ? "ROOT " : "JOINT ") << j.name << "\n" << pad << "{\n";
    o << pad << "  OFFSET " << j.offset.x << " " << j.offset.y << " " << j.offset.z
      << "\n";
    o << pad << "  CHANNELS " << j.channels.size();
    for (const std::string& c : j.channels) o << " " << c;
    o << "\n";
    for (size_t c = 0; c < m.joints.size(); ++c)
      if (m.joints[c].parent == index) write(int(c), depth + 1);
    if (j.end_site)
      o << pad << "  End Site\n"
        << pad << "  {\n"
        << pad << "    OFFSET " << j.end_offset.x << " " << j.end_offset.y << " "
        << j.end_offset.z << "\n"
        << pad << "  }\n";
    o << pad << "}\n";
  };
  for (size_t i = 0; i < m.joints.size(); ++i)
    if (m.joints[i].parent < 0) write(int(i), 0);
  o << "MOTION\nFrames: " << m.frames.size() << "\nFrame Time: " << m.frame_time << "\n";
  for (const auto& frame : m.frames) {
    for (size_t i = 0; i < frame.size(); ++i) o << (i ? " " : "") << frame[i];
    o << "\n";
  }
  return o.str();
}

namespace {

// Whitespace-separated tokens with their line numbers.
class Tokens {
 public:
  Tokens(const std::string& text, std::string source) : source_(std::move(source)) {
    int line = 1;
    std::string token;
    for (size_t i = 0; i <= text.size(); ++i) {
      const char c = i < text.size() ? text[i] : ' ';
      if (std::isspace(static_cast<unsigned char>(c))) {
        if (!token.empty()) tokens_.push_back({token, line}), token.clear();
        if (c == '\n') ++line;
      } else {
        token += c;
      }
    }
  }
  bool done() const { return at_ >= tokens_.size(); }
  size_t left() const { return tokens_.size() - std::min(at_, tokens_.size()); }
  const std::string& Peek() const {
    static const std::string end = "<end of file>";
    return done() ? end : tokens_[at_].first;
  }
  std::string Next() {
    if (done()) Fail("unexpected end of file");
    return tokens_[at_++].first;
  }
  void Expect(const std::string& word) {
    const std::string got = Next();
    if (got != word) Fail("expected '" + word + "', got '" + got + "'", -1);
  }
  double Number() {
    const std::string t = Next();
    char* end = nullptr;
    const double v = std::strtod(t.c_str(), &end);
    if (t.empty() || *end != '\0' || !std::isfinite(v))
      Fail("expected a number, got '" + t + "'", -1);
    return v;
  }
  long Count(long max) {
    const double v = Number();
    if (v < 0 || v > max || v != std::floor(v))
      Fail("expected a count up to " + std::to_string(max), -1);
    return long(v);
  }
  [[noreturn]] void Fail(const std::string& what, int back = 0) const {
    const size_t i = std::min(tokens_.size() - (tokens_.empty() ? 0 : 1),
                              size_t(std::max(0L, long(at_) + back)));
    const int line = tokens_.empty() ? 1 : tokens_[i].second;
    throw FileError(source_, "line " + std::to_string(line) + ": " + what);
  }

 private:
  std::string source_;
  std::vector<std::pair<std::string, int>> tokens_;
  size_t at_ = 0;
};

void ParseJoint(Tokens& t, int parent, BvhMotion* m, int depth) {
  if (depth > 64) t.Fail("the hierarchy is nested too deeply");
  if (m->joints.size() > 1000) t.Fail("too many joints");
  BvhJoint j;
  j.parent = parent;
  j.name = t.Next();
  t.Expect("{");
  t.Expect("OFFSET");
  j.offset = {t.Number(), t.Number(), t.Number()};
  t.Expect("CHANNELS");
  const long n = t.Count(6);
  for (long i = 0; i < n; ++i) {
    const std::string c = t.Next();
    static const std::vector<std::string> known{"Xposition", "Yposition", "Zposition",
                                                "Xrotation", "Yrotation", "Zrotation"};
    if (std::find(known.begin(), known.end(), c) == known.end())
      t.Fail("unknown channel '" + c + "'", -1);
    j.channels.push_back(c);
  }
  const int index = int(m->joints.size());
  m->joints.push_back(j);
  while (t.Peek() != "}") {
    const std::string word = t.Next();
    if (word == "JOINT") {
      ParseJoint(t, index, m, depth + 1);
    } else if (word == "End") {
      t.Expect("Site");
      t.Expect("{");
      t.Expect("OFFSET");
      m->joints[index].end_site = true;
      m->joints[index].end_offset = {t.Number(), t.Number(), t.Number()};
      t.Expect("}");
    } else {
      t.Fail("expected JOINT, End Site or '}', got '" + word + "'", -1);
    }
  }
  t.Expect("}");
}

}  // namespace

BvhMotion ParseBvh(const std::string& text, const std::string& source) {
  Tokens t(text, source);
  BvhMotion m;
  t.Expect("HIERARCHY");
  t.Expect("ROOT");
  ParseJoint(t, -1, &m, 0);
  t.Expect("MOTION");
  t.Expect("Frames:");
  const long frames = t.Count(10000000);
  const int channels = m.channel_count();
  // Frames are allocated only for values that are there.
  if (channels == 0 && frames > 0) t.Fail("frames, but no joint has channels", -1);
  t.Expect("Frame");
  t.Expect("Time:");
  m.frame_time = t.Number();
  if (!(m.frame_time > 0)) t.Fail("the frame time must be positive", -1);
  if (t.left() < size_t(frames) * channels) t.Fail("fewer values than Frames x channels");
  m.frames.reserve(frames);
  for (long f = 0; f < frames; ++f) {
    std::vector<double> values(channels);
    for (double& v : values) v = t.Number();
    m.frames.push_back(std::move(values));
  }
  if (!t.done()) t.Fail("more values than Frames x channels");
  return m;
}

namespace {

// FileError unless the motion's skeleton is this hand's: its joints, their
// parents and channels.
void CheckHandSkeleton(const BvhMotion& m, const std::string& source) {
  if (int(m.joints.size()) != kNumJoints)
    throw FileError(source, "not this hand's skeleton (" +
                                std::to_string(m.joints.size()) + " joints)");
  for (int j = 0; j < kNumJoints; ++j)
    if (m.joints[j].name != JointName(j) || m.joints[j].parent != JointParent(j) ||
        m.joints[j].channels.size() != (j == 0 ? 6u : 3u))
      throw FileError(source, std::string("not this hand's skeleton (joint '") +
                                  m.joints[j].name + "')");
}

// A joint's flexion and abduction in degrees from its own turn `q` in its
// anatomical frame: abduction after flexion about the rig's axes.
std::pair<double, double> FlexAndAbduction(const HandRig& rig, int j,
                                           const glm::dmat3& q) {
  const bool has_f = glm::length(rig.flex_axis[j]) > 0,
             has_a = glm::length(rig.abduction_axis[j]) > 0;
  const glm::dvec3 f = has_f ? glm::normalize(rig.flex_axis[j]) : glm::dvec3(0);
  const glm::dvec3 a = has_a ? glm::normalize(rig.abduction_axis[j]) : glm::dvec3(0);
  double abduction = 0, flex = 0;
  if (has_a && has_f) {
    // Q f = A(a, abduction) f: the flexion axis turned by the abduction
    // alone; measured in the plane across a (the thumb's axes are not
    // perpendicular).
    const glm::dvec3 turned = q * f;
    const glm::dvec3 f0 = f - glm::dot(f, a) * a, f1 = turned - glm::dot(turned, a) * a;
    abduction =
        glm::degrees(std::atan2(glm::dot(a, glm::cross(f0, f1)), glm::dot(f0, f1)));
  }
  glm::dmat3 flex_only = q;
  if (has_a)
    flex_only = glm::dmat3(glm::rotate(glm::dmat4(1.0), glm::radians(-abduction), a)) * q;
  if (has_f) {
    // flex_only turns about f: measure it on a vector across f.
    const glm::dvec3 across = glm::normalize(
        std::abs(f.x) < 0.9 ? glm::cross(f, {1, 0, 0}) : glm::cross(f, {0, 1, 0}));
    const glm::dvec3 turned = flex_only * across;
    flex = glm::degrees(
        std::atan2(glm::dot(f, glm::cross(across, turned)), glm::dot(across, turned)));
  }
  return {flex, abduction};
}

// The pose of one BVH frame of this hand's skeleton, `rest` its rest pose.
HandPose PoseFromBvhFrame(const HandRig& rig, const Skeleton& rest,
                          const std::vector<double>& values) {
  std::array<glm::dmat3, kNumJoints> g, world;
  HandPose pose;
  pose.translation_m = glm::dvec3(values[0], values[1], values[2]) / kCm;
  size_t v = 3;
  for (int j = 0; j < kNumJoints; ++j, v += 3) {
    const glm::dmat3 local = RotationZxyDeg(values[v], values[v + 1], values[v + 2]);
    const int parent = JointParent(j);
    g[j] = parent < 0 ? local : g[parent] * local;
    world[j] = g[j] * rest.rotation[j];
  }
  const glm::dvec3 zxy = EulerZxyDeg(g[0]);
  pose.roll_deg = zxy.x;
  pose.pitch_deg = zxy.y;
  pose.yaw_deg = zxy.z;
  // Each joint's own turn in its anatomical frame, Q = R_j^T R_p W_p^T W_j
  // (kinematics.cc).
  for (int j = 1; j < kNumJoints; ++j) {
    const int p = JointParent(j);
    const glm::dmat3 q = glm::transpose(rig.model_from_joint_rotation[j]) *
                         rig.model_from_joint_rotation[p] * glm::transpose(world[p]) *
                         world[j];
    const auto [flex, abduction] = FlexAndAbduction(rig, j, q);
    for (int d = 0; d < kNumFingerDofs; ++d)
      if (JointOfDof(d) == j) pose.angles_deg[d] = IsAbduction(d) ? abduction : flex;
  }
  return pose;
}

}  // namespace

std::vector<HandPose> PosesFromBvh(const HandRig& rig, const HandShape& shape,
                                   const BvhMotion& m, const std::string& source) {
  CheckHandSkeleton(m, source);
  const Skeleton rest = Posed(rig, shape, HandPose{});
  std::vector<HandPose> poses;
  for (const auto& values : m.frames)
    poses.push_back(PoseFromBvhFrame(rig, rest, values));
  return poses;
}

std::string TrackCsv(const Track& track) {
  std::ostringstream o;
  o.precision(9);
  o << "frame,time_s,found,familiar,raw,letter";
  for (int i = 0; i < HandPose::kNumParams; ++i) o << "," << HandPose::ParamName(i);
  o << "\n";
  for (const TrackFrame& f : track.frames) {
    o << f.index << "," << f.index / track.fps << "," << f.found << "," << f.familiar
      << "," << f.raw << "," << f.letter;
    for (double v : f.pose.ToVector()) o << "," << v;
    o << "\n";
  }
  return o.str();
}

std::vector<HandPose> TrackPoses(const Track& track) {
  std::vector<HandPose> poses;
  for (const TrackFrame& f : track.frames) poses.push_back(f.pose);
  return poses;
}

}  // namespace sleight

namespace sleight {

Json LandmarksJson(const Track& track, const HandRig& rig, const HandShape& shape) {
  track.Check();
  const Intrinsics& camera = track.camera.intrinsics;
  Json frames = Json::array();
  for (const TrackFrame& f : track.frames) {
    const HandLandmarks l =
        f.has_landmarks ? f.landmarks : ComputeLandmarks(rig, shape, f.pose, camera);
    // A version 1 track has no match distance scale: familiar 1, else 0.5.
    const double confidence =
        f.has_landmarks ? f.confidence : (f.found ? (f.familiar ? 1.0 : 0.5) : 0.0);
    frames.push_back({{"frame", f.index},
                      {"found", f.found},
                      {"confidence", confidence},
                      {"points_px", ImagePointsJson(l)},
                      {"camera_m", CameraPointsJson(l)}});
  }
  return {{"format", "sleight-landmarks"},
          {"version", 1},
          {"width", track.width},
          {"height", track.height},
          {"fps", track.fps},
          {"hand", SideName(track.hand)},
          {"mediapipe_handedness", track.hand == Side::kLeft ? "Right" : "Left"},
          {"landmark_names", LandmarkNamesJson()},
          {"camera",
           {{"vertical_fov_deg", track.vertical_fov_deg},
            {"fx", camera.fx},
            {"fy", camera.fy},
            {"cx", camera.cx},
            {"cy", camera.cy}}},
          {"frames", frames}};
}

}  // namespace sleight
