#include "util/process_defaults.h"

#include <cstdlib>

namespace sleight {

void ConfigureProcessDefaults() {
  ::setenv("LP_NUM_THREADS", "0", /*overwrite=*/0);
  ::setenv("OPENCV_FFMPEG_LOGLEVEL", "-8", /*overwrite=*/0);
}

}  // namespace sleight
