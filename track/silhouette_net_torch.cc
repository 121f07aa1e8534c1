// The module of silhouette_net_backend.h: the networks of silhouette_net.h
// with libtorch. The architecture, the augmentations and the schedule are
// scripts/experiments/learned/cnn.py's, where they were chosen (on hand1).
// It uses none of Sleight's compiled code (only the options struct and
// constants of the headers): the program that loads it exports no symbols.
#include <torch/torch.h>

#include <algorithm>
#include <cmath>
#include <istream>
#include <numbers>
#include <ostream>
#include <random>
#include <thread>

#include "track/silhouette_net_backend.h"

namespace sleight {

namespace F = torch::nn::functional;

namespace {

// libtorch's intra-op threads, a process-wide setting (0: one per core).
void UseThreads(int threads) {
  const int wanted = threads > 0 ? threads : int(std::thread::hardware_concurrency());
  if (torch::get_num_threads() != wanted) torch::set_num_threads(wanted);
}

// Four blocks of convolution, batch norm, ReLU and 2x2 max pooling (64 to
// 4 pixels), then two fully connected layers with dropout.
torch::nn::Sequential Network(int width, int classes) {
  torch::nn::Sequential net;
  int in = 1;
  for (int out : {width, 2 * width, 4 * width, 4 * width}) {
    net->push_back(torch::nn::Conv2d(torch::nn::Conv2dOptions(in, out, 3).padding(1)));
    net->push_back(torch::nn::BatchNorm2d(out));
    net->push_back(torch::nn::ReLU());
    net->push_back(torch::nn::MaxPool2d(torch::nn::MaxPool2dOptions(2)));
    in = out;
  }
  const int cells = (kSilhouetteSide / 16) * (kSilhouetteSide / 16);
  net->push_back(torch::nn::Flatten());
  net->push_back(torch::nn::Dropout(0.3));
  net->push_back(torch::nn::Linear(in * cells, 256));
  net->push_back(torch::nn::ReLU());
  net->push_back(torch::nn::Dropout(0.3));
  net->push_back(torch::nn::Linear(256, classes));
  return net;
}

// N x 1 x side x side floats in [0, 1].
torch::Tensor Batch(const std::vector<std::vector<uint8_t>>& silhouettes,
                    const std::vector<long>& rows) {
  const long n = long(rows.size()), pixels = long(kSilhouetteSide) * kSilhouetteSide;
  torch::Tensor bytes =
      torch::empty({n, 1, kSilhouetteSide, kSilhouetteSide}, torch::kUInt8);
  uint8_t* out = bytes.data_ptr<uint8_t>();
  for (long i = 0; i < n; ++i)
    std::copy_n(silhouettes[size_t(rows[size_t(i)])].data(), pixels, out + i * pixels);
  return bytes.to(torch::kFloat32).div_(255);
}

torch::Tensor Uniform(long n, double half_width) {
  return (torch::rand({n}) * 2 - 1) * half_width;
}

// Turned up to 12 degrees, scaled and stretched by up to 10%, moved by up
// to 3% of the side.
torch::Tensor Affine(const torch::Tensor& x) {
  const long n = x.size(0);
  const torch::Tensor turn = Uniform(n, 12 * std::numbers::pi / 180),
                      scale = 1 + Uniform(n, 0.1), aspect = 1 + Uniform(n, 0.1);
  torch::Tensor theta = torch::zeros({n, 2, 3});
  theta.select(1, 0).select(1, 0).copy_(torch::cos(turn) * scale * aspect);
  theta.select(1, 0).select(1, 1).copy_(-torch::sin(turn) * scale);
  theta.select(1, 1).select(1, 0).copy_(torch::sin(turn) * scale * aspect);
  theta.select(1, 1).select(1, 1).copy_(torch::cos(turn) * scale);
  theta.select(1, 0).select(1, 2).copy_(Uniform(n, 0.06));
  theta.select(1, 1).select(1, 2).copy_(Uniform(n, 0.06));
  const torch::Tensor grid = F::affine_grid(theta, x.sizes(), false);
  return F::grid_sample(x, grid, F::GridSampleFuncOptions().align_corners(false));
}

torch::Tensor Dilate(const torch::Tensor& m, int k) {
  return torch::max_pool2d(m, {2 * k + 1, 2 * k + 1}, {1, 1}, {k, k});
}
torch::Tensor Erode(const torch::Tensor& m, int k) { return -Dilate(-m, k); }

// x where a random `fraction` of the batch takes `changed` instead.
torch::Tensor Pick(const torch::Tensor& x, const torch::Tensor& changed,
                   double fraction) {
  const torch::Tensor pick =
      (torch::rand({x.size(0), 1, 1, 1}) < fraction).to(torch::kFloat32);
  return pick * changed + (1 - pick) * x;
}

// A smooth random displacement of up to a few pixels (an 8 x 8 grid of
// offsets, interpolated).
torch::Tensor Elastic(const torch::Tensor& x) {
  const long n = x.size(0);
  const torch::Tensor shift =
      F::interpolate(torch::randn({n, 2, 8, 8}) * 0.03,
                     F::InterpolateFuncOptions()
                         .size(std::vector<int64_t>{kSilhouetteSide, kSilhouetteSide})
                         .mode(torch::kBicubic)
                         .align_corners(false))
          .permute({0, 2, 3, 1});
  const torch::Tensor identity = torch::eye(2, 3).unsqueeze(0).repeat({n, 1, 1});
  const torch::Tensor grid = F::affine_grid(identity, x.sizes(), false) + shift;
  return F::grid_sample(x, grid, F::GridSampleFuncOptions().align_corners(false));
}

// The domain randomisation of cnn.py (ALL_AUGMENTS), on a batch of masks.
torch::Tensor Augment(torch::Tensor x, std::mt19937_64* rng) {
  const long n = x.size(0);
  x = Affine(x);
  // Fingers thicker or thinner: the edge moved by k pixels, in the whole batch.
  if (const int k = int((*rng)() % 3)) {
    const torch::Tensor thicker = (torch::rand({n, 1, 1, 1}) < 0.5).to(torch::kFloat32);
    x = thicker * Dilate(x, k) + (1 - thicker) * Erode(x, k);
  }
  // The gaps between touching fingers closed, in half the batch.
  const int close = 1 + int((*rng)() % 3);
  x = Pick(x, Erode(Dilate(x, close), close), 0.5);
  x = Elastic(x);
  // The wrist cut at another height, in half the batch.
  const torch::Tensor rows =
      torch::arange(kSilhouetteSide, torch::kFloat32).view({1, 1, kSilhouetteSide, 1});
  const torch::Tensor height = kSilhouetteSide - torch::rand({n, 1, 1, 1}) * 12;
  x = x * ((rows < height) | (torch::rand({n, 1, 1, 1}) < 0.5)).to(torch::kFloat32);
  // Shadow holes in a quarter of the masks.
  std::vector<long> order(size_t(n), 0);
  for (long i = 0; i < n; ++i) order[size_t(i)] = i;
  std::shuffle(order.begin(), order.end(), *rng);
  for (long j = 0; j < n / 4; ++j) {
    const long cx = 16 + long((*rng)() % 32), cy = 16 + long((*rng)() % 32),
               r = 2 + long((*rng)() % 4);
    using torch::indexing::Slice;
    x.index_put_(
        {order[size_t(j)], Slice(), Slice(cy - r, cy + r), Slice(cx - r, cx + r)}, 0);
  }
  return x;
}

// PyTorch's OneCycleLR with its defaults (30% warm-up, cosine annealing,
// Adam's beta1 cycled between 0.95 and 0.85): the learning rate and beta1
// of `step` out of `steps`.
std::pair<double, double> OneCycle(long step, long steps, double peak) {
  const double initial = peak / 25, final_lr = initial / 1e4;
  const double up = 0.3 * double(steps) - 1, down = double(steps) - 1;
  auto cosine = [](double from, double to, double t) {
    return to +
           (from - to) / 2 * (1 + std::cos(std::numbers::pi * std::clamp(t, 0.0, 1.0)));
  };
  if (double(step) <= up) {
    const double t = up > 0 ? double(step) / up : 1;
    return {cosine(initial, peak, t), cosine(0.95, 0.85, t)};
  }
  const double t = (double(step) - up) / std::max(1.0, down - up);
  return {cosine(peak, final_lr, t), cosine(0.85, 0.95, t)};
}

struct TrainedNet {
  torch::nn::Sequential net;
  double accuracy = 0;  // the last epoch's, on the augmented batches
};

TrainedNet TrainOne(const std::vector<std::vector<uint8_t>>& silhouettes,
                    const torch::Tensor& labels, int classes,
                    const SilhouetteNetOptions& o, uint64_t seed,
                    const std::function<void()>& batch_done) {
  torch::manual_seed(seed);
  std::mt19937_64 rng(seed);
  TrainedNet out{Network(o.width, classes)};
  torch::nn::Sequential& net = out.net;
  net->train();
  torch::optim::AdamW optimiser(net->parameters(),
                                torch::optim::AdamWOptions(2e-3).weight_decay(1e-3));
  const long n = long(silhouettes.size());
  const long batches = (n + o.batch - 1) / o.batch, steps = o.epochs * batches;
  long step = 0;
  for (int epoch = 0; epoch < o.epochs; ++epoch) {
    const torch::Tensor order = torch::randperm(n, torch::kLong);
    const int64_t* index = order.data_ptr<int64_t>();
    long right = 0;
    for (long b = 0; b < batches; ++b, ++step) {
      const std::vector<long> rows(index + b * o.batch,
                                   index + std::min(n, (b + 1) * o.batch));
      const torch::Tensor x = Augment(Batch(silhouettes, rows), &rng);
      const torch::Tensor y = labels.index({torch::tensor(rows, torch::kLong)});
      const torch::Tensor logits = net->forward(x);
      const torch::Tensor loss =
          F::cross_entropy(logits, y, F::CrossEntropyFuncOptions().label_smoothing(0.1));
      const auto [rate, beta1] = OneCycle(step, steps, o.learning_rate);
      for (auto& group : optimiser.param_groups()) {
        auto& options = static_cast<torch::optim::AdamWOptions&>(group.options());
        options.lr(rate);
        options.betas({beta1, std::get<1>(options.betas())});
      }
      optimiser.zero_grad();
      loss.backward();
      optimiser.step();
      if (epoch + 1 == o.epochs) right += (logits.argmax(1) == y).sum().item<long>();
      if (batch_done) batch_done();
    }
    out.accuracy = double(right) / double(n);
  }
  net->eval();
  return out;
}

// The tensors a network's file record holds, in order: parameters, then
// the floating-point buffers (batch norm's running mean and variance).
std::vector<std::pair<std::string, torch::Tensor>> Stored(
    const torch::nn::Sequential& net) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : net->named_parameters()) out.emplace_back(p.key(), p.value());
  for (const auto& b : net->named_buffers())
    if (b.value().scalar_type() == torch::kFloat32) out.emplace_back(b.key(), b.value());
  return out;
}

template <typename T>
void Put(std::ostream& out, const T& value) {
  out.write(reinterpret_cast<const char*>(&value), sizeof(T));
}

template <typename T>
bool Get(std::istream& in, T* value) {
  return bool(in.read(reinterpret_cast<char*>(value), sizeof(T)));
}

struct TorchNets : SilhouetteNetBackend::Nets {
  std::vector<torch::nn::Sequential> nets;
};

// One network's tensors from `in` into `net`; what is wrong, or "".
std::string ReadTensors(std::istream& in, torch::nn::Sequential& net) {
  const auto tensors = Stored(net);
  int32_t count = 0;
  if (!Get(in, &count)) return "truncated model";
  if (count != int32_t(tensors.size()))
    return "corrupt model (a silhouette network's tensors)";
  torch::NoGradGuard no_grad;
  for (const auto& [name, tensor] : tensors) {
    uint32_t length = 0;
    int64_t numel = 0;
    if (!Get(in, &length)) return "truncated model";
    std::string stored(length < 256 ? length : 0, '\0');
    if (length >= 256 || !in.read(stored.data(), std::streamsize(length)) ||
        stored != name || !Get(in, &numel) || numel != tensor.numel())
      return "corrupt model (silhouette network tensor " + name + ")";
    std::vector<float> values(size_t(tensor.numel()));
    if (!in.read(reinterpret_cast<char*>(values.data()),
                 std::streamsize(values.size() * sizeof(float))))
      return "truncated model";
    for (float v : values)
      if (!std::isfinite(v)) return "corrupt model (a non-finite network weight)";
    tensor.copy_(torch::from_blob(values.data(), tensor.sizes(), torch::kFloat32));
  }
  net->eval();
  return "";
}

class TorchBackend : public SilhouetteNetBackend {
 public:
  std::shared_ptr<const Nets> Train(const std::vector<std::vector<uint8_t>>& silhouettes,
                                    const std::vector<int>& labels, int classes,
                                    const SilhouetteNetOptions& options,
                                    const std::function<void()>& batch_done,
                                    std::vector<double>* accuracy) const override {
    UseThreads(options.threads);
    std::vector<int64_t> label_values(labels.begin(), labels.end());
    const torch::Tensor y = torch::tensor(label_values, torch::kLong);
    auto out = std::make_shared<TorchNets>();
    for (int i = 0; i < options.networks; ++i) {
      TrainedNet t = TrainOne(silhouettes, y, classes, options,
                              options.seed + uint64_t(i), batch_done);
      out->nets.push_back(t.net);
      accuracy->push_back(t.accuracy);
    }
    return out;
  }

  std::vector<std::vector<float>> LogProbabilities(
      const Nets& nets, const std::vector<std::vector<uint8_t>>& silhouettes, int classes,
      int threads) const override {
    const auto& state = static_cast<const TorchNets&>(nets);
    UseThreads(threads);
    torch::NoGradGuard no_grad;
    const long n = long(silhouettes.size());
    std::vector<std::vector<float>> out(size_t(n),
                                        std::vector<float>(size_t(classes), 0));
    constexpr long kChunk = 256;
    for (long start = 0; start < n; start += kChunk) {
      std::vector<long> rows;
      for (long i = start; i < std::min(n, start + kChunk); ++i) rows.push_back(i);
      const torch::Tensor x = Batch(silhouettes, rows);
      torch::Tensor sum = torch::zeros({long(rows.size()), classes});
      for (torch::nn::Sequential net : state.nets)  // a handle: forward is not const
        sum += torch::log_softmax(net->forward(x), 1);
      sum = (sum / double(state.nets.size())).contiguous();
      const float* values = sum.data_ptr<float>();
      for (size_t i = 0; i < rows.size(); ++i)
        std::copy_n(values + i * size_t(classes), classes, out[size_t(rows[i])].data());
    }
    return out;
  }

  void Write(const Nets& nets, std::ostream& out) const override {
    for (const torch::nn::Sequential& net : static_cast<const TorchNets&>(nets).nets) {
      const auto tensors = Stored(net);
      Put<int32_t>(out, int32_t(tensors.size()));
      for (const auto& [name, tensor] : tensors) {
        Put<uint32_t>(out, uint32_t(name.size()));
        out.write(name.data(), std::streamsize(name.size()));
        const torch::Tensor t = tensor.detach().contiguous();
        Put<int64_t>(out, t.numel());
        out.write(reinterpret_cast<const char*>(t.data_ptr<float>()),
                  std::streamsize(t.numel() * sizeof(float)));
      }
    }
  }

  std::shared_ptr<const Nets> Read(std::istream& in, int count, int width, int classes,
                                   std::string* error) const override {
    auto out = std::make_shared<TorchNets>();
    for (int i = 0; i < count; ++i) {
      torch::nn::Sequential net = Network(width, classes);
      *error = ReadTensors(in, net);
      if (!error->empty()) return nullptr;
      out->nets.push_back(net);
    }
    return out;
  }
};

}  // namespace

}  // namespace sleight

extern "C" const sleight::SilhouetteNetBackend* SleightSilhouetteNetBackendV1() {
  static const sleight::TorchBackend backend;
  return &backend;
}
