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
    for (int i = 0; i < dim; ++i)
      centre(i) = 3 + normal(centres_rng), dir1(i) = normal(centres_rng),
      dir2(i) = normal(centres_rng);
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
  for (long i = 0; i < test.x.rows(); ++i)
    right += c.Predict(test.x.row(i).data()).label == test.labels[i];
  return double(right) / test.x.rows();
}

TEST(Classifier, NearestNeighbourIsExact) {
  const Data train = Clusters(6, 40, 50, testing::kTestSeed);
  ClassifierOptions options;
  options.method = ClassifierMethod::kNearest;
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
  options.subspace_dims = 2;  // one class's spread is two-dimensional
  options.residual_threshold = 0.05;
  options.min_leaf = 10;
  const Classifier tree = Classifier::Train(train.x, train.labels, options);
  EXPECT_GT(tree.summary().leaves, 1);
  EXPECT_EQ(tree.summary().leaf_members,
            train.x.rows());  // hard assignment: each sample once
  const Data test = Clusters(8, 20, 64, testing::kTestSeed + 1);
  EXPECT_GT(Accuracy(tree, test), 0.9);
  // Fewer candidates than the whole database: that is the tree's point.
  EXPECT_LT(tree.Predict(test.x.row(0).data()).candidates, train.x.rows());
  // More leaves visited, more candidates; never less accurate here.
  options.search_leaves = 4;
  const Classifier wide = Classifier::Train(train.x, train.labels, options);
  EXPECT_GE(wide.Predict(test.x.row(0).data()).candidates,
            tree.Predict(test.x.row(0).data()).candidates);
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
  for (const char* method : {"tree", "nearest", "hnsw"}) {
    ClassifierOptions options;
    options.method = ParseClassifierMethod(method);
    options.project_dims = 12;
    options.subspace_dims = 3;
    options.residual_threshold = 0.02;
    const Classifier c = Classifier::Train(train.x, train.labels, options);
    std::stringstream bytes;
    c.Write(bytes);
    const Classifier back = Classifier::Read(bytes, "mem");
    for (long i = 0; i < train.x.rows(); i += 7) {
      const Prediction a = c.Predict(train.x.row(i).data()),
                       b = back.Predict(train.x.row(i).data());
      EXPECT_EQ(a.sample, b.sample);
      EXPECT_EQ(a.label, b.label);
      EXPECT_FLOAT_EQ(a.distance, b.distance);
    }
    // Every truncation is an error naming the source, never a crash.
    const std::string all = bytes.str();
    for (size_t cut :
         {size_t(0), size_t(3), all.size() / 3, all.size() / 2, all.size() - 1}) {
      std::stringstream part(all.substr(0, cut));
      EXPECT_THROW(Classifier::Read(part, "mem"), FileError)
          << method << " cut at " << cut;
    }
  }
}

TEST(Classifier, HnswFindsTheExactNeighbourAndGivesTheSameBytes) {
  const Data train = Clusters(6, 150, 32, testing::kTestSeed);
  const Data test = Clusters(6, 20, 32, testing::kTestSeed + 1);
  ClassifierOptions options;
  options.project_dims = 16;
  const Classifier exact = Classifier::Train(train.x, train.labels, options);
  options.method = ClassifierMethod::kHnsw;
  const Classifier hnsw = Classifier::Train(train.x, train.labels, options);
  int same = 0;
  for (long i = 0; i < test.x.rows(); ++i) {
    const Prediction a = exact.Predict(test.x.row(i).data()),
                     b = hnsw.Predict(test.x.row(i).data());
    same += a.sample == b.sample;
    EXPECT_LT(b.candidates, train.x.rows());
  }
  EXPECT_GE(same, 0.95 * test.x.rows());
  EXPECT_GE(Accuracy(hnsw, test), Accuracy(exact, test) - 0.02);
  // Left out, a training sample is not its own neighbour.
  EXPECT_NE(hnsw.PredictSample(5).sample, 5);
  // One thread, a seed: the same samples give the same graph.
  std::stringstream one, two;
  hnsw.Write(one);
  Classifier::Train(train.x, train.labels, options).Write(two);
  EXPECT_EQ(one.str(), two.str());
}

TEST(Classifier, StreamedTrainingIsTrainOnProjectedFeatures) {
  const Data train = Clusters(5, 40, 30, testing::kTestSeed);
  ClassifierOptions options;
  options.project_dims = 8;
  options.fit_samples = 50;
  const Classifier whole = Classifier::Train(train.x, train.labels, options);
  // The rows Train fits its PCA on: ProjectionSamples of them, evenly spread.
  const long want = Classifier::ProjectionSamples(options);
  FeatureMatrix sample(want, train.x.cols());
  for (long i = 0; i < want; ++i)
    sample.row(i) = train.x.row(long(double(i) * train.x.rows() / want));
  const FeatureProjection projection = Classifier::FitProjection(sample, options);
  FeatureMatrix projected(train.x.rows(), 8);
  for (long i = 0; i < train.x.rows(); ++i) {
    const std::vector<float> p = projection.Apply(train.x.row(i).data());
    projected.row(i) = Eigen::Map<const Eigen::RowVectorXf>(p.data(), 8);
  }
  const Classifier streamed =
      Classifier::TrainProjected(30, projection, projected, train.labels, options);
  EXPECT_EQ(streamed.projected_dimension(), 8);
  for (long i = 0; i < train.x.rows(); i += 3) {
    EXPECT_EQ(streamed.Predict(train.x.row(i).data(), i).sample,
              whole.Predict(train.x.row(i).data(), i).sample);
    EXPECT_EQ(streamed.PredictSample(i).sample,
              whole.Predict(train.x.row(i).data(), i).sample);
  }
}

TEST(Classifier, EveryDamagedGraphIsAFileErrorOrStillSearchable) {
  // hnswlib trusts its structures: the graph is checked in full when read.
  // Every byte of the stored graph changed, and every cut, gives an error
  // naming the source, or a classifier whose queries find a sample.
  const Data train = Clusters(3, 30, 8, testing::kTestSeed);
  ClassifierOptions options;
  options.method = ClassifierMethod::kHnsw;
  options.project_dims = 0;
  options.hnsw_links = 4;
  std::stringstream bytes, plain;
  Classifier::Train(train.x, train.labels, options).Write(bytes);
  const std::string all = bytes.str();
  // The graph ends the bytes: its size is the difference from the same
  // classifier without one ("nearest" is three letters longer than "hnsw").
  options.method = ClassifierMethod::kNearest;
  Classifier::Train(train.x, train.labels, options).Write(plain);
  const size_t graph = all.size() - plain.str().size() + 3 + 4;  // and its flag
  ASSERT_GT(graph, 4 * 90u);
  int errors = 0, read = 0;
  for (size_t at = all.size() - graph; at < all.size(); ++at)
    for (int change : {0, 1}) {
      std::string damaged = all;
      damaged[at] = change == 0 ? char(0xff) : char(damaged[at] ^ 1);
      if (damaged == all) continue;
      std::stringstream in(damaged);
      try {
        const Classifier c = Classifier::Read(in, "mem");
        const Prediction p = c.Predict(train.x.row(0).data());
        EXPECT_GE(p.sample, 0);
        EXPECT_LT(p.sample, c.size());
        ++read;
      } catch (const FileError& e) {
        EXPECT_NE(std::string(e.what()).find("mem"), std::string::npos);
        ++errors;
      }
    }
  EXPECT_GT(errors, 0);
  EXPECT_GT(read, 0);
  for (size_t cut = all.size() - graph; cut < all.size(); cut += 5) {
    std::stringstream part(all.substr(0, cut));
    EXPECT_THROW(Classifier::Read(part, "mem"), FileError) << "cut at " << cut;
  }
}

TEST(Classifier, RejectsBadOptions) {
  const Data train = Clusters(2, 5, 4, 1);
  ClassifierOptions o;
  EXPECT_EQ(testing::ErrorOf([&] { ParseClassifierMethod("svm"); }),
            "method: expected tree, nearest or hnsw, got 'svm'");
  for (ClassifierMethod m :
       {ClassifierMethod::kTree, ClassifierMethod::kNearest, ClassifierMethod::kHnsw})
    EXPECT_EQ(ParseClassifierMethod(ClassifierMethodName(m)), m);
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
