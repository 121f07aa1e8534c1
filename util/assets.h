// Where the product finds its own data files (the default rig).
#pragma once

#include <string>

namespace sleight {

// The asset folder: $SLEIGHT_ASSETS if set, else the one configured at build time.
std::string AssetDir();
// A file in the asset folder; a FileError says how to fetch it if missing.
std::string AssetPath(const std::string& relative);

}  // namespace sleight
