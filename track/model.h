// The tracker's model: the database's features in a classifier, and for
// every training sample what the tracker retrieves when a frame matches it
// (paper, section 2.2): its letter and view, the hand's pose in the
// camera's frame, and the geometry of its image (for depth and in-plane
// rotation, section 2.1). Views marked ambiguous between letters (section
// 6) and the distance beyond which a frame is unfamiliar come with it.
//
// model.bin, little-endian: "SLTRKMDL", uint32 version (kModelVersion),
// uint64 n, n bytes of JSON (labels, feature options, unfamiliar distance,
// ambiguous views, provenance), uint64 count and the samples' records
// (int32 label, view, has_pose; 37 doubles: pose, circle, ellipse, wrist,
// focal length), the classifier's bytes, and a CRC-32 of everything before
// it. Version 2 adds the HNSW options and graph to the classifier's bytes;
// version 3 the silhouette networks after them (int32 0 when there are
// none); versions 1 and 2 are still read.
#pragma once

#include <cstdint>
#include <functional>
#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "track/classifier.h"
#include "track/features.h"
#include "track/hand_regions.h"
#include "track/silhouette_net.h"
#include "util/json_file.h"

namespace sleight {

inline constexpr uint32_t kModelVersion = 3;

// What a training sample contributes besides its feature.
struct SampleRecord {
  int label = 0;
  int view = 0;             // index into the database's views (0 for photos)
  HandPose pose_in_camera;  // wrist in the camera's frame (camera at the origin looking
                            // down -Z)
  bool has_pose = false;    // false for photos: the letter's library pose stands in
  Circle circle;            // in the sample image's pixels
  Ellipse ellipse;
  double wrist_u = 0, wrist_v = 0;  // the wrist's projection, pixels
  double focal_px = 0;              // the sample camera's focal length (0: unknown)
};

struct TrackModel {
  std::vector<std::string> labels;
  FeatureOptions features;
  std::vector<SampleRecord> samples;
  Classifier classifier;
  // (label, view) cells of the database whose samples are often taken for
  // another letter's, with those letters: a match there keeps the previous
  // interpretation if it is one of them (section 6: a side view of v after
  // a w stays w).
  std::map<std::pair<int, int>, std::set<int>> ambiguous_views;
  double familiar_distance = 0;  // matches farther than this are unfamiliar
  Json provenance;               // what it was trained on, and how
  // Beyond the paper (issue #13): networks on the canonical silhouette,
  // whose log-probabilities and the nearest neighbour's distances choose
  // the letter together. Empty: the classifier alone.
  SilhouetteNets nets;

  // The match of a region's feature and canonical silhouette
  // (CanonicalSilhouette; ignored, and may be empty, without networks).
  // With networks: the letter of the best combined score
  // (CombinedLetterScores) and its nearest sample.
  Prediction Predict(const std::vector<float>& feature,
                     const std::vector<uint8_t>& silhouette) const;
  // The same given the networks' log-probabilities for the silhouette
  // (SilhouetteNets::LogProbabilities, for many queries at once), at
  // `temperature` (0: the networks' own).
  Prediction PredictCombined(const std::vector<float>& feature,
                             const std::vector<float>& log_p,
                             double temperature = 0) const;

  // Atomically; FileError if unwritable.
  void Write(const std::string& path) const;
  // FileError naming the file: missing, truncated, corrupt, another format or version.
  static TrackModel Read(const std::string& path);
  // The same for a model file's bytes; `source` names it in errors.
  static TrackModel FromBytes(std::string bytes, const std::string& source);
};

struct TrainOptions {
  FeatureOptions features;
  ClassifierOptions classifier;
  // A (label, view) cell is ambiguous when more than this fraction of its
  // samples (at least 3 checked) have their nearest other sample in another
  // letter.
  double ambiguous_fraction = 0.35;
  // The unfamiliar threshold: this multiple of the 95th percentile of the
  // training samples' distances to their nearest other sample.
  double familiar_factor = 2.0;
  int threads = 0;  // feature extraction (0: one per core)
  // A database of more samples than this (and than the projection's sample,
  // with project_dims > 0) streams (issue #17): the PCA is fitted on an
  // evenly spread sample of it first, and every feature is projected as it
  // is read, so only projected features are held. Smaller ones are held raw
  // (ModelBuilder::features()) and trained on as before, so that the figures
  // measured on them stay as they were (their PCA is fitted on all samples,
  // photos included). 0: every database larger than the projection's sample.
  long stream_above = 100000;
  // Networks on the silhouettes (none by default); they need the exact
  // nearest neighbour and a database that is held, not streamed.
  SilhouetteNetOptions nets;
  void Check() const;
};

// Collects features and records, then trains.
class ModelBuilder {
 public:
  explicit ModelBuilder(const TrainOptions& options);
  // The label's index, added if new.
  int LabelIndex(const std::string& name);
  // False (and nothing added) if the mask holds no hand.
  bool Add(const Image8& grey, const Image8& mask, SampleRecord record);
  // Adds many at once on several threads: `make(i, &grey, &mask, &record)`
  // fills sample i, or returns false to skip it.
  using SampleMaker =
      std::function<bool(long i, Image8* grey, Image8* mask, SampleRecord* record)>;
  long AddMany(long count, const SampleMaker& make,
               const std::function<void(long done)>& progress = nullptr);
  long size() const { return long(records_.size()); }
  const std::vector<SampleRecord>& records() const { return records_; }
  // Raw features, or projected ones once FitProjection was called.
  const std::vector<std::vector<float>>& features() const { return features_; }
  // From now on (and for the features already added) features are held
  // projected; `sample` holds raw features (rows) the PCA is fitted on.
  void FitProjection(const FeatureMatrix& sample);
  bool projected() const { return !projection_.empty(); }
  const FeatureProjection& projection() const { return projection_; }
  const TrainOptions& options() const { return options_; }
  // The raw feature of a sample image (empty if the mask holds no hand), and
  // its region's circle and ellipse in `record`, and its canonical
  // silhouette in `silhouette` if given and the options train networks.
  std::vector<float> RawFeature(const Image8& grey, const Image8& mask,
                                SampleRecord* record,
                                std::vector<uint8_t>* silhouette = nullptr) const;
  const std::vector<std::string>& labels() const { return labels_; }
  // `net_progress(done, total)` counts the networks' training batches.
  TrackModel Finish(Json provenance,
                    const std::function<void(long, long)>& net_progress = nullptr);

 private:
  bool trains_nets() const { return options_.nets.networks > 0; }
  TrainOptions options_;
  std::vector<std::string> labels_;
  std::vector<SampleRecord> records_;
  std::vector<std::vector<float>> features_;
  std::vector<std::vector<uint8_t>> silhouettes_;  // with networks only
  FeatureProjection projection_;
  int raw_dimension_ = 0;
};

// The networks train trains unless told: DefaultNetworkCount(), or none
// where they cannot train (another method than nearest; a database of more
// than stream_above samples) or would not help: a database of fewer than
// kMinDefaultNetworkSamples, where the default four epochs are under 64
// steps of training a network, and such networks, weighted as the default
// temperature weighs trained ones, outvote the nearest neighbour (a
// 120-sample database of three letters: a rendered 5 read as y).
// `database_samples` 0 when there is none.
constexpr long kMinDefaultNetworkSamples = 1000;
int DefaultNetworkCount(const TrainOptions& options, long database_samples);
// Why a database of that size trains no default networks, for a note:
// "N samples, fewer than they need (1000; ...)" or "... more than they
// train on (...)"; empty where the size is not why.
std::string NoDefaultNetworksReason(const TrainOptions& options, long database_samples);

// Adds every sample of a database folder (sleight synth); returns the
// database's manifest as provenance.
Json AddDatabase(const HandRig& rig, const std::string& db_dir, ModelBuilder* builder,
                 const std::function<void(long done, long total)>& progress = nullptr);

// Trains on a database folder alone.
TrackModel TrainFromDatabase(
    const HandRig& rig, const std::string& db_dir, const TrainOptions& options,
    const std::function<void(long done, long total)>& progress = nullptr);

// One still image's nearest training sample (what `sleight classify` prints).
struct ImageMatch {
  bool found = false;  // a hand in the image; if not, `no_hand` says why
  std::string no_hand;
  Prediction prediction;  // valid if found
  bool familiar = false;  // within the model's unfamiliar distance
};
// A photo: its hand region by RegionOfPhoto (segmented as `sleight
// classify` does), its feature, the classifier's answer.
ImageMatch ClassifyPhoto(const TrackModel& model, const Image8& rgb);
// A grey image and its hand mask (a database sample's): the region as
// training takes it (RegionFromMask).
ImageMatch ClassifyMasked(const TrackModel& model, const Image8& grey,
                          const Image8& mask);

}  // namespace sleight
