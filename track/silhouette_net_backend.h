// The libtorch half of silhouette_net.h, built as a module of its own
// (libsleight_nets.so, track/silhouette_net_torch.cc) that SilhouetteNets
// loads the first time it trains, runs or reads networks. libtorch's
// start-up (the registration of its operators) costs about 0.55 s of every
// process that links it, here: loaded on demand, only a process that uses
// networks pays it (`sleight --version` 0.44 s instead of 0.76 s).
//
// The module is never unloaded, but libtorch's static destructors run at
// exit before those of statics made before it was loaded: do not keep
// SilhouetteNets in a static or global object.
//
// The module links libtorch alone, none of Sleight's libraries (their
// symbols are not exported from the program that loads it), so nothing
// here throws Sleight's errors: Read returns what is wrong instead.
#pragma once

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "track/silhouette_net.h"

namespace sleight {

class SilhouetteNetBackend {
 public:
  // Trained or read networks, opaque outside the module.
  class Nets {
   public:
    virtual ~Nets() = default;
  };
  virtual ~SilhouetteNetBackend() = default;

  // `options` checked and the samples validated by the caller;
  // `batch_done` after every batch; `accuracy` gets each network's last
  // epoch's accuracy on its augmented batches.
  virtual std::shared_ptr<const Nets> Train(
      const std::vector<std::vector<uint8_t>>& silhouettes,
      const std::vector<int>& labels, int classes, const SilhouetteNetOptions& options,
      const std::function<void()>& batch_done, std::vector<double>* accuracy) const = 0;
  // The networks' mean log-probability of each class, for each silhouette,
  // on `threads` intra-op threads (0: one per core).
  virtual std::vector<std::vector<float>> LogProbabilities(
      const Nets& nets, const std::vector<std::vector<uint8_t>>& silhouettes, int classes,
      int threads) const = 0;
  // Each network's named tensors (the part of the file after the options).
  virtual void Write(const Nets& nets, std::ostream& out) const = 0;
  // `count` networks of `width` and `classes` from the same bytes; null
  // and `error` set ("truncated model", "corrupt model (...)") if the bytes
  // are short or inconsistent with the networks the options build.
  virtual std::shared_ptr<const Nets> Read(std::istream& in, int count, int width,
                                           int classes, std::string* error) const = 0;
};

}  // namespace sleight

// The module's one entry point, looked up by name after dlopen. The name
// carries the interface's version: change it with SilhouetteNetBackend or
// SilhouetteNetOptions, so that a stale module from an older install is
// refused rather than called through the wrong layout.
extern "C" const sleight::SilhouetteNetBackend* SleightSilhouetteNetBackendV1();
inline constexpr const char* kSilhouetteNetBackendEntry = "SleightSilhouetteNetBackendV1";
