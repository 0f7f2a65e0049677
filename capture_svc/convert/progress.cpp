// Terminal progress bar or plain progress lines (progress.hpp).
#include "capture_svc/convert/progress.hpp"

#include <unistd.h>

#include <cmath>

namespace egomi::convert {

Progress::Progress(std::FILE* out, bool interactive, std::size_t total_episodes)
    : out_(out), interactive_(interactive), total_(total_episodes) {
  if (interactive_) redraw_ = std::thread([this] { redraw_loop(); });
}

Progress::~Progress() { finish(); }

bool Progress::is_terminal(std::FILE* f) { return ::isatty(::fileno(f)) == 1; }

std::string Progress::clock_text(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "--:--";
  const auto s = static_cast<long long>(std::llround(seconds));
  char buf[32];
  if (s >= 3600) {
    std::snprintf(buf, sizeof(buf), "%lld:%02lld:%02lld", s / 3600, (s / 60) % 60, s % 60);
  } else {
    std::snprintf(buf, sizeof(buf), "%lld:%02lld", s / 60, s % 60);
  }
  return buf;
}

std::string Progress::line_locked() const {
  const double elapsed = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  const std::size_t worked = done_ - resumed_;
  const double per_episode = worked > 0 ? elapsed / static_cast<double>(worked) : NAN;
  const double eta = per_episode * static_cast<double>(total_ - done_);
  constexpr int kWidth = 24;
  const int filled = total_ ? static_cast<int>(kWidth * done_ / total_) : kWidth;
  std::string bar(static_cast<std::size_t>(filled), '#');
  bar.resize(kWidth, '.');
  char buf[256];
  std::snprintf(buf, sizeof(buf), "[%s] %zu/%zu episodes, %zu rejected, %zu resumed, %lld frames, %.1fx real time, ETA %s",
                bar.c_str(), done_, total_, rejected_, resumed_, static_cast<long long>(frames_),
                elapsed > 0 ? converted_s_ / elapsed : 0.0, done_ == total_ ? "0:00" : clock_text(eta).c_str());
  return buf;
}

void Progress::episode_done(const EpisodeOutcome& o) {
  std::lock_guard lock(mutex_);
  ++done_;
  switch (o.kind) {
    case OutcomeKind::kConverted:
      frames_ += o.frames;
      converted_s_ += o.duration_s;
      break;
    case OutcomeKind::kRejected: ++rejected_; break;
    case OutcomeKind::kResumed: ++resumed_; break;
    case OutcomeKind::kResumedRejected: ++resumed_, ++rejected_; break;
    case OutcomeKind::kFailed: ++failed_; break;
  }
  if (interactive_) {
    cv_.notify_all();
    return;
  }
  const char* what = o.kind == OutcomeKind::kConverted         ? "converted"
                     : o.kind == OutcomeKind::kRejected        ? "rejected"
                     : o.kind == OutcomeKind::kResumed         ? "already converted"
                     : o.kind == OutcomeKind::kResumedRejected ? "already rejected"
                                                               : "FAILED";
  std::string detail;
  if (o.kind == OutcomeKind::kConverted) detail = " (" + std::to_string(o.frames) + " frames)";
  for (const Reason& r : o.reasons) detail += (detail.empty() ? " (" : ", ") + r.code;
  if (!o.reasons.empty()) detail += ")";
  if (!o.error.empty()) detail = ": " + o.error;
  std::fprintf(out_, "convert: %zu/%zu %s %s%s\n", done_, total_, o.raw_name.c_str(), what, detail.c_str());
  std::fflush(out_);
}

void Progress::redraw_loop() {
  std::unique_lock lock(mutex_);
  while (!stop_) {
    std::fprintf(out_, "\r\033[K%s", line_locked().c_str());
    std::fflush(out_);
    cv_.wait_for(lock, std::chrono::milliseconds(500));
  }
}

void Progress::finish() {
  {
    std::lock_guard lock(mutex_);
    if (stop_) return;
    stop_ = true;
  }
  cv_.notify_all();
  if (redraw_.joinable()) redraw_.join();
  std::lock_guard lock(mutex_);
  if (interactive_) std::fprintf(out_, "\r\033[K%s\n", line_locked().c_str());
  std::fflush(out_);
}

}  // namespace egomi::convert
