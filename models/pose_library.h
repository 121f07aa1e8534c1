// The configuration library: the poses the tracker can ever output (paper,
// section 2.2) and the disengagements its interpolator passes through
// (section 3). The built-in library is models/poses/library.json, compiled
// into the binary; a user's file adds entries or overrides them by name.
#pragma once

#include <string>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "util/json_file.h"

namespace sleight {

enum class PoseKind { kLetter, kDigit, kBasic, kDisengagement, kCustom };
const char* PoseKindName(PoseKind kind);

struct LibraryPose {
  std::string name;  // "a", "5", "t-out"
  PoseKind kind = PoseKind::kCustom;
  Side hand = Side::kRight;  // the hand it was authored on; angles fit either hand
  // Finger angles, and the wrist's rotation in which the letter is signed
  // (g and h point sideways, p and q down); the translation stays zero.
  HandPose pose;
  std::string disengagement;  // the entry to pass through on the way in or out, or empty
  std::string notes;
};

// The 24 static fingerspelling letters: a-y without j (j and z are motions).
const std::vector<std::string>& StaticLetters();

// Configurations for ordinary hand motion rather than fingerspelling (the
// issue on real video): open (5), relaxed, half-closed, the curls a closing
// hand passes through (c, o), fist, point, pinch, OK, thumbs-up and
// counting 1-4.
const std::vector<std::string>& MotionConfigurations();
// What `demo --video` renders for a user's footage: open, half-closed and
// closed hands (1-5, relaxed, c, o, and one fist, so that closed frames
// agree in the majority filter rather than split among a, e, m, n, s, t).
const std::vector<std::string>& VideoConfigurations();

// A --letters value: comma-separated entry names and named sets
// ("letters": the 24 static letters, "motion": MotionConfigurations,
// "video": VideoConfigurations), each
// name once, in order ("motion,c,o").
std::vector<std::string> ConfigurationSet(const std::string& spec);

// An entry named LETTER~FORM is another way of making LETTER (an alternate:
// a person's own a, say): what it is recognised as is LETTER. The label of
// any other name is the name itself.
std::string LabelOfEntry(const std::string& name);

class PoseLibrary;
// A file of letter forms (`source`): FileError naming it for an entry that
// is not LETTER~FORM (it would replace the library's own letter).
void CheckForms(const PoseLibrary& forms, const std::string& source);
// `names` followed by every LETTER~FORM entry of `forms` whose LETTER is
// among them (and which is not already): the letters with their forms.
std::vector<std::string> WithForms(const std::vector<std::string>& names,
                                   const PoseLibrary& forms);

class PoseLibrary {
 public:
  // models/poses/library.json as built into the binary.
  static const PoseLibrary& Builtin();
  // models/poses/forms-handy.json as built into the binary: a third
  // signer's letters (handy.js's recordings, by inverse kinematics), as
  // LETTER~handy forms that synth renders beside the library's letters by
  // default (issue #13, item 3: how real people make the letters).
  static const PoseLibrary& BuiltinForms();
  // JSON: {"format": "sleight-pose-library", "version": 1, "poses": [
  //   {"name": "a", "kind": "letter", "hand": "right",
  //    "wrist": {"yaw_deg": 0, "pitch_deg": 0, "roll_deg": 0}, "angles_deg": {...},
  //    "disengagement": "a-out", "notes": "..."}, ...]}
  // Errors name the file and the key (poses[3].angles_deg.index_pip_flex).
  // A user file may name disengagements of the built-in library, so Read()
  // leaves references to LoadPoseLibrary(), which checks them after merging.
  static PoseLibrary Read(const std::string& path);
  static PoseLibrary FromJson(const JsonView& json, bool check_references = true);
  Json ToJson() const;
  void Write(const std::string& path) const;

  // Adds other's entries, replacing those with the same name.
  void Merge(const PoseLibrary& other);
  // Every disengagement named exists and is itself a disengagement.
  void CheckReferences(const std::string& source) const;

  bool Has(const std::string& name) const;
  const LibraryPose& Get(const std::string& name) const;  // OptionError if unknown
  const std::vector<LibraryPose>& entries() const { return entries_; }
  std::vector<std::string> Names(PoseKind kind) const;
  void Set(const LibraryPose& entry);  // adds or replaces

 private:
  std::vector<LibraryPose> entries_;
};

// The built-in library merged with the user's file when `path` is not empty.
PoseLibrary LoadPoseLibrary(const std::string& user_path = "");

}  // namespace sleight
