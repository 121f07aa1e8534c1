#include "util/assets.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {
namespace fs = std::filesystem;

// A folder holding rig/right.glb (empty: the lookup only checks it is there).
std::string AssetFolderWithRig(const std::string& folder) {
  fs::create_directories(folder + "/rig");
  std::ofstream(folder + "/rig/right.glb") << "";
  return folder;
}

// An install prefix with bin/ and a build tree with a source tree's assets,
// apart; nothing exists unless a test makes it.
struct Layout {
  std::string root = testing::TempDir("assets");
  std::string prefix = root + "/prefix";
  AssetSearch search{.environment = "",
                     .executable = prefix + "/bin/program",
                     .beside_executable = "../share/sleight",
                     .installed = root + "/usr/share/sleight",
                     .build_tree = root + "/checkout/build",
                     .source_tree = root + "/checkout/assets"};
};

TEST(AssetLookup, SleightAssetsWinsOverEverything) {
  Layout layout;
  AssetFolderWithRig(layout.prefix + "/share/sleight");
  layout.search.environment = AssetFolderWithRig(layout.root + "/mine");
  EXPECT_EQ(AssetDir(layout.search), layout.root + "/mine");
  EXPECT_EQ(AssetPath("rig/right.glb", layout.search),
            layout.root + "/mine/rig/right.glb");
}

TEST(AssetLookup, SleightAssetsNamingNoFolderIsOneErrorNamingIt) {
  Layout layout;
  layout.search.environment = layout.root + "/nowhere";
  const std::string error = testing::ErrorOf([&] { AssetDir(layout.search); });
  EXPECT_NE(error.find(layout.root +
                       "/nowhere: SLEIGHT_ASSETS names a folder that does not exist"),
            std::string::npos)
      << error;
  EXPECT_EQ(error.find('\n'), std::string::npos);
}

TEST(AssetLookup, SleightAssetsWithoutTheFileNamesThePath) {
  Layout layout;
  layout.search.environment = layout.root + "/empty";
  fs::create_directories(layout.search.environment);
  const std::string error =
      testing::ErrorOf([&] { AssetPath("rig/left.glb", layout.search); });
  EXPECT_NE(error.find(layout.root + "/empty/rig/left.glb: missing asset"),
            std::string::npos)
      << error;
  EXPECT_NE(error.find("SLEIGHT_ASSETS"), std::string::npos) << error;
}

TEST(AssetLookup, AnInstalledProgramFindsShareSleightBesideItsFolder) {
  Layout layout;
  AssetFolderWithRig(layout.prefix + "/share/sleight");
  AssetFolderWithRig(layout.search.installed);
  EXPECT_EQ(AssetDir(layout.search), layout.prefix + "/share/sleight");
}

TEST(AssetLookup, AProgramElsewhereFindsTheInstalledFolder) {
  Layout layout;
  AssetFolderWithRig(layout.search.installed);
  AssetFolderWithRig(layout.search.source_tree);
  layout.search.executable = layout.root + "/elsewhere/program";
  EXPECT_EQ(AssetDir(layout.search), layout.search.installed);
}

TEST(AssetLookup, AProgramOfTheBuildTreeUsesTheSourceTree) {
  Layout layout;
  AssetFolderWithRig(layout.search.installed);
  AssetFolderWithRig(layout.search.source_tree);
  layout.search.executable = layout.search.build_tree + "/util/util_tests";
  EXPECT_EQ(AssetFolders(layout.search),
            std::vector<std::string>{layout.search.source_tree});
  EXPECT_EQ(AssetDir(layout.search), layout.search.source_tree);
}

TEST(AssetLookup, TheBuildTreeWithoutTheRigSaysHowToFetchIt) {
  Layout layout;
  layout.search.executable = layout.search.build_tree + "/sleight";
  const std::string error =
      testing::ErrorOf([&] { AssetPath("rig/right.glb", layout.search); });
  EXPECT_NE(error.find(layout.search.source_tree +
                       "/rig/right.glb: missing asset; run scripts/fetch-rig.sh"),
            std::string::npos)
      << error;
}

TEST(AssetLookup, AnInstallWithoutItsAssetsNamesThePathAndWhereItLooked) {
  Layout layout;
  AssetFolderWithRig(layout.search.source_tree);  // never used by an installed program
  const std::string beside = layout.prefix + "/share/sleight";
  const std::string error =
      testing::ErrorOf([&] { AssetPath("rig/right.glb", layout.search); });
  EXPECT_EQ(error, beside + "/rig/right.glb: missing asset (looked in " + beside + ", " +
                       layout.search.installed +
                       "); reinstall Sleight, or set SLEIGHT_ASSETS to a folder holding "
                       "rig/left.glb and rig/right.glb");
}

TEST(AssetLookup, ThisProcessKnowsItsExecutable) {
  const AssetSearch search = CurrentAssetSearch();
  EXPECT_EQ(fs::path(search.executable).filename(), "util_tests");
  EXPECT_FALSE(search.installed.empty());
  EXPECT_EQ(AssetFolders({.executable = search.executable,
                          .installed = search.installed,
                          .build_tree = search.build_tree,
                          .source_tree = search.source_tree}),
            std::vector<std::string>{search.source_tree});
}

}  // namespace
}  // namespace sleight
