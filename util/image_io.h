// Image files through OpenImageIO (PNG, JPEG, TIFF, EXR, ...). Writes are
// atomic; every failure is a FileError naming the file.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "util/image.h"

namespace sleight {

// Reads any 8-bit-convertible image; `channels` 0 keeps the file's channels,
// 1 converts to grey, 3 to RGB.
Image8 ReadImage8(const std::string& path, int channels = 0);

// Throws FileError unless `path` can be created and its extension names a
// format OpenImageIO writes (`needs_float`: one that holds floats).
void CheckImageOutput(const std::string& path, bool needs_float = false);

void WriteImage(const std::string& path, const Image8& image);
// A PNG file's bytes, in memory (for archives): 8-bit grey, grey+alpha, RGB
// or RGBA by the image's channels; `EncodePng16` 16-bit grey, row by row
// from `pixels` (width * height values). Deterministic: the same pixels
// give the same bytes.
std::string EncodePng(const Image8& image);
std::string EncodePng16(int width, int height, const std::vector<uint16_t>& pixels);
// Float images (depth); the format must hold floats (EXR, TIFF, HDR).
void WriteImage(const std::string& path, const ImageF& image);

}  // namespace sleight
