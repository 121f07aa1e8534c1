#include "synth/generator.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <future>
#include <map>
#include <opencv2/imgproc.hpp>
#include <random>
#include <set>

#include "models/collision.h"
#include "render/contact_sheet.h"
#include "render/render_pool.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/random.h"

namespace sleight {
namespace fs = std::filesystem;
namespace {

constexpr int kStateVersion = 1;

std::string ChunkName(size_t c) {
  char name[32];
  std::snprintf(name, sizeof name, "chunk-%06zu.bin", c);
  return name;
}

std::string ShardManifestName(int index, int count) {
  return "shard-" + std::to_string(index) + "-of-" + std::to_string(count) + ".json";
}

std::vector<std::pair<double, double>> Views(const SynthOptions& o) {
  std::vector<std::pair<double, double>> views;
  for (double pitch : o.pitches_deg)
    for (int k = 0; k < o.views; ++k)
      views.push_back({o.views == 1
                           ? 0.0
                           : -o.yaw_range_deg + 2 * o.yaw_range_deg * k / (o.views - 1),
                       pitch});
  if (o.back_views) {
    // The same views from behind: yaw + 180 degrees, wrapped to (-180, 180].
    const size_t front = views.size();
    for (size_t i = 0; i < front; ++i) {
      const double yaw = views[i].first + 180;
      views.push_back({yaw > 180 ? yaw - 360 : yaw, views[i].second});
    }
  }
  return views;
}

// The rendered forms (LETTER~FORM entries) and their poses: forms fitted
// again under the same names are another database. Only when there are
// forms, so that other databases keep their identity.
void AddFormPoses(const PoseLibrary& library, const std::vector<std::string>& letters,
                  Json* generator) {
  Json forms = Json::object();
  for (const std::string& name : letters)
    if (LabelOfEntry(name) != name) forms[name] = PoseToJson(library.Get(name).pose);
  if (forms.empty()) return;
  (*generator)["form_poses"] = forms;
  // Since session 29 a letter's forms share its per_view samples (before,
  // each form had per_view of its own): another database.
  (*generator)["forms_share_per_view"] = true;
}

// What determines the content: everything but threads and sharding.
Json GeneratorJson(const SynthOptions& o, const std::vector<std::string>& letters,
                   const UserProfile& profile, const PoseLibrary& library) {
  const PerturbationOptions& p = o.perturbation;
  Json j{{"seed", o.seed},
         {"per_view", o.per_view},
         {"views", o.views},
         {"yaw_range_deg", o.yaw_range_deg},
         {"pitches_deg", o.pitches_deg},
         {"size", o.size},
         {"chunk_size", o.chunk_size},
         {"letters", letters},
         {"perturbation",
          {{"group_sigma_deg", p.group_sigma_deg},
           {"joint_sigma_deg", p.joint_sigma_deg},
           {"spread_sigma_deg", p.spread_sigma_deg},
           {"thumb_sigma_deg", p.thumb_sigma_deg},
           {"shape_sigma", p.shape_sigma},
           {"light_angle_deg", p.light_angle_deg},
           {"intensity_jitter", p.intensity_jitter},
           {"ambient_jitter", p.ambient_jitter},
           {"skin_jitter", p.skin_jitter},
           {"background_jitter", p.background_jitter},
           {"noise_sigma_max", p.noise_sigma_max},
           {"defocus_sigma_max", p.defocus_sigma_max},
           {"motion_blur_max_px", p.motion_blur_max_px},
           {"roll_deg", p.roll_deg},
           {"scale_jitter", p.scale_jitter},
           {"max_attempts", p.max_attempts}}},
         {"profile",
          {{"hand", SideName(profile.hand)},
           {"shape", ShapeToJson(profile.shape)},
           {"texture_crc32", Crc32(std::string(profile.texture.pixels.begin(),
                                               profile.texture.pixels.end()))}}}};
  // Only when on, so that databases made before the option resume as they were.
  if (o.segment) j["segment"] = {{"skin", SkinModelToJson(profile.skin)}};
  if (o.back_views)
    j["back_views"] = true;  // only when on: older databases keep their identity
  AddFormPoses(library, letters, &j);
  return j;
}

}  // namespace

void DegradeSample(const SampleParams& s, Image8* image_in_out) {
  cv::Mat image(image_in_out->height, image_in_out->width, CV_8UC(image_in_out->channels),
                image_in_out->pixels.data());
  if (s.defocus_sigma > 0.05) cv::GaussianBlur(image, image, cv::Size(), s.defocus_sigma);
  if (s.motion_length >= 1) {
    const int n = int(std::ceil(s.motion_length)) | 1;
    cv::Mat kernel = cv::Mat::zeros(n, n, CV_32F);
    const double a = s.motion_angle_deg * M_PI / 180;
    const cv::Point2d c((n - 1) / 2.0, (n - 1) / 2.0),
        d(std::cos(a) * s.motion_length / 2, std::sin(a) * s.motion_length / 2);
    cv::line(kernel, c - d, c + d, cv::Scalar(1.0), 1, cv::LINE_AA);
    kernel /= cv::sum(kernel)[0];
    cv::filter2D(image, image, -1, kernel);
  }
  if (s.noise_sigma > 0.05) {
    cv::RNG rng(s.seed ^ 0x5eedULL);
    cv::Mat noise(image.size(), CV_16SC(image_in_out->channels));
    rng.fill(noise, cv::RNG::NORMAL, 0, s.noise_sigma);
    cv::Mat sum;
    image.convertTo(sum, CV_16S);
    sum += noise;
    sum.convertTo(image, CV_8U);
  }
}

Camera SampleCamera(const HandRig& rig, const SampleParams& s, int size) {
  ViewPlacement view;
  view.yaw_deg = s.view_yaw_deg;
  view.pitch_deg = s.view_pitch_deg;
  view.roll_deg = s.camera_roll_deg;
  view.distance_m = s.camera_distance_m;
  view.target_in_world = HandCentre(rig, s.shape, s.pose);
  return MakeCamera(size, size, view);
}

RenderRequest SampleRequest(const HandRig& rig, const SampleParams& s,
                            const std::shared_ptr<const Image8>& texture, int size,
                            const SkinColorModel* segment_with) {
  RenderRequest request;
  request.pose = s.pose;
  request.shape = s.shape;
  request.camera = SampleCamera(rig, s, size);
  request.lighting.direction_in_cam = s.light_direction;
  request.lighting.ambient = s.ambient;
  request.lighting.intensity = s.intensity;
  request.appearance.texture = texture;
  request.appearance.albedo_gain = s.skin_gain;
  request.appearance.background_rgb = glm::dvec3(s.background);
  request.outputs = kOutputGrey | kOutputMask;
  if (segment_with) {
    request.appearance.background_rgb = SegmentedBackground(s, *segment_with);
    request.outputs |= kOutputColor;
  }
  return request;
}

namespace {

// The sample's mask as a frame's segmentation would find it in the colour
// render: no GrabCut (the video path's per-pixel test).
void SegmentInTheLoop(const SkinColorModel& skin, RenderResult* r) {
  SegmentationOptions options;
  options.refine_with_grabcut = false;
  // A render over a plain background holds no face: no cascade on every
  // sample (it cost two thirds of the time: bench synth --segment 557
  // samples/s with it, 1,663 without; the masks the same).
  options.erase_faces = false;
  const Segmentation s = SegmentSkin(r->color, skin, options);
  // A frame that is nearly all skin has no hand the tracker would see
  // (RegionOptions::max_area_fraction): an empty mask, left out in training.
  if (s.mask.empty() || s.area_fraction > 0.9) {
    r->mask = Image8(r->color.width, r->color.height, 1);
    return;
  }
  r->mask = s.mask;
}

bool ChunkIsComplete(const std::string& path, long expected) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return false;
  try {
    return long(DecodeChunk(ReadFileBytes(path), path, /*with_images=*/false).size()) ==
           expected;
  } catch (const FileError&) {
    return false;  // a damaged chunk is made again
  }
}

}  // namespace

void SynthOptions::Check() const {
  if (views < 1 || views > 1000) throw OptionError("views", "must be 1..1000");
  if (!(yaw_range_deg >= 0 && yaw_range_deg <= 180))
    throw OptionError("yaw_range_deg", "must be 0..180");
  if (pitches_deg.empty() || pitches_deg.size() > 100)
    throw OptionError("pitches_deg", "give 1..100 angles");
  for (double p : pitches_deg)
    if (!(std::abs(p) <= 80)) throw OptionError("pitches_deg", "angles within [-80, 80]");
  if (per_view < 1)
    throw OptionError("per_view", "must be at least 1 (zero samples asked for)");
  if (per_view > 1000000) throw OptionError("per_view", "at most 1000000");
  if (size < 16 || size > 1024) throw OptionError("size", "must be 16..1024");
  if (threads < 0 || threads > 256) throw OptionError("threads", "must be 0..256");
  if (chunk_size < 1 || chunk_size > 65536)
    throw OptionError("chunk_size", "must be 1..65536");
  if (shard_count < 1 || shard_index < 0 || shard_index >= shard_count)
    throw OptionError("shard_index", "expected i/N with 0 <= i < N");
  WithinField("perturbation", [&] { perturbation.Check(); });
}

long SynthOptions::total_samples() const {
  std::set<std::string> labels;
  for (const std::string& name : letters) labels.insert(LabelOfEntry(name));
  const size_t letter_count = letters.empty() ? StaticLetters().size() : labels.size();
  return long(letter_count) * views * long(pitches_deg.size()) * (back_views ? 2 : 1) *
         per_view;
}

glm::dvec3 SegmentedBackground(const SampleParams& params, const SkinColorModel& skin) {
  std::mt19937_64 rng(SplitMix64(params.seed ^ 0xbac6c0105ULL));
  // One in ten near the skin's own colour (where segmentation errs), the
  // rest anywhere; each channel 0..1.
  if (Uniform(rng, 0, 1) < 0.1) {
    glm::dvec3 c;
    for (int k = 0; k < 3; ++k)
      c[k] = std::clamp(skin.mean_rgb[k] / 255.0 * Uniform(rng, 0.6, 1.25), 0.0, 1.0);
    return c;
  }
  return {Uniform(rng, 0, 1), Uniform(rng, 0, 1), Uniform(rng, 0, 1)};
}

Sample RenderSample(Renderer& renderer, const SampleParams& params,
                    const std::shared_ptr<const Image8>& texture, int size,
                    const SkinColorModel* segment_with) {
  RenderResult result =
      renderer.Render(SampleRequest(renderer.rig(), params, texture, size, segment_with));
  if (segment_with) SegmentInTheLoop(*segment_with, &result);
  Sample sample{params, std::move(result.grey), std::move(result.mask)};
  DegradeSample(params, &sample.grey);
  return sample;
}

namespace {

// The entries a database holds and their labels: alternates (LETTER~FORM)
// share their letter's label.
struct LetterEntries {
  std::vector<HandPose> poses;      // per entry
  std::vector<int> label_of_entry;  // per entry, into labels
  std::vector<std::string> labels;
};

LetterEntries ResolveLetters(const PoseLibrary& library,
                             const std::vector<std::string>& letters) {
  LetterEntries entries;
  for (const std::string& name : letters) {
    if (!library.Has(name))
      throw OptionError("letters", "the pose library has no entry '" + name + "'");
    entries.poses.push_back(library.Get(name).pose);
    const std::string label = LabelOfEntry(name);
    const auto it = std::find(entries.labels.begin(), entries.labels.end(), label);
    entries.label_of_entry.push_back(int(it - entries.labels.begin()));
    if (it == entries.labels.end()) entries.labels.push_back(label);
  }
  return entries;
}

// Where each entry's samples lie: letter after letter (its samples
// together), within a letter entry after entry (the library's first), each
// view's together. A letter's per_view samples a view are shared among its
// entries, the first ones taking the remainder (an entry gets none where
// per_view is below the letter's entry count).
class EntryLayout {
 public:
  EntryLayout(const LetterEntries& entries, int letter_per_view, long views) {
    const size_t n = entries.poses.size();
    std::vector<int> forms_of_label(entries.labels.size(), 0);
    for (size_t e = 0; e < n; ++e) ++forms_of_label[entries.label_of_entry[e]];
    per_view_.resize(n);
    for (size_t label = 0; label < entries.labels.size(); ++label) {
      int rank = 0;
      for (size_t e = 0; e < n; ++e) {
        if (entries.label_of_entry[e] != int(label)) continue;
        const int forms = forms_of_label[label];
        per_view_[e] =
            letter_per_view / forms + (rank++ < letter_per_view % forms ? 1 : 0);
        if (per_view_[e] == 0) continue;
        order_.push_back(int(e));
        starts_.push_back(total_);
        total_ += per_view_[e] * views;
      }
    }
  }
  long total() const { return total_; }
  // The entry and view of sample `index` (0 <= index < total()).
  std::pair<int, int> Locate(long index) const {
    const size_t at = size_t(std::upper_bound(starts_.begin(), starts_.end(), index) -
                             starts_.begin()) -
                      1;
    const int entry = order_[at];
    return {entry, int((index - starts_[at]) / per_view_[size_t(entry)])};
  }

 private:
  std::vector<int> per_view_;  // per entry
  std::vector<int> order_;     // the entries with samples, in the database's order
  std::vector<long> starts_;   // per element of order_, its first sample's index
  long total_ = 0;
};

// The lock's name: one run per folder (per shard) at a time, since a second
// would do the whole job again beside the first.
std::string LockName(const SynthOptions& options) {
  return options.shard_count > 1 ? ".synth-lock-" + std::to_string(options.shard_index) +
                                       "-of-" + std::to_string(options.shard_count)
                                 : ".synth-lock";
}

// Records the options this folder's chunks are made with, or checks that a
// resumed run's match them (and clears what a killed run left half written).
void CheckOrWriteState(const std::string& out_dir, const Json& generator) {
  std::error_code ec;
  const std::string state_path = (fs::path(out_dir) / ".synth-state.json").string();
  if (fs::exists(state_path, ec)) {
    const Json state = ReadJsonFile(state_path);
    if (!state.contains("generator") || state["generator"] != generator)
      throw FileError(
          out_dir,
          "holds a generation with other options or another profile; use a new folder");
    RemoveStaleTemporaries(out_dir);  // the chunk a killed run was writing
  } else {
    WriteJsonFile(state_path, Json{{"format", "sleight-synth-state"},
                                   {"version", kStateVersion},
                                   {"generator", generator}});
  }
}

// What every chunk of one run renders with.
struct ChunkRendering {
  const HandRig& rig;
  const UserProfile& profile;
  const SynthOptions& options;
  const LetterEntries& entries;
  const EntryLayout& layout;
  const std::vector<std::pair<double, double>>& views;
  std::shared_ptr<const Image8> texture;
  CollisionChecker checker;
  double distance;
};

// The `count` samples from `first` on, drawn from their indices' seeds,
// rendered on the pool and degraded and compressed on its threads.
std::vector<PackedSample> RenderChunk(const ChunkRendering& r, RenderPool& pool,
                                      long first, long count) {
  const SynthOptions& options = r.options;
  std::vector<SampleParams> params(count);
  std::vector<PackedSample> samples(count);
  pool.Run(
      size_t(count),
      [&](size_t k) {
        const long index = first + long(k);
        const auto [entry, view] = r.layout.Locate(index);
        params[k] = DrawSample(
            SplitMix64(options.seed * 0x100000001b3ULL + uint64_t(index)), entry, view,
            r.views[view].first, r.views[view].second, r.entries.poses, r.profile.shape,
            r.distance, r.checker, options.perturbation);
        params[k].label = r.entries.label_of_entry[size_t(entry)];
        return SampleRequest(r.rig, params[k], r.texture, options.size,
                             options.segment ? &r.profile.skin : nullptr);
      },
      [&](size_t k, RenderResult& result) {
        if (options.segment) SegmentInTheLoop(r.profile.skin, &result);
        // Degrade and compress here, on the render threads.
        Sample sample{params[k], std::move(result.grey), std::move(result.mask)};
        DegradeSample(sample.params, &sample.grey);
        samples[k] = Pack(sample);
      });
  return samples;
}

// The record of chunk `c`, already complete at `path` with `count` samples.
ChunkInfo KeptChunkInfo(size_t c, long count, const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  return {ChunkName(c), count, Crc32(bytes), long(bytes.size())};
}

// Writes chunk `c` on its own thread, so that it is written while the next
// one renders, after waiting for the one before (`writer`).
void WriteChunkInBackground(std::vector<PackedSample> samples, size_t c,
                            const std::string& path, const SynthOptions& options,
                            std::vector<ChunkInfo>* infos, std::future<void>* writer) {
  if (writer->valid()) writer->get();
  const long count = long(samples.size());
  *writer = std::async(
      std::launch::async, [infos, c, count, path, options, packed = std::move(samples)] {
        const std::string bytes = EncodeChunk(packed, options.size, options.size);
        WriteFileAtomically(path, bytes);
        (*infos)[c] = {ChunkName(c), count, Crc32(bytes), long(bytes.size())};
      });
}

// The manifest of a whole database, or of this shard's chunks.
void WriteDatabaseManifest(const std::string& out_dir, const SynthOptions& options,
                           const std::vector<std::string>& labels,
                           const std::vector<std::pair<double, double>>& views,
                           long total, const Json& generator,
                           const std::vector<ChunkInfo>& infos) {
  DatabaseManifest manifest;
  manifest.width = manifest.height = options.size;
  manifest.labels = labels;
  manifest.views = views;
  manifest.samples = total;
  manifest.chunk_size = options.chunk_size;
  manifest.generator = generator;
  if (options.shard_count == 1) {
    manifest.chunks = infos;
    WriteJsonFile((fs::path(out_dir) / "manifest.json").string(), manifest.ToJson());
    return;
  }
  Json shard = manifest.ToJson();
  shard["format"] = "sleight-db-shard";
  shard["shard"] = {{"index", options.shard_index}, {"count", options.shard_count}};
  Json mine_list = Json::array();
  for (size_t c = 0; c < infos.size(); ++c)
    if (int(c % options.shard_count) == options.shard_index)
      mine_list.push_back({{"index", c},
                           {"file", infos[c].file},
                           {"count", infos[c].count},
                           {"crc32", infos[c].crc32},
                           {"bytes", infos[c].bytes}});
  shard["chunks"] = mine_list;
  shard["total_chunks"] = infos.size();
  WriteJsonFile(
      (fs::path(out_dir) / ShardManifestName(options.shard_index, options.shard_count))
          .string(),
      shard);
}

// The database's entries: options.letters (the 24 letters if empty) and,
// where options.builtin_forms, their built-in forms after them.
std::vector<std::string> EntriesToRender(const SynthOptions& options) {
  const std::vector<std::string> letters =
      options.letters.empty() ? StaticLetters() : options.letters;
  return options.builtin_forms ? WithForms(letters, PoseLibrary::BuiltinForms())
                               : letters;
}

// `library` with the built-in letter forms (where options.builtin_forms; a
// form of the same name in `library`, a user's, stays).
PoseLibrary WithBuiltinForms(const PoseLibrary& library, const SynthOptions& options) {
  PoseLibrary out = library;
  if (!options.builtin_forms) return out;
  for (const LibraryPose& form : PoseLibrary::BuiltinForms().entries())
    if (!out.Has(form.name)) out.Set(form);
  return out;
}

void CreateFolder(const std::string& dir) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) throw FileError(dir, "cannot create the database folder: " + ec.message());
}

// The samples of the chunks this shard makes.
long SamplesOfShard(const SynthOptions& options, long total, size_t chunks) {
  long mine = 0;
  for (size_t c = 0; c < chunks; ++c)
    if (int(c % options.shard_count) == options.shard_index)
      mine += std::min<long>(options.chunk_size, total - long(c) * options.chunk_size);
  return mine;
}

}  // namespace

void AddProfileForms(const UserProfile& profile, PoseLibrary* library,
                     SynthOptions* options) {
  if (profile.forms.entries().empty()) return;
  library->Merge(profile.forms);
  options->letters = WithForms(
      options->letters.empty() ? StaticLetters() : options->letters, profile.forms);
}

SynthReport GenerateDatabase(const HandRig& rig, const UserProfile& profile,
                             const PoseLibrary& library, const SynthOptions& options,
                             const std::string& out_dir, const SynthProgress& progress) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  const std::vector<std::string> letters = EntriesToRender(options);
  const PoseLibrary library_and_forms = WithBuiltinForms(library, options);
  const LetterEntries entries = ResolveLetters(library_and_forms, letters);
  const std::vector<std::pair<double, double>> views = Views(options);
  const EntryLayout layout(entries, options.per_view, long(views.size()));
  const long total = layout.total();
  const size_t chunks = size_t((total + options.chunk_size - 1) / options.chunk_size);

  CreateFolder(out_dir);
  const FolderLock lock(out_dir, LockName(options));
  const Json generator = GeneratorJson(options, letters, profile, library_and_forms);
  CheckOrWriteState(out_dir, generator);

  const ChunkRendering rendering{rig,
                                 profile,
                                 options,
                                 entries,
                                 layout,
                                 views,
                                 std::make_shared<Image8>(profile.texture),
                                 CollisionChecker(rig, profile.shape),
                                 kDefaultCameraDistanceM * profile.shape.scale};
  RenderPool pool(rig, options.threads);

  SynthReport report;
  report.samples = total;
  std::vector<ChunkInfo> infos(chunks);
  long done = 0;
  const long mine = SamplesOfShard(options, total, chunks);
  std::future<void> writer;
  for (size_t c = 0; c < chunks; ++c) {
    if (int(c % options.shard_count) != options.shard_index) continue;
    const long first = long(c) * options.chunk_size;
    const long count = std::min<long>(options.chunk_size, total - first);
    const std::string path = (fs::path(out_dir) / ChunkName(c)).string();
    if (ChunkIsComplete(path, count)) {
      ++report.chunks_kept;
      infos[c] = KeptChunkInfo(c, count, path);
    } else {
      std::vector<PackedSample> samples = RenderChunk(rendering, pool, first, count);
      WriteChunkInBackground(std::move(samples), c, path, options, &infos, &writer);
      report.rendered += count;
      ++report.chunks_written;
    }
    done += count;
    if (progress) progress(done, mine);
  }

  if (writer.valid()) writer.get();  // rethrows a write error (a full disk)
  WriteDatabaseManifest(out_dir, options, entries.labels, views, total, generator, infos);
  report.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  report.samples_per_s = report.seconds > 0 ? report.rendered / report.seconds : 0;
  return report;
}

Image8 DatabaseSheet(const DatabaseReader& reader, int per_letter, uint64_t seed,
                     const std::string& title) {
  if (per_letter < 1 || per_letter > 64) throw OptionError("per_letter", "must be 1..64");
  const DatabaseManifest& m = reader.manifest();
  CheckSheetMemory(long(m.labels.size()) * per_letter, m.width, m.height, "per_letter",
                   {"per_letter"});
  // Reservoir sampling per label.
  std::mt19937_64 rng(seed);
  std::vector<std::vector<Sample>> picked(m.labels.size());
  std::vector<long> seen(m.labels.size(), 0);
  reader.ForEach([&](long, const Sample& s) {
    const int label = s.params.label;
    if (label < 0 || label >= int(m.labels.size())) return;
    ++seen[label];
    if (int(picked[label].size()) < per_letter) {
      picked[label].push_back(s);
    } else {
      const long j = std::uniform_int_distribution<long>(0, seen[label] - 1)(rng);
      if (j < per_letter) picked[label][size_t(j)] = s;
    }
  });
  std::vector<SheetTile> tiles;
  for (size_t l = 0; l < picked.size(); ++l)
    for (const Sample& s : picked[l]) {
      char caption[64];
      std::snprintf(caption, sizeof caption, "%s %+.0f", m.labels[l].c_str(),
                    s.params.view_yaw_deg);
      tiles.push_back({s.grey, caption});
    }
  if (tiles.empty()) throw FileError(title, "the database has no samples");
  return ComposeContactSheet(tiles, per_letter, title);
}

ShardManifest ShardManifestFromJson(const JsonView& view) {
  view.CheckFormat("sleight-db-shard", 1);
  ShardManifest shard;
  shard.json = view.json();
  shard.generator = view.At("generator").json();
  shard.total_chunks = size_t(view.At("total_chunks").IntIn(0, 1 << 30));
  for (const JsonView& c : view.At("chunks").Elements()) {
    const size_t index = size_t(c.At("index").IntIn(0, int(shard.total_chunks) - 1));
    ChunkInfo info = ChunkInfoFromJson(c);
    // Merge copies each chunk under its name: a name that is not its index's
    // could overwrite another chunk, or the manifest.
    if (info.file != ChunkName(index))
      c.At("file").Fail("expected " + ChunkName(index) + " for index " +
                        std::to_string(index));
    shard.chunks.push_back({index, std::move(info)});
  }
  return shard;
}

namespace {

// What the shard folders hold: the first manifest (its labels and views
// become the merged one's) and, by index, each chunk and its shard's folder.
// Only what the shards list is held, whatever total they claim.
struct ShardSet {
  Json first;
  std::string first_source;
  size_t total_chunks = 0;
  std::map<size_t, std::pair<ChunkInfo, std::string>> chunks;
};

// The shard manifests (shard-I-of-N.json) in one shard folder.
std::vector<std::string> ShardManifestsIn(const std::string& dir) {
  std::vector<std::string> manifests;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw FileError(dir, "no such shard folder");
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("shard-", 0) == 0 && entry.path().extension() == ".json")
      manifests.push_back(entry.path().string());
  }
  if (manifests.empty())
    throw FileError(dir, "no shard manifest (shard-I-of-N.json): unfinished shard?");
  return manifests;
}

// Every shard's manifest, checked to be of one generation, and every chunk
// listed once.
ShardSet ReadShards(const std::vector<std::string>& shard_dirs) {
  ShardSet set;
  for (const std::string& dir : shard_dirs) {
    for (const std::string& path : ShardManifestsIn(dir)) {
      const Json json = ReadJsonFile(path);
      const ShardManifest shard = ShardManifestFromJson(JsonView(json, path));
      if (set.first.is_null()) {
        set.first = shard.json;
        set.first_source = path;
        set.total_chunks = shard.total_chunks;
      } else if (shard.generator != set.first["generator"] ||
                 shard.total_chunks != set.total_chunks) {
        throw FileError(path, "made with other options than " + set.first_source);
      }
      for (const auto& [index, info] : shard.chunks)
        if (!set.chunks.emplace(index, std::make_pair(info, dir)).second)
          throw FileError(path, "chunk " + std::to_string(index) + " is in two shards");
    }
  }
  for (size_t c = 0; c < set.total_chunks; ++c)
    if (!set.chunks.count(c))
      throw FileError(
          shard_dirs.front(),
          "chunk " + std::to_string(c) + " is in none of the shards: a shard is missing");
  return set;
}

// The joined manifest: the first shard's, listing every chunk.
DatabaseManifest JoinedManifest(const ShardSet& set) {
  Json m = set.first;
  m["format"] = "sleight-db";
  m.erase("shard");
  m.erase("total_chunks");
  m["chunks"] = Json::array();
  long total = 0;
  for (const auto& [index, chunk] : set.chunks) {
    const ChunkInfo& c = chunk.first;
    m["chunks"].push_back(
        {{"file", c.file}, {"count", c.count}, {"crc32", c.crc32}, {"bytes", c.bytes}});
    total += c.count;
  }
  m["samples"] = total;
  return DatabaseManifest::FromJson(JsonView(m, set.first_source));
}

// The chunk's bytes, checked against its shard manifest's size and CRC.
std::string VerifiedChunkBytes(const ChunkInfo& info, const std::string& from) {
  std::string bytes = ReadFileBytes(from);
  if (long(bytes.size()) != info.bytes || Crc32(bytes) != info.crc32)
    throw FileError(from, "corrupt or truncated (differs from its shard manifest)");
  return bytes;
}

// Copies every chunk into `out_dir` and writes the manifest; a failure (a
// full disk) takes back what this merge wrote.
void CopyMergedChunks(const ShardSet& set, const DatabaseManifest& manifest,
                      const std::string& out_dir) {
  std::error_code ec;
  const bool made_folder = !fs::exists(out_dir, ec);
  fs::create_directories(out_dir, ec);
  if (ec) throw FileError(out_dir, "cannot create the database folder: " + ec.message());
  std::vector<std::string> written;
  try {
    for (const auto& [index, chunk] : set.chunks) {
      const auto& [info, dir] = chunk;
      const std::string from = (fs::path(dir) / info.file).string();
      const std::string to = (fs::path(out_dir) / info.file).string();
      if (fs::absolute(from) == fs::absolute(to)) continue;
      WriteFileAtomically(to, VerifiedChunkBytes(info, from));
      written.push_back(to);
    }
    WriteJsonFile((fs::path(out_dir) / "manifest.json").string(), manifest.ToJson());
  } catch (...) {
    for (const std::string& path : written) fs::remove(path, ec);
    if (made_folder) fs::remove(out_dir, ec);  // only if empty: nothing of anyone else's
    throw;
  }
}

}  // namespace

void MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir) {
  if (shard_dirs.empty()) throw OptionError("synth merge: give the shard folders");
  const ShardSet set = ReadShards(shard_dirs);
  // Everything that can fail on the inputs before anything is written: the
  // joined manifest, and every chunk against its shard's size and CRC.
  const DatabaseManifest manifest = JoinedManifest(set);
  for (const auto& [index, chunk] : set.chunks)
    VerifiedChunkBytes(chunk.first, (fs::path(chunk.second) / chunk.first.file).string());
  CopyMergedChunks(set, manifest, out_dir);
}

}  // namespace sleight
