#include "eval/photo_index.h"

#include <gtest/gtest.h>

#include "tests/support/test_support.h"
#include "util/atomic_file.h"

namespace sleight {
namespace {

TEST(PhotoIndex, ReadsTheColumnsItsHeaderNames) {
  // Columns in any order, CRLF and blank lines, an unknown column ignored,
  // no lighting or rep column.
  const std::string text =
      "person,extra,class,path\r\n\r\nhand1,x,a,a/one.png\r\nhand2,y,5,5/two.png\n\n";
  const std::vector<PhotoIndexRow> rows = ParsePhotoIndex(text, "data", "index.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[0].path, "data/a/one.png");
  EXPECT_EQ(rows[0].label, "a");
  EXPECT_EQ(rows[0].person, "hand1");
  EXPECT_EQ(rows[0].lighting, "");
  EXPECT_EQ(rows[0].rep, "");
  EXPECT_EQ(rows[1].label, "5");
  const std::vector<PhotoIndexRow> massey = ParsePhotoIndex(
      "path,class,person,lighting,rep\nb/p.jpeg,b,hand2,dif,3\n", "m", "index.csv");
  ASSERT_EQ(massey.size(), 1u);
  EXPECT_EQ(massey[0].lighting, "dif");
  EXPECT_EQ(massey[0].rep, "3");
}

TEST(PhotoIndex, BadIndexNamesTheFileAndLine) {
  EXPECT_EQ(testing::ErrorOf([] {
              ParsePhotoIndex("path,person\na.png,hand1\n", "d", "d/index.csv");
            }),
            "d/index.csv: line 1: no column 'class'");
  // The header's own line, after blank ones.
  EXPECT_EQ(
      testing::ErrorOf([] { ParsePhotoIndex("\n\npath,class\n", "d", "d/index.csv"); }),
      "d/index.csv: line 3: no column 'person'");
  EXPECT_EQ(testing::ErrorOf([] {
              ParsePhotoIndex("path,class,person\na.png,a,hand1\nb.png,b\n", "d",
                              "d/index.csv");
            }),
            "d/index.csv: line 3: expected 3 columns");
  EXPECT_TRUE(ParsePhotoIndex("", "d", "d/index.csv").empty());
  const std::string dir = testing::TempDir("photo-index");
  EXPECT_NE(testing::ErrorOf([&] { ReadPhotoIndex(dir); }).find(dir + "/index.csv"),
            std::string::npos);
  WriteFileAtomically(dir + "/index.csv", "path,class,person\nx/y.png,c,hand3\n");
  const std::vector<PhotoIndexRow> rows = ReadPhotoIndex(dir);
  ASSERT_EQ(rows.size(), 1u);
  EXPECT_EQ(rows[0].path, dir + "/x/y.png");
}

}  // namespace
}  // namespace sleight
