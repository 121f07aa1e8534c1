#include "eval/photo_training.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "fit/skin_segmentation.h"
#include "models/pose_library.h"
#include "synth/database.h"
#include "track/augment.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/progress.h"
#include "util/random.h"

namespace sleight {

void ModelTrainingOptions::Check() const {
  if (database.empty() && images.empty())
    throw OptionError("database", "give a database folder, images, or both");
  if (variants < -1 || variants > 10000)
    throw OptionError("variants", "must be -1 (auto) or 0..10000");
  train.Check();
}

std::string ModelTrainingSummary::PhotosLine() const {
  return std::to_string(photos) + " photos with a hand, and " +
         std::to_string(photo_variants) + " variants of them";
}

int AutoPhotoVariants(const std::vector<PhotoIndexRow>& rows) {
  std::map<std::string, int> per_letter;
  const std::vector<std::string>& letters = StaticLetters();
  for (const PhotoIndexRow& row : rows)
    if (std::find(letters.begin(), letters.end(), row.label) != letters.end())
      ++per_letter[row.label];
  long photos = 0;
  for (const auto& [letter, n] : per_letter) photos += n;
  return per_letter.empty() || photos > 3 * long(per_letter.size()) ? 0
                                                                    : kEnrolmentVariants;
}

std::pair<long, long> AddLabelledPhotos(const std::vector<PhotoIndexRow>& all_rows,
                                        const std::string& index_path, int variants,
                                        uint64_t seed, ModelBuilder* builder) {
  std::vector<PhotoIndexRow> rows;
  const std::vector<std::string>& letters = StaticLetters();
  for (const PhotoIndexRow& row : all_rows)
    if (std::find(letters.begin(), letters.end(), row.label) != letters.end())
      rows.push_back(row);
  if (rows.empty()) throw FileError(index_path, "no photos of the 24 static letters");
  std::vector<int> labels;
  for (const PhotoIndexRow& row : rows) labels.push_back(builder->LabelIndex(row.label));
  std::vector<GreyAndMask> hands(rows.size());  // kept for the variants
  Progress bar("photos", long(rows.size()));
  const long photos = builder->AddMany(
      long(rows.size()),
      [&](long i, Image8* grey, Image8* mask, SampleRecord* record) {
        const Image8 rgb = ReadImage8(rows[i].path, 3);
        const Segmentation s = SegmentSkin(rgb);
        if (s.mask.empty()) return false;
        *grey = GreyOf(rgb);
        *mask = s.mask;
        if (variants > 0) hands[i] = {*grey, *mask};
        record->label = labels[i];
        return true;
      },
      [&](long) { bar.Add(); });
  bar.Finish();
  if (variants == 0) return {photos, 0};
  Progress variant_bar("variants", long(rows.size()) * variants);
  const long added = builder->AddMany(
      long(rows.size()) * variants,
      [&](long i, Image8* grey, Image8* mask, SampleRecord* record) {
        const GreyAndMask& hand = hands[i / variants];
        if (hand.mask.empty()) return false;
        AugmentOptions photo;
        photo.seed = SplitMix64(seed + uint64_t(i / variants));
        photo.fill_holes = kEnrolmentFillHoles;
        GreyAndMask v;
        if (!AugmentVariant(hand.grey, hand.mask, photo, int(i % variants), &v))
          return false;
        *grey = std::move(v.grey);
        *mask = std::move(v.mask);
        record->label = labels[i / variants];
        return true;
      },
      [&](long) { variant_bar.Add(); });
  variant_bar.Finish();
  return {photos, added};
}

TrackModel TrainModel(const HandRig* rig, const ModelTrainingOptions& options,
                      ModelTrainingSummary* summary) {
  options.Check();
  ModelTrainingSummary local;
  ModelTrainingSummary& s = summary ? *summary : local;
  s = ModelTrainingSummary{};
  ModelBuilder builder(options.train);
  Json provenance = Json::object();
  if (!options.database.empty()) {
    if (rig == nullptr)
      throw OptionError("database", "training on a database needs its rig");
    const DatabaseReader reader(options.database);
    Progress bar("train", reader.manifest().samples);
    provenance = AddDatabase(*rig, options.database, &builder,
                             [&](long done, long) { bar.Set(done); });
    bar.Finish();
    s.database_samples = builder.size();
  }
  if (!options.images.empty()) {
    const std::vector<PhotoIndexRow> rows = ReadPhotoIndex(options.images);
    s.variants = options.variants == -1 ? AutoPhotoVariants(rows) : options.variants;
    const std::string index_path = options.images + "/index.csv";
    const auto [photos, added] =
        AddLabelledPhotos(rows, index_path, s.variants, options.seed, &builder);
    s.photos = photos;
    s.photo_variants = added;
    provenance["images"] = options.images;
    provenance["variants"] = s.variants;
  }
  return FinishTraining(&builder, provenance, "networks");
}

TrackModel FinishTraining(ModelBuilder* builder, Json provenance,
                          const std::string& label) {
  const SilhouetteNetOptions& nets = builder->options().nets;
  if (nets.networks == 0) return builder->Finish(std::move(provenance));
  const long batches = (builder->size() + nets.batch - 1) / nets.batch;
  Progress bar(label, long(nets.networks) * nets.epochs * batches);
  TrackModel model =
      builder->Finish(std::move(provenance), [&](long done, long) { bar.Set(done); });
  bar.Finish();
  std::fprintf(stderr, "%s: %s\n", label.c_str(),
               model.nets.summary().ToString().c_str());
  return model;
}

}  // namespace sleight
