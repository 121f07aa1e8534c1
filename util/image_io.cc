#include "util/image_io.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>
#include <OpenImageIO/imageio.h>
#include <png.h>

#include <algorithm>
#include <csetjmp>
#include <cstdint>
#include <filesystem>
#include <new>
#include <vector>

#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {
namespace OIIO = OIIO_NAMESPACE;

template <typename T>
void WriteWithOiio(const std::string& path, const Image<T>& image, OIIO::TypeDesc type) {
  SLEIGHT_ASSERT(!image.empty(), "writing an empty image");
  CheckWritable(path);
  WriteAtomically(path, [&](const std::string& tmp) {
    auto out = OIIO::ImageOutput::create(tmp);
    if (!out) throw FileError(path, "no image format for this file extension");
    OIIO::ImageSpec spec(image.width, image.height, image.channels, type);
    if (!out->open(tmp, spec)) throw FileError(path, "cannot write: " + out->geterror());
    if (!out->write_image(type, image.pixels.data()) || !out->close())
      throw FileError(path, "cannot write: " + out->geterror());
  });
}
// libpng's full API with a memory sink (its simplified API writes 16-bit
// grey as linear light, converting the values).
std::string EncodePngRows(int width, int height, int channels, int bit_depth,
                          const uint8_t* data) {
  SLEIGHT_ASSERT(width > 0 && height > 0 && channels >= 1 && channels <= 4,
                 "PNG size and channels");
  png_structp png =
      png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  SLEIGHT_ASSERT(png && info, "libpng allocates its structures");
  std::string out;
  const size_t row_bytes = size_t(width) * size_t(channels) * size_t(bit_depth / 8);
  std::vector<uint8_t> row(row_bytes);
  if (setjmp(png_jmpbuf(png))) {  // libpng's only error path: out of memory
    png_destroy_write_struct(&png, &info);
    throw std::bad_alloc();
  }
  png_set_write_fn(
      png, &out,
      [](png_structp p, png_bytep bytes, png_size_t n) {
        static_cast<std::string*>(png_get_io_ptr(p))
            ->append(reinterpret_cast<const char*>(bytes), n);
      },
      nullptr);
  static constexpr int kColorTypes[] = {PNG_COLOR_TYPE_GRAY, PNG_COLOR_TYPE_GRAY_ALPHA,
                                        PNG_COLOR_TYPE_RGB, PNG_COLOR_TYPE_RGB_ALPHA};
  png_set_IHDR(png, info, png_uint_32(width), png_uint_32(height), bit_depth,
               kColorTypes[channels - 1], PNG_INTERLACE_NONE,
               PNG_COMPRESSION_TYPE_DEFAULT, PNG_FILTER_TYPE_DEFAULT);
  // Speed over the last few percent of size: level 6, libpng's default,
  // spent two thirds of a dataset export's time in zlib.
  png_set_compression_level(png, 2);
  png_write_info(png, info);
  for (int y = 0; y < height; ++y) {
    const uint8_t* src = data + size_t(y) * row_bytes;
    if (bit_depth == 16) {  // PNG stores 16-bit samples big-endian
      const uint16_t* values = reinterpret_cast<const uint16_t*>(src);
      for (size_t i = 0; i < row_bytes / 2; ++i) {
        row[2 * i] = uint8_t(values[i] >> 8);
        row[2 * i + 1] = uint8_t(values[i] & 0xFF);
      }
    } else {
      std::copy(src, src + row_bytes, row.begin());
    }
    png_write_row(png, row.data());
  }
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return out;
}

bool IsMarkerInEntropyData(uint8_t second) {
  return second == 0x00 || (second >= 0xD0 && second <= 0xD7);
}

// libjpeg fills the rows a truncated JPEG lacks with grey and only warns
// ("Premature end of JPEG file"); OpenImageIO 2.4 does not pass the warning
// on. So walk the markers from SOI to EOI ourselves: segments carry their
// length, and after each SOS the entropy-coded data runs to the next marker
// (0xFF00 is a stuffed byte, 0xFFD0-D7 restart markers). Bytes between
// segments and after EOI (camera trailers) are allowed.
bool JpegReachesItsEnd(const std::string& bytes) {
  const auto at = [&](size_t k) { return uint8_t(bytes[k]); };
  size_t i = 2;  // after SOI
  while (i + 1 < bytes.size()) {
    if (at(i) !=
        0xFF) {  // padding between segments: libjpeg skips it too (with a warning)
      ++i;
      continue;
    }
    const uint8_t marker = at(i + 1);
    if (marker == 0xFF) {  // a fill byte before a marker
      ++i;
      continue;
    }
    i += 2;
    if (marker == 0xD9) return true;                                     // EOI
    if (marker == 0x01 || (marker >= 0xD0 && marker <= 0xD7)) continue;  // no length
    if (i + 1 >= bytes.size()) return false;
    const size_t length = size_t(at(i)) << 8 | at(i + 1);
    if (length < 2) return false;
    i += length;
    if (marker == 0xDA)  // SOS
      while (i + 1 < bytes.size() &&
             !(at(i) == 0xFF && !IsMarkerInEntropyData(at(i + 1))))
        ++i;
  }
  return false;
}
}  // namespace

void CheckImageOutput(const std::string& path, bool needs_float) {
  CheckWritable(path);
  auto out = OIIO::ImageOutput::create(path);
  if (!out) throw FileError(path, "no image format for this file extension");
  if (needs_float) {
    const std::string format = out->format_name();
    if (format != "openexr" && format != "tiff" && format != "pnm" && format != "hdr" &&
        format != "fits")
      throw FileError(path,
                      "depth needs a float format (.exr, .tif, .pfm), not " + format);
  }
}

namespace {
// A PNG is decoded once by libpng's simplified API first, which keeps its
// errors in png_image::message: OpenImageIO's reader lets libpng print
// "libpng error: ..." on stderr before it fails, a second line beside ours.
void CheckPngQuietly(const std::string& path) {
  const std::string bytes = ReadFileBytes(path);
  static const char kSignature[] = "\x89PNG\r\n\x1a\n";
  if (bytes.size() < 8 || bytes.compare(0, 8, kSignature, 8) != 0)
    return;  // not a PNG: OIIO decides
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  const auto fail = [&](const std::string& what) {
    const std::string message = image.message;
    png_image_free(&image);
    throw FileError(path, what + " (" + message + ")");
  };
  if (!png_image_begin_read_from_memory(&image, bytes.data(), bytes.size()))
    fail("not a readable image");
  if (image.width == 0 || image.height == 0) fail("image has no pixels");
  if (uint64_t(image.width) * image.height > uint64_t(1) << 28)
    throw FileError(path, "image is too large (" + std::to_string(image.width) + "x" +
                              std::to_string(image.height) + ")");
  image.format = PNG_FORMAT_GRAY;  // the cheapest decode that still reads every row
  std::vector<uint8_t> pixels(PNG_IMAGE_SIZE(image));
  if (!png_image_finish_read(&image, nullptr, pixels.data(), 0, nullptr))
    fail("corrupt image");
  png_image_free(&image);
}
}  // namespace

Image8 ReadImage8(const std::string& path, int channels) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw FileError(path, "no such file");
  if (!std::filesystem::is_directory(path, ec)) CheckPngQuietly(path);
  auto in = OIIO::ImageInput::open(path);
  if (!in) throw FileError(path, "not a readable image (" + OIIO::geterror() + ")");
  const OIIO::ImageSpec& spec = in->spec();
  if (spec.width <= 0 || spec.height <= 0 || spec.nchannels <= 0)
    throw FileError(path, "image has no pixels");
  if (int64_t(spec.width) * spec.height > int64_t(1) << 28)
    throw FileError(path, "image is too large (" + std::to_string(spec.width) + "x" +
                              std::to_string(spec.height) + ")");
  Image8 file(spec.width, spec.height, spec.nchannels);
  if (!in->read_image(0, 0, 0, spec.nchannels, OIIO::TypeDesc::UINT8, file.pixels.data()))
    throw FileError(path, "corrupt image (" + in->geterror() + ")");
  in->close();
  if (std::string(in->format_name()) == "jpeg" && !JpegReachesItsEnd(ReadFileBytes(path)))
    throw FileError(
        path,
        "corrupt image (the JPEG data ends before the end of the image: truncated?)");
  if (channels == 0 || channels == file.channels) return file;
  Image8 out(file.width, file.height, channels);
  for (int y = 0; y < file.height; ++y) {
    for (int x = 0; x < file.width; ++x) {
      const uint8_t* p = &file.at(x, y);
      const int r = p[0], g = file.channels >= 3 ? p[1] : p[0],
                b = file.channels >= 3 ? p[2] : p[0];
      if (channels == 1) {
        out.at(x, y) = uint8_t((299 * r + 587 * g + 114 * b + 500) / 1000);
      } else {
        SLEIGHT_ASSERT(channels == 3, "ReadImage8 converts to 1 or 3 channels");
        out.at(x, y, 0) = uint8_t(r);
        out.at(x, y, 1) = uint8_t(g);
        out.at(x, y, 2) = uint8_t(b);
      }
    }
  }
  return out;
}

std::string EncodePng(const Image8& image) {
  SLEIGHT_ASSERT(!image.empty(), "encoding an empty image");
  return EncodePngRows(image.width, image.height, image.channels, 8, image.pixels.data());
}

std::string EncodePng16(int width, int height, const std::vector<uint16_t>& pixels) {
  SLEIGHT_ASSERT(pixels.size() == size_t(width) * size_t(height),
                 "16-bit PNG pixel count");
  return EncodePngRows(width, height, 1, 16,
                       reinterpret_cast<const uint8_t*>(pixels.data()));
}

void WriteImage(const std::string& path, const Image8& image) {
  WriteWithOiio(path, image, OIIO::TypeDesc::UINT8);
}

void WriteImage(const std::string& path, const ImageF& image) {
  WriteWithOiio(path, image, OIIO::TypeDesc::FLOAT);
}

}  // namespace sleight
