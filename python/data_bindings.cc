// sleight.Profile, sleight.Database, sleight.synth and
// sleight.synthetic_profile: user profiles and training databases.
#include <pybind11/stl.h>

#include <cstring>
#include <filesystem>
#include <mutex>
#include <optional>

#include "models/pose_library.h"
#include "models/rig_loader.h"
#include "python/bindings.h"
#include "python/convert.h"
#include "synth/database.h"
#include "synth/dataset_export.h"
#include "synth/generator.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight::python {
namespace {

// sleight.Database: a database folder (sleight synth) read as arrays.
class Database {
 public:
  explicit Database(const std::string& path) : path_(path), reader_(path) {
    long start = 0;
    for (const ChunkInfo& c : reader_.manifest().chunks) {
      chunk_starts_.push_back(start);
      start += c.count;
    }
  }
  const std::string& path() const { return path_; }
  const DatabaseManifest& manifest() const { return reader_.manifest(); }
  long size() const { return manifest().samples; }

  // The per-sample parameters, read once (no image is inflated). Without
  // the GIL, so another thread may come in: the mutex is taken after the
  // GIL is let go and given back before it is taken again (no deadlock).
  const std::vector<Sample>& Params() {
    py::gil_scoped_release release;
    const std::lock_guard<std::mutex> lock(params_mutex_);
    if (!params_read_) {
      reader_.ForEach([&](long, const Sample& s) { params_.push_back(s); },
                      /*with_images=*/false);
      params_read_ = true;
    }
    return params_;
  }

  py::array Values() {
    const std::vector<Sample>& samples = Params();
    py::array_t<double> a(
        {py::ssize_t(samples.size()), py::ssize_t(SampleParams::kNumValues)});
    for (size_t i = 0; i < samples.size(); ++i) {
      const auto v = samples[i].params.ToValues();
      std::memcpy(a.mutable_data(i, 0), v.data(), sizeof(double) * v.size());
    }
    return a;
  }

  template <typename T, typename Field>
  py::array Column(Field field) {
    const std::vector<Sample>& samples = Params();
    py::array_t<T> a(py::ssize_t(samples.size()));
    for (size_t i = 0; i < samples.size(); ++i)
      a.mutable_at(i) = T(field(samples[i].params));
    return a;
  }

  py::dict ParamsOf(long i) {
    const long n = size();
    if (i < 0) i += n;
    if (i < 0 || i >= n)
      throw py::index_error("Database.params: sample " + std::to_string(i) + " of " +
                            std::to_string(n));
    const auto v = Params()[i].params.ToValues();
    const auto& names = SampleParams::ValueNames();
    py::dict d;
    for (int k = 0; k < SampleParams::kNumValues; ++k) d[names[k].c_str()] = v[k];
    return d;
  }

  // Every sample's grey image (or mask), N x H x W, one pass over the chunks.
  py::array Images(bool masks) {
    const DatabaseManifest& m = manifest();
    py::array_t<uint8_t> a(
        {py::ssize_t(m.samples), py::ssize_t(m.height), py::ssize_t(m.width)});
    uint8_t* out = a.mutable_data();
    const size_t per_image = size_t(m.width) * m.height;
    {
      py::gil_scoped_release release;
      reader_.ForEach([&](long i, const Sample& s) {
        std::memcpy(out + size_t(i) * per_image, (masks ? s.mask : s.grey).pixels.data(),
                    per_image);
      });
    }
    return a;
  }

  // One chunk's samples with their images: the way through a database too
  // big for memory.
  py::dict Chunk(long c) {
    const DatabaseManifest& m = manifest();
    if (c < 0 || c >= long(m.chunks.size()))
      throw py::index_error("Database.chunk: chunk " + std::to_string(c) + " of " +
                            std::to_string(m.chunks.size()));
    std::vector<Sample> samples;
    {
      py::gil_scoped_release release;
      samples = reader_.ReadChunk(size_t(c));
    }
    return SamplesToDict(samples, chunk_starts_[c]);
  }

  py::dict SamplesToDict(const std::vector<Sample>& samples, long first) const {
    const DatabaseManifest& m = manifest();
    const py::ssize_t n = py::ssize_t(samples.size());
    py::array_t<uint8_t> grey({n, py::ssize_t(m.height), py::ssize_t(m.width)}),
        mask(grey.request().shape);
    py::array_t<double> values({n, py::ssize_t(SampleParams::kNumValues)});
    py::array_t<int32_t> label(n), view(n);
    py::array_t<uint64_t> seed(n), index(n);
    const size_t per_image = size_t(m.width) * m.height;
    for (py::ssize_t i = 0; i < n; ++i) {
      const Sample& s = samples[i];
      std::memcpy(grey.mutable_data(i), s.grey.pixels.data(), per_image);
      std::memcpy(mask.mutable_data(i), s.mask.pixels.data(), per_image);
      const auto v = s.params.ToValues();
      std::memcpy(values.mutable_data(i, 0), v.data(), sizeof(double) * v.size());
      label.mutable_at(i) = s.params.label;
      view.mutable_at(i) = s.params.view;
      seed.mutable_at(i) = s.params.seed;
      index.mutable_at(i) = uint64_t(first + i);
    }
    py::dict d;
    d["index"] = index;
    d["images"] = grey;
    d["masks"] = mask;
    d["values"] = values;
    d["label"] = label;
    d["view"] = view;
    d["seed"] = seed;
    return d;
  }

  // Sample i alone: its chunk is read and decoded.
  py::dict SampleAt(long i) {
    const long n = size();
    if (i < 0) i += n;
    if (i < 0 || i >= n)
      throw py::index_error("Database: sample " + std::to_string(i) + " of " +
                            std::to_string(n));
    size_t c = 0;
    while (c + 1 < chunk_starts_.size() && chunk_starts_[c + 1] <= i) ++c;
    std::vector<Sample> samples;
    {
      py::gil_scoped_release release;
      samples = reader_.ReadChunk(c);
    }
    const Sample& s = samples[i - chunk_starts_[c]];
    py::dict d;
    d["image"] = ToArray(s.grey);
    d["mask"] = ToArray(s.mask);
    d["letter"] = manifest().labels[s.params.label];
    d["label"] = s.params.label;
    d["view"] = s.params.view;
    d["seed"] = s.params.seed;
    d["params"] = ParamsOf(i);
    return d;
  }

 private:
  std::string path_;
  DatabaseReader reader_;
  std::vector<long> chunk_starts_;  // the index of each chunk's first sample
  std::mutex params_mutex_;
  bool params_read_ = false;
  std::vector<Sample> params_;  // without images, once read
};

py::list Views(const DatabaseManifest& m) {
  py::list views;
  for (const auto& [yaw, pitch] : m.views) views.append(py::make_tuple(yaw, pitch));
  return views;
}

// A letters argument: None (the 24 letters), a --letters string
// ("motion,c,o") or a list of entry names and set names; each entry checked
// against the library.
std::vector<std::string> Letters(const py::handle& letters, const PoseLibrary& library) {
  if (letters.is_none()) return {};
  std::string spec;
  if (py::isinstance<py::str>(letters)) {
    spec = letters.cast<std::string>();
  } else if (py::isinstance<py::sequence>(letters)) {
    for (const py::handle& name : letters) {
      if (!py::isinstance<py::str>(name))
        throw py::type_error("synth: letters: expected names, got " + Describe(name));
      spec += (spec.empty() ? "" : ",") + name.cast<std::string>();
    }
  } else {
    throw py::type_error("synth: letters: expected a str or a list of str, got " +
                         Describe(letters));
  }
  const std::vector<std::string> set = ConfigurationSet(spec);
  for (const std::string& l : set)
    if (!library.Has(l))
      throw OptionError("letters", "the pose library has no entry '" + l + "'");
  return set;
}

}  // namespace

std::string DatabaseArgument(const py::handle& value, const std::string& what) {
  if (py::isinstance<Database>(value)) return value.cast<const Database&>().path();
  return PathFromPython(value, what + " (a sleight.Database or a database folder)");
}

UserProfile ProfileArgument(const py::handle& value, const std::string& what) {
  if (py::isinstance<Profile>(value)) return value.cast<const Profile&>().profile;
  const std::string path =
      PathFromPython(value, what + " (a sleight.Profile or a profile folder)");
  py::gil_scoped_release release;
  return UserProfile::Read(path);
}

namespace {

// sleight.Profile and sleight.synthetic_profile.
void BindProfile(py::module_& m) {
  py::class_<Profile>(
      m, "Profile",
      "Profile(path): a user profile folder (sleight fit, sleight.fit_photo, "
      "sleight.synthetic_profile): the hand, its shape, skin texture and fit.")
      .def(py::init([](const py::object& path) {
             Profile p;
             p.path = PathFromPython(path, "Profile: path");
             py::gil_scoped_release release;
             p.profile = UserProfile::Read(p.path);
             return p;
           }),
           py::arg("path"))
      .def_readonly("path", &Profile::path)
      .def_property_readonly(
          "hand", [](const Profile& p) { return std::string(SideName(p.profile.hand)); })
      .def_property_readonly(
          "shape", [](const Profile& p) { return ShapeToDict(p.profile.shape); },
          "The hand's shape (HandShape fields), as render(shape=...) takes it.")
      .def_property_readonly(
          "fitted_pose",
          [](const Profile& p) { return PoseToDict(p.profile.fitted_pose); },
          "The pose of the hand in the photo, 26 named parameters.")
      .def_property_readonly(
          "texture", [](const Profile& p) { return ToArray(p.profile.texture); },
          "The skin texture, (S, S, 3) uint8 through the rig's UVs.")
      .def_property_readonly("iou", [](const Profile& p) { return p.profile.iou; })
      .def_property_readonly("photo", [](const Profile& p) { return p.profile.photo; })
      .def_property_readonly("texture_coverage",
                             [](const Profile& p) { return p.profile.texture_coverage; })
      .def_property_readonly("warnings",
                             [](const Profile& p) { return p.profile.warnings; })
      .def("__repr__", [](const Profile& p) {
        return "sleight.Profile('" + p.path + "', hand='" + SideName(p.profile.hand) +
               "')";
      });

  m.def(
      "synthetic_profile",
      [](const py::object& out, const std::string& hand, unsigned seed) {
        Profile p;
        p.path = PathFromPython(out, "synthetic_profile: out");
        const Side side = SideFromString(hand, "synthetic_profile: hand");
        py::gil_scoped_release release;
        p.profile = SyntheticProfile(side, seed);
        p.profile.Write(p.path);
        p.profile = UserProfile::Read(p.path);
        return p;
      },
      py::arg("out"), py::kw_only(), py::arg("hand") = "right", py::arg("seed") = 1,
      "Writes a made-up profile (the rig's shape, a random skin texture) to the folder "
      "`out`, as `sleight synth "
      "profile` does, and returns it.");
}

// The samples of a sleight.Database as numpy arrays.
void BindDatabaseArrays(py::class_<Database>& database) {
  database
      .def_property_readonly("values", &Database::Values,
                             "(N, 52) float64: each sample's parameters.")
      .def_property_readonly(
          "label",
          [](Database& d) {
            return d.Column<int32_t>([](const SampleParams& p) { return p.label; });
          },
          "(N,) int32: index into labels.")
      .def_property_readonly(
          "view",
          [](Database& d) {
            return d.Column<int32_t>([](const SampleParams& p) { return p.view; });
          },
          "(N,) int32: index into views.")
      .def_property_readonly(
          "seed",
          [](Database& d) {
            return d.Column<uint64_t>([](const SampleParams& p) { return p.seed; });
          },
          "(N,) uint64: the seed each sample was drawn from.")
      .def("params", &Database::ParamsOf, py::arg("i"),
           "Sample i's 52 values as a dict by name.")
      .def(
          "images", [](Database& d) { return d.Images(false); },
          "Every grey image, (N, H, W) uint8 (all in memory).")
      .def(
          "masks", [](Database& d) { return d.Images(true); },
          "Every mask, (N, H, W) uint8, 255 on the hand.")
      .def("chunk", &Database::Chunk, py::arg("c"),
           "Chunk c (0 .. num_chunks - 1) as a dict of arrays: index, images, masks, "
           "values, label, view, seed.")
      .def("__getitem__", &Database::SampleAt, py::arg("i"),
           "Sample i: image, mask, letter, label, view, seed, params (a dict by name).");
}

// sleight.Database: the manifest's figures, then the samples as arrays.
void BindDatabase(py::module_& m) {
  py::class_<Database> database(
      m, "Database",
      "Database(path): a training database folder (sleight synth, sleight.synth) as "
      "numpy arrays. "
      "Per sample: values (sleight.value_names(), the 52 parameters that made it), label "
      "(an "
      "index into labels), view (into views), seed; images and masks (N, H, W) uint8.");
  database
      .def(py::init([](const py::object& path) {
             return std::make_unique<Database>(PathFromPython(path, "Database: path"));
           }),
           py::arg("path"))
      .def_property_readonly("path", &Database::path)
      .def("__len__", &Database::size)
      .def_property_readonly(
          "labels", [](const Database& d) { return d.manifest().labels; },
          "The letters, indexed by `label`.")
      .def_property_readonly(
          "views", [](const Database& d) { return Views(d.manifest()); },
          "(yaw, pitch) degrees of each view, indexed by `view`.")
      .def_property_readonly("width",
                             [](const Database& d) { return d.manifest().width; })
      .def_property_readonly("height",
                             [](const Database& d) { return d.manifest().height; })
      .def_property_readonly("num_chunks",
                             [](const Database& d) { return d.manifest().chunks.size(); })
      .def_property_readonly(
          "value_names",
          [](const Database&) {
            const auto& names = SampleParams::ValueNames();
            return std::vector<std::string>(names.begin(), names.end());
          },
          "The names of the 52 columns of `values`, with units "
          "(\"pose_index_mcp_flex_deg\").")
      .def_property_readonly(
          "manifest",
          [](const Database& d) { return JsonToPython(d.manifest().ToJson()); },
          "manifest.json as a dict.");
  BindDatabaseArrays(database);
  database.def("__repr__", [](const Database& d) {
    return "sleight.Database('" + d.path() + "', " + std::to_string(d.size()) +
           " samples)";
  });
}

// sleight.synth: a database generated.
void BindSynth(py::module_& m) {
  m.def(
      "synth",
      [](const py::object& profile, const py::object& out, const py::object& letters,
         int views, double yaw_range, std::vector<double> pitches, int per_view, int size,
         uint64_t seed, bool back_views, bool segment, bool builtin_forms, int threads,
         int chunk_size) {
        const std::string out_dir = PathFromPython(out, "synth: out");
        const UserProfile user = ProfileArgument(profile, "synth: profile");
        PoseLibrary library = PoseLibrary::Builtin();
        SynthOptions options;
        options.letters = Letters(letters, library);
        AddProfileForms(user, &library, &options);  // an enrolled profile's own forms
        options.views = views;
        options.yaw_range_deg = yaw_range;
        options.pitches_deg = std::move(pitches);
        options.per_view = per_view;
        options.size = size;
        options.seed = seed;
        options.back_views = back_views;
        options.segment = segment;
        options.builtin_forms = builtin_forms;
        options.threads = threads;
        options.chunk_size = chunk_size;
        RenamingFields({{"yaw_range_deg", "yaw_range"}, {"pitches_deg", "pitches"}}, [&] {
          options.Check();
          py::gil_scoped_release release;
          CheckWritableFolder(out_dir);
          const HandRig rig = LoadDefaultRig(user.hand);
          GenerateDatabase(rig, user, library, options, out_dir);
        });
        return std::make_unique<Database>(out_dir);
      },
      py::arg("profile"), py::arg("out"), py::kw_only(), py::arg("letters") = py::none(),
      py::arg("views") = 15, py::arg("yaw_range") = 40.0,
      py::arg("pitches") = std::vector<double>{0.0},
      py::arg("per_view") = SynthOptions{}.per_view, py::arg("size") = 128,
      py::arg("seed") = 1, py::arg("back_views") = false, py::arg("segment") = false,
      py::arg("builtin_forms") = true, py::arg("threads") = 0,
      py::arg("chunk_size") = 2048,
      R"(Generates a training database for a profile into the folder `out`, as `sleight synth` does
(resumable; the same options give the same bytes), and returns it as a sleight.Database.

profile: a sleight.Profile or a profile folder. letters: None (the 24 static letters), a
`--letters` string ("motion,c,o") or a list of library entries and sets. views: yaw angles over
+- yaw_range degrees; pitches: camera pitches (a yaw x pitch grid); per_view: perturbations per
letter and view (shared among a letter's forms); size: image width and height; back_views:
every view also from behind; segment: masks by the profile's skin model over random
backgrounds; builtin_forms: the built-in letter forms (a third signer's) beside the library's
letters; threads: 0 for one per core.)");
}

// sleight.export_dataset: a database as a dataset for other tools.
void BindExportDataset(py::module_& m) {
  m.def(
      "export_dataset",
      [](const py::object& database, const py::object& out, const std::string& format,
         bool rgb, bool depth, bool labels, const py::object& profile, int threads) {
        const std::string db = DatabaseArgument(database, "export_dataset: database");
        const std::string out_dir = PathFromPython(out, "export_dataset: out");
        DatasetExportOptions options;
        options.format = ParseDatasetFormat(format);
        options.rgb = rgb;
        options.depth = depth;
        options.labels = labels;
        options.threads = threads;
        options.Check();
        const std::optional<UserProfile> user =
            profile.is_none() ? std::nullopt
                              : std::optional<UserProfile>(
                                    ProfileArgument(profile, "export_dataset: profile"));
        DatasetExportSummary summary;
        {
          py::gil_scoped_release release;
          const HandRig rig = LoadDefaultRig(DatabaseHand(db));
          summary =
              ExportDataset(rig, db, user ? &user->texture : nullptr, options, out_dir);
        }
        py::dict result;
        result["samples"] = summary.samples;
        result["parts"] = summary.parts;
        result["parts_kept"] = summary.parts_kept;
        result["seconds"] = summary.seconds;
        result["path"] = out_dir;
        return result;
      },
      py::arg("database"), py::arg("out"), py::kw_only(), py::arg("format") = "folder",
      py::arg("rgb") = false, py::arg("depth") = false, py::arg("labels") = false,
      py::arg("profile") = py::none(), py::arg("threads") = 0,
      R"(Exports a database as a dataset into the new folder `out`, as `sleight synth export` does:
format "folder" (PNG images and one JSON per sample), "coco" (COCO keypoint annotations.json) or
"wds" (WebDataset tar shards), with each sample's named parameters, camera matrix and 21 keypoints
(dataset.json describes it). rgb: colour images rendered again (needs the profile the database was
made with); depth: 16-bit PNG, 0.1 mm a unit; labels: part labels. Resumes an interrupted export.
Returns {samples, parts, parts_kept, seconds, path}.)");
}

}  // namespace

void BindData(py::module_& m) {
  BindProfile(m);
  BindDatabase(m);
  BindSynth(m);
  BindExportDataset(m);
}

}  // namespace sleight::python
