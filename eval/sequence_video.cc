#include "eval/sequence_video.h"

#include <cstdio>
#include <filesystem>

#include "anim/animate.h"
#include "models/collision.h"
#include "models/pose_library.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight {
namespace {

std::string FramePath(const std::string& dir, int index) {
  char name[32];
  std::snprintf(name, sizeof name, "frame-%06d.png", index);
  return (std::filesystem::path(dir) / name).string();
}

// Every output writable and the frames folder made, before any frame.
void CheckOutputs(const SequenceVideoOptions& o) {
  for (const std::string& path : {o.out, o.truth, o.labels})
    if (!path.empty()) CheckWritable(path);
  if (o.frames_dir.empty()) return;
  std::error_code ec;
  std::filesystem::create_directories(o.frames_dir, ec);
  if (ec)
    throw FileError(o.frames_dir, "cannot create the frames folder: " + ec.message());
}

}  // namespace

void SequenceVideoOptions::Check() const {
  sequence.Check();
  if (!FrameSink::IsVideoPath(out))
    throw OptionError("out", "the video must end in .mp4 or .avi, got '" + out + "'");
  if (sequence.width % 2 || sequence.height % 2)
    throw OptionError("width", "the video needs an even width and height");
}

SequenceVideoSummary WriteSequenceVideo(
    const HandRig& rig, const UserProfile& profile, const SequenceVideoOptions& o,
    const std::function<void(long done, long total)>& per_frame) {
  o.Check();
  CheckOutputs(o);
  const CollisionChecker checker(rig, profile.shape);
  SequenceVideoSummary s;
  s.frames = PlanSequence(PoseLibrary::Builtin(), checker, o.sequence);
  s.word = o.sequence.word;
  s.out = o.out;
  s.fps = o.sequence.fps;
  // MPEG-4 part 2 in .mp4 (the tracker's input: H.264 at the writer's
  // default quality blurs the detail it reads), Motion JPEG in .avi.
  FrameSink sink(o.out, o.sequence.fps, VideoUse::kTrack);
  RenderSequence(rig, profile, s.frames, o.sequence, [&](int index, const Image8& rgb) {
    sink.Write(rgb);
    if (!o.frames_dir.empty()) WriteImage(FramePath(o.frames_dir, index), rgb);
    if (per_frame) per_frame(index + 1, long(s.frames.size()));
  });
  sink.Finish();
  if (!o.labels.empty()) WriteFileAtomically(o.labels, SequenceLabelsText(s.frames));
  if (!o.truth.empty())
    WriteSequenceTruth(o.truth, MakeSequenceTruth(o.sequence, profile, s.frames));
  return s;
}

std::string SequenceVideoSummary::OneLine() const {
  char line[512];
  std::snprintf(line, sizeof line, "%zu frames of '%s' (%.1f s at %g fps) in %s",
                frames.size(), word.c_str(), frames.size() / fps, fps, out.c_str());
  return line;
}

}  // namespace sleight
