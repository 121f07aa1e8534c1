// The letter-recognition acceptance on real photos (../shared/data/massey,
// two people): the default configuration against the floors, the
// paper's own configuration reported beside it, and sim2real. Slow (the
// photos are segmented once, then cached): labelled "slow", left out of the
// sanitizer run. The whole folder is segmented with GrabCut at its working
// size 160 (`--grabcut-side 160`), five times faster than the default full
// size and within about two points of it on these photos (README, "GrabCut's
// working size"): it is most of this test's time. sim2real and enrolled share
// their work folder, so the second keeps the first's rendered databases.
#include <gtest/gtest.h>

#include <filesystem>

#include "models/pose_library.h"
#include "tests/support/test_support.h"
#include "track/silhouette_net.h"
#include "util/atomic_file.h"
#include "util/image_io.h"
#include "util/json_file.h"
#include "util/strings.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

class MasseyLetters : public ::testing::Test {
 protected:
  void SetUp() override {
    data_ = testing::SharedDataDir();
    if (data_.empty() || !fs::exists(data_ + "/massey/index.csv")) {
      if (std::getenv("CI")) FAIL() << "../shared/data/massey is missing under CI";
      GTEST_SKIP() << "../shared/data/massey is not here";
    }
    if (cache_.empty()) cache_ = testing::TempDir("massey-cache");
    if (work_.empty()) work_ = testing::TempDir("massey-work");
  }
  // hand1's and hand2's diffuse-light photos of 5 (the open hand), a, b and
  // l, two repetitions each, linked into `dir` with its index.csv (returned).
  std::string TwoPeoplesOpenHandsAndThreeLetters(const std::string& dir) const {
    std::string index = "path,class,person,lighting,rep,static_letter\n";
    for (const char* person : {"hand1", "hand2"})
      for (const char* letter : {"5", "a", "b", "l"})
        for (int rep : {1, 2}) {
          const std::string name = std::string(person) + "_" + letter + "_dif_seg_" +
                                   std::to_string(rep) + "_cropped.jpeg";
          fs::create_directories(dir + "/" + letter);
          fs::create_symlink(data_ + "/massey/" + letter + "/" + name,
                             dir + "/" + letter + "/" + name);
          index += std::string(letter) + "/" + name + "," + letter + "," + person +
                   ",dif," + std::to_string(rep) + "," +
                   (std::string(letter) == "5" ? "no" : "yes") + "\n";
        }
    WriteFileAtomically(dir + "/index.csv", index);
    return index;
  }
  // `output`, if given, receives the command's whole output.
  Json Eval(const std::string& protocol, const std::string& extra = "",
            std::string* output = nullptr) {
    const std::string report = testing::TempDir("massey-" + protocol) + "/r.json";
    const testing::Outcome o =
        testing::Sleight("eval letters --data " + data_ + "/massey --protocol " +
                         protocol + " --cache " + cache_ + " --grabcut-side 160 --work " +
                         work_ + " --report " + report + " " + extra);
    EXPECT_EQ(o.exit_code, 0) << o.output;
    if (output != nullptr) *output = o.output;
    std::printf("%s", o.output.substr(o.output.find("eval letters")).c_str());
    EXPECT_TRUE(
        fs::exists(fs::path(report).replace_extension("").string() + "-confusion.png"));
    const Json r = ReadJsonFile(report);
    // Every report carries the 95% bootstrap interval, overall and per person.
    const Json& interval = r["interval"];
    EXPECT_LE(interval["low"].get<double>(), r["accuracy"].get<double>()) << protocol;
    EXPECT_GE(interval["high"].get<double>(), r["accuracy"].get<double>()) << protocol;
    EXPECT_LT(interval["high"].get<double>() - interval["low"].get<double>(), 0.1)
        << protocol;
    EXPECT_EQ(interval["level"].get<double>(), 0.95);
    EXPECT_EQ(r["per_person_interval"].size(), r["per_person"].size());
    return r;
  }
  std::string data_;
  static std::string cache_, work_;
};
std::string MasseyLetters::cache_, MasseyLetters::work_;

TEST_F(MasseyLetters, DefaultConfigurationMeetsTheFloors) {
  const Json lighting = Eval("lighting");
  EXPECT_GE(lighting["accuracy"].get<double>(), 0.90);
  EXPECT_EQ(lighting["no_hand"].get<int>(), 0);
  EXPECT_EQ(lighting["photos"].get<int>(), 1195);
  EXPECT_EQ(lighting["per_person"].size(), 2u);
  EXPECT_EQ(lighting["per_letter"].size(), 24u);
  EXPECT_EQ(lighting["networks"].get<int>(), 0);  // the default's train on renders only
  const Json cross = Eval("cross-person");
  EXPECT_GE(cross["accuracy"].get<double>(), 0.80);
  const Json person = Eval("person-cv");
  EXPECT_GE(person["accuracy"].get<double>(), 0.97);
  // The paper's configuration, faithfully, is selectable and reported; it
  // is well below ours on these photos.
  const Json paper = Eval("lighting", "--paper");
  EXPECT_LT(paper["accuracy"].get<double>(), lighting["accuracy"].get<double>() - 0.1);
  EXPECT_EQ(paper["features"], "grey");
}

TEST_F(MasseyLetters, Sim2RealLearnsFromRenderedHandsAlone) {
  // Trained only on a database rendered from one open-hand photo per
  // person: far above chance (1/24), though far from real training data.
  // With one silhouette network (libtorch) beside the nearest neighbour:
  // each fold reports the nearest neighbour alone too (`nearest_alone`),
  // and prints it, the network alone and the combination at several
  // temperatures. One network of two epochs, not the default's five of
  // four, for CI's time, and at the temperature that suits so weak a
  // network (0.5; the default five's, 2, gave it 0.552): measured 0.613 on
  // these masks with the built-in letter forms (hand1 0.615, hand2 0.612;
  // 0.576 without them), and the nearest neighbour alone 0.586 (0.560).
  const std::string pairs = testing::TempDir("massey-pairs") + "/pairs.png";
  const bool nets = HaveSilhouetteNets();
  const Json s = Eval(
      "sim2real", std::string(nets ? "--networks 1 --net-epochs 2 --net-temperature 0.5"
                                   : "--networks 0") +
                      " --pairs " + pairs);
  ASSERT_EQ(s["folds"].size(), 2u);
  EXPECT_EQ(s["networks"].get<int>(), nets ? 1 : 0);
  EXPECT_GE(s["accuracy"].get<double>(), nets ? 0.58 : 0.55);
  if (nets) {
    EXPECT_EQ(s["net_epochs"].get<int>(), 2);
    double nearest = 0;
    for (const Json& fold : s["folds"])
      nearest += fold["nearest_alone"].get<double>() / 2;
    EXPECT_GE(nearest, 0.55);
  }
  // The photos beside their nearest renders: a row per letter, two photos
  // and their matches per person.
  const Image8 sheet = ReadImage8(pairs, 3);
  EXPECT_GE(sheet.width, 8 * 96);
  EXPECT_GE(sheet.height, 24 * 96);
}

TEST_F(MasseyLetters, PhotoProtocolsTrainNetworksWhenAsked) {
  // The photo-only protocols train none by default (the first test) and
  // networks on each fold's training photos when --networks asks: one of two
  // epochs here, for CI's time, beside the nearest neighbour.
  if (!HaveSilhouetteNets()) GTEST_SKIP() << "built without libtorch";
  std::string output;
  const Json c = Eval("cross-person", "--networks 1 --net-epochs 2", &output);
  EXPECT_EQ(c["networks"].get<int>(), 1);
  EXPECT_EQ(c["net_temperature"].get<double>(),
            SilhouetteNetOptions::kPhotosAloneTemperature);
  // Each fold trained its network and printed the sweep of the two answers.
  for (const char* fold : {"test hand1: nearest", "test hand2: nearest"})
    EXPECT_NE(output.find(fold), std::string::npos) << fold << "\n" << output;
  ASSERT_EQ(c["folds"].size(), 2u);
  EXPECT_GE(c["accuracy"].get<double>(), 0.80);  // measured 0.842 on these masks
}

TEST_F(MasseyLetters, EnrolmentWithOnePhotoPerLetterBeatsRendersAlone) {
  // One labelled photo per letter (the first repetition in diffuse light)
  // and their variants, with the rendered database: the rest of the person's
  // photos, in every lighting. hand2 has no diffuse-light t: its first t in
  // another lighting enrols instead.
  // One database per person (measured 0.783 on these masks with 100 variants, half
  // of them with their holes filled; 0.792 with none, 0.805 at GrabCut's full size;
  // --repeats 2, which RepeatsScoreEachPhotoOnEachDatabase tests on a few photos, would
  // take twice the time). The nearest neighbour alone, as in sim2real's test. 100
  // variants a photo, not the default 400, to keep CI's time (the default's resolution is
  // letter_eval_test's).
  const Json e = Eval("enrolled", "--networks 0 --enrol-variants 100");
  EXPECT_GE(e["accuracy"].get<double>(), 0.77);
  EXPECT_EQ(e["photos"].get<int>(), 1195 - 2 * 24);
  EXPECT_EQ(e["repeats"].get<int>(), 1);
  ASSERT_EQ(e["folds"].size(), 2u);
  EXPECT_NE(e["folds"][0]["fold"].get<std::string>().find("enrolled in dif"),
            std::string::npos);
}

TEST_F(MasseyLetters, RepeatsScoreEachPhotoOnEachDatabase) {
  // Two people's open hands and three letters: sim2real with two small
  // databases per person (seeds 1 and 2), each photo scored on both.
  const std::string dir = testing::TempDir("massey-repeats");
  const std::string index = TwoPeoplesOpenHandsAndThreeLetters(dir);
  const std::string report = dir + "/r.json";
  const testing::Outcome o = testing::Sleight(
      "eval letters --data " + dir + " --protocol sim2real --repeats 2 " +
      "--letters a,b,l --per-view 2 --views 3 --report " + report);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Json r = ReadJsonFile(report);
  EXPECT_EQ(r["repeats"].get<int>(), 2);
  EXPECT_EQ(r["photos"].get<int>(), 2 * 3 * 2);  // the static letters' photos
  ASSERT_EQ(r["folds"].size(), 4u);
  EXPECT_NE(r["folds"][0]["fold"].get<std::string>().find("sim2real hand1 seed 1"),
            std::string::npos)
      << r["folds"];
  EXPECT_NE(r["folds"][1]["fold"].get<std::string>().find("sim2real hand1 seed 2"),
            std::string::npos)
      << r["folds"];
  EXPECT_NE(o.output.find("each on 2 databases"), std::string::npos) << o.output;
}

TEST_F(MasseyLetters, LetterFormsFittedToOnePersonAreRenderedBesideTheLibrarysLetters) {
  // hand2's a, b and l fitted to their first diffuse-light photos: three
  // forms a~hand2, b~hand2, l~hand2 (issue #13, item 3), which synth --forms
  // renders beside the library's letters under their letters' labels; and
  // hand1's own, enrolled into their profile (item 4).
  const std::string dir = testing::TempDir("massey-forms");
  TwoPeoplesOpenHandsAndThreeLetters(dir);
  const std::string forms = dir + "/forms.json", sheet = dir + "/forms.png";
  testing::Outcome o =
      testing::Sleight("letters fit " + dir + " --person hand2 --cache " + cache_ +
                       " --out " + forms + " --sheet " + sheet);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_TRUE(fs::exists(sheet));
  const Json library = ReadJsonFile(forms);
  ASSERT_EQ(library["poses"].size(), 3u) << library;
  const PoseLibrary fitted = PoseLibrary::Read(forms);
  for (const Json& entry : library["poses"]) {
    const std::string name = entry["name"].get<std::string>();
    ASSERT_EQ(name.substr(1), "~hand2") << name;
    EXPECT_NE(entry["notes"].get<std::string>().find("hand2_" + name.substr(0, 1) +
                                                     "_dif_seg_1"),
              std::string::npos)
        << entry["notes"];
    // The fit moved the library's letter (hand2's fingers are not the rig's).
    EXPECT_NE(fitted.Get(name).pose.angles_deg,
              PoseLibrary::Builtin().Get(name.substr(0, 1)).pose.angles_deg)
        << name;
  }
  // Two of the three letters rendered: their forms join them, l~hand2 does not.
  const std::string profile = dir + "/profile", db = dir + "/db";
  ASSERT_EQ(testing::Sleight("synth profile --out " + profile).exit_code, 0);
  o = testing::Sleight("synth --profile " + profile + " --forms " + forms +
                       " --letters a,b --views 1 --per-view 2 --out " + db);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Json manifest = ReadJsonFile(db + "/manifest.json");
  EXPECT_EQ(manifest["labels"], Json({"a", "b"})) << manifest["labels"];
  // A letter's forms share its samples (2 a view): a's go to a and a~hand2
  // (the built-in a~handy, third, gets none at this count).
  EXPECT_EQ(manifest["samples"].get<int>(), 2 * 2);
  EXPECT_NE(manifest.dump().find("a~hand2"), std::string::npos);
  EXPECT_EQ(manifest.dump().find("l~hand2"), std::string::npos);
  // Forms fitted again under the same names are another database: the
  // folder refuses them rather than resuming with the old renders.
  PoseLibrary refitted = fitted;
  LibraryPose a = refitted.Get("a~hand2");
  a.pose.angle(Dof::kThumbCmcAbd) += 10;
  refitted.Set(a);
  refitted.Write(dir + "/refitted.json");
  o = testing::Sleight("synth --profile " + profile + " --forms " + dir +
                       "/refitted.json --letters a,b --views 1 --per-view 2 --out " + db);
  EXPECT_NE(o.exit_code, 0) << o.output;
  // eval letters --forms-from-others: each person's database renders the
  // other's forms, not their own.
  const std::string work = dir + "/work";
  o = testing::Sleight("eval letters --data " + dir + " --protocol sim2real --cache " +
                       cache_ + " --forms-from-others --letters a,b,l --per-view 1 " +
                       "--views 3 --networks 0 --work " + work);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const std::string hand1_db = ReadJsonFile(work + "/db-hand1/manifest.json").dump();
  EXPECT_NE(hand1_db.find("l~hand2"), std::string::npos);
  EXPECT_EQ(hand1_db.find("~hand1"), std::string::npos);
  const std::string hand2_db = ReadJsonFile(work + "/db-hand2/manifest.json").dump();
  EXPECT_NE(hand2_db.find("a~hand1"), std::string::npos);
  EXPECT_EQ(hand2_db.find("~hand2"), std::string::npos);
  EXPECT_TRUE(fs::exists(work + "/letters-hand1.png"));
  // enroll: the user's own forms kept in a copy of their profile, which
  // synth renders without being told.
  const std::string enrolled = dir + "/enrolled";
  o = testing::Sleight("enroll " + dir + " --person hand1 --profile " + profile +
                       " --cache " + cache_ + " --out " + enrolled);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Json own = ReadJsonFile(enrolled + "/forms.json");
  ASSERT_EQ(own["poses"].size(), 3u);
  EXPECT_EQ(own["poses"][0]["name"], "a~own");
  EXPECT_EQ(ReadJsonFile(enrolled + "/profile.json")["forms"]["count"], 3);
  o = testing::Sleight("synth --profile " + enrolled +
                       " --letters l --views 1 --per-view 1 --out " + dir + "/db-own");
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(ReadJsonFile(dir + "/db-own/manifest.json").dump().find("l~own"),
            std::string::npos);
  // Several people and none named: one line naming --person, nothing written.
  o = testing::Sleight("letters fit " + dir + " --out " + dir + "/both.json");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--person"), std::string::npos) << o.output;
  EXPECT_FALSE(fs::exists(dir + "/both.json"));
}

TEST_F(MasseyLetters, CrossRendersTrainsOnOthersPhotosAndTheTestedHandsRenders) {
  // Two people's open hands and three letters: each person tested on all
  // their photos, with a model of the other's photos and a small database
  // rendered from their own fitted open hand.
  const std::string dir = testing::TempDir("massey-cross-renders");
  const std::string index = TwoPeoplesOpenHandsAndThreeLetters(dir);
  const std::string report = dir + "/r.json", work = dir + "/work";
  const testing::Outcome o = testing::Sleight(
      "eval letters --data " + dir + " --protocol cross-renders --enrol-variants 0 " +
      "--letters a,b,l --per-view 2 --views 3 --work " + work + " --report " + report);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  const Json r = ReadJsonFile(report);
  EXPECT_EQ(r["protocol"], "cross-renders");
  EXPECT_EQ(r["photos"].get<int>(), 2 * 3 * 2);  // every static letter's photo, once
  ASSERT_EQ(r["folds"].size(), 2u);
  EXPECT_NE(r["folds"][0]["fold"].get<std::string>().find("cross-renders hand1"),
            std::string::npos)
      << r["folds"];
  // Each person's own database was rendered from their own profile.
  for (const char* made : {"/profile-hand1", "/profile-hand2", "/db-hand1", "/db-hand2"})
    EXPECT_TRUE(fs::exists(work + made)) << made << "\n" << o.output;
  // One person alone has nobody else to train on.
  const size_t hand2 = index.find("\n", index.find("hand1_l_dif_seg_2"));
  WriteFileAtomically(dir + "/index.csv", index.substr(0, hand2 + 1));
  const testing::Outcome one =
      testing::Sleight("eval letters --data " + dir + " --protocol cross-renders");
  EXPECT_NE(one.exit_code, 0);
  EXPECT_NE(one.output.find("--protocol: cross-renders needs two people"),
            std::string::npos)
      << one.output;
}

TEST_F(MasseyLetters, LightingSkipsAPersonWithOneLightingCondition) {
  // hand1 in two lighting conditions, hand2 in one: hand2 is skipped with
  // a note, hand1 is evaluated; with hand2 alone there is nothing to do.
  const std::string dir = testing::TempDir("massey-one-light");
  std::string index = "path,class,person,lighting,rep,static_letter\n";
  auto add = [&](const std::string& person, const std::string& light,
                 const std::string& letter, int rep) {
    const std::string name = person + "_" + letter + "_" + light + "_seg_" +
                             std::to_string(rep) + "_cropped.jpeg";
    fs::create_directories(dir + "/" + letter);
    fs::create_symlink(data_ + "/massey/" + letter + "/" + name,
                       dir + "/" + letter + "/" + name);
    index += letter + "/" + name + "," + letter + "," + person + "," + light + "," +
             std::to_string(rep) + ",yes\n";
  };
  for (const char* letter : {"a", "b", "l"})
    for (int rep : {1, 2}) {
      add("hand1", "bot", letter, rep);
      add("hand1", "top", letter, rep);
      add("hand2", "dif", letter, rep);
    }
  WriteFileAtomically(dir + "/index.csv", index);
  const std::string report = dir + "/r.json";
  const testing::Outcome o = testing::Sleight("eval letters --data " + dir +
                                              " --protocol lighting --report " + report);
  ASSERT_EQ(o.exit_code, 0) << o.output;
  EXPECT_NE(o.output.find("skipping hand2: one lighting condition ('dif')"),
            std::string::npos)
      << o.output;
  const Json r = ReadJsonFile(report);
  EXPECT_EQ(r["photos"].get<int>(), 12);
  ASSERT_EQ(r["per_person"].size(), 1u);
  EXPECT_TRUE(r["per_person"].contains("hand1"));
  ASSERT_EQ(r["skipped"].size(), 1u);
  EXPECT_EQ(r["skipped"][0]["person"], "hand2");

  std::string only_hand2 = "path,class,person,lighting,rep,static_letter\n";
  for (const std::string& line : SplitString(index, '\n'))
    if (line.find(",hand2,") != std::string::npos) only_hand2 += line + "\n";
  WriteFileAtomically(dir + "/index.csv", only_hand2);
  const testing::Outcome none =
      testing::Sleight("eval letters --data " + dir + " --protocol lighting");
  EXPECT_EQ(none.exit_code, 2) << none.output;
  EXPECT_NE(none.output.find("no person in " + dir + " has two lighting conditions"),
            std::string::npos)
      << none.output;
}

TEST_F(MasseyLetters, BadRenderedProtocolOptionsAreNamedBeforeAnyWork) {
  // Each refused from the index alone, in well under the seconds that
  // segmentation would take.
  const std::string base = "eval letters --data " + data_ + "/massey ";
  for (const auto& [args, flag] : std::vector<std::pair<std::string, std::string>>{
           {"--protocol sim2real --letters-from nobody", "--letters-from"},
           {"--protocol lighting --letters-from hand1", "--letters-from"},
           {"--protocol enrolled --enrol-variants -3", "--enrol-variants"},
           {"--protocol enrolled --enrol-gradient 1.5", "--enrol-gradient"},
           {"--protocol enrolled --enrol-fill-holes 1.5", "--enrol-fill-holes"},
           {"--protocol lighting --pairs p.png", "--pairs"},
           {"--protocol sim2real --per-view 0", "--per-view"},
           {"--protocol enrolled --pitches 95", "--pitches"},
           {"--protocol lighting --repeats 3", "--repeats"},
           {"--protocol sim2real --repeats 0", "--repeats"},
           {"--protocol sim2real --networks 2 --net-epochs 0", "--net-epochs"},
           {"--protocol sim2real --networks 2 --method tree", "--networks"},
           {"--protocol sim2real --networks 2 --per-view 300", "--networks"},
           {"--protocol fancy", "--protocol"}}) {
    const testing::Outcome o = testing::Sleight(base + args);
    EXPECT_EQ(o.exit_code, 2) << args << ": " << o.output;
    EXPECT_NE(o.output.find(flag), std::string::npos) << args << ": " << o.output;
  }
}

TEST_F(MasseyLetters, BadBootstrapOptionIsNamed) {
  const testing::Outcome o =
      testing::Sleight("eval letters --data " + data_ + "/massey --bootstrap 5");
  EXPECT_EQ(o.exit_code, 2) << o.output;
  EXPECT_NE(o.output.find("--bootstrap"), std::string::npos) << o.output;
}

}  // namespace
}  // namespace sleight
