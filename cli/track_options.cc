#include "cli/track_options.h"

#include <cstdio>

#include "util/error.h"
#include "util/strings.h"

namespace sleight::cli {

TrainOptions ModelOptions::Defaults() {
  TrainOptions o;
  o.nets.networks = DefaultNetworkCount();
  return o;
}

TrainOptions ModelOptions::Paper() {
  TrainOptions o;
  o.features = FeatureOptions::Paper();
  o.classifier = ClassifierOptions::Paper();  // the tree, 16 dimensions, threshold 0.1
  return o;
}

void ModelOptions::AddTo(CLI::App& app) {
  ClassifierOptions& c = train.classifier;
  FeatureOptions& f = train.features;
  app.add_flag(
      "--paper", paper,
      "The paper's configuration: grey rings only, the VQPCA tree (section 4, 5)");
  app.add_option("--features", channels,
                 "Feature channels, e.g. grey+silhouette+orientation");
  app.add_option("--orientation-weight", f.orientation_weight,
                 "Weight of the orientation values")
      ->capture_default_str();
  app.add_option("--detail-scale", f.detail_scale,
                 "Detail channel: local mean's sigma / circum-radius")
      ->capture_default_str();
  app.add_option("--grid-size", f.grid_size, "Grid channel: cells per side")
      ->capture_default_str();
  app.add_option("--grid-weight", f.grid_weight, "Grid channel: weight")
      ->capture_default_str();
  app.add_option("--method", method,
                 "Classifier: tree (VQPCA), nearest (exact) or hnsw (approximate, for "
                 "large databases)")
      ->capture_default_str();
  app.add_option("--hnsw-links", c.hnsw_links, "hnsw: links per node")
      ->capture_default_str();
  app.add_option("--hnsw-build-candidates", c.hnsw_build_candidates,
                 "hnsw: candidate list while building")
      ->capture_default_str();
  app.add_option("--hnsw-search-candidates", c.hnsw_search_candidates,
                 "hnsw: candidate list while searching (more: slower, closer to exact)")
      ->capture_default_str();
  app.add_option("--project", c.project_dims,
                 "Global PCA to this many dimensions first (0: none)")
      ->capture_default_str();
  app.add_option("--subspace-dims", c.subspace_dims, "Dimensions of each tree node's PCA")
      ->capture_default_str();
  app.add_option("--residual-threshold", c.residual_threshold,
                 "Stop splitting below this residual")
      ->capture_default_str();
  app.add_option("--soft-threshold", c.soft_threshold,
                 "Softened tree: both children below this (0: hard)")
      ->capture_default_str();
  app.add_flag("--centre-subspaces", c.centre_subspaces,
               "Centre each node's subspace on its members");
  app.add_option("--search-leaves", c.search_leaves, "Leaves visited per query")
      ->capture_default_str();
  app.add_option("--neighbours", c.neighbours, "k of the nearest-neighbour vote")
      ->capture_default_str();
  app.add_option("--familiar-factor", train.familiar_factor,
                 "Unfamiliar beyond this multiple of the database's 95th-percentile "
                 "match distance")
      ->capture_default_str();
  AddNetworksTo(app);
}

void ModelOptions::AddNetworksTo(CLI::App& app) {
  AddNetworkOptions(app, &train.nets);
  networks_flag_ = app.get_option("--networks");
  epochs_flag_ = app.get_option("--net-epochs");
  temperature_flag_ = app.get_option("--net-temperature");
}

void ModelOptions::UsePhotosAloneDefaults(TrainOptions* options) const {
  if (epochs_flag_ == nullptr || epochs_flag_->count() == 0)
    options->nets.epochs = SilhouetteNetOptions::kPhotosAloneEpochs;
  if (temperature_flag_ == nullptr || temperature_flag_->count() == 0)
    options->nets.temperature = SilhouetteNetOptions::kPhotosAloneTemperature;
}

void AddNetworkOptions(CLI::App& app, SilhouetteNetOptions* options) {
  SilhouetteNetOptions& n = *options;
  app.add_option("--networks", n.networks,
                 "Silhouette networks trained beside the nearest neighbour (libtorch; "
                 "0: none)")
      ->capture_default_str();
  app.add_option("--net-epochs", n.epochs, "Networks: passes over the database")
      ->capture_default_str();
  app.add_option("--net-width", n.width, "Networks: channels of the first layer")
      ->capture_default_str();
  app.add_option("--net-temperature", n.temperature,
                 "Networks: weight of their log-probability against the distance ratio "
                 "(on photos alone 0.5 unless given)")
      ->capture_default_str();
  app.add_option("--net-seed", n.seed, "Networks: seed of the first (then +1, +2, ...)")
      ->capture_default_str()
      ->check(SeedCheck());
  app.add_option("--net-threads", n.threads,
                 "Networks: libtorch's threads (0: one per core; more spin beside other "
                 "work)")
      ->capture_default_str();
}

const FlagOfField& ModelOptions::Flags() {
  static const FlagOfField flags{{"project_dims", "--project"},
                                 {"channels", "--features"},
                                 {"epochs", "--net-epochs"},
                                 {"width", "--net-width"},
                                 {"temperature", "--net-temperature"},
                                 // the one typed of the two
                                 {"threads", "--threads"},
                                 {"threads", "--net-threads"}};
  return flags;
}

TrainOptions ModelOptions::Resolve() const {
  TrainOptions o = train;
  o.classifier.method = ParseClassifierMethod(method);
  if (paper) {
    const TrainOptions p = Paper();
    o.features.channels = p.features.channels;
    o.features.normalise_channels = false;
    o.classifier.method = p.classifier.method;
    o.classifier.project_dims = p.classifier.project_dims;
  }
  if (!channels.empty()) o.features.channels = FeatureOptions::ParseChannels(channels);
  if (!NetworksGiven()) o.nets.networks = DefaultNetworkCount(o, 0);
  o.Check();
  return o;
}

void DatabaseOptions::AddTo(CLI::App& app) {
  SynthOptions& o = synth;
  app.add_option("--per-view", o.per_view, "Perturbations per letter and view")
      ->capture_default_str();
  app.add_option("--views", o.views, "Yaw angles over +- --yaw-range")
      ->capture_default_str();
  app.add_option("--yaw-range", o.yaw_range_deg, "Degrees either side of the front")
      ->capture_default_str();
  app.add_option("--pitches", pitches,
                 "Comma-separated camera pitches (a yaw x pitch grid)")
      ->capture_default_str();
  app.add_option("--letters", letters,
                 "Comma-separated library entries, or a named set: letters (the default, "
                 "the 24 letters) or motion");
  app.add_option("--library", library_path,
                 "A pose library file to add to the built-in one");
  app.add_option("--forms", forms_path,
                 "Letter forms (sleight letters fit): each LETTER~FORM of a rendered "
                 "letter is rendered too, labelled LETTER");
  app.add_option("--size", o.size, "Image width and height")->capture_default_str();
  app.add_option("--seed", o.seed, "Seed of every random choice")
      ->capture_default_str()
      ->check(SeedCheck());
  app.add_flag("--back", o.back_views,
               "Every view also from behind (yaw + 180): the back of the hand");
  app.add_flag("!--no-builtin-forms", o.builtin_forms,
               "Render the library's letters alone, without the built-in letter forms "
               "(a third signer's, models/poses/forms-handy.json)");
  app.add_flag("--segment", o.segment,
               "Segmentation in the loop: colour over random backgrounds, masks by the "
               "profile's skin model");
  AddPerturbationOptions(app, &o.perturbation);
}

void AddPerturbationOptions(CLI::App& app, PerturbationOptions* perturbation) {
  PerturbationOptions& p = *perturbation;
  app.add_option("--group-sigma", p.group_sigma_deg,
                 "Flexion shared by fingers that curl alike, degrees")
      ->capture_default_str();
  app.add_option("--joint-sigma", p.joint_sigma_deg,
                 "Independent flexion per joint, degrees")
      ->capture_default_str();
  app.add_option("--spread-sigma", p.spread_sigma_deg,
                 "Abduction shared by all fingers, degrees")
      ->capture_default_str();
  app.add_option("--thumb-sigma", p.thumb_sigma_deg, "Per thumb DoF, degrees")
      ->capture_default_str();
  app.add_option("--shape-sigma", p.shape_sigma, "Per shape multiplier, relative")
      ->capture_default_str();
  app.add_option("--light-angle", p.light_angle_deg, "Light direction jitter, degrees")
      ->capture_default_str();
  app.add_option("--skin-jitter", p.skin_jitter, "Skin tone jitter per channel, relative")
      ->capture_default_str();
  app.add_option("--noise", p.noise_sigma_max,
                 "Camera noise up to this sigma, grey levels")
      ->capture_default_str();
  app.add_option("--defocus", p.defocus_sigma_max,
                 "Defocus blur up to this sigma, pixels")
      ->capture_default_str();
  app.add_option("--motion-blur", p.motion_blur_max_px,
                 "Motion blur up to this length, pixels")
      ->capture_default_str();
  app.add_option("--roll", p.roll_deg, "In-plane rotation within +- degrees")
      ->capture_default_str();
  app.add_option("--scale-jitter", p.scale_jitter, "Camera distance jitter, relative")
      ->capture_default_str();
}

SynthOptions DatabaseOptions::Resolve() const {
  SynthOptions o = synth;
  o.pitches_deg = ParseNumberList(pitches, "--pitches");
  if (!letters.empty()) o.letters = ConfigurationSet(letters);
  if (!forms_path.empty())
    o.letters = WithForms(o.letters.empty() ? StaticLetters() : o.letters,
                          PoseLibrary::Read(forms_path));
  o.Check();
  return o;
}

const FlagOfField& DatabaseOptions::Flags() {
  static const FlagOfField flags{{"yaw_range_deg", "--yaw-range"},
                                 {"pitches_deg", "--pitches"},
                                 {"chunk_size", "--chunk-size"},
                                 {"perturbation.group_sigma_deg", "--group-sigma"},
                                 {"perturbation.joint_sigma_deg", "--joint-sigma"},
                                 {"perturbation.spread_sigma_deg", "--spread-sigma"},
                                 {"perturbation.thumb_sigma_deg", "--thumb-sigma"},
                                 {"perturbation.shape_sigma", "--shape-sigma"},
                                 {"perturbation.light_angle_deg", "--light-angle"},
                                 {"perturbation.skin_jitter", "--skin-jitter"},
                                 {"perturbation.noise_sigma_max", "--noise"},
                                 {"perturbation.defocus_sigma_max", "--defocus"},
                                 {"perturbation.motion_blur_max_px", "--motion-blur"},
                                 {"perturbation.roll_deg", "--roll"},
                                 {"perturbation.scale_jitter", "--scale-jitter"}};
  return flags;
}

PoseLibrary DatabaseOptions::Library() const {
  PoseLibrary library = LoadPoseLibrary(library_path);
  if (!forms_path.empty()) {
    const PoseLibrary forms = PoseLibrary::Read(forms_path);
    CheckForms(forms, forms_path);
    library.Merge(forms);
  }
  if (!letters.empty())
    for (const std::string& l : ConfigurationSet(letters))
      if (!library.Has(l))
        throw OptionError("--letters: the pose library has no entry '" + l + "'");
  return library;
}

namespace {

// What refinement does (track/refine.h), where it is on.
void AddRefinementOptions(CLI::App& app, RefineOptions* refine) {
  // Palm or back, decided by refinement from both sides.
  app.add_flag("!--no-side", refine->decide_side,
               "With refinement: do not refine each frame also turned to show its other "
               "side (palm "
               "or back) and keep the better silhouette (half the refinement's time)");
  app.add_option(
         "--side-margin", refine->side_margin,
         "The turned side is kept where its silhouette cost is lower by more than this")
      ->capture_default_str();
  app.add_option("--side-window", refine->side_window,
                 "Frames the two sides' cost difference is averaged over")
      ->capture_default_str();
  app.add_option("--neighbour-passes", refine->neighbour_passes,
                 "With refinement: passes refining each frame again from its neighbours' "
                 "refined poses, keeping the best silhouette (0: none)")
      ->capture_default_str();
  app.add_option("--refine-alternates", refine->alternates,
                 "With refinement: each frame refined also from the fingers of this many "
                 "other configurations, those whose nearest views lie next nearest its "
                 "region, keeping the best silhouette (0: the tracked pose alone)")
      ->capture_default_str();
  app.add_option(
         "--keypoint-window", refine->keypoint_window,
         "With refinement: each frame's 21 keypoints are the median of the refined "
         "ones over this many frames around it (odd; 1: none; the pose is not "
         "changed)")
      ->capture_default_str();
  app.add_option("--refine-prior-weight", refine->prior_weight,
                 "With refinement: the pull toward the tracked pose (per 30 degrees, "
                 "mean of the squares) against the silhouette cost")
      ->capture_default_str();
  app.add_option("--shading-weight", refine->shading_weight,
                 "The side decision also weighs how much better the frame's luminance "
                 "correlates with "
                 "the hand rendered on one side than the other (0: the silhouette alone)")
      ->capture_default_str();
}

}  // namespace

void AddHandChoiceOptions(CLI::App& app, TrackerOptions* options) {
  app.add_option("--forearm-cut", options->regions.forearm_cut_radii,
                 "A region entering across the border is cut this many palm radii beyond "
                 "the palm (0: never)")
      ->capture_default_str();
  app.add_option(
         "--background-spread", options->regions.background_spread,
         "The profile photo's background colours also reject this many brightness "
         "bins (16 grey levels) either side of their own (a video's exposure "
         "drifts)")
      ->capture_default_str();
  app.add_flag(
      "!--no-faces", options->erase_faces,
      "Do not look for faces (OpenCV's cascade) to keep their skin out of the hand");
  app.add_option("--face-interval", options->face_interval,
                 "Look for faces every this many frames")
      ->capture_default_str();
  app.add_option(
         "--candidates", options->candidates,
         "Skin regions per frame that may be the hand (1: the largest, as before)")
      ->capture_default_str();
  auto* mirror = app.add_flag_callback(
      "--mirror", [options] { options->mirror_views = true; },
      "Match each region mirrored as well and keep the nearer: a mirrored match is its "
      "view's other side, the back of the hand from palm views (the default wherever "
      "refinement does not decide the side over a window of frames)");
  app.add_flag_callback(
         "--no-mirror", [options] { options->mirror_views = false; },
         "Match each region only as it is")
      ->excludes(mirror);
  AddRefinementOptions(app, &options->refine);
}

const FlagOfField& DemoFlags() {
  static const FlagOfField flags{{"per_view", "--per-view"},
                                 {"frame", "--frame"},
                                 {"letters", "--letters"},
                                 {"forearm_cut_radii", "--forearm-cut"},
                                 {"background_spread", "--background-spread"},
                                 {"refine.side_margin", "--side-margin"},
                                 {"refine.side_window", "--side-window"},
                                 {"refine.neighbour_passes", "--neighbour-passes"},
                                 {"refine.alternates", "--refine-alternates"},
                                 {"refine.prior_weight", "--refine-prior-weight"},
                                 {"refine.keypoint_window", "--keypoint-window"},
                                 {"refine.shading_weight", "--shading-weight"},
                                 {"epochs", "--net-epochs"},
                                 {"width", "--net-width"},
                                 {"temperature", "--net-temperature"},
                                 {"threads", "--threads"},  // the one typed of the two
                                 {"threads", "--net-threads"}};
  return flags;
}

void PrintLine(const std::string& line) { std::printf("%s\n", line.c_str()); }

}  // namespace sleight::cli
