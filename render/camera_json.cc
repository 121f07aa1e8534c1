#include "render/camera_json.h"

namespace sleight {

Camera VideoCamera(int width, int height, double vertical_fov_deg) {
  Camera camera;
  camera.intrinsics = IntrinsicsFromFov(width, height, vertical_fov_deg);
  camera.projection = Projection::kPerspective;
  camera.cam_from_world = glm::dmat4(1.0);  // the world frame is the camera frame
  return camera;
}

Json VideoCameraToJson(const Camera& camera, double vertical_fov_deg) {
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r) {
    Json row = Json::array();
    for (int c = 0; c < 4; ++c)
      row.push_back(camera.cam_from_world[c][r]);  // glm: [column][row]
    rows.push_back(row);
  }
  const Intrinsics& k = camera.intrinsics;
  return Json{{"projection", "perspective"},
              {"vertical_fov_deg", vertical_fov_deg},
              {"width", k.width},
              {"height", k.height},
              {"fx", k.fx},
              {"fy", k.fy},
              {"cx", k.cx},
              {"cy", k.cy},
              {"cam_from_world", rows}};
}

Camera VideoCameraFromJson(const JsonView& json, int width, int height,
                           double* vertical_fov_deg) {
  if (json.At("projection").String() != "perspective")
    json.At("projection").Fail("expected \"perspective\"");
  *vertical_fov_deg = json.At("vertical_fov_deg").NumberIn(1, 179);
  Camera camera;
  Intrinsics& k = camera.intrinsics;
  k.width = json.At("width").Int();
  k.height = json.At("height").Int();
  if (k.width != width || k.height != height)
    json.At("width").Fail("the camera's size differs from the file's width and height");
  k.fx = json.At("fx").NumberIn(1e-3, 1e7);
  k.fy = json.At("fy").NumberIn(1e-3, 1e7);
  k.cx = json.At("cx").Number();
  k.cy = json.At("cy").Number();
  const std::vector<JsonView> rows = json.At("cam_from_world").Elements();
  if (rows.size() != 4) json.At("cam_from_world").Fail("expected 4 rows of 4 numbers");
  for (int r = 0; r < 4; ++r) {
    const std::vector<double> row = rows[r].Numbers(4);
    for (int c = 0; c < 4; ++c) camera.cam_from_world[c][r] = row[c];
  }
  return camera;
}

}  // namespace sleight
