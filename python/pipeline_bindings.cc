// sleight.fit_photo, sleight.train, sleight.Model and sleight.track: the
// library functions behind `sleight fit`, `train`, `classify` and `track`.
#include <pybind11/stl.h>

#include <filesystem>
#include <optional>

#include "eval/fit_pipeline.h"
#include "fit/hand_fitter.h"
#include "fit/photo_fit.h"
#include "models/collision.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "render/camera.h"
#include "render/camera_json.h"
#include "synth/database.h"
#include "track/tracker.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"

namespace sleight::python {
namespace fs = std::filesystem;
namespace {

struct FitArgs {
  std::string photo, out, hand, start;
  FitProfileOptions options;
};

struct FitOutcome {
  FitProfileResult result;
  double other_iou = -1;  // the other hand's, with hand="auto"
};

// What `sleight fit PHOTO --out DIR` does, from the checks to the files
// (profile.json, texture.png, overlay.png, mask.png), without the GIL.
FitOutcome FitAndWrite(FitArgs a) {
  std::optional<HandRig> rig;
  if (a.hand != "auto")
    rig = LoadDefaultRig(SideFromString(a.hand, "fit_photo: hand (or 'auto')"));
  FitPipelineOptions o;
  o.photo = a.photo;
  o.out = a.out;
  o.rig = rig ? &*rig : nullptr;
  o.profile = a.options;
  FitPipelineSummary s = RunFitPipeline(o);
  FitOutcome outcome;
  outcome.result = std::move(s.result);
  if (!rig) outcome.other_iou = s.other_iou;
  return outcome;
}

// The summary `sleight fit --report` writes, plus the hand, shape and pose.
py::dict FitSummaryDict(const FitArgs& a, const FitOutcome& outcome) {
  const FitProfileResult& r = outcome.result;
  const FitSummary& s = r.fit.summary;
  py::dict d;
  d["photo"] = a.photo;
  d["profile"] = a.out;
  d["hand"] = SideName(r.profile.hand);
  d["iou"] = s.photo_iou;
  d["iou_at_fit_resolution"] = s.final_iou;
  d["initial_iou"] = s.initial_iou;
  d["evaluations"] = s.evaluations;
  d["seconds"] = s.seconds;
  d["termination"] = s.termination;
  d["initial_cost"] = s.initial_cost;
  d["final_cost"] = s.final_cost;
  d["stages"] = s.stages;
  d["texture_coverage"] = r.profile.texture_coverage;
  d["warnings"] = r.warnings;
  d["shape"] = ShapeToDict(r.profile.shape);
  d["pose"] = PoseToDict(r.profile.fitted_pose);
  if (a.hand == "auto") d["other_iou"] = outcome.other_iou;
  return d;
}

const Model& ModelArgument(const py::handle& value, const std::string& what,
                           Model* storage) {
  if (py::isinstance<Model>(value)) return value.cast<const Model&>();
  storage->path = PathFromPython(value, what + " (a sleight.Model or a model file)");
  py::gil_scoped_release release;
  storage->model = TrackModel::Read(storage->path);
  return *storage;
}

// The image Model.classify was given, classified.
ImageMatch Classify(const TrackModel& model, const py::handle& image,
                    const py::handle& mask) {
  if (py::isinstance<py::str>(image) || py::hasattr(image, "__fspath__")) {
    if (!mask.is_none())
      throw py::type_error(
          "Model.classify: mask: give it with a grey (H, W) array, not a path");
    const std::string path = PathFromPython(image, "Model.classify: image");
    py::gil_scoped_release release;
    return ClassifyPhoto(model, ReadImage8(path, 3));
  }
  if (mask.is_none()) {
    if (IsArray(image) && py::reinterpret_borrow<py::array>(image).ndim() == 2)
      throw py::value_error(
          "Model.classify: image: a grey (H, W) array needs its hand mask (mask=, (H, W) "
          "uint8); "
          "a photo is (H, W, 3)");
    const Image8 rgb = ImageFromArray(image, "Model.classify: image (a photo)", 3);
    py::gil_scoped_release release;
    return ClassifyPhoto(model, rgb);
  }
  const Image8 grey =
      ImageFromArray(image, "Model.classify: image (grey, with a mask)", 1);
  const Image8 hand = ImageFromArray(mask, "Model.classify: mask", 1);
  if (hand.width != grey.width || hand.height != grey.height)
    throw py::value_error("Model.classify: mask: shape (" + std::to_string(hand.height) +
                          ", " + std::to_string(hand.width) +
                          ") differs from the image's (" + std::to_string(grey.height) +
                          ", " + std::to_string(grey.width) + ")");
  py::gil_scoped_release release;
  return ClassifyMasked(model, grey, hand);
}

py::dict MatchToDict(const TrackModel& model, const ImageMatch& match) {
  py::dict d;
  d["found"] = match.found;
  if (!match.found) {
    d["letter"] = py::none();
    d["reason"] = match.no_hand;
    return d;
  }
  const Prediction& p = match.prediction;
  const SampleRecord& s = model.samples[p.sample];
  d["letter"] = model.labels[p.label];
  d["label"] = p.label;
  d["familiar"] = match.familiar;
  d["distance"] = p.distance;
  d["residual"] = p.residual;
  d["sample"] = p.sample;
  d["view"] = s.view;
  d["yaw_deg"] = s.pose_in_camera.yaw_deg;
  return d;
}

// `sleight train DB --out MODEL`: the rig is the database's hand.
TrackModel TrainAndWrite(const std::string& db, const std::string& out,
                         const TrainOptions& options) {
  options.Check();
  CheckWritable(out);
  const DatabaseReader reader(db);
  const std::string hand = HandOfGenerator(reader.manifest().generator);
  const HandRig rig = LoadDefaultRig(hand.empty() ? Side::kRight : ParseSide(hand));
  TrackModel model = TrainFromDatabase(rig, db, options);
  model.Write(out);
  return model;
}

// The checks `sleight track` makes of a profile and model together: the
// profile's hand is the one tracked, and a model rendered for the other is refused.
void CheckSameHand(const UserProfile& profile, const Model& model,
                   const std::string& profile_name) {
  const std::string profile_hand = SideName(profile.hand);
  const Json& provenance = model.model.provenance;
  const std::string model_hand =
      provenance.is_object() && provenance.contains("generator")
          ? HandOfGenerator(provenance["generator"])
          : "";
  if (!model_hand.empty() && model_hand != profile_hand)
    throw OptionError("--model " + model.path + " was trained on a " + model_hand +
                      " hand's database, but --profile " + profile_name + " is a " +
                      profile_hand + " hand");
}

// track.json's layout (WriteTrack), every frame with its pose also as the
// 26 named parameters ("params").
py::dict TrackToDict(const Track& track) {
  Json frames = Json::array();
  for (const TrackFrame& f : track.frames) {
    Json frame = TrackFrameToJson(f);
    Json params = Json::object();
    const auto v = f.pose.ToVector();
    for (int i = 0; i < HandPose::kNumParams; ++i) params[HandPose::ParamName(i)] = v[i];
    frame["params"] = params;
    frames.push_back(frame);
  }
  const Json j{{"fps", track.fps},
               {"width", track.width},
               {"height", track.height},
               {"hand", SideName(track.hand)},
               {"labels", track.labels},
               {"vertical_fov_deg", track.vertical_fov_deg},
               {"camera", VideoCameraToJson(track.camera, track.vertical_fov_deg)},
               {"landmark_names", LandmarkNamesJson()},
               {"provenance", track.provenance},
               {"frames", frames}};
  return JsonToPython(j);
}

// sleight.fit_photo.
void BindFitPhoto(py::module_& m) {
  m.def(
      "fit_photo",
      [](const py::object& photo, const py::object& out, const std::string& hand,
         const std::string& start, unsigned seed, int restarts, int max_evaluations,
         double fov, double distance, int texture_size) {
        FitArgs a;
        a.photo = PathFromPython(photo, "fit_photo: photo");
        a.out = PathFromPython(out, "fit_photo: out");
        a.hand = hand;
        if (hand != "auto") SideFromString(hand, "fit_photo: hand (or 'auto')");
        a.options.start = start;
        a.options.fit.seed = seed;
        a.options.fit.restarts = restarts;
        a.options.fit.max_evaluations = max_evaluations;
        a.options.fit.camera.vertical_fov_deg = fov;
        a.options.fit.camera.distance_m = distance;
        a.options.texture.size = texture_size;
        FitOutcome outcome;
        RenamingFields({{"vertical_fov_deg", "fov"},
                        {"distance_m", "distance"},
                        {"size", "texture_size"}},
                       [&] {
                         py::gil_scoped_release release;
                         outcome = FitAndWrite(a);
                       });
        py::dict summary = FitSummaryDict(a, outcome);
        Profile p{a.out, outcome.result.profile};
        summary["profile"] = py::cast(std::move(p));
        return summary;
      },
      py::arg("photo"), py::arg("out"), py::kw_only(), py::arg("hand") = "right",
      py::arg("start") = "5", py::arg("seed") = 1,
      py::arg("restarts") = FitOptions{}.restarts,
      py::arg("max_evaluations") = FitOptions{}.max_evaluations,
      py::arg("fov") = kDefaultVerticalFovDeg,
      py::arg("distance") = kDefaultCameraDistanceM,
      py::arg("texture_size") = TextureOptions{}.size,
      R"(Fits the hand model to a photo of the open hand (a path) and writes the profile folder `out`
(profile.json, texture.png, overlay.png, mask.png), as `sleight fit` does: each file atomically,
nothing written if the fit fails. hand: 'right', 'left' or 'auto' (fits both, keeps the better).

Returns the summary `sleight fit --report` writes (iou, evaluations, seconds, termination,
stages, texture_coverage, warnings ...) plus hand, shape, pose and profile (a sleight.Profile).)");
}

// sleight.Model: a model file, and its classifier on still images.
void BindModel(py::module_& m) {
  py::class_<Model>(m, "Model",
                    "Model(path): a tracker's model file (sleight train, sleight.train).")
      .def(py::init([](const py::object& path) {
             Model model;
             model.path = PathFromPython(path, "Model: path");
             py::gil_scoped_release release;
             model.model = TrackModel::Read(model.path);
             return model;
           }),
           py::arg("path"))
      .def_readonly("path", &Model::path)
      .def_property_readonly("labels", [](const Model& m) { return m.model.labels; })
      .def(
          "__len__", [](const Model& m) { return m.model.samples.size(); },
          "The training samples.")
      .def_property_readonly(
          "familiar_distance", [](const Model& m) { return m.model.familiar_distance; },
          "Matches farther than this are unfamiliar.")
      .def_property_readonly(
          "provenance", [](const Model& m) { return JsonToPython(m.model.provenance); })
      .def(
          "classify",
          [](const Model& m, const py::object& image, const py::object& mask) {
            return MatchToDict(m.model, Classify(m.model, image, mask));
          },
          py::arg("image"), py::arg("mask") = py::none(),
          R"(The nearest training sample to one still image, as `sleight classify` gives it.

image: a photo's path, or an (H, W, 3) uint8 RGB photo (segmented by skin colour, as
`sleight classify` does), or an (H, W) uint8 grey image with mask= its (H, W) uint8 hand mask
(a database sample: taken as training takes it). Returns a dict: found, letter, label,
familiar, distance, residual, sample, view, yaw_deg; without a hand found is False, letter None
and reason says why.)")
      .def("__repr__", [](const Model& m) {
        return "sleight.Model('" + m.path + "', " +
               std::to_string(m.model.samples.size()) + " samples)";
      });
}

// sleight.train.
void BindTrain(py::module_& m) {
  m.def(
      "train",
      [](const py::object& database, const py::object& out, const std::string& method,
         double familiar_factor, int threads, std::optional<int> networks,
         uint64_t net_seed, int net_epochs, double net_temperature) {
        TrainOptions options;
        options.classifier.method = ParseClassifierMethod(method);
        const std::string db = DatabaseArgument(database, "train: database");
        Model model;
        model.path = PathFromPython(out, "train: out");
        options.familiar_factor = familiar_factor;
        options.threads = threads;
        const long samples = DatabaseReader(db).manifest().samples;
        options.nets.networks =
            networks ? *networks : DefaultNetworkCount(options, samples);
        // The note `sleight train` prints, as a Python warning.
        const std::string reason = NoDefaultNetworksReason(options, samples);
        if (!networks && DefaultNetworkCount() > 0 && !reason.empty())
          py::module_::import("warnings")
              .attr("warn")("train: no silhouette networks: " + db + " has " + reason);
        options.nets.seed = net_seed;
        options.nets.epochs = net_epochs;
        options.nets.temperature = net_temperature;
        options.Check();  // OptionError naming the field, before any work
        py::gil_scoped_release release;
        model.model = TrainAndWrite(db, model.path, options);
        return model;
      },
      py::arg("database"), py::arg("out"), py::kw_only(),
      py::arg("method") = ClassifierMethodName(ClassifierOptions{}.method),
      py::arg("familiar_factor") = TrainOptions{}.familiar_factor, py::arg("threads") = 0,
      py::arg("networks") = py::none(), py::arg("net_seed") = SilhouetteNetOptions{}.seed,
      py::arg("net_epochs") = SilhouetteNetOptions{}.epochs,
      py::arg("net_temperature") = SilhouetteNetOptions{}.temperature,
      R"(Trains the tracker's model on a database (a sleight.Database or its folder) and writes it to
`out` atomically, as `sleight train DB --out MODEL` does (the default features; method 'nearest'
or 'tree'; `networks` silhouette networks beside the nearest neighbour, as `--networks`, seeds
net_seed onward; None: train's default, 5 with libtorch and the nearest method on a database of
1,000 to 100,000 samples), trained net_epochs passes over the database (--net-epochs) and scored
at net_temperature (--net-temperature). Returns the sleight.Model.)");
}

// `sleight track VIDEO --profile P --model M [--out OUT]` with the provenance given.
Track TrackAndWrite(const std::string& video, const UserProfile& user, const Model& m,
                    const TrackerOptions& options, const Json& provenance,
                    const std::string& out) {
  const HandRig rig = LoadDefaultRig(user.hand);
  const CollisionChecker checker(rig, user.shape);
  const Tracker tracker(m.model, PoseLibrary::Builtin(), checker, user.skin, options);
  Track track = TrackVideoFile(tracker, video);
  track.provenance = provenance;
  if (!out.empty()) WriteTrack(out, track);
  return track;
}

// sleight.track's keywords: TrackerOptions', the video, profile, model and out.
py::dict TrackKeywords(const py::object& video, const py::object& profile,
                       const py::object& model, int window, int f_min, double smoothing,
                       double familiar_scale, double fov,
                       const std::string& configuration, bool faces, int face_interval,
                       int candidates, double forearm_cut, int background_spread,
                       bool refine, std::optional<bool> mirror, const py::object& out) {
  const std::string video_path = PathFromPython(video, "track: video");
  const std::string profile_name = py::isinstance<Profile>(profile)
                                       ? profile.cast<const Profile&>().path
                                       : PathFromPython(profile, "track: profile");
  const std::string out_path = out.is_none() ? "" : PathFromPython(out, "track: out");
  TrackerOptions options;
  options.majority_window = window;
  options.f_min = f_min;
  options.smoothing = smoothing;
  options.familiar_scale = familiar_scale;
  options.vertical_fov_deg = fov;
  options.configuration = ParseFingerConfiguration(configuration);
  options.erase_faces = faces;
  options.face_interval = face_interval;
  options.candidates = candidates;
  options.regions.forearm_cut_radii = forearm_cut;
  options.regions.background_spread = background_spread;
  options.refine.enabled = refine;
  options.mirror_views = mirror;
  RenamingFields({{"majority_window", "window"},
                  {"vertical_fov_deg", "fov"},
                  {"forearm_cut_radii", "forearm_cut"}},
                 [&] { options.Check(); });
  if (!out_path.empty()) CheckWritable(out_path);
  const UserProfile user = ProfileArgument(profile, "track: profile");
  Model storage;
  const Model& m = ModelArgument(model, "track: model", &storage);
  CheckSameHand(user, m, profile_name);
  const Json provenance = {{"video", video_path},
                           {"profile", profile_name},
                           {"model", m.path},
                           {"hand", SideName(user.hand)},
                           {"options",
                            {{"window", window},
                             {"f_min", f_min},
                             {"smoothing", smoothing},
                             {"configuration", configuration},
                             {"faces", faces},
                             {"face_interval", face_interval},
                             {"candidates", candidates},
                             {"forearm_cut", forearm_cut},
                             {"background_spread", background_spread},
                             {"mirror", MirrorsViews(options, false)},
                             {"stream", false},
                             {"refine", refine}}}};
  Track track;
  {
    py::gil_scoped_release release;
    track = TrackAndWrite(video_path, user, m, options, provenance, out_path);
  }
  return TrackToDict(track);
}

// sleight.track.
void BindTrack(py::module_& m) {
  m.def(
      "track", &TrackKeywords, py::arg("video"), py::arg("profile"), py::arg("model"),
      py::kw_only(), py::arg("window") = TrackerOptions{}.majority_window,
      py::arg("f_min") = TrackerOptions{}.f_min,
      py::arg("smoothing") = TrackerOptions{}.smoothing,
      py::arg("familiar_scale") = TrackerOptions{}.familiar_scale,
      py::arg("fov") = TrackerOptions{}.vertical_fov_deg,
      py::arg("configuration") = FingerConfigurationName(TrackerOptions{}.configuration),
      py::arg("faces") = TrackerOptions{}.erase_faces,
      py::arg("face_interval") = TrackerOptions{}.face_interval,
      py::arg("candidates") = TrackerOptions{}.candidates,
      py::arg("forearm_cut") = RegionOptions{}.forearm_cut_radii,
      py::arg("background_spread") = RegionOptions{}.background_spread,
      py::arg("refine") = false, py::arg("mirror") = py::none(),
      py::arg("out") = py::none(),
      R"(Tracks the hand through a video (a file, an image sequence, a camera, a URL), as
`sleight track VIDEO --profile P --model M` does; with out= also writes track.json there.
refine=True refines each frame's pose against its silhouette (track --refine);
forearm_cut and background_spread are track's --forearm-cut and --background-spread;
mirror=True matches each region mirrored too, for the back of the hand (track --mirror);
None, the default, does so unless refine decides the side over a window (MirrorsViews).

profile: a sleight.Profile or folder (its skin colour, shape and hand); model: a sleight.Model
or file (trained for the same hand). Returns track.json's content as a dict: fps, width,
height, hand, labels, vertical_fov_deg, camera (intrinsics fx, fy, cx, cy and the 4x4
cam_from_world, the identity), landmark_names, provenance and frames, a list with one
dict per frame (index, found, raw, letter, familiar, distance, circle, pose, confidence,
landmarks_px, landmarks_m, and params: the pose's 26 named parameters).)");
}

}  // namespace

void BindPipeline(py::module_& m) {
  BindFitPhoto(m);
  BindModel(m);
  BindTrain(m);
  BindTrack(m);
}

}  // namespace sleight::python
