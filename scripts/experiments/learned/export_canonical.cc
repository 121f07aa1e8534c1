// Writes, for every sample of a rendered database or every photo of a
// Massey-layout folder, the hand region's silhouette and masked grey image
// referred to its circum-circle (65 x 65, as the feature's canonical hand,
// track/features.cc) and the default feature, for the learned-classifier
// experiment (README.md here). Photos need the masks an `eval letters
// --cache C` run (GrabCut at full size) left in C.
//
//   export_canonical db DB_DIR OUT
//   export_canonical photos DATA_DIR CACHE OUT
//
// OUT.mask and OUT.grey: N x 65 x 65 bytes; OUT.feat: N x D float32;
// OUT.txt: a line per sample, "letter view" or "letter person lighting rep".
#include <cstdio>
#include <exception>
#include <filesystem>
#include <fstream>
#include <opencv2/imgproc.hpp>
#include <string>
#include <vector>

#include "eval/letter_eval.h"
#include "eval/photo_index.h"
#include "synth/database.h"
#include "track/features.h"
#include "track/hand_regions.h"
#include "util/image_io.h"
#include "util/parallel.h"

namespace {
using namespace sleight;
namespace fs = std::filesystem;

constexpr int kRadius = 32, kSide = 2 * kRadius + 1;

struct Canonical {
  std::vector<uint8_t> mask, grey;
  std::vector<float> feature;
  std::string line;
};

cv::Mat Wrap(const Image8& image) {
  return cv::Mat(image.height, image.width, CV_8UC1, (void*)image.pixels.data());
}

// Empty if no hand region is found.
Canonical Canonicalise(const Image8& grey, const Image8& mask) {
  const HandRegion region = RegionFromMask(grey, mask);
  if (region.area_px <= 0) return {};
  const Circle c = CircumCircle(region.mask);
  if (c.radius <= 0) return {};
  Canonical out;
  out.feature = InvariantFeature(region.grey, region.mask, {});
  const double s = kRadius / c.radius;
  const cv::Mat warp = (cv::Mat_<double>(2, 3) << s, 0, kRadius + 0.5 - s * c.cx, 0, s,
                        kRadius + 0.5 - s * c.cy);
  cv::Mat masked_grey = cv::Mat::zeros(region.grey.height, region.grey.width, CV_8UC1);
  Wrap(region.grey).copyTo(masked_grey, Wrap(region.mask) > 0);
  cv::Mat m, g;
  cv::warpAffine(Wrap(region.mask), m, warp, {kSide, kSide}, cv::INTER_AREA);
  cv::warpAffine(masked_grey, g, warp, {kSide, kSide}, cv::INTER_AREA);
  out.mask.assign(m.datastart, m.dataend);
  out.grey.assign(g.datastart, g.dataend);
  return out;
}

void Write(const std::string& out, const std::vector<Canonical>& samples) {
  std::ofstream mask(out + ".mask", std::ios::binary),
      grey(out + ".grey", std::ios::binary), feature(out + ".feat", std::ios::binary),
      text(out + ".txt");
  for (const Canonical& c : samples) {
    if (c.mask.empty()) continue;
    mask.write(reinterpret_cast<const char*>(c.mask.data()),
               std::streamsize(c.mask.size()));
    grey.write(reinterpret_cast<const char*>(c.grey.data()),
               std::streamsize(c.grey.size()));
    feature.write(reinterpret_cast<const char*>(c.feature.data()),
                  std::streamsize(c.feature.size() * sizeof(float)));
    text << c.line << "\n";
  }
}

std::vector<Canonical> DatabaseSamples(const std::string& db) {
  const DatabaseReader reader(db);
  const DatabaseManifest& manifest = reader.manifest();
  std::vector<Canonical> out;
  for (size_t chunk = 0; chunk < manifest.chunks.size(); ++chunk) {
    const std::vector<Sample> samples = reader.ReadChunk(chunk);
    std::vector<Canonical> part(samples.size());
    ParallelFor(samples.size(), 0, [&](size_t i) {
      part[i] = Canonicalise(samples[i].grey, samples[i].mask);
      part[i].line = manifest.labels[samples[i].params.label] + " " +
                     std::to_string(samples[i].params.view);
    });
    for (Canonical& c : part) out.push_back(std::move(c));
  }
  return out;
}

std::vector<Canonical> Photos(const std::string& data, const std::string& cache) {
  const std::vector<PhotoIndexRow> rows = ReadPhotoIndex(data);
  std::vector<Canonical> out(rows.size());
  ParallelFor(rows.size(), 0, [&](size_t i) {
    const std::string mask = CachedMaskPath(rows[i].path, data, cache, {});
    if (!fs::exists(mask)) return;
    out[i] = Canonicalise(GreyOf(ReadImage8(rows[i].path, 3)), ReadImage8(mask, 1));
    out[i].line =
        rows[i].label + " " + rows[i].person + " " + rows[i].lighting + " " + rows[i].rep;
  });
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  const std::vector<std::string> args(argv + 1, argv + argc);
  try {
    if (args.size() == 3 && args[0] == "db") {
      Write(args[2], DatabaseSamples(args[1]));
    } else if (args.size() == 4 && args[0] == "photos") {
      Write(args[3], Photos(args[1], args[2]));
    } else {
      std::fprintf(stderr,
                   "usage: export_canonical db DB_DIR OUT | photos DATA_DIR CACHE OUT\n");
      return 2;
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "export_canonical: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
