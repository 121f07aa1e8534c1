// Generating a per-user training database (paper, section 8): every letter
// times out-of-plane views times perturbations, rendered with the user's hand.
// Deterministic (each sample depends only on the seed and its index),
// resumable (complete chunks are kept) and shardable (--shard i/N writes
// every N-th chunk; merging the shards gives the single run's database).
#pragma once

#include <functional>
#include <string>
#include <vector>

#include "fit/skin_segmentation.h"
#include "fit/user_profile.h"
#include "models/hand_rig.h"
#include "models/pose_library.h"
#include "render/renderer.h"
#include "synth/database.h"
#include "synth/perturbation.h"

namespace sleight {

struct SynthOptions {
  std::vector<std::string> letters;  // empty: the 24 static letters
  int views = 15;  // yaw angles evenly over +- yaw_range_deg (section 2.2)
  double yaw_range_deg = 40;
  std::vector<double> pitches_deg{0};  // several for a grid of yaw and pitch
  // Perturbations per letter and view, shared among its forms: 20 since
  // session 29 (hand1's sim2real with the built-in forms 0.662 at 10, 0.688
  // at 20; the measured database, eval letters' own).
  int per_view = 20;
  int size = 128;  // image width and height
  uint64_t seed = 1;
  int threads = 0;        // 0: one per core
  int chunk_size = 2048;  // samples per chunk file
  int shard_index = 0, shard_count = 1;
  PerturbationOptions perturbation;
  // Segmentation in the loop (the issue on rendered databases): each sample
  // is rendered in colour over a background of a random colour (now and
  // then one near skin), and its mask is what the skin segmentation of a
  // frame finds there with the profile's skin model (smoothing, threshold,
  // closing, largest component), not the renderer's exact silhouette.
  bool segment = false;
  // Every view also from behind (yaw + 180): the back of the hand, for
  // footage where the hand turns (the issue on real video).
  bool back_views = false;
  // The built-in letter forms (PoseLibrary::BuiltinForms: a third signer's
  // letters, LETTER~handy) beside each rendered letter that has one, the
  // default since issue #13's session 29. Any letter's per_view samples a
  // view are shared among its entries (the library's letter first, then its
  // forms), so forms change what a database holds, not its size.
  bool builtin_forms = true;
  void Check() const;          // OptionError naming the field
  long total_samples() const;  // letters (labels) x views x per_view
};

struct SynthReport {
  long samples = 0;   // in the whole database
  long rendered = 0;  // by this run
  int chunks_written = 0;
  int chunks_kept = 0;  // complete chunks found from an earlier, interrupted run
  double seconds = 0;
  double samples_per_s = 0;
};

// Called after each chunk with the samples done so far (kept included) of this run's
// part.
using SynthProgress = std::function<void(long done, long total)>;

// The profile's own letter forms (sleight enroll) beside the letters they
// are forms of: merged into `library` and added to options->letters (the 24
// letters if empty). Nothing for a profile without forms.
void AddProfileForms(const UserProfile& profile, PoseLibrary* library,
                     SynthOptions* options);

// Writes out_dir/chunk-*.bin and, for a single run, manifest.json; for a
// shard, shard-I-of-N.json. Throws OptionError for bad options or an unknown
// letter, FileError if out_dir holds a generation with other options.
SynthReport GenerateDatabase(const HandRig& rig, const UserProfile& profile,
                             const PoseLibrary& library, const SynthOptions& options,
                             const std::string& out_dir,
                             const SynthProgress& progress = nullptr);

// shard-I-of-N.json: a manifest.json of format "sleight-db-shard" whose
// chunks carry their "index" in the whole database, plus "total_chunks".
struct ShardManifest {
  Json json;       // the file (its labels and views become the merged manifest's)
  Json generator;  // the options it was made with: the same in every shard
  size_t total_chunks = 0;
  std::vector<std::pair<size_t, ChunkInfo>> chunks;  // (index in the database, chunk)
};
// FileError naming the file and key for anything missing or malformed.
ShardManifest ShardManifestFromJson(const JsonView& view);

// Joins shard folders into out_dir: the database a single run would make.
void MergeShards(const std::vector<std::string>& shard_dirs, const std::string& out_dir);

// A contact sheet of `per_letter` random samples of each label (one
// streaming pass over the database). FileError if it has no samples.
Image8 DatabaseSheet(const DatabaseReader& reader, int per_letter, uint64_t seed,
                     const std::string& title);

// The camera a sample is rendered with (size x size pixels).
Camera SampleCamera(const HandRig& rig, const SampleParams& params, int size);

// The request that renders a sample (grey and mask; colour too when
// `segment_with`); callers may add outputs.
RenderRequest SampleRequest(const HandRig& rig, const SampleParams& params,
                            const std::shared_ptr<const Image8>& texture, int size,
                            const SkinColorModel* segment_with = nullptr);

// The camera's degradations of a sample (defocus, motion blur, noise, all
// from its parameters) on its grey image, or on each channel of a colour one.
void DegradeSample(const SampleParams& params, Image8* image_in_out);

// Renders one sample from its parameters (what the generator does for each,
// and how a test checks a stored image); `segment_with` the profile's skin
// model if the database was made with `segment`.
Sample RenderSample(Renderer& renderer, const SampleParams& params,
                    const std::shared_ptr<const Image8>& texture, int size,
                    const SkinColorModel* segment_with = nullptr);

// The background colour a segmented sample is rendered over, from its seed.
glm::dvec3 SegmentedBackground(const SampleParams& params, const SkinColorModel& skin);

}  // namespace sleight
