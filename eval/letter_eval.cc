#include "eval/letter_eval.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <opencv2/imgproc.hpp>
#include <optional>
#include <set>

#include "eval/photo_index.h"
#include "eval/photo_training.h"
#include "fit/photo_fit.h"
#include "render/contact_sheet.h"
#include "render/cv_image.h"
#include "synth/database.h"
#include "track/hand_regions.h"
#include "util/choices.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/parallel.h"
#include "util/progress.h"
#include "util/random.h"
#include "util/strings.h"

namespace sleight {
namespace fs = std::filesystem;
namespace {

struct Photo {
  PhotoIndexRow row;
  int label = -1;                   // index into the 24 letters
  std::vector<float> feature;       // empty: no hand found
  std::vector<uint8_t> silhouette;  // CanonicalSilhouette, for models with networks
};

struct Fold {
  std::string name;
  std::vector<int> train, test;  // photo indices
};

// The photo's hand mask: segmented, or read from `cache` if an earlier run
// left it there (segmentation is most of an evaluation's time). Empty (all
// zero) if no hand was found.
Image8 PhotoMask(const Photo& photo, const Image8& rgb, const std::string& data,
                 const std::string& cache, const SegmentationOptions& segmentation) {
  auto segment = [&] {
    const Segmentation s = SegmentSkin(rgb, {}, segmentation);
    return s.mask.empty() ? Image8(rgb.width, rgb.height, 1) : s.mask;
  };
  if (cache.empty()) return segment();
  const std::string path = CachedMaskPath(photo.row.path, data, cache, segmentation);
  std::error_code ec;
  if (fs::exists(path, ec)) {
    Image8 mask = ReadImage8(path, 1);
    if (mask.width != rgb.width || mask.height != rgb.height)
      throw FileError(path, "a cached mask of another size");
    return mask;
  }
  Image8 mask = segment();
  WriteImage(path, mask);
  return mask;
}

HandRegion PhotoRegion(const Photo& photo, const std::string& data,
                       const std::string& cache,
                       const SegmentationOptions& segmentation) {
  const Image8 rgb = ReadImage8(photo.row.path, 3);
  return RegionFromMask(GreyOf(rgb), PhotoMask(photo, rgb, data, cache, segmentation));
}

// Features of every photo, on all cores.
void ComputeFeatures(std::vector<Photo>* photos, const FeatureOptions& features,
                     int threads, const std::string& data, const std::string& cache,
                     const SegmentationOptions& segmentation) {
  Progress bar("features", long(photos->size()));
  ParallelFor(photos->size(), threads, [&](size_t i) {
    Photo& p = (*photos)[i];
    const HandRegion region = PhotoRegion(p, data, cache, segmentation);
    if (region.area_px > 0) {
      p.feature = InvariantFeature(region.grey, region.mask, features);
      p.silhouette = CanonicalSilhouette(region.mask);
    }
    bar.Add();
  });
  bar.Finish();
}

std::vector<std::string> People(const std::vector<Photo>& photos) {
  std::set<std::string> people;
  for (const Photo& p : photos) people.insert(p.row.person);
  return {people.begin(), people.end()};
}

// person-cv: within each person, 5 folds stratified by letter.
std::vector<Fold> PersonFolds(const std::vector<Photo>& photos, int folds) {
  std::vector<Fold> out;
  for (const std::string& person : People(photos)) {
    std::map<int, int> seen;  // per letter, how many so far
    std::vector<int> fold_of(photos.size(), -1);
    for (size_t i = 0; i < photos.size(); ++i)
      if (photos[i].row.person == person) fold_of[i] = seen[photos[i].label]++ % folds;
    for (int f = 0; f < folds; ++f) {
      Fold fold{person + " fold " + std::to_string(f + 1), {}, {}};
      for (size_t i = 0; i < photos.size(); ++i)
        if (fold_of[i] >= 0) (fold_of[i] == f ? fold.test : fold.train).push_back(int(i));
      out.push_back(fold);
    }
  }
  return out;
}

// lighting: within each person, leave one lighting condition out. A person
// photographed in one lighting condition has nothing to train on: skipped,
// with a note in `skipped`.
std::vector<Fold> LightingFolds(const std::vector<Photo>& photos, Json* skipped) {
  std::vector<Fold> out;
  for (const std::string& person : People(photos)) {
    std::set<std::string> lightings;
    for (const Photo& p : photos)
      if (p.row.person == person) lightings.insert(p.row.lighting);
    if (lightings.size() < 2) {
      const std::string why =
          "one lighting condition ('" + *lightings.begin() + "'): nothing to train on";
      std::fprintf(stderr, "eval letters lighting: skipping %s: %s\n", person.c_str(),
                   why.c_str());
      skipped->push_back({{"person", person}, {"why", why}});
      continue;
    }
    for (const std::string& light : lightings) {
      Fold fold{person + " without " + light, {}, {}};
      for (size_t i = 0; i < photos.size(); ++i)
        if (photos[i].row.person == person)
          (photos[i].row.lighting == light ? fold.test : fold.train).push_back(int(i));
      out.push_back(fold);
    }
  }
  return out;
}

// cross-person: leave one person out.
std::vector<Fold> CrossPersonFolds(const std::vector<Photo>& photos) {
  std::vector<Fold> out;
  for (const std::string& person : People(photos)) {
    Fold fold{"test " + person, {}, {}};
    for (size_t i = 0; i < photos.size(); ++i)
      (photos[i].row.person == person ? fold.test : fold.train).push_back(int(i));
    out.push_back(fold);
  }
  return out;
}

Classifier TrainOn(const std::vector<Photo>& photos, const std::vector<int>& indices,
                   const ClassifierOptions& options) {
  std::vector<int> used;
  for (int i : indices)
    if (!photos[i].feature.empty()) used.push_back(i);
  if (used.empty())
    throw OptionError("protocol",
                      "a fold has no training photo with a hand (a person with one "
                      "lighting condition?)");
  FeatureMatrix x(long(used.size()), long(photos[used[0]].feature.size()));
  std::vector<int> labels;
  for (size_t r = 0; r < used.size(); ++r) {
    std::memcpy(x.row(long(r)).data(), photos[used[r]].feature.data(),
                sizeof(float) * x.cols());
    labels.push_back(photos[used[r]].label);
  }
  return Classifier::Train(x, labels, options);
}

struct Tally {
  ConfusionMatrix all;  // every trial (a photo tested with --repeats R counts R times)
  std::map<int, double> right,
      trials;  // per tested photo: trials it was right in, of how many
  std::set<int> no_hand;
  Json folds = Json::array();
  // Per photo, the fraction of its trials that were right (of `person`'s, or everyone's).
  std::vector<double> Scores(const std::vector<Photo>& photos,
                             const std::string& person = "") const {
    std::vector<double> out;
    for (const auto& [i, n] : trials)
      if (person.empty() || photos[i].row.person == person)
        out.push_back(right.at(i) / n);
    return out;
  }
};

void Score(const std::vector<Photo>& photos, const std::vector<int>& test,
           const std::function<int(const Photo&)>& predict, const std::string& fold_name,
           Tally* tally) {
  long correct = 0;
  for (int i : test) {
    const Photo& p = photos[i];
    const int predicted = p.feature.empty() ? -1 : predict(p);
    if (p.feature.empty()) tally->no_hand.insert(i);
    tally->all.Add(p.label, predicted);
    tally->right[i] += predicted == p.label;
    tally->trials[i] += 1;
    correct += predicted == p.label;
  }
  tally->folds.push_back(
      {{"fold", fold_name},
       {"tested", test.size()},
       {"accuracy", test.empty() ? 0.0 : double(correct) / test.size()}});
}

// A hand as the feature sees it: the grey image inside its mask, the mask's
// bounding square scaled to size x size.
Image8 MaskedTile(const Image8& grey, const Image8& mask, int size) {
  const cv::Mat g = View(grey), m = View(mask);
  cv::Mat masked = cv::Mat::zeros(g.size(), CV_8UC1);
  g.copyTo(masked, m);
  const cv::Rect box = cv::boundingRect(m);
  cv::Mat tile = cv::Mat::zeros(size, size, CV_8UC1);
  if (box.area() > 0) {
    const int side = int(std::max(box.width, box.height) * 1.08) + 1;
    cv::Mat square = cv::Mat::zeros(side, side, CV_8UC1);
    masked(box).copyTo(square(cv::Rect((side - box.width) / 2, (side - box.height) / 2,
                                       box.width, box.height)));
    cv::resize(square, tile, tile.size(), 0, 0, cv::INTER_AREA);
  }
  return ToImage(tile);
}

// The pairs picture: real photos of each letter beside the database sample
// nearest each (what the classifier matched), captioned with the answer.
struct PairsSheet {
  int per_letter = 2;  // photos per letter and person
  void AddPerson(const std::vector<Photo>& photos, const std::vector<int>& test,
                 const TrackModel& model, const std::string& db, const std::string& data,
                 const std::string& cache, const SegmentationOptions& segmentation,
                 int letters) {
    std::map<int, std::vector<int>> shown;  // letter -> photos
    for (int i : test)
      if (!photos[i].feature.empty() && int(shown[photos[i].label].size()) < per_letter)
        shown[photos[i].label].push_back(i);
    std::map<int, Prediction> matches;  // photo -> its match
    std::map<long, Sample>
        nearest;  // model sample -> the database sample, in one pass below
    for (const auto& [letter, list] : shown)
      for (int i : list)
        nearest.emplace(
            (matches[i] = model.Predict(photos[i].feature, photos[i].silhouette)).sample,
            Sample{});
    // The model's samples are the database's with a hand in their mask, in
    // order (training leaves the empty ones out), then the enrolled photos.
    long rendered = 0;
    if (!db.empty())
      DatabaseReader(db).ForEach([&](long, const Sample& s) {
        if (!std::any_of(s.mask.pixels.begin(), s.mask.pixels.end(),
                         [](uint8_t m) { return m != 0; }))
          return;
        const auto it = nearest.find(rendered++);
        if (it != nearest.end()) it->second = s;
      });
    std::vector<SheetTile> person_tiles;
    for (int l = 0; l < letters; ++l)
      for (int k = 0; k < per_letter; ++k) {
        if (k >= int(shown[l].size())) {
          person_tiles.push_back({Image8(kTile, kTile, 1), ""});
          person_tiles.push_back({Image8(kTile, kTile, 1), ""});
          continue;
        }
        const Photo& p = photos[shown[l][k]];
        const HandRegion region = PhotoRegion(p, data, cache, segmentation);
        const Prediction& match = matches.at(shown[l][k]);
        const std::string& answer = model.labels[match.label];
        person_tiles.push_back({MaskedTile(region.grey, region.mask, kTile),
                                p.row.person + " " + p.row.label});
        const char* verdict = answer == p.row.label ? "=" : "->";
        const std::string& label =
            match.sample >= 0 ? model.labels[model.samples[match.sample].label] : answer;
        char caption[64];
        if (match.sample < 0 || match.sample >= rendered) {
          std::snprintf(caption, sizeof caption, "%s %s photo", verdict, label.c_str());
          person_tiles.push_back({Image8(kTile, kTile, 1), caption});
          continue;
        }
        const Sample& s = nearest.at(match.sample);
        std::snprintf(caption, sizeof caption, "%s %s %+.0f", verdict, label.c_str(),
                      s.params.view_yaw_deg);
        person_tiles.push_back({MaskedTile(s.grey, s.mask, kTile), caption});
      }
    tiles_by_person.push_back(std::move(person_tiles));
  }
  // People side by side: each row is one letter.
  Image8 Compose(const std::string& title) const {
    std::vector<SheetTile> all;
    const size_t per_row = 2 * per_letter;
    const size_t rows = tiles_by_person.empty() ? 0 : tiles_by_person[0].size() / per_row;
    for (size_t r = 0; r < rows; ++r)
      for (const auto& person : tiles_by_person)
        for (size_t c = 0; c < per_row; ++c) all.push_back(person[r * per_row + c]);
    return ComposeContactSheet(all, int(per_row * tiles_by_person.size()), title);
  }
  static constexpr int kTile = 96;
  std::vector<std::vector<SheetTile>> tiles_by_person;
};

// sim2real and enrolled, for one person: a profile from one of their
// open-hand photos (written to work_dir/profile-PERSON unless work_dir is "").
UserProfile FitPersonProfile(const std::vector<PhotoIndexRow>& rows,
                             const std::string& person, const HandRig& rig,
                             const std::string& work_dir) {
  const PhotoIndexRow* open = nullptr;
  for (const PhotoIndexRow& r : rows)
    if (r.person == person && r.label == "5" &&
        (open == nullptr || r.lighting == "dif")) {
      if (open == nullptr || open->lighting != "dif") open = &r;
    }
  if (open == nullptr)
    throw OptionError("protocol",
                      "person '" + person + "' has no class 5 photo to fit a profile to");
  FitProfileOptions fit;
  fit.rig = &rig;
  fit.library = &PoseLibrary::Builtin();
  std::fprintf(stderr, "%s: fitting %s\n", person.c_str(), open->path.c_str());
  const FitProfileResult fitted = FitProfileFromPhoto(open->path, fit);
  if (!work_dir.empty())
    fitted.profile.Write((fs::path(work_dir) / ("profile-" + person)).string());
  return fitted.profile;
}

// The person's own letters: each enrolment photo's configuration fitted to
// its silhouette from the library's letter, with the person's shape
// (FitConfiguration), on all cores. Draws the fits, photo by photo, into
// `sheet_path`.
PoseLibrary FitLetters(const HandRig& rig, const PoseLibrary& library,
                       const HandShape& shape, const std::vector<Photo>& photos,
                       const std::vector<int>& enrolled, const std::string& data,
                       const std::string& cache, const SegmentationOptions& segmentation,
                       int threads, const std::string& person,
                       const std::string& sheet_path) {
  std::vector<FitResult> fits(enrolled.size());
  std::vector<SheetTile> tiles(enrolled.size());
  Progress bar("fit letters " + person, long(enrolled.size()));
  ParallelFor(enrolled.size(), threads, [&](size_t k) {
    const Photo& p = photos[enrolled[k]];
    const Image8 rgb = ReadImage8(p.row.path, 3);
    const Image8 mask = PhotoMask(p, rgb, data, cache, segmentation);
    if (std::find(mask.pixels.begin(), mask.pixels.end(), 255) == mask.pixels.end())
      throw FileError(p.row.path,
                      "no hand found to fit the letter " + p.row.label + " to");
    fits[k] = FitConfiguration(rig, mask, shape, library.Get(p.row.label).pose);
    char caption[64];
    std::snprintf(caption, sizeof caption, "%s IoU %.2f", p.row.label.c_str(),
                  fits[k].summary.photo_iou);
    const Image8 overlay = DrawFitOverlay(rgb, fits[k].fitted_mask, mask);
    cv::Mat small;
    cv::resize(View(overlay), small, cv::Size(160, 160), 0, 0, cv::INTER_AREA);
    tiles[k] = {ToImage(small), caption};
    bar.Add();
  });
  bar.Finish();
  PoseLibrary own;
  double iou = 0;
  for (size_t k = 0; k < enrolled.size(); ++k) {
    LibraryPose entry = library.Get(photos[enrolled[k]].row.label);
    entry.pose = fits[k].pose;
    entry.pose.translation_m = glm::dvec3(0);
    entry.notes = "fitted to " + photos[enrolled[k]].row.path;
    own.Set(entry);
    iou += fits[k].summary.photo_iou;
  }
  std::fprintf(stderr, "%s: %zu letters fitted, mean IoU %.3f\n", person.c_str(),
               enrolled.size(), enrolled.empty() ? 0.0 : iou / enrolled.size());
  if (!sheet_path.empty())
    WriteImage(sheet_path,
               ComposeContactSheet(tiles, 8,
                                   person + ": letters fitted to the enrolment photos"));
  return own;
}

// A database of the profile's hand over the library's letters, in work_dir/db-PERSON.
std::string RenderPersonDatabase(const HandRig& rig, const UserProfile& profile,
                                 const PoseLibrary& library, const SynthOptions& synth,
                                 const std::string& work_dir, const std::string& person) {
  const std::string db = (fs::path(work_dir) / ("db-" + person)).string();
  Progress bar("synth " + person, synth.total_samples());
  GenerateDatabase(rig, profile, library, synth, db,
                   [&](long done, long) { bar.Set(done); });
  bar.Finish();
  return db;
}

// The silhouette networks' log-probabilities of a fold's test photos, all
// at once (a model without networks: none, and the classifier decides).
class NetAnswers {
 public:
  NetAnswers(const TrackModel& model, const std::vector<Photo>& photos,
             const std::vector<int>& test) {
    if (model.nets.empty()) return;
    std::vector<std::vector<uint8_t>> silhouettes;
    for (int i : test)
      if (!photos[i].silhouette.empty()) {
        row_[&photos[i]] = silhouettes.size();
        silhouettes.push_back(photos[i].silhouette);
      }
    if (!silhouettes.empty()) log_p_ = model.nets.LogProbabilities(silhouettes);
  }
  Prediction Predict(const TrackModel& model, const Photo& p) const {
    const auto it = row_.find(&p);
    if (it == row_.end()) return model.classifier.Predict(p.feature);
    return model.PredictCombined(p.feature, log_p_[it->second]);
  }
  // The fold's accuracy for the nearest neighbour alone, the networks
  // alone and the combined score at other temperatures, on stderr: the
  // temperature is chosen on one person from this line. Returns the
  // nearest neighbour's alone.
  double PrintSweep(const TrackModel& model, const std::vector<Photo>& photos,
                    const std::vector<int>& test, const std::string& fold_name) const {
    std::string line = fold_name + ":";
    auto accuracy = [&](const std::function<int(const Photo&, size_t)>& label) {
      long right = 0, tested = 0;
      for (int i : test) {
        const auto it = row_.find(&photos[i]);
        tested += 1;
        if (it != row_.end())
          right += model.labels[label(photos[i], it->second)] == photos[i].row.label;
      }
      return tested ? double(right) / double(tested) : 0.0;
    };
    char part[64];
    const double nearest = accuracy([&](const Photo& p, size_t) {
      return model.classifier.Predict(p.feature).label;
    });
    std::snprintf(part, sizeof(part), " nearest %.3f", nearest);
    line += part;
    std::snprintf(part, sizeof(part), ", networks %.3f",
                  accuracy([&](const Photo&, size_t r) {
                    const std::vector<float>& lp = log_p_[r];
                    return int(std::max_element(lp.begin(), lp.end()) - lp.begin());
                  }));
    line += part;
    for (double t : {0.1, 0.25, 0.5, 1.0, 2.0, 4.0}) {
      std::snprintf(part, sizeof(part), ", T %g %.3f", t,
                    accuracy([&](const Photo& p, size_t r) {
                      return model.PredictCombined(p.feature, log_p_[r], t).label;
                    }));
      line += part;
    }
    std::fprintf(stderr, "%s\n", line.c_str());
    return nearest;
  }

 private:
  std::map<const Photo*, size_t> row_;
  std::vector<std::vector<float>> log_p_;
};

// The model of one person: their rendered database (if `db` is given) and
// their enrolled photos with `augment.variants` variants of each.
TrackModel PersonModel(const HandRig& rig, const std::string& db,
                       const std::vector<Photo>& photos, const std::vector<int>& enrolled,
                       const std::string& data, const std::string& cache,
                       const SegmentationOptions& segmentation,
                       const AugmentOptions& augment, const TrainOptions& train,
                       const std::string& person) {
  ModelBuilder builder(train);
  Json provenance{{"person", person},
                  {"enrolled_photos", enrolled.size()},
                  {"variants_per_photo", augment.variants}};
  if (!db.empty()) {
    Progress bar("train " + person, DatabaseReader(db).manifest().samples);
    provenance["database"] =
        AddDatabase(rig, db, &builder, [&](long done, long) { bar.Set(done); });
    bar.Finish();
  }
  for (size_t k = 0; k < enrolled.size(); ++k) {
    const Photo& p = photos[enrolled[k]];
    if (p.feature.empty()) continue;
    const HandRegion region = PhotoRegion(p, data, cache, segmentation);
    SampleRecord record;
    record.label = builder.LabelIndex(p.row.label);
    builder.Add(region.grey, region.mask, record);
    AugmentOptions each = augment;
    each.seed = SplitMix64(augment.seed + k);
    for (const GreyAndMask& v : AugmentHand(region.grey, region.mask, each))
      builder.Add(v.grey, v.mask, record);
  }
  return FinishTraining(&builder, provenance, "networks " + person);
}

// Repetitions in order: as numbers where both are.
bool RepBefore(const std::string& a, const std::string& b) {
  char *end_a = nullptr, *end_b = nullptr;
  const long x = std::strtol(a.c_str(), &end_a, 10),
             y = std::strtol(b.c_str(), &end_b, 10);
  if (!a.empty() && !b.empty() && *end_a == '\0' && *end_b == '\0') return x < y;
  return a < b;
}

// enrolled: per person, the first repetition of each letter in one lighting
// condition (`lighting`, or the person's first if they lack it) enrols; a
// letter with no photo in it enrols its first photo in another (noted).
// Every other photo of theirs is tested.
Fold EnrolmentOf(const std::vector<Photo>& photos, const std::string& person,
                 const std::string& lighting) {
  std::set<std::string> lightings;
  for (const Photo& p : photos)
    if (p.row.person == person) lightings.insert(p.row.lighting);
  const std::string used = lightings.count(lighting) ? lighting : *lightings.begin();
  // Per letter the photo to enrol: in `used` first, then by lighting and repetition.
  auto before = [&](const Photo& a, const Photo& b) {
    if ((a.row.lighting == used) != (b.row.lighting == used))
      return a.row.lighting == used;
    if (a.row.lighting != b.row.lighting) return a.row.lighting < b.row.lighting;
    return RepBefore(a.row.rep, b.row.rep);
  };
  std::map<int, int> first;  // letter -> photo
  for (size_t i = 0; i < photos.size(); ++i) {
    const Photo& p = photos[i];
    if (p.row.person != person) continue;
    auto it = first.find(p.label);
    if (it == first.end() || before(p, photos[it->second])) first[p.label] = int(i);
  }
  Fold fold{person + " enrolled in " + used, {}, {}};
  std::set<int> enrolled;
  for (const auto& [letter, i] : first) {
    fold.train.push_back(i);
    enrolled.insert(i);
    if (photos[i].row.lighting != used)
      std::fprintf(stderr,
                   "eval letters enrolled: %s has no '%s' photo of %s; enrolling %s\n",
                   person.c_str(), used.c_str(), photos[i].row.label.c_str(),
                   photos[i].row.path.c_str());
  }
  for (size_t i = 0; i < photos.size(); ++i)
    if (photos[i].row.person == person && !enrolled.count(int(i)))
      fold.test.push_back(int(i));
  return fold;
}

// Photos of the 24 static letters in the index, in its order.
std::vector<Photo> StaticLetterPhotos(const std::vector<PhotoIndexRow>& rows) {
  const std::vector<std::string>& letters = StaticLetters();
  std::vector<Photo> photos;
  for (const PhotoIndexRow& row : rows) {
    const auto it = std::find(letters.begin(), letters.end(), row.label);
    if (it != letters.end()) photos.push_back({row, int(it - letters.begin()), {}, {}});
  }
  return photos;
}

// The folds of the protocols trained on photos alone (person-cv, lighting,
// cross-person): from the index, before any photo is segmented.
std::vector<Fold> PhotoFolds(const LetterEvalOptions& o, const std::vector<Photo>& photos,
                             Json* skipped) {
  std::vector<Fold> folds =
      o.protocol == LetterProtocol::kPersonCv   ? PersonFolds(photos, 5)
      : o.protocol == LetterProtocol::kLighting ? LightingFolds(photos, skipped)
                                                : CrossPersonFolds(photos);
  if (o.protocol == LetterProtocol::kLighting && folds.empty())
    throw OptionError("protocol lighting: no person in " + o.data +
                      " has two lighting conditions");
  return folds;
}

// Silhouette networks on a fold's training photos (their silhouettes and
// letters), with their progress bar and summary line.
SilhouetteNets NetsOnPhotos(const std::vector<Photo>& photos,
                            const std::vector<int>& indices,
                            const SilhouetteNetOptions& options,
                            const std::string& fold_name) {
  std::vector<std::vector<uint8_t>> silhouettes;
  std::vector<int> labels;
  for (int i : indices)
    if (!photos[i].silhouette.empty()) {
      silhouettes.push_back(photos[i].silhouette);
      labels.push_back(photos[i].label);
    }
  const long batches = (long(silhouettes.size()) + options.batch - 1) / options.batch;
  Progress bar("networks " + fold_name,
               long(options.networks) * options.epochs * batches);
  SilhouetteNets nets =
      SilhouetteNets::Train(silhouettes, labels, int(StaticLetters().size()), options,
                            [&](long done, long) { bar.Set(done); });
  bar.Finish();
  return nets;
}

// person-cv, lighting, cross-person: a classifier per fold, and networks
// beside it if the options ask.
void ScorePhotoFolds(const std::vector<Photo>& photos, const std::vector<Fold>& folds,
                     const TrainOptions& train, Tally* tally) {
  Progress bar("folds", long(folds.size()));
  for (const Fold& fold : folds) {
    TrackModel model;  // the letters' indices are the photos' labels
    model.labels = StaticLetters();
    model.classifier = TrainOn(photos, fold.train, train.classifier);
    if (train.nets.networks > 0)
      model.nets = NetsOnPhotos(photos, fold.train, train.nets, fold.name);
    const NetAnswers answers(model, photos, fold.test);
    Score(
        photos, fold.test,
        [&](const Photo& p) { return answers.Predict(model, p).label; }, fold.name,
        tally);
    if (!model.nets.empty())
      tally->folds.back()["nearest_alone"] =
          answers.PrintSweep(model, photos, fold.test, fold.name);
    bar.Add();
  }
  bar.Finish();
}

// A temporary work folder goes, however the evaluation ends.
struct RemovedFolder {
  std::string dir;
  ~RemovedFolder() {
    std::error_code ec;
    if (!dir.empty()) fs::remove_all(dir, ec);
  }
};

// What every fold of sim2real and enrolled shares.
struct RenderedFolds {
  const LetterEvalOptions& o;
  const std::vector<PhotoIndexRow>& rows;
  const std::vector<Photo>& photos;
  const PoseLibrary& library;  // the options', or the built-in one
  std::string work;            // the work folder
  SynthOptions synth;          // with the evaluation's threads
  int nthreads;
};

// The work folder: the options', or a temporary one of this process.
std::string WorkFolder(const LetterEvalOptions& o) {
  if (!o.work.empty()) return o.work;
  return (fs::temp_directory_path() /
          ("sleight-" + std::string(LetterProtocolName(o.protocol)) + "-" +
           std::to_string(::getpid())))
      .string();
}

// `fitted` renamed LETTER~FORM, labelled LETTER, without disengagements.
PoseLibrary AsForms(const PoseLibrary& fitted, const std::string& form) {
  // A fit may turn the wrist past +-180 degrees; the library file holds
  // them within it.
  auto wrapped = [](double deg) { return std::remainder(deg, 360.0); };
  PoseLibrary forms;
  for (LibraryPose entry : fitted.entries()) {
    entry.name += "~" + form;
    entry.disengagement.clear();
    entry.pose.yaw_deg = wrapped(entry.pose.yaw_deg);
    entry.pose.pitch_deg = wrapped(entry.pose.pitch_deg);
    entry.pose.roll_deg = wrapped(entry.pose.roll_deg);
    forms.Set(entry);
  }
  return forms;
}

// Each person's letter forms (LETTER~PERSON): their letters fitted to
// their enrolment photos, with the shape of a profile fitted to their open
// hand; the fits drawn into work/letters-PERSON.png.
PoseLibrary FormsOf(const RenderedFolds& f, const std::string& person) {
  const LetterEvalOptions& o = f.o;
  const UserProfile q = FitPersonProfile(f.rows, person, *o.rig, f.work);
  return AsForms(FitLetters(*o.rig, f.library, q.shape, f.photos,
                            EnrolmentOf(f.photos, person, o.enrol_lighting).train, o.data,
                            o.cache, o.segmentation, f.nthreads, person,
                            (fs::path(f.work) / ("letters-" + person + ".png")).string()),
                 person);
}

// sim2real --letters-from Q: Q's letters, fitted to Q's enrolment photos,
// stand in for the library's for everyone else (Q is not tested); with
// alternates, beside the library's (LETTER~PERSON), added to `synth`'s
// letters.
std::optional<PoseLibrary> BorrowedLetters(const RenderedFolds& f, SynthOptions* synth) {
  const LetterEvalOptions& o = f.o;
  if (o.letters_from.empty()) return std::nullopt;
  const PoseLibrary forms = FormsOf(f, o.letters_from);
  std::optional<PoseLibrary> borrowed = f.library;
  if (!o.alternates) {
    for (LibraryPose entry : forms.entries()) {
      entry.name = LabelOfEntry(entry.name);
      entry.disengagement = f.library.Get(entry.name).disengagement;
      borrowed->Set(entry);
    }
    return borrowed;
  }
  if (synth->letters.empty()) synth->letters = StaticLetters();
  borrowed->Merge(forms);
  synth->letters = WithForms(synth->letters, forms);
  return borrowed;
}

// The person's fold: enrolled trains on some of their photos and tests on
// the others; sim2real tests on all of them; cross-renders trains on
// everyone else's and tests on all of theirs.
Fold PersonFold(const LetterEvalOptions& o, const std::vector<Photo>& photos,
                const std::string& person) {
  Fold fold{LetterProtocolName(o.protocol) + (" " + person), {}, {}};
  if (o.protocol == LetterProtocol::kEnrolled)
    return EnrolmentOf(photos, person, o.enrol_lighting);
  const bool others_train = o.protocol == LetterProtocol::kCrossRenders;
  for (size_t i = 0; i < photos.size(); ++i) {
    if (photos[i].row.person == person)
      fold.test.push_back(int(i));
    else if (others_train)
      fold.train.push_back(int(i));
  }
  return fold;
}

// One person's fold: a profile fitted to their photos, and per repeat R a
// database (seeds seed .. seed + R - 1) and model, each photo tested on each.
void ScorePerson(const RenderedFolds& f, const PoseLibrary& letters_library,
                 const std::string& person, PairsSheet* pairs_sheet, Tally* tally) {
  const LetterEvalOptions& o = f.o;
  const HandRig& rig = *o.rig;
  const std::vector<std::string>& letters = StaticLetters();
  const Fold fold = PersonFold(o, f.photos, person);
  const bool render = o.TrainsOnRenders();
  const UserProfile profile =
      render ? FitPersonProfile(f.rows, person, rig, f.work) : UserProfile{};
  PoseLibrary own = letters_library;
  if (o.protocol == LetterProtocol::kEnrolled && o.enrol_fit && render)
    own.Merge(FitLetters(rig, f.library, profile.shape, f.photos, fold.train, o.data,
                         o.cache, o.segmentation, f.nthreads, person,
                         (fs::path(f.work) / ("letters-" + person + ".png")).string()));
  for (int r = 0; r < o.repeats; ++r) {
    SynthOptions this_synth = f.synth;
    this_synth.seed = f.synth.seed + uint64_t(r);
    const std::string name =
        o.repeats > 1 ? person + "-seed" + std::to_string(this_synth.seed) : person;
    const std::string db =
        render ? RenderPersonDatabase(rig, profile, own, this_synth, f.work, name) : "";
    const TrackModel model =
        PersonModel(rig, db, f.photos, fold.train, o.data, o.cache, o.segmentation,
                    o.PhotoAugment(), o.train, person);
    const std::string fold_name =
        o.repeats > 1 ? fold.name + " seed " + std::to_string(this_synth.seed)
                      : fold.name;
    const NetAnswers answers(model, f.photos, fold.test);
    Score(
        f.photos, fold.test,
        [&](const Photo& p) {
          const std::string& label = model.labels[answers.Predict(model, p).label];
          return int(std::find(letters.begin(), letters.end(), label) - letters.begin());
        },
        fold_name, tally);
    if (!model.nets.empty())
      tally->folds.back()["nearest_alone"] =
          answers.PrintSweep(model, f.photos, fold.test, fold_name);
    std::fprintf(stderr, "%s: %.3f\n", fold_name.c_str(),
                 tally->folds.back()["accuracy"].get<double>());
    if (!o.pairs.empty() && r == 0)
      pairs_sheet->AddPerson(f.photos, fold.test, model, db, o.data, o.cache,
                             o.segmentation, int(letters.size()));
  }
}

// --forms-from-others: every person's forms, fitted once (the index's
// people in order).
std::map<std::string, PoseLibrary> EveryonesForms(const RenderedFolds& f) {
  std::map<std::string, PoseLibrary> forms;
  if (!f.o.forms_from_others) return forms;
  for (const std::string& person : People(f.photos)) forms[person] = FormsOf(f, person);
  return forms;
}

// The person's fold with everyone else's forms beside the library's letters.
void ScoreWithOthersForms(const RenderedFolds& f,
                          const std::map<std::string, PoseLibrary>& forms,
                          const std::string& person, PairsSheet* pairs_sheet,
                          Tally* tally) {
  PoseLibrary others;
  for (const auto& [who, theirs] : forms)
    if (who != person) others.Merge(theirs);
  PoseLibrary with_forms = f.library;
  with_forms.Merge(others);
  RenderedFolds g = f;
  g.synth.letters =
      WithForms(f.synth.letters.empty() ? StaticLetters() : f.synth.letters, others);
  ScorePerson(g, with_forms, person, pairs_sheet, tally);
}

// sim2real, enrolled: per person a profile, database(s) and model, made in
// the work folder; each of the person's test photos scored on each model.
void ScoreRenderedFolds(const LetterEvalOptions& o,
                        const std::vector<PhotoIndexRow>& rows,
                        const std::vector<Photo>& photos, int nthreads, Tally* tally) {
  RenderedFolds f{o,
                  rows,
                  photos,
                  o.library ? *o.library : PoseLibrary::Builtin(),
                  WorkFolder(o),
                  o.synth,
                  nthreads};
  f.synth.threads = nthreads;
  const RemovedFolder cleanup{o.work.empty() ? f.work : ""};
  PairsSheet pairs_sheet;
  const std::optional<PoseLibrary> borrowed = BorrowedLetters(f, &f.synth);
  const std::map<std::string, PoseLibrary> forms = EveryonesForms(f);
  for (const std::string& person : People(photos)) {
    if (person == o.letters_from) continue;
    if (o.forms_from_others)
      ScoreWithOthersForms(f, forms, person, &pairs_sheet, tally);
    else
      ScorePerson(f, borrowed ? *borrowed : f.library, person, &pairs_sheet, tally);
  }
  if (!o.pairs.empty())
    WriteImage(o.pairs,
               pairs_sheet.Compose(LetterProtocolName(o.protocol) +
                                   std::string(": photos and their nearest renders")));
}

// The masks' cache folder, made if `cache` is given; FileError naming it.
void CreateCacheFolder(const std::string& cache) {
  if (cache.empty()) return;
  std::error_code ec;
  fs::create_directories(cache, ec);
  if (ec) throw FileError(cache, "cannot create the cache folder: " + ec.message());
}

// The index against the options: what cannot run says so before the
// photos are segmented.
void CheckAgainstIndex(const LetterEvalOptions& o, const std::vector<Photo>& photos) {
  const std::vector<std::string> people = People(photos);
  if (o.protocol == LetterProtocol::kCrossRenders && people.size() < 2)
    throw OptionError("protocol", "cross-renders needs two people or more in " + o.data);
  if (o.forms_from_others && people.size() < 2)
    throw OptionError("forms_from_others", "nobody else's forms in " + o.data);
  if (o.letters_from.empty()) return;
  if (std::find(people.begin(), people.end(), o.letters_from) == people.end())
    throw OptionError("letters_from",
                      "no person '" + o.letters_from + "' in " + o.data + "/index.csv");
  if (people.size() < 2)
    throw OptionError("letters_from", "nobody else to test in " + o.data);
}

}  // namespace

SynthOptions LetterEvalOptions::Sim2RealSynth() {
  SynthOptions o;
  o.per_view = 20;
  return o;
}

AugmentOptions LetterEvalOptions::EnrolmentAugment() {
  AugmentOptions o;
  o.variants = -1;
  o.fill_holes = -1;
  return o;
}

AugmentOptions LetterEvalOptions::PhotoAugment() const {
  AugmentOptions o = augment;
  if (o.variants == -1)
    o.variants = protocol == LetterProtocol::kCrossRenders ? kCrossRendersVariants
                                                           : kEnrolmentVariants;
  if (o.fill_holes == -1)
    o.fill_holes = protocol == LetterProtocol::kCrossRenders ? 0 : kEnrolmentFillHoles;
  return o;
}

namespace {
constexpr NamedChoice<LetterProtocol> kProtocols[] = {
    {LetterProtocol::kPersonCv, "person-cv"},
    {LetterProtocol::kLighting, "lighting"},
    {LetterProtocol::kCrossPerson, "cross-person"},
    {LetterProtocol::kSim2Real, "sim2real"},
    {LetterProtocol::kEnrolled, "enrolled"},
    {LetterProtocol::kCrossRenders, "cross-renders"}};
}  // namespace

LetterProtocol ParseLetterProtocol(const std::string& name) {
  return ParseChoice<LetterProtocol>(kProtocols, name, "protocol");
}
const char* LetterProtocolName(LetterProtocol protocol) {
  return ChoiceName<LetterProtocol>(kProtocols, protocol);
}

void LetterEvalOptions::Check() const {
  if (data.empty()) throw OptionError("data", "the folder with index.csv is required");
  train.Check();
  synth.Check();
  WithinField("augment", [&] { PhotoAugment().Check(); });
  if (threads < 0) throw OptionError("threads", "must be >= 0");
  WithinField("segmentation", [&] { segmentation.Check(); });
  WithinField("bootstrap", [&] { bootstrap.Check(); });
  if (!pairs.empty() && !Rendered())
    throw OptionError("pairs", "only with protocol sim2real or enrolled", {"protocol"});
  if (alternates && letters_from.empty())
    throw OptionError("alternates", "only with letters_from", {"letters_from"});
  if (repeats < 1 || repeats > 100) throw OptionError("repeats", "must be 1..100");
  if (repeats > 1 && !Rendered())
    throw OptionError(
        "repeats", "only with protocol sim2real or enrolled (the others render nothing)",
        {"protocol"});
  if (!letters_from.empty() && protocol != LetterProtocol::kSim2Real)
    throw OptionError("letters_from", "only with protocol sim2real", {"protocol"});
  if (forms_from_others && !TrainsOnRenders())
    throw OptionError(
        "forms_from_others",
        "only with a protocol that renders (sim2real, enrolled, cross-renders)",
        {"protocol"});
  if (forms_from_others && !letters_from.empty())
    throw OptionError("forms_from_others", "not with letters_from", {"letters_from"});
  if (Rendered() && rig == nullptr)
    throw OptionError("rig", "the rendered protocols need the hand's rig");
  if (TrainsOnRenders() && train.nets.networks > 0 &&
      synth.total_samples() > train.stream_above)
    throw OptionError("networks", "a database of " +
                                      std::to_string(synth.total_samples()) +
                                      " samples is more than they train on (" +
                                      std::to_string(train.stream_above) + ")");
  if (library != nullptr)
    for (const std::string& l : synth.letters)
      if (!library->Has(l))
        throw OptionError("synth.letters: the pose library has no entry '" + l + "'");
}

std::string LetterEvalSummary::OneLine() const {
  char line[256];
  std::snprintf(
      line, sizeof line,
      "eval letters %s: accuracy %.3f (95%% interval %.3f-%.3f) over %ld photos (%ld "
      "without a hand found)%s",
      protocol.c_str(), overall.accuracy, overall.low, overall.high, photos, no_hand,
      repeats > 1 ? (", each on " + std::to_string(repeats) + " databases").c_str() : "");
  return line;
}

std::string LetterEvalSummary::Report() const {
  std::string out = OneLine() + "\n";
  char line[256];
  for (const auto& [person, interval] : per_person) {
    std::snprintf(line, sizeof line, "  %s: %.3f (%.3f-%.3f)\n", person.c_str(),
                  interval.accuracy, interval.low, interval.high);
    out += line;
  }
  out += "  per letter:";
  for (int l = 0; l < confusion.n(); ++l) {
    std::snprintf(line, sizeof line, " %s %.2f", letters[l].c_str(), confusion.Recall(l));
    out += line;
  }
  return out + "\n";
}

Json LetterEvalSummary::ToJson(const std::string& confusion_image) const {
  Json per_person_accuracy = Json::object(), per_person_interval = Json::object(),
       per_letter = Json::object();
  for (const auto& [person, interval] : per_person) {
    per_person_accuracy[person] = interval.accuracy;
    per_person_interval[person] = interval.ToJson();
  }
  for (int l = 0; l < confusion.n(); ++l) per_letter[letters[l]] = confusion.Recall(l);
  return {{"format", "sleight-eval-letters"},
          {"version", 1},
          {"data", data},
          {"protocol", protocol},
          {"accuracy", overall.accuracy},
          {"interval", overall.ToJson()},
          {"photos", photos},
          {"repeats", repeats},
          {"no_hand", no_hand},
          {"per_person", per_person_accuracy},
          {"per_person_interval", per_person_interval},
          {"skipped", skipped},
          {"per_letter", per_letter},
          {"features", train.features.ChannelNames()},
          {"method", ClassifierMethodName(train.classifier.method)},
          {"project_dims", train.classifier.project_dims},
          {"neighbours", train.classifier.neighbours},
          {"networks", train.nets.networks},
          {"net_width", train.nets.width},
          {"net_epochs", train.nets.epochs},
          {"net_temperature", train.nets.temperature},
          {"folds", folds},
          {"confusion", confusion.ToJson()},
          {"confusion_image", confusion_image},
          {"seconds", seconds}};
}

std::string CachedMaskPath(const std::string& photo, const std::string& data_dir,
                           const std::string& cache_dir,
                           const SegmentationOptions& segmentation) {
  std::string name;
  for (char c : fs::relative(photo, data_dir).string())
    name += c == '%' ? "%25" : c == '/' ? "%2F" : std::string(1, c);
  // Masks made with another GrabCut size are other masks.
  if (segmentation.grabcut_hand_side_px > 0)
    name += ".gc" + std::to_string(segmentation.grabcut_hand_side_px);
  return (fs::path(cache_dir) / (name + ".mask.png")).string();
}

LetterEvalSummary EvaluateLetters(const LetterEvalOptions& o) {
  const auto start = std::chrono::steady_clock::now();
  o.Check();
  const int nthreads = ThreadCount(o.threads);
  const std::vector<PhotoIndexRow> rows = ReadPhotoIndex(o.data);
  std::vector<Photo> photos = StaticLetterPhotos(rows);
  if (photos.empty())
    throw FileError(o.data + "/index.csv", "no photos of the 24 static letters");
  CreateCacheFolder(o.cache);
  CheckAgainstIndex(o, photos);
  LetterEvalSummary summary;
  std::vector<Fold> folds;
  if (!o.Rendered()) folds = PhotoFolds(o, photos, &summary.skipped);
  ComputeFeatures(&photos, o.train.features, nthreads, o.data, o.cache, o.segmentation);

  const std::vector<std::string>& letters = StaticLetters();
  Tally tally{ConfusionMatrix(letters), {}, {}, {}, Json::array()};
  if (o.Rendered()) {
    ScoreRenderedFolds(o, rows, photos, nthreads, &tally);
  } else {
    ScorePhotoFolds(photos, folds, o.train, &tally);
  }

  summary.data = o.data;
  summary.protocol = LetterProtocolName(o.protocol);
  summary.repeats = o.repeats;
  summary.train = o.train;
  summary.letters = letters;
  summary.confusion = tally.all;
  summary.overall = BootstrapAccuracy(tally.Scores(photos), o.bootstrap);
  summary.photos = long(tally.trials.size());
  summary.no_hand = long(tally.no_hand.size());
  summary.folds = tally.folds;
  std::set<std::string> tested_people;
  for (const auto& [i, n] : tally.trials) tested_people.insert(photos[i].row.person);
  for (const std::string& person : tested_people)
    summary.per_person[person] =
        BootstrapAccuracy(tally.Scores(photos, person), o.bootstrap);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return summary;
}

namespace {
bool IsFormName(const std::string& name) {
  return name.find_first_of("~, /\\") == std::string::npos;
}
}  // namespace

void LetterFormsOptions::Check() const {
  if (data.empty()) throw OptionError("data", "a folder of labelled photos is required");
  if (rig == nullptr) throw OptionError("rig", "required");
  if (threads < 0) throw OptionError("threads", "must be 0 (one per core) or more");
  if (!form.empty() && !IsFormName(form))
    throw OptionError("form",
                      "'" + form + "': no '~', ',', space or slash in a form's name");
  segmentation.Check();
}

PoseLibrary FitLetterForms(const LetterFormsOptions& o) {
  o.Check();
  const std::vector<PhotoIndexRow> rows = ReadPhotoIndex(o.data);
  const std::vector<Photo> photos = StaticLetterPhotos(rows);
  const std::vector<std::string> people = People(photos);
  if (people.empty())
    throw FileError(o.data + "/index.csv", "no photos of the 24 static letters");
  std::string person = o.person;
  if (person.empty() && people.size() > 1)
    throw OptionError("person", "the index holds " + std::to_string(people.size()) +
                                    " people (" + JoinStrings(people, ", ") +
                                    "): name one");
  if (person.empty()) person = people[0];
  if (std::find(people.begin(), people.end(), person) == people.end())
    throw OptionError("person", "'" + person + "' has no letter photo in " + o.data);
  CreateCacheFolder(o.cache);
  const std::string form = o.form.empty() ? person : o.form;
  if (!IsFormName(form))
    throw OptionError("form", "the person's name '" + form +
                                  "' cannot name their forms (no '~', ',', space or "
                                  "slash): give --form");
  const bool has_open_hand = std::any_of(rows.begin(), rows.end(), [&](const auto& r) {
    return r.person == person && r.label == "5";
  });
  if (o.profile.empty() && !has_open_hand)
    throw OptionError("profile", "'" + person +
                                     "' has no class 5 photo to fit a shape to: give "
                                     "their profile");
  const HandShape shape = o.profile.empty()
                              ? FitPersonProfile(rows, person, *o.rig, "").shape
                              : UserProfile::Read(o.profile).shape;
  const PoseLibrary fitted =
      FitLetters(*o.rig, PoseLibrary::Builtin(), shape, photos,
                 EnrolmentOf(photos, person, o.lighting).train, o.data, o.cache,
                 o.segmentation, ThreadCount(o.threads), person, o.sheet);
  return AsForms(fitted, form);
}

}  // namespace sleight
