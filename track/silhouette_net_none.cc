// silhouette_net.h in a build without libtorch (the sanitized one): no
// networks, and a clear word wherever they would be needed.
#include <istream>
#include <ostream>

#include "track/silhouette_net.h"
#include "util/binary_io.h"
#include "util/error.h"

namespace sleight {

struct SilhouetteNets::State {};

bool HaveSilhouetteNets() { return false; }

SilhouetteNets SilhouetteNets::Train(const std::vector<std::vector<uint8_t>>&,
                                     const std::vector<int>&, int,
                                     const SilhouetteNetOptions& options,
                                     const std::function<void(long, long)>&) {
  options.Check();  // throws for networks > 0
  return {};
}

std::vector<std::vector<float>> SilhouetteNets::LogProbabilities(
    const std::vector<std::vector<uint8_t>>&) const {
  SLEIGHT_ASSERT(false, "no networks in a build without libtorch");
  return {};
}

void SilhouetteNets::Write(std::ostream& out) const { PutBinary<int32_t>(out, 0); }

SilhouetteNets SilhouetteNets::Read(std::istream& in, const std::string& source) {
  if (GetBinary<int32_t>(in, source, "model") != 0)
    throw FileError(source,
                    "the model holds silhouette networks and this Sleight was built "
                    "without libtorch (install Debian's libtorch-dev and build again)");
  return {};
}

}  // namespace sleight
