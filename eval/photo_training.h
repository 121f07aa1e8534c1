// The tracker's model (section 5) trained on a rendered database (sleight
// synth), on labelled photos (a folder with index.csv), or on both: what
// `sleight train` runs. Photos join without a pose: a frame matching one
// takes its letter's library configuration and interpolated geometry.
#pragma once

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "eval/photo_index.h"
#include "models/hand_rig.h"
#include "track/model.h"

namespace sleight {

struct ModelTrainingOptions {
  std::string database;  // a database folder; "" for none
  std::string images;    // a folder of labelled photos with index.csv; "" for none
  // Variants of each photo (track/augment.h); -1: AutoPhotoVariants.
  int variants = -1;
  uint64_t seed = 1;  // the variants'
  TrainOptions train;
  // OptionError naming the field ("database: ..." when neither is given).
  void Check() const;
};

struct ModelTrainingSummary {
  long database_samples = 0;  // the database's samples with a hand
  long photos = 0;            // photos with a hand found
  long photo_variants = 0;    // variants of them added
  int variants = 0;           // per photo, after -1 is resolved
  // "N photos with a hand, and M variants of them" (with images).
  std::string PhotosLine() const;
};

// Enrolment (a few labelled photos beside a rendered database) wants many
// variants of each photo; a folder with many photos of each letter has the
// variety already: kEnrolmentVariants (400) for at most 3 photos a letter
// on average, else 0.
// Measured on the Massey photos (README, "Letters on real photos").
int AutoPhotoVariants(const std::vector<PhotoIndexRow>& rows);

// Adds the static-letter photos of `rows` (read from `index_path`):
// segmented, and `variants` variants of each, photo k's being AugmentHand's
// with seed SplitMix64(seed + k) as in `eval letters --protocol enrolled`.
// Returns the photos with a hand and the variants added. FileError naming
// index_path if it has no photo of the 24 static letters.
std::pair<long, long> AddLabelledPhotos(const std::vector<PhotoIndexRow>& rows,
                                        const std::string& index_path, int variants,
                                        uint64_t seed, ModelBuilder* builder);

// builder->Finish with a progress bar over the silhouette networks'
// training (named `label`) and their summary on stderr, when the options
// train networks.
TrackModel FinishTraining(ModelBuilder* builder, Json provenance,
                          const std::string& label);

// Trains the model. `rig` is the database's hand (needed with a database
// only). FileError naming a missing or bad database, index or photo.
TrackModel TrainModel(const HandRig* rig, const ModelTrainingOptions& options,
                      ModelTrainingSummary* summary = nullptr);

}  // namespace sleight
