#include "track/model.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <mutex>
#include <sstream>

#include "models/kinematics.h"
#include "synth/database.h"
#include "synth/generator.h"
#include "util/atomic_file.h"
#include "util/binary_io.h"
#include "util/error.h"
#include "util/parallel.h"

namespace sleight {
namespace {

constexpr char kMagic[8] = {'S', 'L', 'T', 'R', 'K', 'M', 'D', 'L'};
constexpr int kRecordValues = HandPose::kNumParams + 3 + 5 + 2 + 1;

template <typename T>
T GetModelValue(std::istream& in, const std::string& source) {
  return GetBinary<T>(in, source, "model");
}

void PutRecord(std::ostream& out, const SampleRecord& r) {
  PutBinary<int32_t>(out, r.label);
  PutBinary<int32_t>(out, r.view);
  PutBinary<int32_t>(out, r.has_pose ? 1 : 0);
  std::array<double, kRecordValues> v{};
  const auto pose = r.pose_in_camera.ToVector();
  std::copy(pose.begin(), pose.end(), v.begin());
  int i = HandPose::kNumParams;
  for (double x : {r.circle.cx, r.circle.cy, r.circle.radius, r.ellipse.cx, r.ellipse.cy,
                   r.ellipse.major, r.ellipse.minor, r.ellipse.angle_deg, r.wrist_u,
                   r.wrist_v, r.focal_px})
    v[i++] = x;
  out.write(reinterpret_cast<const char*>(v.data()), sizeof(v));
}

SampleRecord GetRecord(std::istream& in, const std::string& source, int labels) {
  SampleRecord r;
  r.label = GetModelValue<int32_t>(in, source);
  r.view = GetModelValue<int32_t>(in, source);
  r.has_pose = GetModelValue<int32_t>(in, source) != 0;
  std::array<double, kRecordValues> v{};
  if (!in.read(reinterpret_cast<char*>(v.data()), sizeof(v)))
    throw FileError(source, "truncated model");
  for (double x : v)
    if (!std::isfinite(x))
      throw FileError(source, "corrupt model (a non-finite sample value)");
  if (r.label < 0 || r.label >= labels || r.view < 0)
    throw FileError(source, "corrupt model (a sample's label)");
  std::array<double, HandPose::kNumParams> pose;
  std::copy(v.begin(), v.begin() + HandPose::kNumParams, pose.begin());
  r.pose_in_camera = HandPose::FromVector(pose);
  int i = HandPose::kNumParams;
  r.circle = {v[i], v[i + 1], v[i + 2]};
  i += 3;
  r.ellipse.cx = v[i++];
  r.ellipse.cy = v[i++];
  r.ellipse.major = v[i++];
  r.ellipse.minor = v[i++];
  r.ellipse.angle_deg = v[i++];
  r.wrist_u = v[i++];
  r.wrist_v = v[i++];
  r.focal_px = v[i++];
  return r;
}

Json FeatureOptionsJson(const FeatureOptions& f) {
  return Json{{"circles", f.circles},
              {"points_on_innermost", f.points_on_innermost},
              {"canonical_radius_px", f.canonical_radius_px},
              {"smoothing_width_px", f.smoothing_width_px},
              {"channels", f.ChannelNames()},
              {"orientation_weight", f.orientation_weight},
              {"grid_size", f.grid_size},
              {"grid_weight", f.grid_weight},
              {"detail_scale", f.detail_scale},
              {"normalise_channels", f.normalise_channels}};
}

FeatureOptions FeatureOptionsFromJson(const JsonView& j) {
  FeatureOptions f;
  f.circles = j.At("circles").IntIn(1, 200);
  f.points_on_innermost = j.At("points_on_innermost").IntIn(1, 100);
  f.canonical_radius_px = j.At("canonical_radius_px").IntIn(8, 512);
  f.smoothing_width_px = j.At("smoothing_width_px").NumberIn(0, 64);
  try {
    f.channels = FeatureOptions::ParseChannels(j.At("channels").String());
  } catch (const OptionError& e) {
    j.At("channels").Fail(e.what());
  }
  f.orientation_weight = j.At("orientation_weight").NumberIn(0, 100);
  // Models written before these three were kept used the defaults.
  if (const auto v = j.Find("grid_size")) f.grid_size = v->IntIn(2, 64);
  if (const auto v = j.Find("grid_weight")) f.grid_weight = v->NumberIn(0, 100);
  if (const auto v = j.Find("detail_scale")) f.detail_scale = v->NumberIn(0, 1);
  f.normalise_channels = j.At("normalise_channels").Bool();
  try {
    f.Check();
  } catch (const OptionError& e) {
    j.Fail(e.what());
  }
  return f;
}

double Percentile(std::vector<double> values, double p) {
  if (values.empty()) return 0;
  const size_t k = std::min(values.size() - 1, size_t(p * values.size()));
  std::nth_element(values.begin(), values.begin() + k, values.end());
  return values[k];
}

}  // namespace

void TrainOptions::Check() const {
  features.Check();
  classifier.Check();
  if (!(ambiguous_fraction > 0 && ambiguous_fraction <= 1))
    throw OptionError("ambiguous_fraction", "must be in (0, 1]");
  if (!(familiar_factor > 0 && familiar_factor <= 100))
    throw OptionError("familiar_factor", "must be in (0, 100]");
  if (threads < 0 || threads > 256) throw OptionError("threads", "must be 0..256");
  if (stream_above < 0) throw OptionError("stream_above", "must be at least 0");
  nets.Check();
  if (nets.networks > 0 && classifier.method != ClassifierMethod::kNearest)
    throw OptionError::Naming("networks need the nearest method (method: nearest)",
                              {"networks", "method"});
}

ModelBuilder::ModelBuilder(const TrainOptions& options) : options_(options) {
  options.Check();
}

int ModelBuilder::LabelIndex(const std::string& name) {
  const auto it = std::find(labels_.begin(), labels_.end(), name);
  if (it != labels_.end()) return int(it - labels_.begin());
  labels_.push_back(name);
  return int(labels_.size()) - 1;
}

std::vector<float> ModelBuilder::RawFeature(const Image8& grey, const Image8& mask,
                                            SampleRecord* record,
                                            std::vector<uint8_t>* silhouette) const {
  const HandRegion region = RegionFromMask(grey, mask);
  if (region.area_px <= 0) return {};
  std::vector<float> feature =
      InvariantFeature(region.grey, region.mask, options_.features);
  record->circle = region.circle;
  record->ellipse = region.ellipse;
  if (silhouette && trains_nets() && !feature.empty())
    *silhouette = CanonicalSilhouette(region.mask);
  return feature;
}

void ModelBuilder::FitProjection(const FeatureMatrix& sample) {
  SLEIGHT_ASSERT(!projected(), "one projection per builder");
  projection_ = Classifier::FitProjection(sample, options_.classifier);
  if (projection_.empty()) return;
  raw_dimension_ = int(sample.cols());
  for (std::vector<float>& f : features_) f = projection_.Apply(f.data());
}

bool ModelBuilder::Add(const Image8& grey, const Image8& mask, SampleRecord record) {
  std::vector<uint8_t> silhouette;
  std::vector<float> feature = RawFeature(grey, mask, &record, &silhouette);
  if (feature.empty()) return false;
  if (projected()) feature = projection_.Apply(feature.data());
  records_.push_back(record);
  features_.push_back(std::move(feature));
  if (trains_nets()) silhouettes_.push_back(std::move(silhouette));
  return true;
}

long ModelBuilder::AddMany(long count, const SampleMaker& make,
                           const std::function<void(long)>& progress) {
  struct Made {
    bool ok = false;
    SampleRecord record;
    std::vector<float> feature;
    std::vector<uint8_t> silhouette;
  };
  std::vector<Made> made(count);
  std::atomic<long> done{0};
  std::mutex progress_mutex;
  long reported = 0;
  ParallelFor(size_t(std::max(0L, count)), options_.threads, [&](size_t item) {
    const long i = long(item);
    Image8 grey, mask;
    SampleRecord record;
    if (make(i, &grey, &mask, &record)) {
      made[i].feature = RawFeature(grey, mask, &record, &made[i].silhouette);
      made[i].ok = !made[i].feature.empty();
      if (made[i].ok && projected())
        made[i].feature = projection_.Apply(made[i].feature.data());
      made[i].record = record;
    }
    const long d = ++done;
    if (progress) {
      // One caller at a time, counts only going up: the callback may be
      // a progress bar that adds differences.
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (d > reported) progress(reported = d);
    }
  });
  long added = 0;
  for (Made& m : made) {
    if (!m.ok) continue;
    records_.push_back(m.record);
    features_.push_back(std::move(m.feature));
    if (trains_nets()) silhouettes_.push_back(std::move(m.silhouette));
    ++added;
  }
  return added;
}

namespace {

// One sample's prediction by the others, and how often the samples of each
// rendered cell (label, view) were taken for another letter.
struct LeaveOneOut {
  struct Cell {
    int wrong = 0, checked = 0;
    std::map<int, int> taken_for;  // the other letters, and how often
  };
  std::map<std::pair<int, int>, Cell> cells;
  std::vector<double> distances;  // to the nearest other sample
};

// Leave-one-out on (at most) a few thousand samples, evenly spread: the
// typical distance to the nearest other sample sets the unfamiliar
// threshold, and the cells whose samples are often nearest to another
// letter's are the ambiguous views. `matrix` is read only if not `projected`.
LeaveOneOut CheckLeavingOneOut(const Classifier& classifier, bool projected,
                               const FeatureMatrix& matrix,
                               const std::vector<SampleRecord>& records) {
  LeaveOneOut out;
  const long n = long(records.size());
  const long checks = std::min<long>(n, 6000);
  for (long c = 0; c < checks; ++c) {
    const long i = long(double(c) * n / checks);
    // Projected features were moved into the classifier: its own row.
    const Prediction p = projected ? classifier.PredictSample(i)
                                   : classifier.Predict(matrix.row(i).data(), i);
    if (p.sample < 0) continue;
    out.distances.push_back(p.distance);
    // Views only mean something for rendered samples; photos all share view 0.
    if (!records[i].has_pose) continue;
    LeaveOneOut::Cell& cell = out.cells[{records[i].label, records[i].view}];
    cell.checked += 1;
    if (p.label != records[i].label) {
      cell.wrong += 1;
      cell.taken_for[p.label] += 1;
    }
  }
  return out;
}

}  // namespace

TrackModel ModelBuilder::Finish(Json provenance,
                                const std::function<void(long, long)>& net_progress) {
  if (records_.empty()) throw OptionError("train: no training sample has a hand");
  TrackModel model;
  model.labels = labels_;
  model.features = options_.features;
  model.provenance = std::move(provenance);
  const int dim = int(features_[0].size());
  FeatureMatrix matrix(long(features_.size()), dim);
  std::vector<int> labels(records_.size());
  for (size_t i = 0; i < features_.size(); ++i) {
    std::memcpy(matrix.row(long(i)).data(), features_[i].data(), sizeof(float) * dim);
    labels[i] = records_[i].label;
  }
  features_.clear();
  features_.shrink_to_fit();
  if (projected()) {
    model.classifier = Classifier::TrainProjected(
        raw_dimension_, projection_, std::move(matrix), labels, options_.classifier);
  } else {
    model.classifier = Classifier::Train(matrix, labels, options_.classifier);
  }

  LeaveOneOut checked =
      CheckLeavingOneOut(model.classifier, projected(), matrix, records_);
  for (const auto& [key, cell] : checked.cells) {
    if (cell.checked < 3 || cell.wrong <= options_.ambiguous_fraction * cell.checked)
      continue;
    std::set<int>& partners = model.ambiguous_views[key];
    for (const auto& [label, count] : cell.taken_for) partners.insert(label);
  }
  model.familiar_distance =
      options_.familiar_factor * std::max(1e-6, Percentile(checked.distances, 0.95));
  model.samples = std::move(records_);
  if (trains_nets()) {
    model.nets = SilhouetteNets::Train(silhouettes_, labels, int(labels_.size()),
                                       options_.nets, net_progress);
    silhouettes_.clear();
  }
  return model;
}

Prediction TrackModel::PredictCombined(const std::vector<float>& feature,
                                       const std::vector<float>& log_p,
                                       double temperature) const {
  const std::vector<Prediction> nearest =
      classifier.NearestOfEachLabel(feature.data(), int(labels.size()));
  std::vector<double> d2(nearest.size());
  for (size_t c = 0; c < d2.size(); ++c)
    d2[c] = nearest[c].sample >= 0 ? nearest[c].distance * nearest[c].distance
                                   : std::numeric_limits<double>::infinity();
  const std::vector<double> score = CombinedLetterScores(
      log_p, d2, temperature > 0 ? temperature : nets.options().temperature);
  return nearest[size_t(std::max_element(score.begin(), score.end()) - score.begin())];
}

Prediction TrackModel::Predict(const std::vector<float>& feature,
                               const std::vector<uint8_t>& silhouette) const {
  if (nets.empty() || silhouette.empty()) return classifier.Predict(feature);
  return PredictCombined(feature, nets.LogProbabilities({silhouette})[0]);
}

void TrackModel::Write(const std::string& path) const {
  Json header{{"format", "sleight-model"},
              {"version", kModelVersion},
              {"labels", labels},
              {"features", FeatureOptionsJson(features)},
              {"familiar_distance", familiar_distance},
              {"provenance", provenance}};
  Json ambiguous = Json::array();
  for (const auto& [cell, partners] : ambiguous_views)
    ambiguous.push_back({cell.first, cell.second,
                         Json(std::vector<int>(partners.begin(), partners.end()))});
  header["ambiguous_views"] = ambiguous;
  std::ostringstream out;
  out.write(kMagic, 8);
  PutBinary<uint32_t>(out, kModelVersion);
  const std::string text = header.dump();
  PutBinary<uint64_t>(out, text.size());
  out << text;
  PutBinary<uint64_t>(out, samples.size());
  for (const SampleRecord& r : samples) PutRecord(out, r);
  classifier.Write(out);
  nets.Write(out);
  std::string bytes = out.str();
  const uint32_t crc = Crc32(bytes);
  AppendBinary(&bytes, crc);
  WriteFileAtomically(path, bytes);
}

TrackModel TrackModel::Read(const std::string& path) {
  return FromBytes(ReadFileBytes(path), path);
}

namespace {

// The model file's version, after checking its magic, version and CRC;
// the CRC is taken off `bytes`.
uint32_t CheckModelBytes(std::string* bytes, const std::string& path) {
  if (bytes->size() < 16 || std::memcmp(bytes->data(), kMagic, 8) != 0)
    throw FileError(path, "not a Sleight model (train one with sleight train)");
  uint32_t version = 0;
  std::memcpy(&version, bytes->data() + 8, 4);
  if (version < 1 || version > kModelVersion)
    throw FileError(path, "a model of version " + std::to_string(version) +
                              "; this Sleight reads versions 1 to " +
                              std::to_string(kModelVersion) + " (train it again)");
  uint32_t crc = 0;
  std::memcpy(&crc, bytes->data() + bytes->size() - 4, 4);
  bytes->resize(bytes->size() - 4);
  if (Crc32(*bytes) != crc)
    throw FileError(path, "corrupt or truncated model (CRC mismatch)");
  return version;
}

// The header's labels, features, familiar distance, provenance and
// ambiguous views, into `model`.
void ReadModelHeader(const JsonView& h, uint32_t version, TrackModel* model) {
  if (h.CheckFormat("sleight-model", int(kModelVersion)) != int(version))
    h.At("version").Fail("differs from the file's version " + std::to_string(version));
  h.RejectUnknownKeys({"format", "version", "labels", "features", "familiar_distance",
                       "provenance", "ambiguous_views"});
  for (const JsonView& label : h.At("labels").Elements()) {
    model->labels.push_back(label.String());
    if (model->labels.back().empty()) label.Fail("an empty label");
    if (std::count(model->labels.begin(), model->labels.end(), model->labels.back()) > 1)
      label.Fail("the label '" + model->labels.back() + "' is listed twice");
  }
  if (model->labels.empty()) h.At("labels").Fail("no labels");
  model->features = FeatureOptionsFromJson(h.At("features"));
  model->familiar_distance = h.At("familiar_distance").NumberIn(0, 1e9);
  model->provenance = h.Has("provenance") ? h.At("provenance").json() : Json::object();
  const int labels = int(model->labels.size());
  for (const JsonView& cell : h.At("ambiguous_views").Elements()) {
    const std::vector<JsonView> parts = cell.Elements();
    if (parts.size() != 3) cell.Fail("expected [label, view, [letters]]");
    std::set<int>& partners = model->ambiguous_views[{parts[0].IntIn(0, labels - 1),
                                                      parts[1].IntIn(0, 1 << 20)}];
    for (const JsonView& partner : parts[2].Elements())
      partners.insert(partner.IntIn(0, labels - 1));
  }
}

}  // namespace

TrackModel TrackModel::FromBytes(std::string bytes, const std::string& path) {
  const uint32_t version = CheckModelBytes(&bytes, path);
  std::istringstream in(bytes);
  in.seekg(12);
  const uint64_t text_size = GetModelValue<uint64_t>(in, path);
  if (text_size > bytes.size()) throw FileError(path, "corrupt model (header size)");
  std::string text(text_size, '\0');
  in.read(text.data(), std::streamsize(text_size));
  // ParseJson, as every JSON reader: it also refuses nesting that would
  // overflow the stack when the provenance is copied.
  const Json header = ParseJson(text, path + " (header)");
  TrackModel model;
  ReadModelHeader(JsonView(header, path), version, &model);
  const uint64_t n = GetModelValue<uint64_t>(in, path);
  if (n == 0 || n > bytes.size() / (3 * 4 + 8 * kRecordValues))
    throw FileError(path, "corrupt model (sample count)");
  model.samples.reserve(n);
  for (uint64_t i = 0; i < n; ++i)
    model.samples.push_back(GetRecord(in, path, int(model.labels.size())));
  model.classifier = Classifier::Read(in, path, version);
  if (model.classifier.size() != long(n) ||
      model.classifier.dimension() != model.features.dimension())
    throw FileError(path, "corrupt model (the classifier does not match its samples)");
  for (long i = 0; i < long(n); ++i)
    if (model.classifier.labels()[i] != model.samples[i].label)
      throw FileError(path, "corrupt model (labels)");
  if (version >= 3) {
    model.nets = SilhouetteNets::Read(in, path);
    if (!model.nets.empty() && model.nets.classes() != int(model.labels.size()))
      throw FileError(path, "corrupt model (the silhouette networks' letters)");
  }
  return model;
}

namespace {

// What a database sample contributes besides its feature; false if the
// manifest does not know its label or view.
bool DatabaseRecord(const HandRig& rig, const DatabaseManifest& m,
                    const std::vector<int>& label_of, const Sample& s,
                    SampleRecord* record) {
  if (s.params.label < 0 || s.params.label >= int(label_of.size()) || s.params.view < 0)
    return false;
  record->label = label_of[s.params.label];
  record->view = s.params.view;
  const Camera camera = SampleCamera(rig, s.params, m.width);
  record->pose_in_camera = ReexpressPose(s.params.pose, camera.cam_from_world);
  record->has_pose = true;
  const glm::dvec2 wrist = camera.Project(s.params.pose.translation_m);
  record->wrist_u = wrist.x;
  record->wrist_v = wrist.y;
  record->focal_px = camera.intrinsics.fy;
  return true;
}

// Streaming's first pass: the raw features of `want` samples evenly spread
// over the database (the rows Classifier::Train would fit its PCA on; only
// their images are inflated), and the builder's projection fitted on them.
void FitProjectionOnDatabase(const DatabaseReader& reader, long want,
                             ModelBuilder* builder) {
  const DatabaseManifest& m = reader.manifest();
  std::vector<long> picks;
  for (long i = 0; i < want; ++i) picks.push_back(long(double(i) * m.samples / want));
  picks.erase(std::unique(picks.begin(), picks.end()), picks.end());
  std::vector<std::vector<float>> rows;
  size_t next = 0;
  long start = 0;
  for (size_t c = 0; c < m.chunks.size() && next < picks.size(); ++c) {
    const long end = start + m.chunks[c].count;
    if (picks[next] < end) {
      std::vector<char> chosen(size_t(m.chunks[c].count), 0);
      for (size_t k = next; k < picks.size() && picks[k] < end; ++k)
        chosen[size_t(picks[k] - start)] = 1;
      const std::vector<Sample> samples =
          reader.ReadChunk(c, true, [&](long k) { return chosen[size_t(k)] != 0; });
      for (; next < picks.size() && picks[next] < end; ++next) {
        const Sample& s = samples[size_t(picks[next] - start)];
        SampleRecord record;
        std::vector<float> f = builder->RawFeature(s.grey, s.mask, &record);
        if (!f.empty()) rows.push_back(std::move(f));
      }
    }
    start = end;
  }
  if (rows.empty()) return;
  FeatureMatrix sample(long(rows.size()), long(rows[0].size()));
  for (size_t i = 0; i < rows.size(); ++i)
    std::memcpy(sample.row(long(i)).data(), rows[i].data(),
                sizeof(float) * sample.cols());
  builder->FitProjection(sample);
}

}  // namespace

int DefaultNetworkCount(const TrainOptions& options, long database_samples) {
  if (options.classifier.method != ClassifierMethod::kNearest) return 0;
  if (!NoDefaultNetworksReason(options, database_samples).empty()) return 0;
  return DefaultNetworkCount();
}

std::string NoDefaultNetworksReason(const TrainOptions& options, long database_samples) {
  const std::string n = std::to_string(database_samples) + " samples, ";
  if (database_samples > options.stream_above)
    return n + "more than they train on (" + std::to_string(options.stream_above) + ")";
  if (database_samples > 0 && database_samples < kMinDefaultNetworkSamples)
    return n + "fewer than they need (" + std::to_string(kMinDefaultNetworkSamples) +
           "; --networks N trains them anyway)";
  return "";
}

Json AddDatabase(const HandRig& rig, const std::string& db_dir, ModelBuilder* builder,
                 const std::function<void(long done, long total)>& progress) {
  const DatabaseReader reader(db_dir);
  const DatabaseManifest& m = reader.manifest();
  std::vector<int> label_of;
  for (const std::string& label : m.labels)
    label_of.push_back(builder->LabelIndex(label));
  const ClassifierOptions& classifier = builder->options().classifier;
  if (builder->options().nets.networks > 0 && m.samples > builder->options().stream_above)
    throw OptionError::Naming(db_dir + ": " + std::to_string(m.samples) +
                                  " samples, more than networks train on (stream_above)",
                              {"networks", "stream_above"});
  if (m.samples > builder->options().stream_above && !builder->projected() &&
      classifier.project_dims > 0 &&
      m.samples > Classifier::ProjectionSamples(classifier))
    FitProjectionOnDatabase(reader, Classifier::ProjectionSamples(classifier), builder);
  long done_before = 0;
  for (size_t c = 0; c < m.chunks.size(); ++c) {
    const std::vector<Sample> samples = reader.ReadChunk(c);
    builder->AddMany(
        long(samples.size()),
        [&](long i, Image8* grey, Image8* mask, SampleRecord* record) {
          const Sample& s = samples[i];
          if (!DatabaseRecord(rig, m, label_of, s, record))
            throw FileError(db_dir, "a sample's label or view is not in the manifest");
          *grey = s.grey;
          *mask = s.mask;
          return true;
        },
        [&](long done) {
          if (progress) progress(done_before + done, m.samples);
        });
    done_before += long(samples.size());
  }
  return Json{{"database", db_dir}, {"samples", m.samples}, {"generator", m.generator}};
}

TrackModel TrainFromDatabase(const HandRig& rig, const std::string& db_dir,
                             const TrainOptions& options,
                             const std::function<void(long done, long total)>& progress) {
  ModelBuilder builder(options);
  const Json provenance = AddDatabase(rig, db_dir, &builder, progress);
  return builder.Finish(provenance);
}

namespace {

ImageMatch MatchRegion(const TrackModel& model, const HandRegion& region) {
  ImageMatch match;
  const std::vector<float> feature =
      region.area_px > 0 ? InvariantFeature(region.grey, region.mask, model.features)
                         : std::vector<float>{};
  if (feature.empty()) {
    match.no_hand = "no hand found";
    return match;
  }
  match.found = true;
  match.prediction =
      model.Predict(feature, model.nets.empty() ? std::vector<uint8_t>{}
                                                : CanonicalSilhouette(region.mask));
  match.familiar = match.prediction.distance <= model.familiar_distance;
  return match;
}

}  // namespace

ImageMatch ClassifyPhoto(const TrackModel& model, const Image8& rgb) {
  std::string warning;
  const HandRegion region = RegionOfPhoto(rgb, {}, {}, &warning);
  ImageMatch match = MatchRegion(model, region);
  // The segmentation's own words when it says why there is no hand.
  if (!match.found && warning.rfind("no hand found", 0) == 0) match.no_hand = warning;
  return match;
}

ImageMatch ClassifyMasked(const TrackModel& model, const Image8& grey,
                          const Image8& mask) {
  return MatchRegion(model, RegionFromMask(grey, mask));
}

}  // namespace sleight
