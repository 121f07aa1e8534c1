// Progress of long work: a bar with rate and ETA on a terminal, a plain line
// every few seconds otherwise (logs, CI). Thread-safe Add().
#pragma once

#include <atomic>
#include <chrono>
#include <cstdio>
#include <mutex>
#include <string>

namespace sleight {

class Progress {
 public:
  // `total` units of work, shown as `label`; writes to `out` (stderr).
  Progress(std::string label, long total, std::FILE* out = stderr);
  // Finish(), unless an exception is unwinding: then nothing is printed
  // (the error is the one line), and a terminal's bar is erased.
  ~Progress();
  void Add(long done = 1);
  // `done` units in all so far: for callbacks that count from the start.
  void Set(long done);
  // The last line, "done in"; work that ended early counts as all done.
  void Finish();
  // Turns progress output off (the tests' main does).
  static void SetEnabled(bool enabled);

 private:
  void Draw(bool final);
  void DrawNowAndThen();  // at most every 0.1 s on a terminal, 5 s otherwise
  std::string label_;
  long total_;
  std::FILE* out_;
  bool tty_;
  std::atomic<long> done_{0};
  std::mutex mutex_;
  std::chrono::steady_clock::time_point start_, last_draw_;
  bool finished_ = false;
  bool drawn_ = false;           // something was printed
  int exceptions_at_start_ = 0;  // std::uncaught_exceptions() when made
};

}  // namespace sleight
