#include "tests/support/test_support.h"

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <vector>

namespace sleight::testing {
namespace fs = std::filesystem;

namespace {
std::mutex g_mutex;
std::vector<std::string>* g_dirs = nullptr;
void RemoveDirs() {
  if (!g_dirs) return;
  for (const std::string& d : *g_dirs) {
    std::error_code ec;
    fs::remove_all(d, ec);
  }
}
}  // namespace

std::string TempDir(const std::string& tag) {
  std::lock_guard lock(g_mutex);
  if (!g_dirs) {
    g_dirs = new std::vector<std::string>;
    std::atexit(RemoveDirs);
  }
  std::string pattern =
      (fs::temp_directory_path() / ("sleight-" + tag + "-XXXXXX")).string();
  if (!::mkdtemp(pattern.data())) std::abort();
  g_dirs->push_back(pattern);
  return pattern;
}

std::string SharedDataDir() {
  const char* shared = std::getenv("SLEIGHT_SHARED");
  if (!shared) return "";
  const fs::path data = fs::path(shared) / "data";
  std::error_code ec;
  return fs::is_directory(data, ec) ? data.string() : "";
}

std::string SleightBinary() {
  const char* bin = std::getenv("SLEIGHT_BIN");
  return bin ? bin : "sleight";
}

int RunCommand(const std::string& command, std::string* output) {
  output->clear();
  std::FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return -1;
  char buffer[4096];
  size_t n;
  while ((n = std::fread(buffer, 1, sizeof buffer, pipe)) > 0) output->append(buffer, n);
  const int status = ::pclose(pipe);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128;
}

Outcome Sleight(const std::string& args) {
  Outcome o;
  o.exit_code = RunCommand(SleightBinary() + " " + args, &o.output);
  return o;
}

std::string ErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::exception& e) {
    return e.what();
  }
  return "";
}

}  // namespace sleight::testing
