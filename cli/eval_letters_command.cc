// sleight eval letters: letter recognition on a folder of labelled photos
// (the Massey layout), under the four protocols.
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <map>
#include <set>
#include <thread>

#include "cli/commands.h"
#include "cli/common.h"
#include "cli/track_options.h"
#include "fit/photo_fit.h"
#include "models/pose_library.h"
#include "synth/generator.h"
#include "track/confusion.h"
#include "track/hand_regions.h"
#include "util/atomic_file.h"
#include "util/error.h"
#include "util/image_io.h"
#include "util/progress.h"
#include "util/strings.h"

namespace sleight::cli {
namespace fs = std::filesystem;
namespace {

struct Photo {
  PhotoIndexRow row;
  int label = -1;  // index into the 24 letters
  std::vector<float> feature;  // empty: no hand found
};

struct Fold {
  std::string name;
  std::vector<int> train, test;  // photo indices
};

// Features of every photo, on all cores.
// The photo's hand mask: segmented, or read from `cache` if an earlier run
// left it there (segmentation is most of an evaluation's time).
HandRegion PhotoRegion(const Photo& photo, const std::string& data, const std::string& cache,
                       const SegmentationOptions& segmentation) {
  const Image8 rgb = ReadImage8(photo.row.path, 3);
  if (cache.empty()) return RegionOfPhoto(rgb, {}, segmentation);
  // The photo's path in the folder, escaped into one file name.
  std::string name;
  for (char c : fs::relative(photo.row.path, data).string()) name += c == '%' ? "%25" : c == '/' ? "%2F" : std::string(1, c);
  // Masks made with another GrabCut size are other masks.
  if (segmentation.grabcut_hand_side_px > 0) name += ".gc" + std::to_string(segmentation.grabcut_hand_side_px);
  const std::string path = (fs::path(cache) / (name + ".mask.png")).string();
  std::error_code ec;
  if (fs::exists(path, ec)) {
    const Image8 mask = ReadImage8(path, 1);
    if (mask.width != rgb.width || mask.height != rgb.height) throw FileError(path, "a cached mask of another size");
    return RegionFromMask(GreyOf(rgb), mask);
  }
  const Segmentation s = SegmentSkin(rgb, {}, segmentation);
  Image8 mask = s.mask.empty() ? Image8(rgb.width, rgb.height, 1) : s.mask;
  WriteImage(path, mask);
  return RegionFromMask(GreyOf(rgb), mask);
}

void ComputeFeatures(std::vector<Photo>* photos, const FeatureOptions& features, int threads,
                     const std::string& data, const std::string& cache, const SegmentationOptions& segmentation) {
  Progress bar("features", long(photos->size()));
  std::atomic<size_t> next{0};
  std::exception_ptr failure;
  std::mutex mutex;
  auto work = [&] {
    for (size_t i; (i = next++) < photos->size();) {
      try {
        Photo& p = (*photos)[i];
        const HandRegion region = PhotoRegion(p, data, cache, segmentation);
        if (region.area_px > 0) p.feature = InvariantFeature(region.grey, region.mask, features);
        bar.Add();
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!failure) failure = std::current_exception();
        next = photos->size();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  bar.Finish();
  if (failure) std::rethrow_exception(failure);
}

std::vector<std::string> People(const std::vector<Photo>& photos) {
  std::set<std::string> people;
  for (const Photo& p : photos) people.insert(p.row.person);
  return {people.begin(), people.end()};
}

// person-cv: within each person, 5 folds stratified by letter.
std::vector<Fold> PersonFolds(const std::vector<Photo>& photos, int folds) {
  std::vector<Fold> out;
  for (const std::string& person : People(photos)) {
    std::map<int, int> seen;  // per letter, how many so far
    std::vector<int> fold_of(photos.size(), -1);
    for (size_t i = 0; i < photos.size(); ++i)
      if (photos[i].row.person == person) fold_of[i] = seen[photos[i].label]++ % folds;
    for (int f = 0; f < folds; ++f) {
      Fold fold{person + " fold " + std::to_string(f + 1), {}, {}};
      for (size_t i = 0; i < photos.size(); ++i)
        if (fold_of[i] >= 0) (fold_of[i] == f ? fold.test : fold.train).push_back(int(i));
      out.push_back(fold);
    }
  }
  return out;
}

// lighting: within each person, leave one lighting condition out. A person
// photographed in one lighting condition has nothing to train on: skipped,
// with a note in `skipped`.
std::vector<Fold> LightingFolds(const std::vector<Photo>& photos, Json* skipped) {
  std::vector<Fold> out;
  for (const std::string& person : People(photos)) {
    std::set<std::string> lightings;
    for (const Photo& p : photos)
      if (p.row.person == person) lightings.insert(p.row.lighting);
    if (lightings.size() < 2) {
      const std::string why = "one lighting condition ('" + *lightings.begin() + "'): nothing to train on";
      std::fprintf(stderr, "eval letters lighting: skipping %s: %s\n", person.c_str(), why.c_str());
      skipped->push_back({{"person", person}, {"why", why}});
      continue;
    }
    for (const std::string& light : lightings) {
      Fold fold{person + " without " + light, {}, {}};
      for (size_t i = 0; i < photos.size(); ++i)
        if (photos[i].row.person == person) (photos[i].row.lighting == light ? fold.test : fold.train).push_back(int(i));
      out.push_back(fold);
    }
  }
  return out;
}

// cross-person: leave one person out.
std::vector<Fold> CrossPersonFolds(const std::vector<Photo>& photos) {
  std::vector<Fold> out;
  for (const std::string& person : People(photos)) {
    Fold fold{"test " + person, {}, {}};
    for (size_t i = 0; i < photos.size(); ++i) (photos[i].row.person == person ? fold.test : fold.train).push_back(int(i));
    out.push_back(fold);
  }
  return out;
}

Classifier TrainOn(const std::vector<Photo>& photos, const std::vector<int>& indices, const ClassifierOptions& options) {
  std::vector<int> used;
  for (int i : indices)
    if (!photos[i].feature.empty()) used.push_back(i);
  if (used.empty())
    throw OptionError("--protocol: a fold has no training photo with a hand (a person with one lighting condition?)");
  FeatureMatrix x(long(used.size()), long(photos[used[0]].feature.size()));
  std::vector<int> labels;
  for (size_t r = 0; r < used.size(); ++r) {
    std::memcpy(x.row(long(r)).data(), photos[used[r]].feature.data(), sizeof(float) * x.cols());
    labels.push_back(photos[used[r]].label);
  }
  return Classifier::Train(x, labels, options);
}

struct Tally {
  ConfusionMatrix all;
  std::vector<uint8_t> correct;                           // per tested photo
  std::map<std::string, std::vector<uint8_t>> person;     // the same, per person
  long no_hand = 0;
  Json folds = Json::array();
};

void Score(const std::vector<Photo>& photos, const std::vector<int>& test, const std::function<int(const Photo&)>& predict,
           const std::string& fold_name, Tally* tally) {
  long correct = 0;
  for (int i : test) {
    const Photo& p = photos[i];
    const int predicted = p.feature.empty() ? -1 : predict(p);
    tally->no_hand += p.feature.empty();
    tally->all.Add(p.label, predicted);
    tally->correct.push_back(predicted == p.label);
    tally->person[p.row.person].push_back(predicted == p.label);
    correct += predicted == p.label;
  }
  tally->folds.push_back({{"fold", fold_name}, {"tested", test.size()},
                          {"accuracy", test.empty() ? 0.0 : double(correct) / test.size()}});
}

// sim2real, for one person: a profile from one of their open-hand photos,
// a database rendered with it, a model trained on that alone.
TrackModel Sim2RealModel(const std::vector<PhotoIndexRow>& rows, const std::string& person, const HandRig& rig,
                         const TrainOptions& train, const SynthOptions& synth, const std::string& work_dir) {
  const PhotoIndexRow* open = nullptr;
  for (const PhotoIndexRow& r : rows)
    if (r.person == person && r.label == "5" && (open == nullptr || r.lighting == "dif")) {
      if (open == nullptr || open->lighting != "dif") open = &r;
    }
  if (open == nullptr) throw OptionError("--protocol sim2real: person '" + person + "' has no class 5 photo to fit");
  FitProfileOptions fit;
  fit.rig = &rig;
  fit.library = &PoseLibrary::Builtin();
  std::fprintf(stderr, "sim2real %s: fitting %s\n", person.c_str(), open->path.c_str());
  const FitProfileResult fitted = FitProfileFromPhoto(open->path, fit);
  const std::string db = (fs::path(work_dir) / ("db-" + person)).string();
  fitted.profile.Write((fs::path(work_dir) / ("profile-" + person)).string());
  {
    Progress bar("synth " + person, synth.total_samples());
    long last = 0;
    GenerateDatabase(rig, fitted.profile, PoseLibrary::Builtin(), synth, db, [&](long done, long) {
      bar.Add(done - last);
      last = done;
    });
    bar.Finish();
  }
  Progress bar("train " + person, synth.total_samples());
  long last = 0;
  return TrainFromDatabase(rig, db, train, [&](long done, long) {
    bar.Add(done - last);
    last = done;
  });
}

int RunEvalLetters(int argc, char** argv) {
  CLI::App app("Letter recognition on a folder of labelled photos (index.csv of path, class, person, lighting).",
               "sleight eval letters");
  std::string data, protocol = "person-cv", report, confusion, work_dir, cache;
  int threads = 0;
  BootstrapOptions bootstrap;
  SegmentationOptions segmentation;
  ModelOptions model_options;
  model_options.AddTo(app);
  RigOptions rig_options;
  rig_options.AddTo(app);
  SynthOptions synth;
  synth.per_view = 20;
  app.add_option("--data", data, "Folder with index.csv")->required();
  app.add_option("--protocol", protocol, "person-cv, lighting, cross-person or sim2real")->capture_default_str();
  app.add_option("--report", report, "Write the figures as JSON (and the confusion picture beside it)");
  app.add_option("--confusion", confusion, "Write the confusion matrix picture here");
  app.add_option("--cache", cache, "Keep each photo's segmentation here and reuse it next time");
  app.add_option("--threads", threads, "Feature threads (0: one per core)")->capture_default_str();
  app.add_option("--work", work_dir, "sim2real: where profiles and databases go (default: a temporary folder)");
  app.add_option("--per-view", synth.per_view, "sim2real: database perturbations per letter and view")->capture_default_str();
  app.add_option("--seed", synth.seed, "sim2real: the database's seed")->capture_default_str();
  app.add_option("--grabcut-side", segmentation.grabcut_hand_side_px,
                 "Segment the photos with GrabCut at most this many pixels on a side (0: full size)")
      ->capture_default_str();
  app.add_option("--bootstrap", bootstrap.resamples, "Resamplings of the photos for the 95% intervals")->capture_default_str();
  app.add_option("--bootstrap-seed", bootstrap.seed, "The resampling's seed")->capture_default_str();
  return RunCommand(app, argc, argv, [&] {
    const auto start = std::chrono::steady_clock::now();
    const TrainOptions train = model_options.Resolve();
    if (protocol != "person-cv" && protocol != "lighting" && protocol != "cross-person" && protocol != "sim2real")
      throw OptionError("--protocol: expected person-cv, lighting, cross-person or sim2real, got '" + protocol + "'");
    if (threads < 0) throw OptionError("--threads: must be >= 0");
    // The libraries' own checks, led by the flag that set the value.
    try {
      segmentation.Check();
    } catch (const OptionError& e) {
      throw OptionError(std::string("--grabcut-side: ") + e.what());
    }
    try {
      bootstrap.Check();
    } catch (const OptionError& e) {
      throw OptionError(std::string("--bootstrap: ") + e.what());
    }
    if (confusion.empty() && !report.empty()) confusion = fs::path(report).replace_extension("").string() + "-confusion.png";
    if (!report.empty()) CheckWritable(report);
    if (!confusion.empty()) CheckImageOutput(confusion);
    const int nthreads = threads > 0 ? threads : int(std::max(1u, std::thread::hardware_concurrency()));

    const std::vector<PhotoIndexRow> rows = ReadPhotoIndex(data);
    const std::vector<std::string>& letters = StaticLetters();
    std::vector<Photo> photos;
    for (const PhotoIndexRow& row : rows) {
      const auto it = std::find(letters.begin(), letters.end(), row.label);
      if (it != letters.end()) photos.push_back({row, int(it - letters.begin()), {}});
    }
    if (photos.empty()) throw FileError(data + "/index.csv", "no photos of the 24 static letters");
    if (!cache.empty()) {
      std::error_code ec;
      fs::create_directories(cache, ec);
      if (ec) throw FileError(cache, "cannot create the cache folder: " + ec.message());
    }
    // The folds need only the index: an evaluation that cannot run says so
    // before the photos are segmented.
    Json skipped = Json::array();
    std::vector<Fold> folds;
    if (protocol != "sim2real") {
      folds = protocol == "person-cv" ? PersonFolds(photos, 5)
              : protocol == "lighting" ? LightingFolds(photos, &skipped)
                                       : CrossPersonFolds(photos);
      if (protocol == "lighting" && folds.empty())
        throw OptionError("--protocol lighting: no person in " + data + " has two lighting conditions");
    }
    ComputeFeatures(&photos, train.features, nthreads, data, cache, segmentation);

    Tally tally{ConfusionMatrix(letters), {}, {}, 0, Json::array()};
    if (protocol == "sim2real") {
      const HandRig rig = rig_options.Load();
      std::string work = work_dir;
      if (work.empty()) work = (fs::temp_directory_path() / ("sleight-sim2real-" + std::to_string(::getpid()))).string();
      // A temporary work folder goes, however the evaluation ends.
      struct Cleanup {
        std::string dir;
        ~Cleanup() {
          std::error_code ec;
          if (!dir.empty()) fs::remove_all(dir, ec);
        }
      } cleanup{work_dir.empty() ? work : ""};
      synth.threads = nthreads;
      for (const std::string& person : People(photos)) {
        const TrackModel model = Sim2RealModel(rows, person, rig, train, synth, work);
        std::vector<int> test;
        for (size_t i = 0; i < photos.size(); ++i)
          if (photos[i].row.person == person) test.push_back(int(i));
        Score(photos, test, [&](const Photo& p) {
          const std::string& name = model.labels[model.classifier.Predict(p.feature).label];
          return int(std::find(letters.begin(), letters.end(), name) - letters.begin());
        }, "sim2real " + person, &tally);
        std::fprintf(stderr, "sim2real %s: %.3f\n", person.c_str(), tally.folds.back()["accuracy"].get<double>());
      }
    } else {
      Progress bar("folds", long(folds.size()));
      for (const Fold& fold : folds) {
        const Classifier classifier = TrainOn(photos, fold.train, train.classifier);
        Score(photos, fold.test, [&](const Photo& p) { return classifier.Predict(p.feature).label; }, fold.name, &tally);
        bar.Add();
      }
      bar.Finish();
    }

    const ConfusionMatrix& cm = tally.all;
    const AccuracyInterval overall = BootstrapAccuracy(tally.correct, bootstrap);
    std::printf("eval letters %s: accuracy %.3f (95%% interval %.3f-%.3f) over %ld photos (%ld without a hand found)\n",
                protocol.c_str(), cm.accuracy(), overall.low, overall.high, cm.total(), tally.no_hand);
    Json per_person = Json::object(), per_person_interval = Json::object(), per_letter = Json::object();
    for (const auto& [person, correct] : tally.person) {
      const AccuracyInterval interval = BootstrapAccuracy(correct, bootstrap);
      per_person[person] = interval.accuracy;
      per_person_interval[person] = interval.ToJson();
      std::printf("  %s: %.3f (%.3f-%.3f)\n", person.c_str(), interval.accuracy, interval.low, interval.high);
    }
    std::string worst;
    for (int l = 0; l < cm.n(); ++l) {
      per_letter[letters[l]] = cm.Recall(l);
      char buf[32];
      std::snprintf(buf, sizeof buf, " %s %.2f", letters[l].c_str(), cm.Recall(l));
      worst += buf;
    }
    std::printf("  per letter:%s\n", worst.c_str());
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    if (!confusion.empty())
      WriteImage(confusion, cm.Draw("eval letters " + protocol + ": accuracy " + FormatNumber(std::round(cm.accuracy() * 1000) / 1000)));
    if (!report.empty()) {
      Json j{{"format", "sleight-eval-letters"}, {"version", 1}, {"data", data}, {"protocol", protocol},
             {"accuracy", cm.accuracy()}, {"interval", overall.ToJson()}, {"photos", cm.total()},
             {"no_hand", tally.no_hand}, {"per_person", per_person}, {"per_person_interval", per_person_interval},
             {"skipped", skipped}, {"per_letter", per_letter},
             {"features", train.features.ChannelNames()}, {"method", train.classifier.method},
             {"project_dims", train.classifier.project_dims}, {"neighbours", train.classifier.neighbours},
             {"folds", tally.folds}, {"confusion", cm.ToJson()}, {"confusion_image", confusion},
             {"seconds", seconds}};
      WriteJsonFile(report, j);
    }
    return 0;
  });
}

}  // namespace

int RunEvalLettersCommand(int argc, char** argv) { return RunEvalLetters(argc, argv); }

}  // namespace sleight::cli
