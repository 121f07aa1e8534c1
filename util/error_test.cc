#include "util/error.h"

#include <gtest/gtest.h>

namespace sleight {
namespace {

std::string Flag(const std::string& field) {
  if (field == "familiar_factor") return "--familiar-factor";
  if (field == "letters_from") return "--letters-from";
  if (field == "profile") return "--profile";
  return "";
}

TEST(OptionError, NamesItsField) {
  const OptionError e("familiar_factor", "must be in (0, 100]");
  EXPECT_EQ(e.field(), "familiar_factor");
  EXPECT_STREQ(e.what(), "familiar_factor: must be in (0, 100]");
  EXPECT_STREQ(e.Renamed(Flag).what(), "--familiar-factor: must be in (0, 100]");
  EXPECT_EQ(e.Renamed(Flag).field(), "--familiar-factor");
}

TEST(OptionError, RenamesTheFieldsItMentions) {
  const OptionError only("alternates", "only with letters_from (not letters_fromage)",
                         {"letters_from"});
  EXPECT_STREQ(only.Renamed(Flag).what(),
               "alternates: only with --letters-from (not letters_fromage)");
  const OptionError needs =
      OptionError::Needs("rgb", "profile", "the profile db was rendered with");
  EXPECT_STREQ(needs.what(), "rgb needs profile, the profile db was rendered with");
  EXPECT_STREQ(needs.Renamed(Flag).what(),
               "rgb needs --profile, the profile db was rendered with");
  // Renamed again (a command's map after a scoped one): unchanged.
  EXPECT_STREQ(needs.Renamed(Flag).Renamed(Flag).what(),
               "rgb needs --profile, the profile db was rendered with");
}

TEST(OptionError, WithoutAFieldIsLeftAlone) {
  const OptionError e("render: no valid output requested");
  EXPECT_EQ(e.field(), "");
  EXPECT_STREQ(e.Renamed(Flag).what(), "render: no valid output requested");
}

}  // namespace
}  // namespace sleight
