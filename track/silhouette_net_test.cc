#include "track/silhouette_net.h"

#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <random>
#include <sstream>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

// A mask of `width` x `height` holding a filled shape: an upright bar
// (class 0), a lying bar (1) or a disc (2), a little moved, turned and
// resized by `rng`.
Image8 ShapeMask(int shape, std::mt19937_64* rng) {
  std::uniform_real_distribution<double> jitter(-1, 1);
  Image8 mask(160, 120, 1);
  cv::Mat view(mask.height, mask.width, CV_8UC1, mask.pixels.data());
  const cv::Point2f centre(float(80 + 10 * jitter(*rng)), float(60 + 8 * jitter(*rng)));
  const float size = float(40 + 6 * jitter(*rng)), turn = float(10 * jitter(*rng));
  if (shape == 2) {
    cv::circle(view, centre, int(size / 2), 255, cv::FILLED);
  } else {
    const cv::Size2f box =
        shape == 0 ? cv::Size2f(size / 3, size) : cv::Size2f(size, size / 3);
    cv::Point2f corners[4];
    cv::RotatedRect(centre, box, turn).points(corners);
    std::vector<cv::Point> polygon(corners, corners + 4);
    cv::fillConvexPoly(view, polygon, 255);
  }
  return mask;
}

struct Shapes {
  std::vector<std::vector<uint8_t>> silhouettes;
  std::vector<int> labels;
};
Shapes MakeShapes(int per_class, uint64_t seed) {
  std::mt19937_64 rng(seed);
  Shapes s;
  for (int i = 0; i < 3 * per_class; ++i) {
    s.silhouettes.push_back(CanonicalSilhouette(ShapeMask(i % 3, &rng)));
    s.labels.push_back(i % 3);
  }
  return s;
}

SilhouetteNetOptions Small() {
  SilhouetteNetOptions o;
  o.networks = 1;
  o.epochs = 8;
  o.width = 4;
  o.batch = 16;
  o.threads = 2;
  return o;
}

TEST(CanonicalSilhouette, PutsTheCircumCircleOnTheSquare) {
  std::mt19937_64 rng(1);
  const std::vector<uint8_t> s = CanonicalSilhouette(ShapeMask(2, &rng));
  ASSERT_EQ(s.size(), size_t(kSilhouetteSide * kSilhouetteSide));
  // A disc is its own circum-circle: full at the centre, empty in the corners.
  EXPECT_EQ(s[32 * kSilhouetteSide + 32], 255);
  EXPECT_EQ(s[0], 0);
  EXPECT_EQ(s[3 * kSilhouetteSide + 3], 0);
  // The disc's edge is at 32 pixels from the centre.
  EXPECT_GT(s[32 * kSilhouetteSide + 3], 128);
  EXPECT_TRUE(CanonicalSilhouette(Image8(40, 30, 1)).empty());
}

TEST(CombinedLetterScores, WeighsDistanceAgainstTheBest) {
  // The networks prefer letter 1; letter 0 is nearer. At a low temperature
  // the distance decides, at a high one the networks.
  const std::vector<float> log_p = {std::log(0.2f), std::log(0.8f)};
  const std::vector<double> d2 = {1.0, 2.0};
  const std::vector<double> cold = CombinedLetterScores(log_p, d2, 0.1);
  EXPECT_GT(cold[0], cold[1]);
  const std::vector<double> hot = CombinedLetterScores(log_p, d2, 100);
  EXPECT_LT(hot[0], hot[1]);
  // score = log p - d2 / (T * best d2)
  EXPECT_NEAR(cold[1], std::log(0.8) - 2.0 / 0.1, 1e-6);
  const std::vector<double> missing =
      CombinedLetterScores(log_p, {1.0, std::numeric_limits<double>::infinity()}, 100);
  EXPECT_TRUE(std::isinf(missing[1]) && missing[1] < 0);
}

TEST(SilhouetteNetOptions, CheckNamesTheField) {
  SilhouetteNetOptions o;
  o.Check();
  o.temperature = 0;
  EXPECT_THROW(o.Check(), OptionError);
  o = {};
  o.epochs = 0;
  try {
    o.Check();
    FAIL();
  } catch (const OptionError& e) {
    EXPECT_EQ(e.field(), "epochs");
  }
}

TEST(SilhouetteNets, WithoutLibtorchTrainingAndReadingSaySo) {
  if (HaveSilhouetteNets()) GTEST_SKIP() << "this build has libtorch";
  const Shapes shapes = MakeShapes(4, 1);
  EXPECT_THROW(SilhouetteNets::Train(shapes.silhouettes, shapes.labels, 3, Small()),
               OptionError);
  // A model's networks record that holds networks.
  std::istringstream in(std::string("\x01\x00\x00\x00", 4));
  EXPECT_THROW(SilhouetteNets::Read(in, "m.bin"), FileError);
}

TEST(SilhouetteNets, LearnShapesThatSurviveTheAugmentation) {
  if (!HaveSilhouetteNets()) GTEST_SKIP() << "built without libtorch";
  const Shapes train = MakeShapes(60, 1), test = MakeShapes(20, 2);
  const SilhouetteNets nets =
      SilhouetteNets::Train(train.silhouettes, train.labels, 3, Small());
  ASSERT_FALSE(nets.empty());
  EXPECT_EQ(nets.summary().networks, 1);
  const auto log_p = nets.LogProbabilities(test.silhouettes);
  int right = 0;
  for (size_t i = 0; i < log_p.size(); ++i) {
    ASSERT_EQ(log_p[i].size(), 3u);
    right += int(std::max_element(log_p[i].begin(), log_p[i].end()) - log_p[i].begin()) ==
             test.labels[i];
  }
  EXPECT_GE(right, int(0.9 * double(log_p.size()))) << right << " of " << log_p.size();
}

TEST(SilhouetteNets, AreTheSameForOneSeedAndSurviveTheFile) {
  if (!HaveSilhouetteNets()) GTEST_SKIP() << "built without libtorch";
  const Shapes train = MakeShapes(10, 1), test = MakeShapes(3, 2);
  SilhouetteNetOptions o = Small();
  o.epochs = 1;
  const SilhouetteNets a = SilhouetteNets::Train(train.silhouettes, train.labels, 3, o);
  const SilhouetteNets b = SilhouetteNets::Train(train.silhouettes, train.labels, 3, o);
  EXPECT_EQ(a.LogProbabilities(test.silhouettes), b.LogProbabilities(test.silhouettes));

  std::stringstream file;
  a.Write(file);
  const std::string bytes = file.str();
  const SilhouetteNets read = SilhouetteNets::Read(file, "m.bin");
  EXPECT_EQ(read.classes(), 3);
  EXPECT_EQ(read.options().temperature, o.temperature);
  EXPECT_EQ(read.LogProbabilities(test.silhouettes),
            a.LogProbabilities(test.silhouettes));

  // Cut short, a tensor renamed, a weight made infinite: each one line.
  std::istringstream short_file(bytes.substr(0, bytes.size() / 2));
  EXPECT_THROW(SilhouetteNets::Read(short_file, "m.bin"), FileError);
  std::string renamed = bytes;
  renamed[renamed.find("weight")] = 'W';
  std::istringstream renamed_file(renamed);
  EXPECT_THROW(SilhouetteNets::Read(renamed_file, "m.bin"), FileError);
  std::string infinite = bytes;
  const float inf = std::numeric_limits<float>::infinity();
  std::memcpy(&infinite[infinite.size() - sizeof(float)], &inf, sizeof(float));
  std::istringstream infinite_file(infinite);
  EXPECT_THROW(SilhouetteNets::Read(infinite_file, "m.bin"), FileError);
}

}  // namespace
}  // namespace sleight
