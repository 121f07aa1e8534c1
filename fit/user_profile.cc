#include "fit/user_profile.h"

#include <filesystem>

#include "fit/synthetic_photo.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/json_file.h"

namespace sleight {
namespace fs = std::filesystem;
namespace {
constexpr int kProfileVersion = 1;
constexpr const char* kTextureFile = "texture.png";
constexpr const char* kFormsFile = "forms.json";

// A file name inside the profile folder, or the key's error.
std::string FileInFolder(const JsonView& key) {
  const std::string file = key.String();
  if (file.empty() || file.find('/') != std::string::npos ||
      file.find("..") != std::string::npos)
    key.Fail("must be a file name inside the profile folder");
  return file;
}
}  // namespace

void UserProfile::Write(const std::string& dir) const {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError(dir, "cannot create the profile folder: " + ec.message());
  SLEIGHT_ASSERT(!texture.empty(), "a profile needs its texture");
  WriteImage((fs::path(dir) / kTextureFile).string(), texture);
  Json warnings_json = Json::array();
  for (const std::string& w : warnings) warnings_json.push_back(w);
  const Json json = {
      {"format", "sleight-profile"},
      {"version", kProfileVersion},
      {"hand", SideName(hand)},
      {"shape", ShapeToJson(shape)},
      {"fitted_pose", PoseToJson(fitted_pose)},
      {"skin", SkinModelToJson(skin)},
      {"camera",
       {{"vertical_fov_deg", camera.vertical_fov_deg},
        {"distance_m", camera.distance_m}}},
      {"photo", {{"path", photo}, {"width", photo_width}, {"height", photo_height}}},
      {"texture", {{"file", kTextureFile}, {"coverage", texture_coverage}}},
      {"fit",
       {{"iou", iou},
        {"evaluations", evaluations},
        {"termination", termination},
        {"warnings", warnings_json}}}};
  Json with_forms = json;
  if (!forms.entries().empty()) {
    forms.Write((fs::path(dir) / kFormsFile).string());
    with_forms["forms"] = {{"file", kFormsFile}, {"count", forms.entries().size()}};
  }
  WriteJsonFile((fs::path(dir) / "profile.json").string(), with_forms);
}

UserProfile UserProfile::Read(const std::string& where) {
  // A profile is the folder `fit` writes; its profile.json, named instead,
  // stands for the folder (users reach for the JSON file).
  std::error_code ec;
  const fs::path given(where);
  const bool json_named =
      given.filename() == "profile.json" && fs::is_regular_file(given, ec);
  const std::string dir =
      json_named ? (given.has_parent_path() ? given.parent_path().string() : ".") : where;
  if (!fs::is_directory(dir, ec))
    throw FileError(where, fs::exists(given, ec) ? "a file, not a profile folder"
                                                 : "no such profile folder");
  const std::string path = (fs::path(dir) / "profile.json").string();
  const Json json = ReadJsonFile(path);
  std::string texture_file, forms_file;
  UserProfile p = FromJson(JsonView(json, path), &texture_file, &forms_file);
  p.texture = ReadImage8((fs::path(dir) / texture_file).string(), 3);
  if (!forms_file.empty())
    p.forms = PoseLibrary::Read((fs::path(dir) / forms_file).string());
  return p;
}

UserProfile UserProfile::FromJson(const JsonView& root, std::string* texture_file,
                                  std::string* forms_file) {
  root.CheckFormat("sleight-profile", kProfileVersion);
  root.RejectUnknownKeys({"format", "version", "hand", "shape", "fitted_pose", "skin",
                          "camera", "photo", "texture", "fit", "forms", "notes"});
  UserProfile p;
  const std::string side = root.At("hand").String();
  if (side != "left" && side != "right") root.At("hand").Fail("expected left or right");
  p.hand = ParseSide(side);
  p.shape = ShapeFromJson(root.At("shape"));
  p.fitted_pose = PoseFromJson(root.At("fitted_pose"));
  p.skin = SkinModelFromJson(root.At("skin"));
  const JsonView camera = root.At("camera");
  p.camera.vertical_fov_deg = camera.At("vertical_fov_deg").NumberIn(1, 170);
  p.camera.distance_m = camera.At("distance_m").NumberIn(0.05, 20);
  const JsonView photo = root.At("photo");
  p.photo = photo.At("path").String();
  p.photo_width = photo.At("width").IntIn(1, 100000);
  p.photo_height = photo.At("height").IntIn(1, 100000);
  const JsonView texture = root.At("texture");
  *texture_file = FileInFolder(texture.At("file"));
  p.texture_coverage = texture.At("coverage").NumberIn(0, 1);
  if (const auto forms = root.Find("forms")) {
    forms->RejectUnknownKeys({"file", "count"});
    const std::string file = FileInFolder(forms->At("file"));
    forms->At("count").IntIn(1, 100000);
    if (forms_file != nullptr) *forms_file = file;
  }
  if (const auto fit = root.Find("fit")) {
    p.iou = fit->At("iou").NumberIn(0, 1);
    p.evaluations = fit->At("evaluations").IntIn(0, 1 << 30);
    // Profiles before #18 item 10 stored the fit's seconds; the fit's report
    // keeps them now, so that the same photo gives the same bytes.
    fit->RejectUnknownKeys({"iou", "evaluations", "seconds", "termination", "warnings"});
    if (const auto seconds = fit->Find("seconds")) p.seconds = seconds->NumberIn(0, 1e9);
    p.termination = fit->At("termination").String();
    for (const JsonView& w : fit->At("warnings").Elements())
      p.warnings.push_back(w.String());
  }
  return p;
}

UserProfile SyntheticProfile(Side hand, unsigned seed) {
  UserProfile p;
  p.hand = hand;
  p.texture = MakeSkinTexture(512, glm::dvec3(0.82, 0.62, 0.52), seed);
  p.texture_coverage = 1;
  p.photo = "(synthetic)";
  p.photo_width = p.photo_height = 1;
  p.iou = 1;
  p.termination = "synthetic profile";
  return p;
}

}  // namespace sleight
