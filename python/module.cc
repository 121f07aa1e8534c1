// The Python module `sleight`: render, fit, synthesise, train, classify
// and track from Python, with numpy arrays (the project's README,
// "Python").
#include <pybind11/pybind11.h>

#include "python/bindings.h"
#include "python/convert.h"
#include "track/silhouette_net.h"
#include "util/process_defaults.h"

PYBIND11_MODULE(sleight, m) {
  // On import, before the module starts a thread or a context or opens a video.
  sleight::ConfigureProcessDefaults();
  m.doc() =
      "Sleight: 3D hand tracking by classification plus interpolation. render() a pose "
      "to numpy arrays; "
      "fit_photo() a user profile from a photo; synth() a training database and read it "
      "with Database; "
      "train() a Model and classify() still images; track() a video to a list of frames. "
      "Errors are "
      "sleight.FileError (an OSError), sleight.OptionError (a ValueError) and "
      "sleight.ResourceError, all "
      "sleight.Error (a RuntimeError), with the command-line tool's messages (an option "
      "named by its "
      "keyword argument where the tool names its flag).";
  m.attr("__version__") = SLEIGHT_VERSION;
  // train(networks=...) needs a build with libtorch.
  m.attr("has_silhouette_networks") = sleight::HaveSilhouetteNets();
  sleight::python::RegisterExceptions(m);
  sleight::python::BindRender(m);
  sleight::python::BindData(m);
  sleight::python::BindPipeline(m);
}
