#include "synth/sequence.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <memory>
#include <opencv2/imgproc.hpp>
#include <random>

#include "models/kinematics.h"
#include "models/transitions.h"
#include "render/camera_json.h"
#include "render/renderer.h"
#include "synth/perturbation.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/json_file.h"
#include "util/random.h"
#include "util/strings.h"

namespace sleight {
namespace {

constexpr int kTruthVersion = 1;
// Background colours at least this far from the skin model (squared
// Mahalanobis distance; the segmentation calls skin what is within 9).
constexpr double kMinBackgroundSkinDistance2 = 14;

// A slow, smooth random signal in [-1, 1]: three sines of random phase with
// periods of 2.5-9 s, weights summing to 1 (so the bound holds).
class Drift {
 public:
  explicit Drift(std::mt19937_64& rng) {
    for (int k = 0; k < 3; ++k) {
      period_s_[k] = Uniform(rng, 2.5, 9.0);
      phase_[k] = Uniform(rng, 0, 2 * M_PI);
    }
  }
  double operator()(double t) const {
    double v = 0;
    for (int k = 0; k < 3; ++k)
      v += kWeight[k] * std::sin(2 * M_PI * t / period_s_[k] + phase_[k]);
    return v;
  }

 private:
  static constexpr double kWeight[3] = {0.5, 0.3, 0.2};
  std::array<double, 3> period_s_{}, phase_{};
};

// The drift of everything geometric that is not the hand's configuration.
struct ViewDrift {
  explicit ViewDrift(std::mt19937_64& rng)
      : yaw(rng), roll(rng), x(rng), y(rng), distance(rng) {}
  Drift yaw, roll, x, y, distance;
};

// The palm's centre in the (shaped) hand frame: midway between the wrist and
// the four knuckles. The drift moves this point, not the wrist, so the hand
// stays in view however the letter turns it (g and h point sideways).
glm::dvec3 PalmInHand(const CollisionChecker& checker) {
  const PosedSkeleton rest = PoseSkeleton(checker.rig(), checker.shape(), HandPose{});
  glm::dvec3 knuckles(0.0);
  for (int j : {kIndexProximal, kMiddleProximal, kRingProximal, kPinkyProximal})
    knuckles += rest.joint_in_world(j) / 4.0;
  return 0.5 * (rest.joint_in_world(kWrist) + knuckles);
}

// Each letter's configuration for this occurrence: the library's, perturbed
// with a fraction of the database's finger sigmas.
std::vector<HandPose> LetterConfigurations(const PoseLibrary& library,
                                           const CollisionChecker& checker,
                                           const SequenceOptions& o,
                                           std::mt19937_64& rng) {
  const std::vector<std::string>& names = StaticLetters();
  std::vector<HandPose> letters;
  for (const std::string& name : names) letters.push_back(library.Get(name).pose);
  PerturbationOptions p;
  p.group_sigma_deg *= o.perturbation_scale;
  p.joint_sigma_deg *= o.perturbation_scale;
  p.spread_sigma_deg *= o.perturbation_scale;
  p.thumb_sigma_deg *= o.perturbation_scale;
  std::vector<HandPose> configurations;
  for (char c : o.word) {
    const int index =
        int(std::find(names.begin(), names.end(), std::string(1, c)) - names.begin());
    configurations.push_back(
        o.perturbation_scale > 0
            ? PerturbConfiguration(letters[index], index, letters, checker, p, rng)
            : letters[index]);
  }
  return configurations;
}

// Along the polyline of keys at fraction s of its length in joint angles:
// the fingers move at constant speed, resting nowhere on the way.
HandPose AlongKeys(const std::vector<HandPose>& keys, double s) {
  std::vector<double> length{0.0};
  for (size_t k = 0; k + 1 < keys.size(); ++k)
    length.push_back(length.back() +
                     std::sqrt(ConfigurationDistance2(keys[k], keys[k + 1])));
  if (length.back() < 1e-9) return Interpolate(keys.front(), keys.back(), s);
  const double at = s * length.back();
  size_t k = 0;
  while (k + 2 < keys.size() && length[k + 1] < at) ++k;
  const double span = length[k + 1] - length[k];
  return Interpolate(keys[k], keys[k + 1], span > 0 ? (at - length[k]) / span : 0.0);
}

// The configurations strictly between the holds of a and b.
std::vector<HandPose> TransitionPoses(const PoseLibrary& library,
                                      const CollisionChecker& checker,
                                      const std::string& from, const std::string& to,
                                      const HandPose& a, const HandPose& b, int frames) {
  std::vector<HandPose> keys = PlanTransition(library, checker, from, to).keys;
  // The ends are this occurrence's perturbed letters; a double letter has one key.
  if (keys.size() < 2) keys = {a, b};
  keys.front() = a;
  keys.back() = b;
  std::vector<HandPose> poses;
  for (int i = 0; i < frames; ++i) {
    const double s = double(i + 1) / (frames + 1);
    HandPose pose = AlongKeys(keys, s);
    // Disengagements are finger configurations; the wrist turns straight
    // from one letter's orientation to the next.
    const HandPose wrist = Interpolate(a, b, s);
    pose.yaw_deg = wrist.yaw_deg;
    pose.pitch_deg = wrist.pitch_deg;
    pose.roll_deg = wrist.roll_deg;
    poses.push_back(pose);
  }
  return poses;
}

// The configuration placed in the camera frame at time t: the view drift
// turns the hand about its long axis (yaw) and the viewing axis (roll), and
// moves the palm centre about a point straight ahead.
HandPose Place(HandPose pose, const ViewDrift& drift, double t,
               const glm::dvec3& palm_in_hand, const Intrinsics& k,
               const SequenceOptions& o) {
  pose.yaw_deg += o.yaw_range_deg * drift.yaw(t);
  pose.roll_deg += o.roll_range_deg * drift.roll(t);
  const double distance = o.distance_m * (1 + o.distance_jitter * drift.distance(t));
  const glm::dvec3 palm_in_cam(o.translation_px * drift.x(t) * distance / k.fx,
                               o.translation_px * drift.y(t) * distance / k.fy,
                               -distance);
  pose.translation_m = glm::dvec3(0.0);
  const glm::dmat3 cam_from_hand(WorldFromHand(pose));
  pose.translation_m = palm_in_cam - cam_from_hand * palm_in_hand;
  return pose;
}

glm::dvec3 RgbToYCrCb(const glm::dvec3& rgb) {
  cv::Mat pixel(1, 1, CV_8UC3, cv::Scalar(255 * rgb.r, 255 * rgb.g, 255 * rgb.b)), out;
  cv::cvtColor(pixel, out, cv::COLOR_RGB2YCrCb);
  const cv::Vec3b v = out.at<cv::Vec3b>(0, 0);
  return {v[0], v[1], v[2]};
}

// A plain background: a grey or muted colour of mid brightness (so both the
// lit and the shaded side of the hand stand out) that is not skin-coloured.
glm::dvec3 Background(const SkinColorModel& skin, uint64_t seed) {
  std::mt19937_64 rng(SplitMix64(seed ^ 0xbac6f00dULL));
  for (int attempt = 0; attempt < 100; ++attempt) {
    cv::Mat hsv(
        1, 1, CV_32FC3,
        cv::Scalar(Uniform(rng, 0, 360), Uniform(rng, 0, 0.5), Uniform(rng, 0.2, 0.75)));
    cv::Mat rgb;
    cv::cvtColor(hsv, rgb, cv::COLOR_HSV2RGB);
    const cv::Vec3f c = rgb.at<cv::Vec3f>(0, 0);
    const glm::dvec3 colour(c[0], c[1], c[2]);
    const glm::dvec3 ycrcb = RgbToYCrCb(colour);
    if (skin.Distance2(ycrcb[1], ycrcb[2]) > kMinBackgroundSkinDistance2) return colour;
  }
  return {0.30, 0.38, 0.48};  // slate blue: far from any skin tone
}

void AddNoise(double sigma, uint64_t seed, Image8* rgb) {
  if (sigma <= 0) return;
  cv::Mat image(rgb->height, rgb->width, CV_8UC3, rgb->pixels.data());
  cv::RNG rng(seed);
  cv::Mat noise(image.size(), CV_16SC3), sum;
  rng.fill(noise, cv::RNG::NORMAL, 0, sigma);
  image.convertTo(sum, CV_16SC3);
  sum += noise;
  sum.convertTo(image, CV_8UC3);  // saturates
}

}  // namespace

void SequenceOptions::Check() const {
  auto in = [](double v, double lo, double hi, const char* name) {
    if (!(v >= lo && v <= hi))
      throw OptionError(
          name, "must be in [" + FormatNumber(lo) + ", " + FormatNumber(hi) + "]");
  };
  if (word.empty()) throw OptionError("word", "give at least one letter");
  if (word.size() > 1000) throw OptionError("word", "at most 1000 letters");
  const std::vector<std::string>& letters = StaticLetters();
  for (size_t i = 0; i < word.size(); ++i) {
    const char c = word[i];
    // A multi-byte UTF-8 character is named whole ("ä", not a lone byte).
    size_t length = 1;
    while ((static_cast<unsigned char>(c) & 0xC0) == 0xC0 && i + length < word.size() &&
           (static_cast<unsigned char>(word[i + length]) & 0xC0) == 0x80 && length < 4)
      ++length;
    const std::string letter = word.substr(i, length);
    i += length - 1;
    if (c == 'j' || c == 'z')
      throw OptionError(
          "word", "'" + letter +
                      "' is a moving letter; only the 24 static letters (a-y without "
                      "j) can be signed");
    if (std::find(letters.begin(), letters.end(), letter) == letters.end())
      throw OptionError(
          "word", "'" + letter +
                      "' is not a letter of the pose library (lower-case a-y without j)");
  }
  in(fps, 1, 240, "fps");
  in(hold_frames, 1, 10000, "hold_frames");
  in(transition_frames, 0, 10000, "transition_frames");
  in(lead_frames, 0, 10000, "lead_frames");
  in(width, 16, 4096, "width");
  in(height, 16, 4096, "height");
  in(vertical_fov_deg, 5, 120, "vertical_fov_deg");
  in(yaw_range_deg, 0, 90, "yaw_range_deg");
  in(roll_range_deg, 0, 180, "roll_range_deg");
  in(translation_px, 0, std::min(width, height) / 2.0, "translation_px");
  in(distance_m, 0.1, 10, "distance_m");
  in(distance_jitter, 0, 0.5, "distance_jitter");
  in(noise_sigma, 0, 64, "noise_sigma");
  in(perturbation_scale, 0, 3, "perturbation_scale");
}

std::vector<SequenceFrame> PlanSequence(const PoseLibrary& library,
                                        const CollisionChecker& checker,
                                        const SequenceOptions& options) {
  options.Check();
  std::mt19937_64 rng(options.seed);
  const std::vector<HandPose> letters =
      LetterConfigurations(library, checker, options, rng);
  const ViewDrift drift(rng);
  const glm::dvec3 palm_in_hand = PalmInHand(checker);
  const Intrinsics intrinsics = SequenceCamera(options).intrinsics;

  std::vector<SequenceFrame> frames;
  auto add = [&](const HandPose& configuration, const std::string& label) {
    const int index = int(frames.size());
    frames.push_back({index, label,
                      Place(configuration, drift, index / options.fps, palm_in_hand,
                            intrinsics, options)});
  };
  const size_t n = options.word.size();
  for (size_t i = 0; i < n; ++i) {
    const std::string letter(1, options.word[i]);
    const int hold = options.hold_frames + (i == 0 ? options.lead_frames : 0) +
                     (i + 1 == n ? options.lead_frames : 0);
    for (int f = 0; f < hold; ++f) add(letters[i], letter);
    if (i + 1 == n) break;
    for (const HandPose& pose :
         TransitionPoses(library, checker, letter, std::string(1, options.word[i + 1]),
                         letters[i], letters[i + 1], options.transition_frames))
      add(pose, "");
  }
  return frames;
}

Camera SequenceCamera(const SequenceOptions& options) {
  const Camera camera =
      VideoCamera(options.width, options.height, options.vertical_fov_deg);
  camera.Check();
  return camera;
}

void RenderSequence(const HandRig& rig, const UserProfile& profile,
                    const std::vector<SequenceFrame>& frames,
                    const SequenceOptions& options,
                    const std::function<void(int index, const Image8& rgb)>& sink) {
  options.Check();
  if (rig.side != profile.hand)
    throw OptionError(std::string("sequence: the rig is a ") + SideName(rig.side) +
                      " hand, the profile's a " + SideName(profile.hand) + " hand");
  Renderer renderer(rig);
  RenderRequest request;
  request.shape = profile.shape;
  request.camera = SequenceCamera(options);
  const SkinColorModel& skin = profile.skin;
  request.appearance.skin_rgb =
      glm::dvec3(skin.mean_rgb[0], skin.mean_rgb[1], skin.mean_rgb[2]) / 255.0;
  if (!profile.texture.empty())
    request.appearance.texture = std::make_shared<Image8>(profile.texture);
  request.appearance.background_rgb = Background(skin, options.seed);
  request.outputs = kOutputColor;
  RenderResult result;
  for (const SequenceFrame& frame : frames) {
    request.pose = frame.pose;
    renderer.Render(request, &result);
    AddNoise(options.noise_sigma,
             SplitMix64(options.seed * 0x100000001b3ULL + uint64_t(frame.index)),
             &result.color);
    sink(frame.index, result.color);
  }
}

SequenceTruth MakeSequenceTruth(const SequenceOptions& options,
                                const UserProfile& profile,
                                const std::vector<SequenceFrame>& frames) {
  SequenceTruth truth;
  truth.word = options.word;
  truth.fps = options.fps;
  truth.width = options.width;
  truth.height = options.height;
  truth.vertical_fov_deg = options.vertical_fov_deg;
  truth.hand = profile.hand;
  truth.shape = profile.shape;
  truth.camera = SequenceCamera(options);
  truth.frames = frames;
  return truth;
}

void WriteSequenceTruth(const std::string& path, const SequenceTruth& truth) {
  Json frames = Json::array();
  for (const SequenceFrame& f : truth.frames)
    frames.push_back(
        {{"index", f.index}, {"label", f.label}, {"pose", PoseToJson(f.pose)}});
  WriteJsonFile(path,
                Json{{"format", "sleight-sequence"},
                     {"version", kTruthVersion},
                     {"word", truth.word},
                     {"fps", truth.fps},
                     {"width", truth.width},
                     {"height", truth.height},
                     {"hand", SideName(truth.hand)},
                     {"shape", ShapeToJson(truth.shape)},
                     {"camera", VideoCameraToJson(truth.camera, truth.vertical_fov_deg)},
                     {"frames", frames}});
}

SequenceTruth ReadSequenceTruth(const std::string& path) {
  const Json json = ReadJsonFile(path);
  return SequenceTruthFromJson(JsonView(json, path));
}

SequenceTruth SequenceTruthFromJson(const JsonView& view) {
  view.CheckFormat("sleight-sequence", kTruthVersion);
  SequenceTruth truth;
  truth.word = view.At("word").String();
  truth.fps = view.At("fps").NumberIn(1e-3, 1000);
  truth.width = view.At("width").IntIn(1, 8192);
  truth.height = view.At("height").IntIn(1, 8192);
  if (auto hand = view.Find("hand")) {
    const std::string side = hand->String();
    if (side != "left" && side != "right") hand->Fail("expected \"left\" or \"right\"");
    truth.hand = ParseSide(side);
  }
  if (auto shape = view.Find("shape")) truth.shape = ShapeFromJson(*shape);
  truth.camera = VideoCameraFromJson(view.At("camera"), truth.width, truth.height,
                                     &truth.vertical_fov_deg);
  for (const JsonView& f : view.At("frames").Elements()) {
    SequenceFrame frame;
    frame.index = f.At("index").Int();
    if (frame.index != int(truth.frames.size()))
      f.At("index").Fail("expected " + std::to_string(truth.frames.size()) +
                         " (frames in order)");
    frame.label = f.At("label").String();
    frame.pose = PoseFromJson(f.At("pose"));
    truth.frames.push_back(std::move(frame));
  }
  return truth;
}

std::string SequenceLabelsText(const std::vector<SequenceFrame>& frames) {
  std::string text;
  for (const SequenceFrame& f : frames) text += (f.label.empty() ? "-" : f.label) + "\n";
  return text;
}

}  // namespace sleight
