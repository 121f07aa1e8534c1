// sleight.Renderer and sleight.render: a pose to numpy arrays.
#include <pybind11/stl.h>

#include <cmath>
#include <map>
#include <memory>
#include <thread>

#include "models/joints.h"
#include "models/kinematics.h"
#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "render/camera.h"
#include "render/landmarks.h"
#include "render/renderer.h"
#include "synth/perturbation.h"
#include "util/error.h"

namespace sleight::python {
namespace {

constexpr const char* kOutputNames[] = {"mask", "grey", "color", "depth", "labels"};

unsigned OutputBits(const std::vector<std::string>& outputs) {
  unsigned bits = 0;
  for (const std::string& name : outputs) {
    int i = 0;
    while (i < 5 && name != kOutputNames[i]) ++i;
    if (i == 5)
      throw py::value_error("render: outputs: no output named '" + name +
                            "' (color, grey, mask, depth, labels)");
    bits |= 1u << i;
  }
  if (bits == 0)
    throw py::value_error(
        "render: outputs: give at least one of color, grey, mask, depth, labels");
  return bits;
}

glm::dvec3 Colour(const py::handle& value, const std::string& what) {
  const std::vector<double> rgb = NumbersFromPython(value, 3, what);
  for (double c : rgb)
    if (!(c >= 0 && c <= 1))
      throw OptionError(what + ": each of r, g, b must be in [0, 1]");
  return {rgb[0], rgb[1], rgb[2]};
}

// Everything render() takes besides the renderer.
struct RenderArgs {
  py::object pose, letter, shape, profile, texture, skin, background;
  int width = 256, height = 256;
  ViewPlacement view;
  double fov = kDefaultVerticalFovDeg;
  std::vector<std::string> outputs;
};

// The request, and the hand it is for (a profile's, if one is given).
RenderRequest MakeRequest(const RenderArgs& a, std::optional<Side>* profile_hand) {
  for (const auto& [name, v] : {std::pair{"width", a.width}, {"height", a.height}})
    if (v < 1 || v > 8192)
      throw OptionError(std::string("render: ") + name + ": must be 1..8192, got " +
                        std::to_string(v));
  if (!(a.fov > 1 && a.fov < 170))
    throw OptionError("render: fov: must be between 1 and 170 degrees");
  if (!(a.view.distance_m > 0.01 && a.view.distance_m < 1000))
    throw OptionError("render: distance: must be between 0.01 and 1000 metres");
  for (const auto& [name, v] : {std::pair{"yaw", a.view.yaw_deg},
                                {"pitch", a.view.pitch_deg},
                                {"roll", a.view.roll_deg}})
    if (!(std::abs(v) <= 360))
      throw OptionError(std::string("render: ") + name +
                        ": must be a number of degrees within [-360, 360]");
  RenderRequest request;
  if (!a.letter.is_none() && !py::isinstance<py::str>(a.letter))
    throw py::type_error("render: letter: expected a library entry's name (str), got " +
                         Describe(a.letter));
  const std::string letter = a.letter.is_none() ? "" : a.letter.cast<std::string>();
  request.pose = PoseFromPython(a.pose, letter, "render: pose");
  request.shape = ShapeFromPython(a.shape, "render: shape");
  request.outputs = OutputBits(a.outputs);
  request.camera = MakeCamera(a.width, a.height, a.view, Projection::kPerspective, a.fov);
  request.appearance.skin_rgb = Colour(a.skin, "render: skin");
  request.appearance.background_rgb = Colour(a.background, "render: background");
  if (!a.profile.is_none()) {
    if (!a.shape.is_none() || !a.texture.is_none())
      throw OptionError(
          "render: profile: gives the shape and texture; leave out shape and texture");
    const UserProfile profile = ProfileArgument(a.profile, "render: profile");
    request.shape = profile.shape;
    request.appearance.texture = std::make_shared<Image8>(profile.texture);
    *profile_hand = profile.hand;
  }
  if (!a.texture.is_none())
    request.appearance.texture =
        std::make_shared<Image8>(ImageFromArray(a.texture, "render: texture", 3));
  CheckRenderRequest(request);
  return request;
}

py::dict ResultToDict(const RenderResult& r, const RenderRequest& request,
                      const HandRig& rig) {
  py::dict out;
  if (request.outputs & kOutputColor) out["color"] = ToArray(r.color);
  if (request.outputs & kOutputGrey) out["grey"] = ToArray(r.grey);
  if (request.outputs & kOutputMask) out["mask"] = ToArray(r.mask);
  if (request.outputs & kOutputDepth) out["depth"] = ToArray(r.depth);
  if (request.outputs & kOutputLabels) out["labels"] = ToArray(r.labels);
  // The keypoints through the same camera (cheap: kinematics only).
  const HandPose in_camera = ReexpressPose(request.pose, request.camera.cam_from_world);
  const HandLandmarks l =
      ComputeLandmarks(rig, request.shape, in_camera, request.camera.intrinsics);
  py::array_t<double> px({kNumLandmarks, 2}), m({kNumLandmarks, 3});
  for (int i = 0; i < kNumLandmarks; ++i) {
    for (int k = 0; k < 2; ++k) px.mutable_at(i, k) = l.image_px[i][k];
    for (int k = 0; k < 3; ++k) m.mutable_at(i, k) = l.camera_m[i][k];
  }
  out["landmarks_px"] = px;
  out["landmarks_m"] = m;
  out["pose"] = PoseToDict(request.pose);
  return out;
}

// sleight.Renderer: the default rig of one hand and an OSMesa context,
// bound to the thread that made it (OSMesa's context is current there).
class PyRenderer {
 public:
  explicit PyRenderer(Side side)
      : thread_(std::this_thread::get_id()),
        rig_(LoadDefaultRig(side)),
        renderer_(std::make_unique<Renderer>(rig_)) {}

  py::dict Render(const RenderArgs& args) {
    if (std::this_thread::get_id() != thread_)
      throw ResourceError(
          "Renderer.render: called from a thread other than the one that made this "
          "Renderer (make "
          "one per thread; sleight.render() keeps one per thread)");
    std::optional<Side> profile_hand;
    const RenderRequest request = MakeRequest(args, &profile_hand);
    if (profile_hand && *profile_hand != rig_.side)
      throw OptionError(std::string("render: profile: a ") + SideName(*profile_hand) +
                        " hand, but this renders a " + SideName(rig_.side) + " hand");
    RenderResult result;
    {
      py::gil_scoped_release release;
      result = renderer_->Render(request);
    }
    return ResultToDict(result, request, rig_);
  }
  Side side() const { return rig_.side; }

 private:
  std::thread::id thread_;
  HandRig rig_;  // outlives renderer_ (declared first)
  std::unique_ptr<Renderer> renderer_;
};

// sleight.render()'s renderers: one per thread and hand, made on first use.
PyRenderer& ThreadRenderer(Side side) {
  thread_local std::map<Side, std::unique_ptr<PyRenderer>> renderers;
  std::unique_ptr<PyRenderer>& r = renderers[side];
  if (!r) r = std::make_unique<PyRenderer>(side);
  return *r;
}

const char* kRenderDoc = R"(Renders the hand to numpy arrays.

pose: None (the rest pose, or `letter`'s), a dict of named parameters
  (sleight.pose_names(): tx, ty, tz in metres; yaw, pitch, roll and the 20
  finger angles in degrees; those left out keep the rest or letter value),
  or a sequence / array of all 26 values in that order.
letter: a pose library entry ('a'..'y', '1'..'5', 'fist', ...) to start from.
shape: a dict of HandShape fields (scale, palm_width, palm_length,
  thickness, finger_length: {thumb, index, middle, ring, pinky} or 5 values).
profile: a sleight.Profile or profile folder: its shape and skin texture.
width, height: pixels. yaw, pitch, roll (degrees), distance (metres): the
  camera around the palm (yaw 0, pitch 0 looks at the palm). fov: vertical
  field of view, degrees.
outputs: any of "color", "grey", "mask", "depth", "labels".
texture: an (H, W, 3) uint8 albedo through the rig's UVs. skin, background:
  r, g, b in [0, 1].

Returns a dict: color (H, W, 3) uint8, grey (H, W) uint8, mask (H, W) uint8
(255 on the hand), depth (H, W) float32 (metres along the view, inf off the
hand), labels (H, W) uint8 (sleight.part_names()), as requested; always
landmarks_px (21, 2) pixels and landmarks_m (21, 3) metres in the camera's
frame (sleight.landmark_names()), and pose (the named parameters rendered).)";

// The arguments render() and Renderer.render() share (pybind11 takes them
// one by one, not as a tuple).
#define SLEIGHT_RENDER_ARGUMENTS                                                       \
  py::arg("pose") = py::none(), py::kw_only(), py::arg("letter") = py::none(),         \
  py::arg("shape") = py::none(), py::arg("profile") = py::none(),                      \
  py::arg("width") = 256, py::arg("height") = 256, py::arg("yaw") = 0.0,               \
  py::arg("pitch") = 0.0, py::arg("roll") = 0.0,                                       \
  py::arg("distance") = kDefaultCameraDistanceM,                                       \
  py::arg("fov") = kDefaultVerticalFovDeg,                                             \
  py::arg("outputs") = std::vector<std::string>{"color", "mask", "depth", "labels"},   \
  py::arg("texture") = py::none(), py::arg("skin") = py::make_tuple(0.87, 0.67, 0.55), \
  py::arg("background") = py::make_tuple(0.0, 0.0, 0.0)

RenderArgs Args(py::object pose, py::object letter, py::object shape, py::object profile,
                int width, int height, double yaw, double pitch, double roll,
                double distance, double fov, std::vector<std::string> outputs,
                py::object texture, py::object skin, py::object background) {
  RenderArgs a;
  a.pose = pose;
  a.letter = letter;
  a.shape = shape;
  a.profile = profile;
  a.width = width;
  a.height = height;
  a.view.yaw_deg = yaw;
  a.view.pitch_deg = pitch;
  a.view.roll_deg = roll;
  a.view.distance_m = distance;
  a.fov = fov;
  a.outputs = std::move(outputs);
  a.texture = texture;
  a.skin = skin;
  a.background = background;
  return a;
}

std::vector<std::string> Names(int count, const char* (*name)(int)) {
  std::vector<std::string> names;
  for (int i = 0; i < count; ++i) names.push_back(name(i));
  return names;
}

// sleight.Renderer and sleight.render.
void BindRenderers(py::module_& m) {
  py::class_<PyRenderer>(m, "Renderer",
                         "Renderer(side='right'): an off-screen renderer of one hand's "
                         "default rig. Bound to the "
                         "thread that made it; reuse one for many renders "
                         "(sleight.render() keeps one per thread "
                         "and hand).")
      .def(py::init([](const std::string& side) {
             return std::make_unique<PyRenderer>(SideFromString(side, "Renderer: side"));
           }),
           py::arg("side") = "right")
      .def_property_readonly(
          "side", [](const PyRenderer& r) { return std::string(SideName(r.side())); })
      .def(
          "render",
          [](PyRenderer& r, py::object pose, py::object letter, py::object shape,
             py::object profile, int width, int height, double yaw, double pitch,
             double roll, double distance, double fov, std::vector<std::string> outputs,
             py::object texture, py::object skin, py::object background) {
            return r.Render(Args(pose, letter, shape, profile, width, height, yaw, pitch,
                                 roll, distance, fov, std::move(outputs), texture, skin,
                                 background));
          },
          SLEIGHT_RENDER_ARGUMENTS, kRenderDoc);

  m.def(
      "render",
      [](py::object pose, py::object letter, py::object shape, py::object profile,
         int width, int height, double yaw, double pitch, double roll, double distance,
         double fov, std::vector<std::string> outputs, py::object texture,
         py::object skin, py::object background, py::object side) {
        // The hand: `side`, else the profile's, else the right.
        Side hand = Side::kRight;
        if (!side.is_none())
          hand = SideFromString(py::str(side), "render: side");
        else if (!profile.is_none())
          hand = ProfileArgument(profile, "render: profile").hand;
        return ThreadRenderer(hand).Render(
            Args(pose, letter, shape, profile, width, height, yaw, pitch, roll, distance,
                 fov, std::move(outputs), texture, skin, background));
      },
      SLEIGHT_RENDER_ARGUMENTS, py::arg("side") = py::none(),
      (std::string(kRenderDoc) +
       "\n\nside: 'left' or 'right' (default: the profile's hand, else right).")
          .c_str());
}

// The names of poses, letters, library entries, parts, landmarks and values.
void BindNames(py::module_& m) {
  m.def(
      "pose_names", [] { return Names(HandPose::kNumParams, HandPose::ParamName); },
      "The 26 pose parameters in order: tx, ty, tz (metres), yaw, pitch, roll, then the "
      "20 finger angles "
      "(degrees).");
  m.def(
      "letters", [] { return StaticLetters(); },
      "The 24 static fingerspelling letters, a-y without j.");
  m.def(
      "library",
      [] {
        std::vector<std::string> names;
        for (const LibraryPose& e : PoseLibrary::Builtin().entries())
          names.push_back(e.name);
        return names;
      },
      "Every entry of the built-in pose library (letters, digits, basic poses, "
      "disengagements).");
  m.def(
      "letter_pose",
      [](const std::string& name) {
        return PoseToDict(PoseLibrary::Builtin().Get(name).pose);
      },
      py::arg("name"), "A library entry's pose as a dict of the 26 named parameters.");
  m.def(
      "part_names", [] { return Names(kNumParts, PartName); },
      "The names of the labels image's values 0..16 (0 background, 1 palm, then three "
      "per finger).");
  m.def(
      "landmark_names", [] { return Names(kNumLandmarks, LandmarkName); },
      "MediaPipe's 21 keypoint names, in the order of landmarks_px and landmarks_m.");
  m.def(
      "value_names",
      [] {
        const auto& names = SampleParams::ValueNames();
        return std::vector<std::string>(names.begin(), names.end());
      },
      "The names of a database sample's 52 values (SampleParams::ValueNames; "
      "manifest.json's \"values\").");
}

}  // namespace

void BindRender(py::module_& m) {
  BindRenderers(m);
  BindNames(m);
}

}  // namespace sleight::python
