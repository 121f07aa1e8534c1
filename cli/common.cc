#include "cli/common.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "models/rig_loader.h"
#include "track/video.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/strings.h"

namespace sleight::cli {

void RigOptions::AddTo(CLI::App& app, bool allow_auto) {
  app.add_option("--hand", hand,
                 allow_auto
                     ? "Which hand: left, right or auto (fit both, keep the better)"
                     : "Which hand: left or right")
      ->capture_default_str();
  app.add_option("--rig", rig_path,
                 "A rigged hand to use instead of the default (glTF, FBX, ...)");
  app.add_option("--rig-mapping", mapping_path,
                 "JSON mapping the rig's joint names to ours");
}

HandRig RigOptions::Load() const {
  const Side side = [&] {
    try {
      return ParseSide(hand);
    } catch (const OptionError&) {
      throw OptionError("--hand: '" + hand + "' is not left or right");
    }
  }();
  HandRig rig;
  WithFlags({{"rig_path", "--rig"}, {"mapping_path", "--rig-mapping"}},
            [&] { rig = LoadRigFromOptions(rig_path, mapping_path, side); });
  return rig;
}

void FitterFlags::AddTo(CLI::App& app, FitOptions* fit, const std::string& flag_prefix) {
  prefix = flag_prefix;
  resolutions.clear();
  for (int r : fit->resolutions)
    resolutions += (resolutions.empty() ? "" : ",") + std::to_string(r);
  const std::string p = "--" + prefix;
  app.add_option(
         p + "resolutions", resolutions,
         "Fit: comma-separated image sizes of its stages, coarse to fine (the longer "
         "side, pixels)")
      ->capture_default_str();
  app.add_option(p + "restarts", fit->restarts,
                 "Fit: extra starts at the finest resolution")
      ->capture_default_str();
  app.add_option(p + "max-evaluations", fit->max_evaluations,
                 "Fit: silhouette evaluations in all")
      ->capture_default_str();
  app.add_option(p + "prior-weight", fit->prior_weight,
                 "Fit: weight of the pull toward the start's configuration and the rig's "
                 "proportions")
      ->capture_default_str();
  if (!prefix.empty()) return;  // the command's own --seed seeds its work
  app.add_option("--seed", fit->seed, "Seed of the restarts")
      ->capture_default_str()
      ->check(SeedCheck());
}

FlagOfField FitterFlags::Flags() const {
  const std::string p = "--" + prefix;
  return {{"resolutions", p + "resolutions"},
          {"restarts", p + "restarts"},
          {"max_evaluations", p + "max-evaluations"},
          {"prior_weight", p + "prior-weight"}};
}

void FitterFlags::Resolve(FitOptions* fit) const {
  fit->resolutions.clear();
  const std::string flag = "--" + prefix + "resolutions";
  for (double r : ParseNumberList(resolutions, flag)) {
    if (r != std::floor(r) || r < 16 || r > 1024) {
      char value[32];
      std::snprintf(value, sizeof value, "%g", r);
      throw OptionError(flag + ": " + value +
                        " is not a whole number of pixels in 16..1024");
    }
    fit->resolutions.push_back(int(r));
  }
}

glm::dvec3 ParseVec3(const std::string& text, const std::string& option) {
  const std::vector<double> v = ParseNumberList(text, option);
  if (v.size() != 3)
    throw OptionError(option + ": expected three numbers, e.g. 0.8,0.6,0.5");
  return {v[0], v[1], v[2]};
}

namespace {
// Library messages (OpenImageIO's, OpenCV's) may span lines; an error is one.
std::string OneLine(std::string text) {
  while (!text.empty() && (text.back() == '\n' || text.back() == ' ')) text.pop_back();
  for (size_t i = 0; (i = text.find('\n', i)) != std::string::npos;)
    text.replace(i, 1, "; ");
  return text;
}
}  // namespace

std::string FlagOf(const CLI::App& app, const FlagOfField& flags,
                   const std::string& field) {
  std::string first;
  for (const auto& [f, flag] : flags) {
    if (f != field) continue;
    const CLI::Option* option = app.get_option_no_throw(flag);
    if (option != nullptr && option->count() > 0) return flag;
    if (first.empty()) first = flag;
  }
  if (!first.empty()) return first;
  std::string flag = "--" + field;
  std::replace(flag.begin(), flag.end(), '_', '-');
  return app.get_option_no_throw(flag) != nullptr ? flag : "";
}

int RunCommand(CLI::App& app, int argc, char** argv, const std::function<int()>& body) {
  return RunCommand(app, argc, argv, {}, body);
}

int RunCommand(CLI::App& app, int argc, char** argv, const FlagOfField& flags,
               const std::function<int()>& body) {
  const std::string name = app.get_name();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::printf("%s", app.help().c_str());
    return 0;
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "%s: error: %s (see --help)\n", name.c_str(), e.what());
    return 2;
  }
  try {
    return body();
  } catch (const OptionError& e) {
    const OptionError named =
        e.Renamed([&](const std::string& field) { return FlagOf(app, flags, field); });
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), OneLine(named.what()).c_str());
    return 2;
  } catch (const FileError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), OneLine(e.what()).c_str());
    return 1;
  } catch (const ResourceError& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), OneLine(e.what()).c_str());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "%s: error: out of memory\n", name.c_str());
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s: error: %s\n", name.c_str(), OneLine(e.what()).c_str());
    return 1;
  }
}

namespace {
bool FieldAt(const std::string& text, size_t at, const std::string& field) {
  if (text.compare(at, field.size(), field) != 0) return false;
  const size_t end = at + field.size();
  return end == text.size() || text[end] == ':' || text[end] == ' ' || text[end] == ')' ||
         text[end] == ',';
}
}  // namespace

void WithFlags(const FlagOfField& flags, const std::function<void()>& body) {
  try {
    body();
  } catch (const OptionError& e) {
    if (!e.field().empty() || !e.mentions().empty())
      RenamingFields(flags, [&] { throw e; });
    std::string message = e.what();
    for (const auto& [field, flag] : flags)
      if (FieldAt(message, 0, field)) {
        message.replace(0, field.size(), flag);
        break;
      }
    for (const auto& [field, flag] : flags)
      for (size_t at = message.find("with " + field); at != std::string::npos;
           at = message.find("with " + field, at + 1))
        if (FieldAt(message, at + 5, field)) message.replace(at + 5, field.size(), flag);
    throw OptionError(message);
  }
}

const CLI::Validator& SeedCheck() {
  static const CLI::Validator check(
      [](std::string& text) -> std::string {
        const bool digits = !text.empty() && text.size() <= 20 &&
                            std::all_of(text.begin(), text.end(),
                                        [](char c) { return c >= '0' && c <= '9'; });
        errno = 0;
        if (digits) std::strtoull(text.c_str(), nullptr, 10);
        if (!digits || errno == ERANGE)
          return "a seed is a whole number from 0 to 18446744073709551615, got '" + text +
                 "'";
        return "";
      },
      "SEED");
  return check;
}

}  // namespace sleight::cli
