#include "util/assets.h"

#include <cstdlib>
#include <filesystem>

#include "util/error.h"

#ifndef SLEIGHT_ASSET_DIR
#error "SLEIGHT_ASSET_DIR must be defined by the build"
#endif

namespace sleight {

std::string AssetDir() {
  if (const char* env = std::getenv("SLEIGHT_ASSETS"); env && *env) return env;
  return SLEIGHT_ASSET_DIR;
}

std::string AssetPath(const std::string& relative) {
  const std::string path = (std::filesystem::path(AssetDir()) / relative).string();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec))
    throw FileError(path, "missing asset; run scripts/fetch-rig.sh (or ./build.sh) to fetch it");
  return path;
}

}  // namespace sleight
