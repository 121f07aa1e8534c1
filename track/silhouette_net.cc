// SilhouetteNets over the libtorch module (silhouette_net_backend.h),
// loaded on first use. A build without libtorch (the sanitized one) has no
// module: HaveSilhouetteNets() is false, and wherever networks would be
// needed there is a clear word instead.
#include "track/silhouette_net.h"

#include <dlfcn.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <istream>
#include <mutex>
#include <ostream>

#include "track/silhouette_net_backend.h"
#include "util/assets.h"
#include "util/binary_io.h"
#include "util/error.h"

namespace sleight {

struct SilhouetteNets::State {
  const SilhouetteNetBackend* backend = nullptr;
  std::shared_ptr<const SilhouetteNetBackend::Nets> nets;
};

namespace {
namespace fs = std::filesystem;

constexpr const char* kWithoutTorch =
    "this Sleight was built without libtorch (install Debian's libtorch-dev and build "
    "again)";

// The module's path: $SLEIGHT_NETS_MODULE if set; the build tree's for a
// program of the build tree (as the assets, util/assets.h); else
// lib/sleight beside the program's prefix, then the installed prefix's.
// "" in a build without libtorch.
#if defined(SLEIGHT_NETS_MODULE_BUILT) && defined(SLEIGHT_NETS_MODULE_INSTALLED) && \
    defined(SLEIGHT_NETS_FROM_BIN) && defined(SLEIGHT_BUILD_DIR)
#define SLEIGHT_HAVE_NETS_MODULE 1
constexpr bool kHaveModule = true;
#else
constexpr bool kHaveModule = false;
#endif
std::string NetsModulePath() {
#ifdef SLEIGHT_HAVE_NETS_MODULE
  const char* env = std::getenv("SLEIGHT_NETS_MODULE");
  if (env && *env) return env;  // set and empty counts as unset, as SLEIGHT_ASSETS
  const std::string code = CodeFile();
  if (IsInside(code, SLEIGHT_BUILD_DIR)) return SLEIGHT_NETS_MODULE_BUILT;
  std::error_code ec;
  if (!code.empty()) {
    const fs::path beside =
        (fs::path(code).parent_path() / SLEIGHT_NETS_FROM_BIN).lexically_normal();
    if (fs::exists(beside, ec)) return beside.string();
  }
  return SLEIGHT_NETS_MODULE_INSTALLED;
#else
  return "";
#endif
}

// The module, loaded once per process and kept; a FileError naming it if
// it cannot be loaded.
const SilhouetteNetBackend& NetsBackend() {
  static std::mutex mutex;
  static const SilhouetteNetBackend* backend = nullptr;
  std::lock_guard<std::mutex> lock(mutex);
  if (backend) return *backend;
  const std::string path = NetsModulePath();
  if (path.empty()) throw OptionError("networks", kWithoutTorch);
  void* handle = ::dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle)
    throw FileError(path, std::string("cannot load the silhouette networks' module (") +
                              ::dlerror() + "); set SLEIGHT_NETS_MODULE to its path");
  using Entry = const SilhouetteNetBackend* (*)();
  const auto entry = reinterpret_cast<Entry>(::dlsym(handle, kSilhouetteNetBackendEntry));
  if (!entry)
    throw FileError(path, "not this Sleight's silhouette networks' module (no " +
                              std::string(kSilhouetteNetBackendEntry) +
                              "; an older install?)");
  backend = entry();
  return *backend;
}

}  // namespace

bool HaveSilhouetteNets() { return kHaveModule; }

void LoadSilhouetteNets() { NetsBackend(); }

SilhouetteNets SilhouetteNets::Train(const std::vector<std::vector<uint8_t>>& silhouettes,
                                     const std::vector<int>& labels, int classes,
                                     const SilhouetteNetOptions& options,
                                     const std::function<void(long, long)>& progress) {
  options.Check();
  if (options.networks == 0) return {};
  SLEIGHT_ASSERT(silhouettes.size() == labels.size(), "a label per silhouette");
  if (silhouettes.empty()) throw OptionError("networks", "no samples to train on");
  for (const std::vector<uint8_t>& s : silhouettes)
    SLEIGHT_ASSERT(s.size() == size_t(kSilhouetteSide) * kSilhouetteSide,
                   "a canonical silhouette per sample");
  for (int label : labels)
    SLEIGHT_ASSERT(label >= 0 && label < classes, "a label per class");
  const auto start = std::chrono::steady_clock::now();
  const long batches =
      long((silhouettes.size() + size_t(options.batch) - 1) / size_t(options.batch));
  const long total = batches * options.epochs * options.networks;
  long done = 0;
  auto state = std::make_shared<State>();
  state->backend = &NetsBackend();
  SilhouetteNets nets;
  nets.options_ = options;
  nets.classes_ = classes;
  state->nets = state->backend->Train(
      silhouettes, labels, classes, options,
      [&] {
        if (progress) progress(++done, total);
      },
      &nets.summary_.train_accuracy);
  nets.state_ = std::move(state);
  nets.summary_.networks = options.networks;
  nets.summary_.samples = long(silhouettes.size());
  nets.summary_.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return nets;
}

std::vector<std::vector<float>> SilhouetteNets::LogProbabilities(
    const std::vector<std::vector<uint8_t>>& silhouettes) const {
  SLEIGHT_ASSERT(!empty(), "no networks to ask");
  for (const std::vector<uint8_t>& s : silhouettes)
    SLEIGHT_ASSERT(s.size() == size_t(kSilhouetteSide) * kSilhouetteSide,
                   "a canonical silhouette per query");
  return state_->backend->LogProbabilities(*state_->nets, silhouettes, classes(),
                                           options_.threads);
}

void SilhouetteNets::Write(std::ostream& out) const {
  PutBinary<int32_t>(out, int32_t(empty() ? 0 : options_.networks));
  if (empty()) return;
  PutBinary<int32_t>(out, classes());
  PutBinary<int32_t>(out, options_.width);
  PutBinary<double>(out, options_.temperature);
  state_->backend->Write(*state_->nets, out);
}

SilhouetteNets SilhouetteNets::Read(std::istream& in, const std::string& source) {
  auto get = [&]<typename T>(T) { return GetBinary<T>(in, source, "model"); };
  const int32_t count = get(int32_t{});
  SilhouetteNets nets;
  if (count == 0) return nets;
  if (!HaveSilhouetteNets())
    throw FileError(
        source, std::string("the model holds silhouette networks and ") + kWithoutTorch);
  const int32_t classes = get(int32_t{}), width = get(int32_t{});
  const double temperature = get(double{});
  // Within SilhouetteNetOptions::Check's ranges: a hostile file cannot make
  // a network larger than training could (one is built at a time).
  if (count < 0 || count > 16 || classes < 1 || classes > 4096 || width < 2 ||
      width > 128 || !(temperature > 0 && temperature <= 1000))
    throw FileError(source, "corrupt model (the silhouette networks' options)");
  nets.options_.networks = count;
  nets.options_.width = width;
  nets.options_.temperature = temperature;
  nets.classes_ = classes;
  auto state = std::make_shared<State>();
  state->backend = &NetsBackend();
  std::string error;
  state->nets = state->backend->Read(in, count, width, classes, &error);
  if (!state->nets) throw FileError(source, error);
  nets.state_ = std::move(state);
  nets.summary_.networks = count;
  return nets;
}

}  // namespace sleight
