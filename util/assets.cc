#include "util/assets.h"

#include <dlfcn.h>
#include <link.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>

#include "util/error.h"

#if !defined(SLEIGHT_ASSET_DIR) || !defined(SLEIGHT_INSTALLED_ASSET_DIR) || \
    !defined(SLEIGHT_ASSETS_FROM_BIN) || !defined(SLEIGHT_BUILD_DIR)
#error \
    "SLEIGHT_ASSET_DIR, SLEIGHT_INSTALLED_ASSET_DIR, SLEIGHT_ASSETS_FROM_BIN and SLEIGHT_BUILD_DIR must be defined by the build"
#endif

namespace sleight {
namespace {
namespace fs = std::filesystem;

bool IsFolder(const std::string& path) {
  std::error_code ec;
  return fs::is_directory(path, ec);
}

}  // namespace

bool IsInside(const std::string& path, const std::string& folder) {
  if (path.empty() || folder.empty()) return false;
  std::error_code ec;
  const fs::path p = fs::weakly_canonical(path, ec);
  if (ec) return false;
  const fs::path f = fs::weakly_canonical(folder, ec);
  if (ec) return false;
  const fs::path relative = p.lexically_relative(f);
  return !relative.empty() && *relative.begin() != "..";
}

std::string CodeFile() {
  Dl_info info{};
  link_map* object = nullptr;
  if (dladdr1(reinterpret_cast<void*>(&CodeFile), &info,
              reinterpret_cast<void**>(&object), RTLD_DL_LINKMAP) != 0 &&
      object != nullptr && object->l_name != nullptr && object->l_name[0] != '\0') {
    std::error_code ec;
    const fs::path path = fs::weakly_canonical(object->l_name, ec);
    if (!ec) return path.string();
  }
  std::error_code ec;  // the main program's link map has no name
  return fs::read_symlink("/proc/self/exe", ec).string();
}

namespace {

std::string BesideExecutable(const AssetSearch& search) {
  return (fs::path(search.executable).parent_path() / search.beside_executable)
      .lexically_normal()
      .string();
}

std::string Joined(const std::vector<std::string>& items) {
  std::string text;
  for (const std::string& item : items) text += (text.empty() ? "" : ", ") + item;
  return text;
}

}  // namespace

AssetSearch CurrentAssetSearch() {
  AssetSearch search;
  if (const char* env = std::getenv("SLEIGHT_ASSETS")) search.environment = env;
  search.executable = CodeFile();
  search.beside_executable = SLEIGHT_ASSETS_FROM_BIN;
  search.installed = SLEIGHT_INSTALLED_ASSET_DIR;
  search.build_tree = SLEIGHT_BUILD_DIR;
  search.source_tree = SLEIGHT_ASSET_DIR;
  return search;
}

std::vector<std::string> AssetFolders(const AssetSearch& search) {
  if (!search.environment.empty()) return {search.environment};
  // A program of the build tree keeps to the checkout it was built from,
  // and an installed one never falls back on a checkout that may be gone.
  if (IsInside(search.executable, search.build_tree)) return {search.source_tree};
  std::vector<std::string> folders;
  if (!search.executable.empty()) folders.push_back(BesideExecutable(search));
  if (std::find(folders.begin(), folders.end(), search.installed) == folders.end())
    folders.push_back(search.installed);
  return folders;
}

std::string AssetDir(const AssetSearch& search) {
  if (!search.environment.empty() && !IsFolder(search.environment))
    throw FileError(
        search.environment,
        "SLEIGHT_ASSETS names a folder that does not exist (unset it, or point it "
        "at a folder holding rig/left.glb and rig/right.glb)");
  const std::vector<std::string> folders = AssetFolders(search);
  for (const std::string& folder : folders)
    if (IsFolder(folder)) return folder;
  return folders.front();
}

std::string AssetDir() { return AssetDir(CurrentAssetSearch()); }

std::string AssetPath(const std::string& relative, const AssetSearch& search) {
  const std::string dir = AssetDir(search);
  const std::string path = (fs::path(dir) / relative).string();
  std::error_code ec;
  if (fs::exists(path, ec)) return path;
  if (!search.environment.empty())
    throw FileError(path, "missing asset in the folder SLEIGHT_ASSETS names");
  const std::vector<std::string> folders = AssetFolders(search);
  if (folders.front() == search.source_tree)
    throw FileError(
        path, "missing asset; run scripts/fetch-rig.sh (or ./build.sh) to fetch it");
  throw FileError(path,
                  "missing asset (looked in " + Joined(folders) +
                      "); reinstall Sleight, or set SLEIGHT_ASSETS to a folder holding "
                      "rig/left.glb and rig/right.glb");
}

std::string AssetPath(const std::string& relative) {
  return AssetPath(relative, CurrentAssetSearch());
}

}  // namespace sleight
