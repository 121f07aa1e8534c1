// Small convolutional networks on the hand's canonical silhouette (issue
// #13, item 6): beyond the paper. Trained on the rendered database with
// domain randomisation (the silhouette turned, stretched, its edge moved,
// gaps between fingers closed, warped, the wrist cut at another height,
// shadow holes punched), they tell letters apart where the renders and the
// real photos differ in ways the ring feature does not survive. Their log-
// probabilities are combined with the nearest neighbour's distances
// (CombinedLetterScores): measured in scripts/experiments/learned/ first,
// then in the product (README, "Letters on real photos").
//
// The networks need libtorch (Debian's libtorch-dev), in a module of its own
// loaded on first use (silhouette_net_backend.h). A build without it (the
// sanitized one) has this interface but no networks: HaveSilhouetteNets()
// is false, Train throws an OptionError and a model file that holds networks
// is refused with a FileError that says so.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "util/image.h"

namespace sleight {

// The side of the canonical silhouette the networks see.
inline constexpr int kSilhouetteSide = 64;

// The region's mask referred to its circum-circle (section 4's translation
// and scale): kSilhouetteSide^2 bytes, 0-255 (area-averaged, so an edge is
// grey), the circle's centre at (32, 32) and its radius 32 pixels. Empty if
// the mask holds no hand.
std::vector<uint8_t> CanonicalSilhouette(const Image8& mask);

bool HaveSilhouetteNets();  // this build has libtorch (its module is not loaded by this)
// Loads the networks' module now, if it is not yet: an OptionError in a build
// without libtorch, a FileError naming the module if it cannot be loaded.
void LoadSilhouetteNets();

// The networks `train`, `eval letters`' rendered protocols and Python's
// train() use unless told: 5 in a build with libtorch (the best measured:
// chosen on hand1's sim2real over 3, reported on hand2, README), none
// without. The library's SilhouetteNetOptions{} has none.
int DefaultNetworkCount();

struct SilhouetteNetOptions {
  int networks = 0;  // trained with seeds seed, seed + 1, ...; 0: none
  int epochs = 4;
  // The epochs of networks trained on labelled photos alone, without a
  // rendered database (`train --images` alone, `eval letters`' photo-only
  // protocols), unless told: their few hundred photos make a few batches an
  // epoch. Chosen on hand1's lighting and cross-person folds (README).
  static constexpr int kPhotosAloneEpochs = 20;
  // The temperature of networks trained on photos alone: chosen on hand1's
  // cross-person folds with three networks of 20 epochs (README).
  static constexpr double kPhotosAloneTemperature = 0.5;
  // Channels of the first convolution (then 2x, 4x, 4x). 8 rather than
  // cnn.py's 16: within a point on hand1 (0.578 against 0.586 over three
  // databases) at a third of the training and query time.
  int width = 8;
  double learning_rate = 3e-3;  // the one-cycle schedule's peak
  int batch = 64;
  // The combined score (CombinedLetterScores): the networks' mean
  // log-probability less d2 / (temperature * d2_best), d2 a letter's
  // nearest squared distance and d2_best the smallest over letters. 2
  // chosen on hand1's sim2real with five networks (0.605 over three
  // databases against 0.598 at 0.5, 0.603 at 1, 0.602 at 4; README).
  double temperature = 2;
  uint64_t seed = 1;
  // libtorch's intra-op threads (0: one per core). One: two threads trained
  // 15% faster on a quiet machine, but beside other work libtorch's OpenMP
  // threads spin waiting for each other and training ran 4 to 8 times slower.
  int threads = 1;
  // OptionError naming the field; with networks, also loads the networks'
  // libtorch module (silhouette_net_backend.h) once, a FileError naming it
  // if it cannot be, so that this fails before any long work does.
  void Check() const;
};

struct SilhouetteNetSummary {
  int networks = 0;
  long samples = 0;
  double seconds = 0;
  std::vector<double> train_accuracy;  // per network, its last epoch (augmented)
  std::string ToString() const;
};

class SilhouetteNets {
 public:
  // `silhouettes` hold kSilhouetteSide^2 bytes each (CanonicalSilhouette),
  // `labels` values in [0, classes). `progress(done, total)` counts batches.
  static SilhouetteNets Train(const std::vector<std::vector<uint8_t>>& silhouettes,
                              const std::vector<int>& labels, int classes,
                              const SilhouetteNetOptions& options,
                              const std::function<void(long, long)>& progress = nullptr);

  bool empty() const { return !state_; }
  int classes() const { return classes_; }
  const SilhouetteNetOptions& options() const { return options_; }
  const SilhouetteNetSummary& summary() const { return summary_; }
  // The combined score's temperature, changed without training again.
  void set_temperature(double temperature);
  // The networks' mean log-probability of each class, for each silhouette.
  std::vector<std::vector<float>> LogProbabilities(
      const std::vector<std::vector<uint8_t>>& silhouettes) const;

  // Our own format (not libtorch's): options, then each network's
  // parameters and buffers as named float arrays, checked in full against
  // the network the options build before any is used.
  void Write(std::ostream& out) const;
  // FileError naming `source` if the bytes are short or inconsistent, or
  // if this build has no libtorch.
  static SilhouetteNets Read(std::istream& in, const std::string& source);

 private:
  struct State;
  std::shared_ptr<const State> state_;  // read-only once trained: copies share it
  int classes_ = 0;
  SilhouetteNetOptions options_;
  SilhouetteNetSummary summary_;
};

// Each letter's score for one query: mean log-probability (`log_p`, one per
// letter) less d2 / (temperature * d2_best) for its nearest squared
// distance d2 (`nearest_d2`, one per letter; infinite for a letter with no
// sample), d2_best the smallest of them. Relative to the query's own best
// match, the distances weigh the same for a photo far from every render as
// for one near them. Chosen on hand1 over a scale fixed by the database
// (its unfamiliar distance squared): README, "Letters on real photos".
std::vector<double> CombinedLetterScores(const std::vector<float>& log_p,
                                         const std::vector<double>& nearest_d2,
                                         double temperature);

}  // namespace sleight
