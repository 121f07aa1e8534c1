// The process-wide settings Sleight runs best with, made once at program
// start instead of from inside the libraries (setenv is not thread-safe, and
// these change the host program's Mesa and OpenCV too).
#pragma once

namespace sleight {

// Sets, unless the environment already gives them:
//  - LP_NUM_THREADS=0: Mesa's llvmpipe draws on the calling thread. Its own
//    raster threads cost more than they give on Sleight's small frames
//    (about 2x); Sleight renders in parallel with one context per thread
//    (render/render_pool.h) instead. Read when the first OpenGL context is made.
//  - OPENCV_FFMPEG_LOGLEVEL=-8 (quiet): FFmpeg's own complaints about a
//    damaged video would precede Sleight's one clear line. OpenCV reads it
//    when it opens a video with FFmpeg.
// Call it at the start of main(), before any thread starts and before the
// first context or video: the `sleight` program and the Python module (on
// import) do. A library user may call it, or set the variables themselves.
void ConfigureProcessDefaults();

}  // namespace sleight
