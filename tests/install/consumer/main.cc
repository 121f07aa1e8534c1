// A program built against an installed Sleight (tests/install/install_test.sh):
// sets the process defaults, loads the default rig through the asset lookup, renders a
// pose to a mask and reads a database. Prints what the test checks:
//   assets: FOLDER
//   hand pixels: N
//   samples: N
#include <sleight/models/basic_poses.h>
#include <sleight/models/rig_loader.h>
#include <sleight/render/renderer.h>
#include <sleight/synth/database.h>
#include <sleight/util/assets.h>
#include <sleight/util/process_defaults.h>

#include <cstdio>
#include <exception>

namespace {

long HandPixels(const sleight::Image8& mask) {
  long count = 0;
  for (uint8_t value : mask.pixels) count += value != 0;
  return count;
}

long SamplesRead(const std::string& database) {
  long count = 0;
  sleight::DatabaseReader(database).ForEach(
      [&](long, const sleight::Sample&) { ++count; });
  return count;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: consumer DATABASE\n");
    return 2;
  }
  sleight::ConfigureProcessDefaults();  // as the sleight program does, before any thread
  try {
    std::printf("assets: %s\n", sleight::AssetDir().c_str());
    const sleight::HandRig rig = sleight::LoadDefaultRig(sleight::Side::kRight);
    sleight::Renderer renderer(rig);
    sleight::RenderRequest request;
    request.pose = sleight::BasicPose("open");
    request.camera = sleight::MakeCamera(128, 128, sleight::ViewPlacement{});
    std::printf("hand pixels: %ld\n", HandPixels(renderer.Render(request).mask));
    std::printf("samples: %ld\n", SamplesRead(argv[1]));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "consumer: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
