#include "cli/track_options.h"

namespace sleight::cli {

TrainOptions ModelOptions::Defaults() { return TrainOptions{}; }

TrainOptions ModelOptions::Paper() {
  TrainOptions o;
  o.features = FeatureOptions::Paper();
  o.classifier = ClassifierOptions::Paper();  // the tree, 16 dimensions, threshold 0.1
  return o;
}

void ModelOptions::AddTo(CLI::App& app) {
  ClassifierOptions& c = train.classifier;
  FeatureOptions& f = train.features;
  app.add_flag("--paper", paper, "The paper's configuration: grey rings only, the VQPCA tree (section 4, 5)");
  app.add_option("--features", channels, "Feature channels, e.g. grey+silhouette+orientation");
  app.add_option("--orientation-weight", f.orientation_weight, "Weight of the orientation values")->capture_default_str();
  app.add_option("--detail-scale", f.detail_scale, "Detail channel: local mean's sigma / circum-radius")->capture_default_str();
  app.add_option("--grid-size", f.grid_size, "Grid channel: cells per side")->capture_default_str();
  app.add_option("--grid-weight", f.grid_weight, "Grid channel: weight")->capture_default_str();
  app.add_option("--method", c.method, "Classifier: tree (VQPCA) or nearest (exact)")->capture_default_str();
  app.add_option("--project", c.project_dims, "Global PCA to this many dimensions first (0: none)")->capture_default_str();
  app.add_option("--subspace-dims", c.subspace_dims, "Dimensions of each tree node's PCA")->capture_default_str();
  app.add_option("--residual-threshold", c.residual_threshold, "Stop splitting below this residual")->capture_default_str();
  app.add_option("--soft-threshold", c.soft_threshold, "Softened tree: both children below this (0: hard)")->capture_default_str();
  app.add_flag("--centre-subspaces", c.centre_subspaces, "Centre each node's subspace on its members");
  app.add_option("--search-leaves", c.search_leaves, "Leaves visited per query")->capture_default_str();
  app.add_option("--neighbours", c.neighbours, "k of the nearest-neighbour vote")->capture_default_str();
  app.add_option("--familiar-factor", train.familiar_factor,
                 "Unfamiliar beyond this multiple of the database's 95th-percentile match distance")
      ->capture_default_str();
}

TrainOptions ModelOptions::Resolve() const {
  TrainOptions o = train;
  if (paper) {
    const TrainOptions p = Paper();
    o.features.channels = p.features.channels;
    o.features.normalise_channels = false;
    o.classifier.method = p.classifier.method;
    o.classifier.project_dims = p.classifier.project_dims;
  }
  if (!channels.empty()) o.features.channels = FeatureOptions::ParseChannels(channels);
  o.Check();
  return o;
}

}  // namespace sleight::cli
