// The camera a video was filmed with, and its block in the files that
// describe a video: track.json (track/track.h) and the sequence truth
// (synth/sequence.h) share this one reader and writer.
//
// {"projection": "perspective", "vertical_fov_deg": 30, "width": 640,
//  "height": 480, "fx": ..., "fy": ..., "cx": ..., "cy": ...,
//  "cam_from_world": [[4 numbers] x 4 rows]}
//
// Frames as in camera.h: cam_from_world maps the file's world frame (the
// poses') to the camera's; the tracker and the sequences write the identity.
#pragma once

#include "render/camera.h"
#include "util/json_file.h"

namespace sleight {

// A video's camera: perspective, square pixels, the principal point at the
// centre (IntrinsicsFromFov), the world frame the camera's
// (cam_from_world = identity). Not checked: a size of 0 stays 0.
Camera VideoCamera(int width, int height, double vertical_fov_deg);

// The block above. `vertical_fov_deg` is written beside the intrinsics it
// made (the readers keep it exact; fx and fy are rounded from it).
Json VideoCameraToJson(const Camera& camera, double vertical_fov_deg);
// FileError naming the file and key for anything missing or malformed, for
// a projection other than perspective, and for a size other than
// width x height (the file's own).
Camera VideoCameraFromJson(const JsonView& json, int width, int height,
                           double* vertical_fov_deg);

}  // namespace sleight
