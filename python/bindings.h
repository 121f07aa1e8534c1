// The module's parts (one Bind function a file) and the Python classes
// that more than one of them takes as arguments.
#pragma once

#include <pybind11/pybind11.h>

#include <string>

#include "fit/user_profile.h"
#include "track/model.h"

namespace sleight::python {
namespace py = pybind11;

// sleight.Profile: a user profile folder as read (UserProfile::Read).
struct Profile {
  std::string path;
  UserProfile profile;
};

// sleight.Model: a model file as read (TrackModel::Read).
struct Model {
  std::string path;
  TrackModel model;
};

// A profile argument: a sleight.Profile or a profile folder's path.
UserProfile ProfileArgument(const py::handle& value, const std::string& what);

// A database argument: a sleight.Database or a database folder's path.
std::string DatabaseArgument(const py::handle& value, const std::string& what);

void BindRender(py::module_& m);    // Renderer, render, pose_names, letters, ...
void BindData(py::module_& m);      // Profile, Database, synth, synthetic_profile
void BindPipeline(py::module_& m);  // fit_photo, train, Model, track

}  // namespace sleight::python
