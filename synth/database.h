// The training database on disk: a folder with manifest.json and chunk files
// of samples (image, mask and every parameter that made them). Readers stream
// it chunk by chunk; it holds any number of samples (64-bit counts, chunks of
// a few thousand).
//
// chunk-NNNNNN.bin, little-endian:
//   "SLDBCHK1", uint32 version (1), uint32 count, uint32 width, uint32 height,
//   uint32 values per sample (SampleParams::kNumValues), then per sample:
//   uint64 seed, uint32 label, uint32 view, double values[...],
//   uint32 n, n bytes of zlib-compressed grey (width*height),
//   uint32 m, m bytes of zlib-compressed mask (width*height, 0 or 255);
//   last, uint32 CRC-32 of all the bytes before it.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "synth/perturbation.h"
#include "util/image.h"
#include "util/json_file.h"

namespace sleight {

struct Sample {
  SampleParams params;
  Image8 grey;  // width x height, one channel
  Image8 mask;  // 255 on the hand
};

// A sample with its images already compressed (done on the render threads).
struct PackedSample {
  SampleParams params;
  std::string grey_z, mask_z;  // zlib streams
  int width = 0, height = 0;
};
PackedSample Pack(const Sample& sample);

// Serialises samples (all of one size) into a chunk's bytes, and back.
std::string EncodeChunk(const std::vector<Sample>& samples, int width, int height);
std::string EncodeChunk(const std::vector<PackedSample>& samples, int width, int height);
// FileError naming `source` if the bytes are truncated, corrupt or of another
// version, or (when `size` is given, as the manifest's width and height) hold
// images of another size: checked before any image is inflated, so that a
// crafted chunk cannot make a small database decode into gigabytes.
struct ImageSize {
  int width = 0, height = 0;  // 0: any
};
// `inflate`, if given, chooses the samples (by index in the chunk) whose
// images are decoded (with_images must be true); the others have none.
std::vector<Sample> DecodeChunk(const std::string& bytes, const std::string& source,
                                bool with_images = true, ImageSize size = {},
                                const std::function<bool(long)>& inflate = nullptr);
uint32_t Crc32(const std::string& bytes);

struct ChunkInfo {
  std::string file;  // name inside the database folder
  long count = 0;
  uint32_t crc32 = 0;
  long bytes = 0;
};

// One entry of a manifest's "chunks": {file, count, crc32, bytes}; the file
// is a name inside the database folder. FileError naming the key if not.
ChunkInfo ChunkInfoFromJson(const JsonView& json);

// manifest.json: {"format": "sleight-db", "version": 1, "width", "height",
//  "labels": [...], "views": [[yaw, pitch], ...], "samples", "chunk_size",
//  "generator": {all options, seed, profile}, "chunks": [{file, count, crc32, bytes}],
//  "values": [SampleParams::ValueNames(), the samples' doubles]}
struct DatabaseManifest {
  int width = 128, height = 128;
  std::vector<std::string> labels;
  std::vector<std::pair<double, double>> views;  // yaw, pitch in degrees
  long samples = 0;
  int chunk_size = 4096;
  Json generator;  // how it was made (options, seed, profile)
  std::vector<ChunkInfo> chunks;

  Json ToJson() const;
  static DatabaseManifest FromJson(const JsonView& json);
};

// The hand a database was rendered for ("left", "right"), from its
// manifest's "generator" record; "" if it does not say.
std::string HandOfGenerator(const Json& generator);

class DatabaseReader {
 public:
  // Reads and checks the manifest; FileError names the file and key.
  explicit DatabaseReader(const std::string& dir);
  const DatabaseManifest& manifest() const { return manifest_; }
  // Calls visit for every sample in order, a chunk at a time; each chunk's
  // size and CRC are checked against the manifest before it is decoded.
  void ForEach(const std::function<void(long index, const Sample& sample)>& visit,
               bool with_images = true) const;
  std::vector<Sample> ReadChunk(size_t chunk, bool with_images = true,
                                const std::function<bool(long)>& inflate = nullptr) const;

 private:
  std::string dir_;
  DatabaseManifest manifest_;
};

}  // namespace sleight
