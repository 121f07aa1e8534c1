#include "util/image_io.h"

#include <OpenImageIO/imageio.h>
#include <gtest/gtest.h>

#include <vector>

#include "tests/support/test_support.h"
#include "util/atomic_file.h"
#include "util/error.h"

namespace sleight {
namespace {

// A picture with detail everywhere, so that every row costs JPEG bytes.
Image8 Gradient() {
  Image8 image(160, 120, 3);
  for (int y = 0; y < image.height; ++y)
    for (int x = 0; x < image.width; ++x)
      for (int c = 0; c < 3; ++c)
        image.at(x, y, c) = uint8_t((x * 7 + y * 13 + c * 50 + x * y) & 255);
  return image;
}

TEST(ImageIo, WritesAndReadsBackPng) {
  const std::string path = testing::TempDir("image") + "/a.png";
  const Image8 image = Gradient();
  WriteImage(path, image);
  const Image8 back = ReadImage8(path);
  EXPECT_EQ(back.pixels, image.pixels);
  EXPECT_EQ(ReadImage8(path, 1).channels, 1);
}

// PNGs made in memory (the dataset export's archives) read back as they
// were, 16-bit values too, and the same pixels give the same bytes.
TEST(ImageIo, EncodesPngInMemory) {
  const std::string dir = testing::TempDir("png-memory");
  const Image8 rgb = Gradient();
  Image8 grey(rgb.width, rgb.height, 1);
  for (size_t i = 0; i < grey.pixels.size(); ++i) grey.pixels[i] = rgb.pixels[3 * i];
  for (const Image8* image : std::vector<const Image8*>{&rgb, &grey}) {
    const std::string bytes = EncodePng(*image);
    EXPECT_EQ(bytes, EncodePng(*image));
    WriteFileAtomically(dir + "/a.png", bytes);
    EXPECT_EQ(ReadImage8(dir + "/a.png").pixels, image->pixels);
  }
  std::vector<uint16_t> depth(7 * 5);
  for (size_t i = 0; i < depth.size(); ++i) depth[i] = uint16_t(i * 1871 + 3);
  WriteFileAtomically(dir + "/d.png", EncodePng16(7, 5, depth));
  auto in = OIIO_NAMESPACE::ImageInput::open(dir + "/d.png");
  ASSERT_TRUE(in);
  EXPECT_EQ(in->spec().format, OIIO_NAMESPACE::TypeDesc::UINT16);
  std::vector<uint16_t> back(depth.size());
  ASSERT_TRUE(in->read_image(0, 0, 0, 1, OIIO_NAMESPACE::TypeDesc::UINT16, back.data()));
  EXPECT_EQ(back, depth);
}

// libjpeg decodes a truncated JPEG into grey rows with only a warning: the
// reader must refuse it, whatever the cut, and still read whole files, with
// bytes after the end of the image too (some cameras append a trailer).
TEST(ImageIo, TruncatedJpegIsAnErrorNamingTheFile) {
  const std::string dir = testing::TempDir("image");
  WriteImage(dir + "/whole.jpg", Gradient());
  const std::string bytes = ReadFileBytes(dir + "/whole.jpg");
  EXPECT_EQ(ReadImage8(dir + "/whole.jpg").width, 160);
  WriteFileAtomically(dir + "/trailer.jpg", bytes + std::string(300, '\0') + "TRAILER");
  EXPECT_EQ(ReadImage8(dir + "/trailer.jpg").width, 160);
  // Padding between two segments (after the first, at 4 + its length).
  const size_t first_end = 4 + (size_t(uint8_t(bytes[4])) << 8 | uint8_t(bytes[5]));
  WriteFileAtomically(
      dir + "/padded.jpg",
      bytes.substr(0, first_end) + std::string(2, '\0') + bytes.substr(first_end));
  EXPECT_EQ(ReadImage8(dir + "/padded.jpg").width, 160);
  for (const double kept : {0.3, 0.6, 0.9}) {
    const std::string cut = dir + "/cut.jpg";
    WriteFileAtomically(cut, bytes.substr(0, size_t(kept * bytes.size())));
    const std::string error = testing::ErrorOf([&] { ReadImage8(cut); });
    EXPECT_NE(error.find(cut + ": corrupt image"), std::string::npos)
        << kept << ": " << error;
  }
  // Without its last two bytes (the end-of-image marker) too.
  WriteFileAtomically(dir + "/no-eoi.jpg", bytes.substr(0, bytes.size() - 2));
  EXPECT_NE(testing::ErrorOf([&] { ReadImage8(dir + "/no-eoi.jpg"); }).find("truncated"),
            std::string::npos);
}

TEST(ImageIo, TruncatedPngIsAnErrorNamingTheFile) {
  const std::string dir = testing::TempDir("image");
  WriteImage(dir + "/whole.png", Gradient());
  const std::string bytes = ReadFileBytes(dir + "/whole.png");
  WriteFileAtomically(dir + "/cut.png", bytes.substr(0, bytes.size() / 2));
  EXPECT_NE(testing::ErrorOf([&] {
              ReadImage8(dir + "/cut.png");
            }).find(dir + "/cut.png: corrupt image"),
            std::string::npos);
}

}  // namespace
}  // namespace sleight
