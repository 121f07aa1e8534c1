#include "models/pose_library.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {

using testing::ErrorOf;

std::string WriteLibrary(const std::string& poses) {
  const std::string path = testing::TempDir("library") + "/lib.json";
  WriteFileAtomically(
      path,
      R"({"format": "sleight-pose-library", "version": 1, "poses": [)" + poses + "]}");
  return path;
}

TEST(PoseLibrary, BuiltinHasEveryStaticLetterAndTheBasics) {
  const PoseLibrary library = PoseLibrary::Builtin();
  EXPECT_EQ(StaticLetters().size(), 24u);
  for (const std::string& letter : StaticLetters()) {
    ASSERT_TRUE(library.Has(letter)) << letter;
    const LibraryPose& entry = library.Get(letter);
    EXPECT_EQ(entry.kind, PoseKind::kLetter) << letter;
    EXPECT_NO_THROW(entry.pose.Check()) << letter;  // within the joint limits
    EXPECT_FALSE(entry.notes.empty()) << letter;
  }
  for (const char* name : {"5", "relaxed", "fist", "1", "2", "3"})
    EXPECT_TRUE(library.Has(name)) << name;
  EXPECT_FALSE(library.Has("j"));
  EXPECT_FALSE(library.Has("z"));
  EXPECT_NO_THROW(library.CheckReferences("builtin"));
  // g, h point sideways, p sideways and down (as the Massey signers hold
  // it), q down: the wrist carries the letter's orientation.
  EXPECT_NEAR(library.Get("g").pose.roll_deg, 90, 1e-9);
  EXPECT_GE(std::abs(library.Get("p").pose.roll_deg), 90);
  EXPECT_GT(std::abs(library.Get("q").pose.roll_deg), 120);
}

TEST(PoseLibrary, FormsJoinTheLettersTheyAreFormsOf) {
  PoseLibrary forms;
  for (const char* name : {"a~bo", "s~bo", "a~cy", "5"}) {
    LibraryPose entry = PoseLibrary::Builtin().Get(LabelOfEntry(name));
    entry.name = name;
    forms.Set(entry);
  }
  // A form of a letter not rendered stays out, as does a plain entry; one
  // already named is not named twice.
  EXPECT_EQ(WithForms({"a", "b"}, forms),
            (std::vector<std::string>{"a", "b", "a~bo", "a~cy"}));
  EXPECT_EQ(WithForms({"s", "a~bo", "a"}, forms),
            (std::vector<std::string>{"s", "a~bo", "a", "s~bo", "a~cy"}));
  EXPECT_EQ(WithForms({"b"}, forms), (std::vector<std::string>{"b"}));
}

TEST(PoseLibrary, TheBuiltinFormsAreAThirdSignersLetters) {
  // models/poses/forms-handy.json: LETTER~handy for each of the 24 letters
  // (free of deep collisions: collision_test).
  const PoseLibrary& forms = PoseLibrary::BuiltinForms();
  EXPECT_EQ(forms.entries().size(), StaticLetters().size());
  for (const std::string& letter : StaticLetters()) {
    ASSERT_TRUE(forms.Has(letter + "~handy")) << letter;
    const LibraryPose& form = forms.Get(letter + "~handy");
    EXPECT_EQ(form.kind, PoseKind::kLetter) << form.name;
    EXPECT_NO_THROW(form.pose.Check()) << form.name;  // within the joint limits
    // Signed in the library letter's orientation (g, h sideways, p, q down).
    EXPECT_EQ(form.pose.roll_deg, PoseLibrary::Builtin().Get(letter).pose.roll_deg);
    EXPECT_NE(form.pose.angles_deg, PoseLibrary::Builtin().Get(letter).pose.angles_deg);
  }
  EXPECT_EQ(WithForms({"a", "5"}, forms),
            (std::vector<std::string>{"a", "5", "a~handy"}));
}

TEST(PoseLibrary, NamedConfigurationSets) {
  EXPECT_EQ(ConfigurationSet("letters"), StaticLetters());
  EXPECT_EQ(ConfigurationSet("motion"), MotionConfigurations());
  EXPECT_EQ(ConfigurationSet("video"), VideoConfigurations());
  EXPECT_EQ(ConfigurationSet("a,b"), (std::vector<std::string>{"a", "b"}));
  // Sets mix with names, and each name comes once.
  const std::vector<std::string> mixed = ConfigurationSet("motion,b,5,y");
  EXPECT_EQ(mixed.size(), MotionConfigurations().size() + 2);
  EXPECT_EQ(mixed.back(), "y");
  for (const std::vector<std::string>* set :
       {&MotionConfigurations(), &VideoConfigurations()})
    for (const std::string& name : *set)
      EXPECT_TRUE(PoseLibrary::Builtin().Has(name)) << name;
  for (const char* name : {"point", "pinch", "ok", "thumbs-up", "half", "c", "o", "fist"})
    EXPECT_NE(
        std::find(MotionConfigurations().begin(), MotionConfigurations().end(), name),
        MotionConfigurations().end())
        << name;
}

TEST(PoseLibrary, RoundTripAndUserOverrides) {
  const std::string path = testing::TempDir("library") + "/copy.json";
  PoseLibrary::Builtin().Write(path);
  const PoseLibrary copy = PoseLibrary::Read(path);
  ASSERT_EQ(copy.entries().size(), PoseLibrary::Builtin().entries().size());
  for (size_t i = 0; i < copy.entries().size(); ++i) {
    const LibraryPose &a = copy.entries()[i], &b = PoseLibrary::Builtin().entries()[i];
    EXPECT_EQ(a.name, b.name);
    EXPECT_EQ(a.disengagement, b.disengagement);
    for (int d = 0; d < kNumFingerDofs; ++d)
      EXPECT_NEAR(a.pose.angles_deg[d], b.pose.angles_deg[d], 0.051);
    EXPECT_NEAR(a.pose.roll_deg, b.pose.roll_deg, 1e-9);
  }
  const std::string user = WriteLibrary(R"(
    {"name": "a", "kind": "letter", "angles_deg": {"index_mcp_flex": 10}, "notes": "mine"},
    {"name": "wave", "kind": "custom", "hand": "left", "angles_deg": {}})");
  const PoseLibrary merged = LoadPoseLibrary(user);
  EXPECT_EQ(merged.Get("a").pose.angle(kIndexMcpFlex), 10);
  EXPECT_EQ(merged.Get("a").notes, "mine");
  EXPECT_EQ(merged.Get("wave").hand, Side::kLeft);
  EXPECT_TRUE(merged.Has("t"));
  // A user's entry may name a built-in disengagement; a missing one is an error.
  const std::string keeps = WriteLibrary(
      R"({"name": "t", "kind": "letter", "disengagement": "t-out", "angles_deg": {}})");
  EXPECT_EQ(LoadPoseLibrary(keeps).Get("t").disengagement, "t-out");
  const std::string dangling = WriteLibrary(
      R"({"name": "t", "kind": "letter", "disengagement": "t-away", "angles_deg": {}})");
  EXPECT_NE(
      ErrorOf([&] { LoadPoseLibrary(dangling); }).find("missing disengagement 't-away'"),
      std::string::npos);
  const std::string not_one = WriteLibrary(
      R"({"name": "t", "kind": "letter", "disengagement": "a", "angles_deg": {}})");
  EXPECT_NE(ErrorOf([&] { LoadPoseLibrary(not_one); }).find("not of kind disengagement"),
            std::string::npos);
  EXPECT_THROW(merged.Get("zz"), OptionError);
}

TEST(PoseLibrary, BadFilesNameTheKey) {
  EXPECT_NE(ErrorOf([] {
              PoseLibrary::Read(
                  WriteLibrary(R"({"name": "a", "angles_deg": {"index_knuckle": 3}})"));
            }).find("poses[0].angles_deg.index_knuckle"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              PoseLibrary::Read(WriteLibrary(
                  R"({"name": "a", "angles_deg": {"index_pip_flex": 300}})"));
            }).find("poses[0].angles_deg.index_pip_flex': value 300 is outside"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              PoseLibrary::Read(
                  WriteLibrary(R"({"name": "a", "kind": "gesture", "angles_deg": {}})"));
            }).find("unknown kind"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              PoseLibrary::Read(WriteLibrary(
                  R"({"name": "a", "angles_deg": {}}, {"name": "a", "angles_deg": {}})"));
            }).find("duplicate"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              LoadPoseLibrary(WriteLibrary(
                  R"({"name": "a", "disengagement": "a-out", "angles_deg": {}})"));
            }).find("missing disengagement"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              PoseLibrary::Read(WriteLibrary(
                  R"({"name": "g", "wrist": {"roll_deg": 400}, "angles_deg": {}})"));
            }).find("poses[0].wrist.roll_deg"),
            std::string::npos);
  EXPECT_NE(ErrorOf([] {
              PoseLibrary::Read(
                  WriteLibrary(R"({"name": "a", "angles_deg": {}, "colour": 3})"));
            }).find("poses[0].colour"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
