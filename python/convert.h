// What every binding shares: the exception mapping, images to and from
// numpy arrays (checked, naming the argument), poses and shapes to and from
// dicts of named values, JSON to Python objects.
#pragma once

#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <string>
#include <vector>

#include "models/hand_pose.h"
#include "models/hand_rig.h"
#include "models/hand_shape.h"
#include "util/image.h"
#include "util/json_file.h"

namespace sleight::python {
namespace py = pybind11;

// sleight.Error (RuntimeError) and its subclasses sleight.FileError (also
// OSError), sleight.OptionError (also ValueError), sleight.ResourceError:
// the C++ FileError, OptionError and ResourceError, with the same message.
void RegisterExceptions(py::module_& m);

// Images as numpy arrays: (H, W) for one channel, (H, W, C) otherwise; a copy.
py::array ToArray(const Image8& image);
py::array ToArray(const ImageF& image);
// `value` as an 8-bit image of `channels` channels (1: shape (H, W), 3:
// shape (H, W, 3)). TypeError if it is not a numpy uint8 array, ValueError
// for another shape; both name `what` ("Model.classify: image"), the
// expected dtype and shape and what was given.
Image8 ImageFromArray(const py::handle& value, const std::string& what, int channels);
bool IsArray(const py::handle& value);
// "float64 array of shape (4, 5)", "list", ...: what a caller passed.
std::string Describe(const py::handle& value);

// A number (int, float or numpy scalar), and a sequence or 1-D array of
// exactly `count` numbers; TypeError or ValueError naming `what`.
double NumberFromPython(const py::handle& value, const std::string& what);
std::vector<double> NumbersFromPython(const py::handle& value, size_t count,
                                      const std::string& what);

// A pose: None (the rest pose, or `letter`'s library pose), a dict of
// named parameters (HandPose::ParamName; those left out keep the rest or
// letter value) or a sequence of all 26 values in that order. Checked
// against the joint limits (OptionError).
HandPose PoseFromPython(const py::handle& pose, const std::string& letter,
                        const std::string& what);
py::dict PoseToDict(const HandPose& pose);
// A shape: None (the rig as drawn) or a dict of HandShape's fields, with
// "finger_length" a dict by finger name or a sequence of 5. Checked.
HandShape ShapeFromPython(const py::handle& shape, const std::string& what);
py::dict ShapeToDict(const HandShape& shape);
// "left" or "right"; OptionError naming `what` otherwise.
Side SideFromString(const std::string& side, const std::string& what);

// Any JSON value as the Python object json.loads would give.
py::object JsonToPython(const Json& json);

// A path argument: a str or an os.PathLike (pathlib.Path); TypeError otherwise.
std::string PathFromPython(const py::handle& value, const std::string& what);

}  // namespace sleight::python
