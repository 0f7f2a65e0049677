// Progress of a conversion run on stderr: on a terminal one line redrawn in place (a bar,
// episodes done, rejected, throughput as x real time, ETA), elsewhere (logs, CI, Slurm) one
// plain line per finished episode.
//
// Threading: episode_done() from any worker thread; the redraw runs on its own thread.
#pragma once

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <cstdio>
#include <mutex>
#include <string>
#include <thread>

#include "capture_svc/convert/episode_converter.hpp"

namespace egomi::convert {

class Progress {
 public:
  // interactive: redraw a bar (true when stderr is a terminal, see is_terminal()).
  Progress(std::FILE* out, bool interactive, std::size_t total_episodes);
  ~Progress();
  Progress(const Progress&) = delete;
  Progress& operator=(const Progress&) = delete;

  void episode_done(const EpisodeOutcome& outcome);
  // Stops the redraw and ends the line.
  void finish();

  static bool is_terminal(std::FILE* f);
  // "0:42", "1:02:03"
  static std::string clock_text(double seconds);

 private:
  std::string line_locked() const;
  void redraw_loop();

  std::FILE* out_;
  bool interactive_;
  std::size_t total_;
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  mutable std::mutex mutex_;
  std::condition_variable cv_;
  std::size_t done_ = 0, rejected_ = 0, resumed_ = 0, failed_ = 0;
  double converted_s_ = 0.0;    // recorded seconds converted in this run
  int64_t frames_ = 0;
  bool stop_ = false;
  std::thread redraw_;
};

}  // namespace egomi::convert
