#include "util/progress.h"

#include <unistd.h>

#include <algorithm>
#include <exception>

namespace sleight {
namespace {
std::atomic<bool> g_enabled{true};

std::string FormatSeconds(double s) {
  char buf[32];
  if (s < 60) {
    std::snprintf(buf, sizeof buf, "%.0fs", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%dm%02ds", int(s) / 60, int(s) % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%dh%02dm", int(s) / 3600, int(s) % 3600 / 60);
  }
  return buf;
}

// Work per second, with the decimals a slow rate needs ("0.25/s", not "0/s").
std::string FormatRate(double rate) {
  char buf[32];
  std::snprintf(buf, sizeof buf,
                rate >= 10  ? "%.0f/s"
                : rate >= 1 ? "%.1f/s"
                            : "%.2f/s",
                rate);
  return buf;
}
}  // namespace

void Progress::SetEnabled(bool enabled) { g_enabled = enabled; }

Progress::Progress(std::string label, long total, std::FILE* out)
    : label_(std::move(label)),
      total_(std::max(total, 1L)),
      out_(out),
      tty_(::isatty(fileno(out)) != 0),
      start_(std::chrono::steady_clock::now()),
      last_draw_(start_),
      exceptions_at_start_(std::uncaught_exceptions()) {}

Progress::~Progress() {
  if (std::uncaught_exceptions() <= exceptions_at_start_) {
    Finish();
    return;
  }
  // Unwinding from an error: no "done" line before the error's own (#18
  // item 9); on a terminal, the half-drawn bar is erased.
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  if (g_enabled && tty_ && drawn_) {
    std::fprintf(out_, "\r\033[K");
    std::fflush(out_);
  }
}

void Progress::Add(long done) {
  done_ += done;
  DrawNowAndThen();
}

void Progress::Set(long done) {
  done_ = done;
  DrawNowAndThen();
}

void Progress::DrawNowAndThen() {
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_draw_).count();
  if (since < (tty_ ? 0.1 : 5.0)) return;
  std::unique_lock lock(mutex_, std::try_to_lock);
  if (!lock.owns_lock()) return;
  last_draw_ = now;
  Draw(false);
}

void Progress::Finish() {
  std::lock_guard lock(mutex_);
  if (finished_) return;
  finished_ = true;
  // Work that ended before its estimate (a fit that converged within its
  // evaluation budget) is done: the last line says so, not "53%".
  if (done_.load() > 0) total_ = std::min(total_, done_.load());
  Draw(true);
}

void Progress::Draw(bool final) {
  if (!g_enabled) return;
  drawn_ = true;
  const long done = std::min(done_.load(), total_);
  const double elapsed =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const double rate = elapsed > 0 ? done / elapsed : 0;
  const double eta = rate > 0 ? (total_ - done) / rate : 0;
  const double fraction = double(done) / total_;
  if (tty_) {
    const int width = 30, filled = int(fraction * width);
    std::fprintf(out_, "\r%s [%s%s] %ld/%ld %s ETA %s   ", label_.c_str(),
                 std::string(filled, '#').c_str(),
                 std::string(width - filled, '.').c_str(), done, total_,
                 FormatRate(rate).c_str(), FormatSeconds(eta).c_str());
    if (final) std::fprintf(out_, "\n");
  } else {
    std::fprintf(out_, "%s: %ld/%ld (%.0f%%) %s %s %s\n", label_.c_str(), done, total_,
                 100 * fraction, FormatRate(rate).c_str(), final ? "done in" : "ETA",
                 FormatSeconds(final ? elapsed : eta).c_str());
  }
  std::fflush(out_);
}

}  // namespace sleight
