// Fuzz target: a profile's profile.json (UserProfile::FromJson; the texture
// beside it is a PNG that OpenImageIO reads). What it accepts passes the
// shape's, pose's and skin model's checks.
#include "fit/user_profile.h"
#include "tests/support/fuzz.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace sleight;
  const auto json = fuzz::JsonInput(data, size);
  if (!json) return 0;
  std::string texture_file;
  const auto profile = fuzz::Parsed([&] {
    return UserProfile::FromJson(JsonView(*json, fuzz::kSource), &texture_file);
  });
  if (!profile) return 0;
  profile->shape.Check();
  profile->fitted_pose.Check();
  profile->skin.Check();
  SLEIGHT_ASSERT(!texture_file.empty() && texture_file.find('/') == std::string::npos,
                 "the texture is a file inside the profile folder");
  return 0;
}
