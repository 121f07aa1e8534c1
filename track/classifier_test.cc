#include "track/classifier.h"

#include <gtest/gtest.h>

#include <random>
#include <sstream>

#include "tests/support/test_support.h"
#include "util/error.h"

namespace sleight {
namespace {

// Samples of `classes` classes, each spread along its own few directions
// (as features of one letter over views are), plus noise.
struct Data {
  FeatureMatrix x;
  std::vector<int> labels;
};
Data Clusters(int classes, int per_class, int dim, uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<float> normal;
  std::mt19937_64 centres_rng(1234);  // the same classes for every seed
  Data d{FeatureMatrix(classes * per_class, dim), {}};
  for (int c = 0; c < classes; ++c) {
    Eigen::VectorXf centre(dim), dir1(dim), dir2(dim);
    for (int i = 0; i < dim; ++i) centre(i) = 3 + normal(centres_rng), dir1(i) = normal(centres_rng), dir2(i) = normal(centres_rng);
    for (int s = 0; s < per_class; ++s) {
      Eigen::VectorXf f = centre + 0.3f * normal(rng) * dir1 + 0.3f * normal(rng) * dir2;
      for (int i = 0; i < dim; ++i) f(i) += 0.15f * normal(rng);
      d.x.row(c * per_class + s) = f.transpose();
      d.labels.push_back(c);
    }
  }
  return d;
}

double Accuracy(const Classifier& c, const Data& test) {
  int right = 0;
  for (long i = 0; i < test.x.rows(); ++i) right += c.Predict(test.x.row(i).data()).label == test.labels[i];
  return double(right) / test.x.rows();
}

TEST(Classifier, NearestNeighbourIsExact) {
  const Data train = Clusters(6, 40, 50, testing::kTestSeed);
  ClassifierOptions options;
  options.method = "nearest";
  options.project_dims = 0;
  const Classifier c = Classifier::Train(train.x, train.labels, options);
  for (long i = 0; i < train.x.rows(); i += 17) {
    const Prediction p = c.Predict(train.x.row(i).data());
    EXPECT_EQ(p.sample, i);
    EXPECT_NEAR(p.distance, 0, 1e-2);
    // Left out, its nearest other sample is of its own class here.
    EXPECT_NE(c.Predict(train.x.row(i).data(), i).sample, i);
  }
  EXPECT_GT(Accuracy(c, Clusters(6, 20, 50, testing::kTestSeed + 1)), 0.97);
}

TEST(Classifier, TreeSplitsUntilResidualsAreSmallAndStaysAccurate) {
  const Data train = Clusters(8, 60, 64, testing::kTestSeed);
  ClassifierOptions options = ClassifierOptions::Paper();
  options.subspace_dims = 2;        // one class's spread is two-dimensional
  options.residual_threshold = 0.05;
  options.min_leaf = 10;
  const Classifier tree = Classifier::Train(train.x, train.labels, options);
  EXPECT_GT(tree.summary().leaves, 1);
  EXPECT_EQ(tree.summary().leaf_members, train.x.rows());  // hard assignment: each sample once
  const Data test = Clusters(8, 20, 64, testing::kTestSeed + 1);
  EXPECT_GT(Accuracy(tree, test), 0.9);
  // Fewer candidates than the whole database: that is the tree's point.
  EXPECT_LT(tree.Predict(test.x.row(0).data()).candidates, train.x.rows());
  // More leaves visited, more candidates; never less accurate here.
  options.search_leaves = 4;
  const Classifier wide = Classifier::Train(train.x, train.labels, options);
  EXPECT_GE(wide.Predict(test.x.row(0).data()).candidates, tree.Predict(test.x.row(0).data()).candidates);
  EXPECT_GE(Accuracy(wide, test), Accuracy(tree, test) - 1e-9);
}

TEST(Classifier, SoftenedTreeSharesSamples) {
  const Data train = Clusters(8, 60, 64, testing::kTestSeed);
  ClassifierOptions options = ClassifierOptions::Paper();
  options.subspace_dims = 2;
  options.residual_threshold = 0.05;
  options.min_leaf = 10;
  options.soft_threshold = 0.2;
  const Classifier soft = Classifier::Train(train.x, train.labels, options);
  EXPECT_GT(soft.summary().leaf_members, train.x.rows());
}

TEST(Classifier, SavesAndLoads) {
  const Data train = Clusters(5, 30, 40, testing::kTestSeed);
  for (const char* method : {"tree", "nearest"}) {
    ClassifierOptions options;
    options.method = method;
    options.project_dims = 12;
    options.subspace_dims = 3;
    options.residual_threshold = 0.02;
    const Classifier c = Classifier::Train(train.x, train.labels, options);
    std::stringstream bytes;
    c.Write(bytes);
    const Classifier back = Classifier::Read(bytes, "mem");
    for (long i = 0; i < train.x.rows(); i += 7) {
      const Prediction a = c.Predict(train.x.row(i).data()), b = back.Predict(train.x.row(i).data());
      EXPECT_EQ(a.sample, b.sample);
      EXPECT_EQ(a.label, b.label);
      EXPECT_FLOAT_EQ(a.distance, b.distance);
    }
    // Every truncation is an error naming the source, never a crash.
    const std::string all = bytes.str();
    for (size_t cut : {size_t(0), size_t(3), all.size() / 3, all.size() / 2, all.size() - 1}) {
      std::stringstream part(all.substr(0, cut));
      EXPECT_THROW(Classifier::Read(part, "mem"), FileError) << method << " cut at " << cut;
    }
  }
}

TEST(Classifier, RejectsBadOptions) {
  const Data train = Clusters(2, 5, 4, 1);
  ClassifierOptions o;
  o.method = "svm";
  EXPECT_NE(testing::ErrorOf([&] { Classifier::Train(train.x, train.labels, o); }).find("--method"), std::string::npos);
  o = {};
  o.residual_threshold = 1.5;
  EXPECT_THROW(Classifier::Train(train.x, train.labels, o), OptionError);
  o = {};
  o.project_dims = -1;
  EXPECT_THROW(Classifier::Train(train.x, train.labels, o), OptionError);
  o = {};
  EXPECT_THROW(Classifier::Train(FeatureMatrix(0, 4), {}, o), OptionError);
}

}  // namespace
}  // namespace sleight
