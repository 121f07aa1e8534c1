#include "synth/database.h"

#include <zlib.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <set>

#include "models/pose_library.h"
#include "util/atomic_file.h"
#include "util/binary_io.h"
#include "util/error.h"
#include "util/strings.h"

namespace sleight {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[8] = {'S', 'L', 'D', 'B', 'C', 'H', 'K', '1'};
constexpr uint32_t kChunkVersion = 1;
constexpr int kManifestVersion = 1;

std::string Compress(const Image8& image) {
  uLongf size = compressBound(uLong(image.pixels.size()));
  std::string buffer(size, '\0');
  if (compress2(reinterpret_cast<Bytef*>(buffer.data()), &size, image.pixels.data(),
                uLong(image.pixels.size()), 1) != Z_OK)
    throw ResourceError("zlib could not compress an image");
  buffer.resize(size);
  return buffer;
}

Image8 Decompress(BinaryCursor& in, int width, int height, const std::string& source,
                  bool keep) {
  const uint32_t n = in.Get<uint32_t>();
  const char* data = in.Take(n);
  if (!keep) return {};
  Image8 image(width, height, 1);
  uLongf size = uLongf(image.pixels.size());
  if (uncompress(image.pixels.data(), &size, reinterpret_cast<const Bytef*>(data), n) !=
          Z_OK ||
      size != image.pixels.size())
    throw FileError(source, "corrupt image data");
  return image;
}

}  // namespace

uint32_t Crc32(const std::string& bytes) {
  return uint32_t(
      crc32(0L, reinterpret_cast<const Bytef*>(bytes.data()), uInt(bytes.size())));
}

PackedSample Pack(const Sample& sample) {
  SLEIGHT_ASSERT(
      sample.grey.width == sample.mask.width && sample.grey.height == sample.mask.height,
      "grey and mask differ in size");
  return {sample.params, Compress(sample.grey), Compress(sample.mask), sample.grey.width,
          sample.grey.height};
}

std::string EncodeChunk(const std::vector<Sample>& samples, int width, int height) {
  std::vector<PackedSample> packed;
  packed.reserve(samples.size());
  for (const Sample& s : samples) packed.push_back(Pack(s));
  return EncodeChunk(packed, width, height);
}

std::string EncodeChunk(const std::vector<PackedSample>& samples, int width, int height) {
  std::string out(kMagic, sizeof kMagic);
  AppendBinary(&out, kChunkVersion);
  AppendBinary(&out, uint32_t(samples.size()));
  AppendBinary(&out, uint32_t(width));
  AppendBinary(&out, uint32_t(height));
  AppendBinary(&out, uint32_t(SampleParams::kNumValues));
  for (const PackedSample& s : samples) {
    SLEIGHT_ASSERT(s.width == width && s.height == height,
                   "chunk samples differ in size");
    AppendBinary(&out, uint64_t(s.params.seed));
    AppendBinary(&out, uint32_t(s.params.label));
    AppendBinary(&out, uint32_t(s.params.view));
    for (double v : s.params.ToValues()) AppendBinary(&out, v);
    AppendBinary(&out, uint32_t(s.grey_z.size()));
    out += s.grey_z;
    AppendBinary(&out, uint32_t(s.mask_z.size()));
    out += s.mask_z;
  }
  AppendBinary(&out, Crc32(out));
  return out;
}

std::vector<Sample> DecodeChunk(const std::string& bytes, const std::string& source,
                                bool with_images, ImageSize size,
                                const std::function<bool(long)>& inflate) {
  if (bytes.size() < sizeof kMagic + 24 ||
      std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    throw FileError(source, "not a Sleight database chunk");
  uint32_t stored_crc;
  std::memcpy(&stored_crc, bytes.data() + bytes.size() - 4, 4);
  if (Crc32(bytes.substr(0, bytes.size() - 4)) != stored_crc)
    throw FileError(source, "corrupt chunk (CRC mismatch)");
  BinaryCursor in(bytes, bytes.size() - 4, source, "chunk");
  in.Take(sizeof kMagic);
  if (in.Get<uint32_t>() != kChunkVersion)
    throw FileError(source, "chunk of another version");
  const uint32_t count = in.Get<uint32_t>();
  const int width = int(in.Get<uint32_t>()), height = int(in.Get<uint32_t>());
  if (in.Get<uint32_t>() != uint32_t(SampleParams::kNumValues))
    throw FileError(source, "chunk with another sample layout");
  if (width < 1 || height < 1 || width > 4096 || height > 4096)
    throw FileError(source, "bad image size");
  if ((size.width && width != size.width) || (size.height && height != size.height))
    throw FileError(source, "corrupt chunk (" + std::to_string(width) + "x" +
                                std::to_string(height) + " images in a " +
                                std::to_string(size.width) + "x" +
                                std::to_string(size.height) + " database)");
  // Each sample holds at least its seed, label, view, values and two stream
  // sizes: a count the bytes cannot hold is corrupt, and is not allocated.
  constexpr size_t kLeastSampleBytes = 8 + 4 + 4 + 8 * SampleParams::kNumValues + 4 + 4;
  if (count > (bytes.size() - 4 - in.pos()) / kLeastSampleBytes)
    throw FileError(
        source, "corrupt chunk (" + std::to_string(count) + " samples do not fit in it)");
  std::vector<Sample> samples;
  samples.reserve(count);
  for (uint32_t i = 0; i < count; ++i) {
    const uint64_t seed = in.Get<uint64_t>();
    const int label = int(in.Get<uint32_t>()), view = int(in.Get<uint32_t>());
    std::array<double, SampleParams::kNumValues> values{};
    for (double& v : values) {
      v = in.Get<double>();
      if (!std::isfinite(v))
        throw FileError(source, "corrupt chunk (a non-finite sample value)");
    }
    Sample s;
    s.params = SampleParams::FromValues(values, seed, label, view);
    const bool keep = with_images && (!inflate || inflate(long(i)));
    s.grey = Decompress(in, width, height, source, keep);
    s.mask = Decompress(in, width, height, source, keep);
    samples.push_back(std::move(s));
  }
  if (in.pos() != bytes.size() - 4) throw FileError(source, "trailing bytes in chunk");
  return samples;
}

Json DatabaseManifest::ToJson() const {
  Json chunk_list = Json::array();
  for (const ChunkInfo& c : chunks)
    chunk_list.push_back(
        {{"file", c.file}, {"count", c.count}, {"crc32", c.crc32}, {"bytes", c.bytes}});
  Json view_list = Json::array();
  for (const auto& [yaw, pitch] : views) view_list.push_back({yaw, pitch});
  Json value_names = Json::array();
  for (const std::string& name : SampleParams::ValueNames()) value_names.push_back(name);
  return Json{{"format", "sleight-db"},   {"version", kManifestVersion},
              {"width", width},           {"height", height},
              {"labels", labels},         {"views", view_list},
              {"values", value_names},    {"samples", samples},
              {"chunk_size", chunk_size}, {"generator", generator},
              {"chunks", chunk_list}};
}

ChunkInfo ChunkInfoFromJson(const JsonView& c) {
  ChunkInfo info;
  info.file = c.At("file").String();
  if (info.file.empty() || info.file.find('/') != std::string::npos ||
      info.file.find("..") != std::string::npos)
    c.At("file").Fail("must be a file name inside the database folder");
  info.count = c.At("count").IntIn(0, 1 << 20);
  info.crc32 = uint32_t(c.At("crc32").Int64In(0, UINT32_MAX));
  info.bytes = long(c.At("bytes").Int64In(0, INT64_MAX));
  return info;
}

namespace {
// The labels and views the generator says it made (synth's manifests record
// both): a hand-edited manifest whose lists disagree would label samples
// with letters that were never rendered.
void CheckAgainstGenerator(const DatabaseManifest& m, const JsonView& root) {
  const JsonView generator = root.At("generator");
  if (!generator.IsObject()) return;
  if (const auto letters = generator.Find("letters")) {
    std::vector<std::string> made;  // alternates (LETTER~FORM) share their letter's label
    for (const JsonView& l : letters->Elements())
      if (const std::string label = LabelOfEntry(l.String());
          std::find(made.begin(), made.end(), label) == made.end())
        made.push_back(label);
    if (made != m.labels)
      root.At("labels").Fail("[" + JoinStrings(m.labels, ", ") +
                             "] differ from the labels of the generator's letters [" +
                             JoinStrings(made, ", ") + "]");
  }
  if (generator.Has("views") && generator.Has("pitches_deg")) {
    const long per_pitch = generator.At("views").IntIn(1, 1 << 20);
    const long pitches = long(generator.At("pitches_deg").Elements().size());
    const bool back = generator.Has("back_views") && generator.At("back_views").Bool();
    const long expected = per_pitch * pitches * (back ? 2 : 1);
    if (long(m.views.size()) != expected)
      root.At("views").Fail(std::to_string(m.views.size()) +
                            " views; the generator made " + std::to_string(expected));
  }
}
}  // namespace

DatabaseManifest DatabaseManifest::FromJson(const JsonView& root) {
  root.CheckFormat("sleight-db", kManifestVersion);
  root.RejectUnknownKeys({"format", "version", "width", "height", "labels", "views",
                          "samples", "chunk_size", "generator", "chunks", "values"});
  // "values" names each sample's doubles (older manifests leave it out); a
  // database of another layout cannot be read by this build.
  if (const auto values = root.Find("values")) {
    std::vector<std::string> names;
    for (const JsonView& v : values->Elements()) names.push_back(v.String());
    const auto& expected = SampleParams::ValueNames();
    if (names != std::vector<std::string>(expected.begin(), expected.end()))
      values->Fail("are not this build's " + std::to_string(expected.size()) +
                   " per-sample values (a database of another Sleight version)");
  }
  DatabaseManifest m;
  m.width = root.At("width").IntIn(8, 4096);
  m.height = root.At("height").IntIn(8, 4096);
  std::set<std::string> seen;
  for (const JsonView& l : root.At("labels").Elements()) {
    m.labels.push_back(l.String());
    if (m.labels.back().empty()) l.Fail("an empty label");
    if (!seen.insert(m.labels.back()).second)
      l.Fail("the label '" + m.labels.back() + "' is listed twice");
  }
  if (m.labels.empty()) root.At("labels").Fail("no labels");
  for (const JsonView& v : root.At("views").Elements()) {
    const std::vector<double> yp = v.Numbers(2);
    if (std::abs(yp[0]) > 180 || std::abs(yp[1]) > 90)
      v.Fail("a view is [yaw in -180..180, pitch in -90..90] degrees");
    m.views.push_back({yp[0], yp[1]});
  }
  if (m.views.empty()) root.At("views").Fail("no views");
  m.samples = long(root.At("samples").Int64In(0, INT64_MAX));
  m.chunk_size = root.At("chunk_size").IntIn(1, 1 << 20);
  m.generator = root.At("generator").json();
  CheckAgainstGenerator(m, root);
  long total = 0;
  std::set<std::string> files;
  for (const JsonView& c : root.At("chunks").Elements()) {
    m.chunks.push_back(ChunkInfoFromJson(c));
    if (!files.insert(m.chunks.back().file).second)
      c.At("file").Fail("names a chunk listed before");
    total += m.chunks.back().count;
  }
  if (total != m.samples) root.At("samples").Fail("does not match the chunks' counts");
  return m;
}

std::string HandOfGenerator(const Json& generator) {
  if (!generator.is_object() || !generator.contains("profile") ||
      !generator["profile"].is_object())
    return "";
  const Json& profile = generator["profile"];
  return profile.contains("hand") && profile["hand"].is_string()
             ? profile["hand"].get<std::string>()
             : "";
}

DatabaseReader::DatabaseReader(const std::string& dir) : dir_(dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw FileError(dir, "no such database folder");
  const std::string path = (fs::path(dir) / "manifest.json").string();
  if (!fs::exists(path, ec))
    throw FileError(
        dir, "no manifest.json: not a database, or its generation has not finished");
  const Json json = ReadJsonFile(path);
  manifest_ = DatabaseManifest::FromJson(JsonView(json, path));
}

std::vector<Sample> DatabaseReader::ReadChunk(
    size_t chunk, bool with_images, const std::function<bool(long)>& inflate) const {
  SLEIGHT_ASSERT(chunk < manifest_.chunks.size(), "chunk index out of range");
  const ChunkInfo& info = manifest_.chunks[chunk];
  const std::string path = (fs::path(dir_) / info.file).string();
  const std::string bytes = ReadFileBytes(path);
  if (long(bytes.size()) != info.bytes)
    throw FileError(path, "truncated or extended (size differs from the manifest)");
  if (Crc32(bytes) != info.crc32)
    throw FileError(path, "corrupt (CRC differs from the manifest)");
  std::vector<Sample> samples =
      DecodeChunk(bytes, path, with_images, {manifest_.width, manifest_.height}, inflate);
  if (long(samples.size()) != info.count)
    throw FileError(path, "sample count differs from the manifest");
  for (const Sample& sample : samples)
    if (sample.params.label < 0 || sample.params.label >= int(manifest_.labels.size()) ||
        sample.params.view < 0 || sample.params.view >= int(manifest_.views.size()))
      throw FileError(path, "a sample's label or view is not in the manifest");
  return samples;
}

void DatabaseReader::ForEach(const std::function<void(long, const Sample&)>& visit,
                             bool with_images) const {
  long index = 0;
  for (size_t c = 0; c < manifest_.chunks.size(); ++c)
    for (const Sample& s : ReadChunk(c, with_images)) visit(index++, s);
}

}  // namespace sleight
