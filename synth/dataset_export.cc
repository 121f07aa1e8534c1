#include "synth/dataset_export.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "fit/skin_segmentation.h"
#include "render/landmarks.h"
#include "render/render_pool.h"
#include "synth/database.h"
#include "synth/generator.h"
#include "util/atomic_file.h"
#include "util/choices.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/tar_writer.h"

namespace sleight {
namespace fs = std::filesystem;

namespace {

constexpr int kExportStateVersion = 1;
constexpr int kDatasetVersion = 1;

std::string Key(long index) {
  char key[16];
  std::snprintf(key, sizeof key, "%09ld", index);
  return key;
}

std::string PartName(size_t part) {
  char name[24];
  std::snprintf(name, sizeof name, "part-%06zu", part);
  return name;
}

double Rounded(double value, double step) { return std::round(value / step) * step; }

// The renderer's camera frame (y up, z backward) to OpenCV's (y down, z forward).
glm::dvec3 ToOpenCvFrame(const glm::dvec3& p) { return {p.x, -p.y, -p.z}; }

Json MatrixJson(const glm::dmat4& m) {  // rows
  Json rows = Json::array();
  for (int r = 0; r < 4; ++r)
    rows.push_back({Rounded(m[0][r], 1e-9), Rounded(m[1][r], 1e-9),
                    Rounded(m[2][r], 1e-9), Rounded(m[3][r], 1e-9)});
  return rows;
}

Json CameraJson(const Camera& camera) {
  const Intrinsics& k = camera.intrinsics;
  glm::dmat4 flip(1.0);
  flip[1][1] = flip[2][2] = -1;
  return Json{{"width", k.width},
              {"height", k.height},
              {"K", {{k.fx, 0, k.cx}, {0, k.fy, k.cy}, {0, 0, 1}}},
              {"cam_from_world", MatrixJson(flip * camera.cam_from_world)}};
}

int Visibility(const glm::dvec2& px, double depth_m, const ImageF& depth,
               double tolerance_m) {
  const int u = int(std::floor(px.x)), v = int(std::floor(px.y));
  if (u < 0 || v < 0 || u >= depth.width || v >= depth.height) return 0;
  const float surface = depth.at(u, v);
  return (!std::isfinite(surface) || depth_m <= surface + tolerance_m) ? 2 : 1;
}

// [x, y, w, h] around the mask's pixels; null for an empty mask.
Json BoundingBoxJson(const Image8& mask) {
  int x0 = mask.width, y0 = mask.height, x1 = -1, y1 = -1;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x)
      if (mask.at(x, y)) {
        x0 = std::min(x0, x), x1 = std::max(x1, x);
        y0 = std::min(y0, y), y1 = std::max(y1, y);
      }
  if (x1 < 0) return nullptr;
  return {x0, y0, x1 - x0 + 1, y1 - y0 + 1};
}

std::vector<uint16_t> DepthUnits(const ImageF& depth) {
  std::vector<uint16_t> units(depth.pixels.size(), 0);
  for (size_t i = 0; i < units.size(); ++i) {
    const double d = depth.pixels[i];
    if (std::isfinite(d) && d > 0)
      units[i] = uint16_t(std::min(65535.0, std::round(d / kDepthUnitM)));
  }
  return units;
}

struct ExportedSample {
  std::string key;
  std::vector<std::pair<std::string, std::string>> files;  // "grey.png" -> bytes
  Json record;                                             // KEY.json
};

// Everything the dataset says of one sample, and its images.
ExportedSample ExportSample(const HandRig& rig, long index, const Sample& sample,
                            const DatabaseManifest& manifest, RenderResult& render,
                            const DatasetExportOptions& options) {
  const SampleParams& p = sample.params;
  const Camera camera = SampleCamera(rig, p, manifest.width);
  const HandLandmarks landmarks = ComputeLandmarks(rig, p.shape, p.pose, camera);
  Json image_px = Json::array(), camera_m = Json::array();
  for (int i = 0; i < kNumLandmarks; ++i) {
    const glm::dvec3 x = ToOpenCvFrame(landmarks.camera_m[i]);
    image_px.push_back(
        {Rounded(landmarks.image_px[i].x, 1e-3), Rounded(landmarks.image_px[i].y, 1e-3)});
    camera_m.push_back({Rounded(x.x, 1e-6), Rounded(x.y, 1e-6), Rounded(x.z, 1e-6)});
  }
  const Json visible = KeypointVisibility(landmarks, render.depth, p.shape);
  Json values = Json::object();
  const auto numbers = p.ToValues();
  for (int i = 0; i < SampleParams::kNumValues; ++i)
    values[SampleParams::ValueNames()[size_t(i)]] = numbers[size_t(i)];

  ExportedSample out;
  out.key = Key(index);
  out.record =
      Json{{"key", out.key},
           {"index", index},
           {"seed", p.seed},
           {"letter", manifest.labels[size_t(p.label)]},
           {"label", p.label},
           {"view", p.view},
           {"params", values},
           {"camera", CameraJson(camera)},
           {"keypoints",
            {{"image_px", image_px}, {"camera_m", camera_m}, {"visibility", visible}}},
           {"bbox_px", BoundingBoxJson(sample.mask)}};
  out.files.emplace_back("grey.png", EncodePng(sample.grey));
  out.files.emplace_back("mask.png", EncodePng(sample.mask));
  if (options.rgb) {
    DegradeSample(p, &render.color);
    out.files.emplace_back("rgb.png", EncodePng(render.color));
  }
  if (options.depth)
    out.files.emplace_back(
        "depth.png",
        EncodePng16(render.depth.width, render.depth.height, DepthUnits(render.depth)));
  if (options.labels) out.files.emplace_back("labels.png", EncodePng(render.labels));
  return out;
}

void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), std::streamsize(bytes.size()));
  if (!out.flush()) throw FileError(path, "cannot write (disk full?)");
}

// COCO's image and annotation entries of a sample.
std::pair<Json, Json> CocoEntries(const ExportedSample& s, const Sample& sample,
                                  const std::string& part,
                                  const DatasetExportOptions& options) {
  const long id = s.record["index"].get<long>() + 1;  // COCO ids start at 1
  Json keypoints = Json::array();
  int labelled = 0;
  for (int i = 0; i < kNumLandmarks; ++i) {
    const int v = s.record["keypoints"]["visibility"][size_t(i)];
    const Json& uv = s.record["keypoints"]["image_px"][size_t(i)];
    keypoints.push_back(v ? uv[0] : Json(0));
    keypoints.push_back(v ? uv[1] : Json(0));
    keypoints.push_back(v);
    labelled += v > 0;
  }
  long area = 0;
  for (uint8_t m : sample.mask.pixels) area += m > 0;
  const std::string stem = part + "/" + s.key;
  const Json image{{"id", id},
                   {"file_name", stem + (options.rgb ? ".rgb.png" : ".grey.png")},
                   {"mask_file_name", stem + ".mask.png"},
                   {"width", sample.mask.width},
                   {"height", sample.mask.height},
                   {"camera", s.record["camera"]}};
  const Json annotation{{"id", id},
                        {"image_id", id},
                        {"category_id", 1},
                        {"keypoints", keypoints},
                        {"num_keypoints", labelled},
                        {"bbox", s.record["bbox_px"].is_null() ? Json::array({0, 0, 0, 0})
                                                               : s.record["bbox_px"]},
                        {"area", area},
                        {"iscrowd", 0},
                        {"segmentation", MaskRleJson(sample.mask)},
                        {"letter", s.record["letter"]},
                        {"view", s.record["view"]},
                        {"keypoints_3d_m", s.record["keypoints"]["camera_m"]}};
  return {image, annotation};
}

// One part of the dataset, written under a hidden temporary name in the
// partial folder and renamed into place when complete: a part that exists
// is whole.
class PartWriter {
 public:
  PartWriter(DatasetFormat format, const std::string& partial_dir,
             const std::string& part, const DatasetExportOptions& options)
      : format_(format), options_(options), part_(part) {
    final_path_ = (fs::path(partial_dir) /
                   (format == DatasetFormat::kWebDataset ? part + ".tar" : part))
                      .string();
    tmp_path_ = (fs::path(partial_dir) /
                 ("." + fs::path(final_path_).filename().string() + ".tmp"))
                    .string();
    std::error_code ec;
    fs::remove_all(tmp_path_, ec);
    if (format == DatasetFormat::kWebDataset) {
      tar_stream_.open(tmp_path_, std::ios::binary | std::ios::trunc);
      if (!tar_stream_) throw FileError(tmp_path_, "cannot create");
      tar_ = std::make_unique<TarWriter>(&tar_stream_);
    } else if (!fs::create_directory(tmp_path_, ec)) {
      throw FileError(tmp_path_, "cannot create: " + ec.message());
    }
  }

  void Add(const ExportedSample& s, const Sample& sample) {
    const std::string record = s.record.dump() + "\n";
    if (format_ == DatasetFormat::kWebDataset) {
      tar_->Add(s.key + ".json", record);
      for (const auto& [name, bytes] : s.files) tar_->Add(s.key + "." + name, bytes);
      return;
    }
    for (const auto& [name, bytes] : s.files) WriteBytes(File(s.key + "." + name), bytes);
    if (format_ == DatasetFormat::kFolder) {
      WriteBytes(File(s.key + ".json"), record);
    } else {
      auto [image, annotation] = CocoEntries(s, sample, part_, options_);
      coco_images_.push_back(std::move(image));
      coco_annotations_.push_back(std::move(annotation));
    }
  }

  void Commit() {
    if (format_ == DatasetFormat::kWebDataset) {
      tar_->Finish();
      if (!tar_stream_.flush()) throw FileError(tmp_path_, "cannot write (disk full?)");
      tar_stream_.close();
    } else if (format_ == DatasetFormat::kCoco) {
      WriteBytes(
          File("annotations.json"),
          Json{{"images", coco_images_}, {"annotations", coco_annotations_}}.dump() +
              "\n");
    }
    std::error_code ec;
    fs::rename(tmp_path_, final_path_, ec);
    if (ec)
      throw FileError(final_path_,
                      "cannot rename the finished part into place: " + ec.message());
  }

 private:
  std::string File(const std::string& name) const {
    return (fs::path(tmp_path_) / name).string();
  }

  DatasetFormat format_;
  const DatasetExportOptions& options_;
  std::string part_, final_path_, tmp_path_;
  std::ofstream tar_stream_;
  std::unique_ptr<TarWriter> tar_;
  Json coco_images_ = Json::array(), coco_annotations_ = Json::array();
};

bool PartIsComplete(DatasetFormat format, const std::string& partial_dir,
                    const std::string& part) {
  std::error_code ec;
  const fs::path path = fs::path(partial_dir) /
                        (format == DatasetFormat::kWebDataset ? part + ".tar" : part);
  return format == DatasetFormat::kWebDataset ? fs::is_regular_file(path, ec)
                                              : fs::is_directory(path, ec);
}

Json OptionsJson(const DatasetExportOptions& o) {
  return Json{{"format", DatasetFormatName(o.format)},
              {"rgb", o.rgb},
              {"depth", o.depth},
              {"labels", o.labels}};
}

// What a resumed run must match: the options and the database's chunks.
Json StateJson(const DatasetExportOptions& options, const DatabaseManifest& manifest) {
  Json chunks = Json::array();
  for (const ChunkInfo& c : manifest.chunks) chunks.push_back({c.file, c.crc32});
  return Json{{"format", "sleight-export-state"},
              {"version", kExportStateVersion},
              {"options", OptionsJson(options)},
              {"chunks", chunks}};
}

Json DatasetJson(const DatabaseManifest& manifest, const DatasetExportOptions& options,
                 const std::string& db_dir) {
  Json images = {"grey", "mask"};
  if (options.rgb) images.push_back("rgb");
  if (options.depth) images.push_back("depth");
  if (options.labels) images.push_back("labels");
  Json parts = Json::array(), views = Json::array(), bones = Json::array();
  for (size_t c = 0; c < manifest.chunks.size(); ++c)
    parts.push_back({{"name", PartName(c)}, {"samples", manifest.chunks[c].count}});
  for (const auto& [yaw, pitch] : manifest.views) views.push_back({yaw, pitch});
  for (const auto& [a, b] : kLandmarkConnections) bones.push_back({a, b});
  return Json{{"format", "sleight-dataset"},
              {"version", kDatasetVersion},
              {"layout", DatasetFormatName(options.format)},
              {"database", fs::absolute(db_dir).lexically_normal().string()},
              {"samples", manifest.samples},
              {"width", manifest.width},
              {"height", manifest.height},
              {"labels", manifest.labels},
              {"views_deg", views},
              {"images", images},
              {"depth_unit_m", kDepthUnitM},
              {"values", SampleParams::ValueNames()},
              {"keypoint_names", LandmarkNamesJson()},
              {"keypoint_bones", bones},
              {"camera_frame",
               "OpenCV: x right, y down, z forward, metres; pixel (i, j) covers [i, i+1) "
               "x [j, j+1)"},
              {"visibility", "2 visible, 1 hidden by the hand, 0 out of the frame"},
              {"parts", parts},
              {"generator", manifest.generator}};
}

// annotations.json of every part, streamed: no more than one part's
// entries are in memory at a time.
void WriteCocoAnnotations(const std::string& partial_dir,
                          const DatabaseManifest& manifest) {
  Json bones = Json::array();
  for (const auto& [a, b] : kLandmarkConnections)
    bones.push_back({a + 1, b + 1});  // COCO counts from 1
  const Json categories = Json::array({{{"id", 1},
                                        {"name", "hand"},
                                        {"supercategory", "person"},
                                        {"keypoints", LandmarkNamesJson()},
                                        {"skeleton", bones}}});
  const std::string path = (fs::path(partial_dir) / "annotations.json").string();
  WriteAtomically(path, [&](const std::string& tmp) {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    out << "{\"info\": "
        << Json{{"description", "Sleight rendered hands"}, {"version", kDatasetVersion}}
               .dump()
        << ",\n\"categories\": " << categories.dump();
    for (const char* section : {"images", "annotations"}) {
      out << ",\n\"" << section << "\": [";
      bool first = true;
      for (size_t c = 0; c < manifest.chunks.size(); ++c) {
        const std::string part_file =
            (fs::path(partial_dir) / PartName(c) / "annotations.json").string();
        const Json part = ReadJsonFile(part_file);
        for (const Json& entry : part.at(section)) {
          out << (first ? "\n" : ",\n") << entry.dump();
          first = false;
        }
      }
      out << "]";
    }
    out << "}\n";
    if (!out.flush()) throw FileError(path, "cannot write (disk full?)");
  });
}

void CheckTexture(const DatabaseManifest& manifest, const Image8* texture,
                  const std::string& db_dir) {
  if (!texture)
    throw OptionError::Needs("rgb", "profile",
                             "the profile " + db_dir + " was rendered with");
  const Json& generator = manifest.generator;
  if (!generator.is_object() || !generator.contains("profile") ||
      !generator["profile"].contains("texture_crc32"))
    return;  // a database that does not record its texture: nothing to check against
  const uint32_t crc = Crc32(std::string(texture->pixels.begin(), texture->pixels.end()));
  if (generator["profile"]["texture_crc32"] != crc)
    throw OptionError("profile",
                      "its texture is not the one " + db_dir + " was rendered with");
}

// Renders what the options need of each sample (depth always: it decides
// the keypoints' visibility) and exports the samples [first, first + n).
void ExportBatch(const HandRig& rig, RenderPool& pool, const std::vector<Sample>& samples,
                 size_t first, size_t n, long first_index,
                 const DatabaseManifest& manifest,
                 const std::shared_ptr<const Image8>& texture,
                 const SkinColorModel* segmented_with,
                 const DatasetExportOptions& options, PartWriter* writer) {
  std::vector<ExportedSample> exported(n);
  pool.Run(
      n,
      [&](size_t k) {
        RenderRequest request = SampleRequest(rig, samples[first + k].params, texture,
                                              manifest.width, segmented_with);
        request.outputs = kOutputDepth;
        if (options.rgb) request.outputs |= kOutputColor;
        if (options.labels) request.outputs |= kOutputLabels;
        return request;
      },
      [&](size_t k, RenderResult& r) {
        exported[k] = ExportSample(rig, first_index + long(first + k), samples[first + k],
                                   manifest, r, options);
      });
  for (size_t k = 0; k < n; ++k) writer->Add(exported[k], samples[first + k]);
}

constexpr NamedChoice<DatasetFormat> kFormats[] = {{DatasetFormat::kFolder, "folder"},
                                                   {DatasetFormat::kCoco, "coco"},
                                                   {DatasetFormat::kWebDataset, "wds"}};

}  // namespace

DatasetFormat ParseDatasetFormat(const std::string& name) {
  return ParseChoice<DatasetFormat>(kFormats, name, "format");
}
const char* DatasetFormatName(DatasetFormat format) {
  return ChoiceName<DatasetFormat>(kFormats, format);
}

void DatasetExportOptions::Check() const {
  if (threads < 0 || threads > 256) throw OptionError("threads", "must be 0..256");
  if (batch < 1 || batch > 1 << 16)
    throw OptionError("batch", "must be 1..65536 samples");
}

Side DatabaseHand(const DatabaseManifest& manifest, const std::string& db_dir) {
  const std::string hand = HandOfGenerator(manifest.generator);
  if (hand.empty()) return Side::kRight;
  if (hand != "left" && hand != "right")
    throw FileError((fs::path(db_dir) / "manifest.json").string(),
                    "key 'generator.profile.hand': expected left or right");
  return ParseSide(hand);
}

Side DatabaseHand(const std::string& db_dir) {
  return DatabaseHand(DatabaseReader(db_dir).manifest(), db_dir);
}

std::array<int, kNumLandmarks> KeypointVisibility(const HandLandmarks& landmarks,
                                                  const ImageF& depth,
                                                  const HandShape& shape) {
  std::array<int, kNumLandmarks> flags{};
  for (int i = 0; i < kNumLandmarks; ++i) {
    const bool deep = i == 0 || i == 1 || (i >= 5 && (i - 5) % 4 == 0);
    const double tolerance =
        (deep ? kDeepKeypointM : kShallowKeypointM) * shape.scale * shape.thickness;
    flags[size_t(i)] =
        Visibility(landmarks.image_px[i], -landmarks.camera_m[i].z, depth, tolerance);
  }
  return flags;
}

Json MaskRleJson(const Image8& mask) {
  Json counts = Json::array();
  long run = 0;
  bool on = false;
  for (int x = 0; x < mask.width; ++x)
    for (int y = 0; y < mask.height; ++y) {
      if ((mask.at(x, y) > 0) != on) {
        counts.push_back(run);
        run = 0;
        on = !on;
      }
      ++run;
    }
  counts.push_back(run);
  return Json{{"size", {mask.height, mask.width}}, {"counts", counts}};
}

namespace {

// OptionError or FileError unless the database, the texture, the rig's side
// and the output folder (new, in a writable parent) fit the export.
void CheckExportInputs(const HandRig& rig, const DatabaseManifest& manifest,
                       const Image8* texture, const DatasetExportOptions& options,
                       const std::string& db_dir, const std::string& out_dir) {
  if (options.rgb) CheckTexture(manifest, texture, db_dir);
  if (const Side hand = DatabaseHand(manifest, db_dir); hand != rig.side)
    throw OptionError(db_dir + " was rendered with a " + SideName(hand) +
                      " hand, the rig is " + SideName(rig.side));
  std::error_code ec;
  if (fs::exists(fs::symlink_status(out_dir, ec)))
    throw FileError(
        out_dir,
        "exists; the export writes a new folder (remove it, or choose another --out)");
  CheckWritableFolder(out_dir);
}

// Records what the partial folder's parts are exported from and with, or
// checks that a resumed export's match.
void CheckOrWriteExportState(const std::string& partial_dir,
                             const std::string& state_path, const Json& state) {
  std::error_code ec;
  if (fs::exists(state_path, ec)) {
    if (ReadJsonFile(state_path) != state)
      throw FileError(
          partial_dir,
          "holds an export of another database or with other options; remove it");
  } else {
    WriteJsonFile(state_path, state);
  }
}

// The skin model a segmented database was made with (null if it was not).
std::optional<SkinColorModel> SegmentedWith(const DatabaseManifest& manifest,
                                            const std::string& db_dir) {
  if (!(manifest.generator.is_object() && manifest.generator.contains("segment")))
    return std::nullopt;
  return SkinModelFromJson(JsonView(manifest.generator["segment"]["skin"], db_dir));
}

// The dataset's summary files, then the partial folder renamed into place.
void FinishExport(const DatabaseManifest& manifest, const DatasetExportOptions& options,
                  const std::string& db_dir, const std::string& partial_dir,
                  const std::string& state_path, const std::string& out_dir) {
  std::error_code ec;
  if (options.format == DatasetFormat::kCoco) WriteCocoAnnotations(partial_dir, manifest);
  WriteJsonFile((fs::path(partial_dir) / "dataset.json").string(),
                DatasetJson(manifest, options, db_dir));
  fs::remove(state_path, ec);
  fs::remove(fs::path(partial_dir) / ".export-lock", ec);
  fs::rename(partial_dir, out_dir, ec);
  if (ec)
    throw FileError(out_dir,
                    "cannot rename " + partial_dir + " into place: " + ec.message());
}

}  // namespace

DatasetExportSummary ExportDataset(const HandRig& rig, const std::string& db_dir,
                                   const Image8* texture,
                                   const DatasetExportOptions& options,
                                   const std::string& out_dir,
                                   const DatasetProgress& progress) {
  options.Check();
  const auto start = std::chrono::steady_clock::now();
  const DatabaseReader reader(db_dir);
  const DatabaseManifest& manifest = reader.manifest();
  CheckExportInputs(rig, manifest, texture, options, db_dir, out_dir);
  std::error_code ec;
  const std::string partial_dir = out_dir + ".partial";
  fs::create_directory(partial_dir, ec);
  if (ec) throw FileError(partial_dir, "cannot create: " + ec.message());
  const FolderLock lock(partial_dir, ".export-lock");
  const std::string state_path = (fs::path(partial_dir) / ".export-state.json").string();
  CheckOrWriteExportState(partial_dir, state_path, StateJson(options, manifest));

  const std::optional<SkinColorModel> skin = SegmentedWith(manifest, db_dir);
  // Depth and labels need the geometry alone: any texture does.
  const auto used_texture =
      std::make_shared<Image8>(texture ? *texture : Image8(4, 4, 3));
  RenderPool pool(rig, options.threads);

  DatasetExportSummary summary;
  summary.samples = manifest.samples;
  summary.parts = int(manifest.chunks.size());
  long done = 0, written = 0, first_index = 0;
  for (size_t c = 0; c < manifest.chunks.size(); ++c) {
    const long count = manifest.chunks[c].count;
    const std::string part = PartName(c);
    if (PartIsComplete(options.format, partial_dir, part)) {
      ++summary.parts_kept;
    } else {
      const std::vector<Sample> samples = reader.ReadChunk(c);
      PartWriter writer(options.format, partial_dir, part, options);
      for (size_t first = 0; first < samples.size(); first += size_t(options.batch)) {
        const size_t n = std::min(samples.size() - first, size_t(options.batch));
        ExportBatch(rig, pool, samples, first, n, first_index, manifest, used_texture,
                    skin ? &*skin : nullptr, options, &writer);
      }
      writer.Commit();
      written += count;
    }
    done += count;
    first_index += count;
    if (progress) progress(done, manifest.samples);
  }
  FinishExport(manifest, options, db_dir, partial_dir, state_path, out_dir);
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  summary.samples_per_s = written / std::max(summary.seconds, 1e-9);
  return summary;
}

}  // namespace sleight
