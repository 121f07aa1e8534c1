// Where the product finds its own data files (the default rig).
#pragma once

#include <string>
#include <vector>

namespace sleight {

// What the asset lookup goes by; CurrentAssetSearch() fills it for this
// process, tests build their own.
struct AssetSearch {
  std::string environment;  // $SLEIGHT_ASSETS; "" when unset
  // The file this code runs from: the program (/proc/self/exe) when the
  // library is linked into it, the shared object that holds it otherwise
  // (the Python module); "" if unknown.
  std::string executable;
  std::string beside_executable =
      "../share/sleight";   // relative to the executable's folder
  std::string installed;    // the install prefix's data folder, PREFIX/share/sleight
  std::string build_tree;   // the build folder this library was built in
  std::string source_tree;  // the source tree's assets/ folder
};

// The program this code runs in (/proc/self/exe), or the shared object
// that holds it (the Python module sleight*.so, run by a python3 outside
// the build tree); "" if unknown.
std::string CodeFile();

// Whether `path` is `folder` or inside it, symbolic links resolved.
bool IsInside(const std::string& path, const std::string& folder);

// This process's environment and executable, and the folders compiled in.
AssetSearch CurrentAssetSearch();

// The folders to look in, in order: SLEIGHT_ASSETS alone when it is set;
// else, for a program inside the build tree, the source tree's assets (as
// fetched by scripts/fetch-rig.sh); else share/sleight beside the
// executable (an installed or relocated prefix), then the installed one.
std::vector<std::string> AssetFolders(const AssetSearch& search);

// The first of AssetFolders() that exists, or the first of them if none
// does. A FileError naming SLEIGHT_ASSETS if it names no folder.
std::string AssetDir(const AssetSearch& search);
std::string AssetDir();

// A file in the asset folder; a FileError naming the path, and what to do,
// if it is missing.
std::string AssetPath(const std::string& relative, const AssetSearch& search);
std::string AssetPath(const std::string& relative);

}  // namespace sleight
