// UnitOutput (unit_output.hpp).
#include "deploy/launcher/unit_output.hpp"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <deque>
#include <fstream>
#include <system_error>

namespace egomi::launch {

namespace {

void write_all(int fd, const std::string& s) {
  std::size_t done = 0;
  for (int tries = 0; done < s.size() && tries < 1000; ++tries) {
    const ssize_t n = ::write(fd, s.data() + done, s.size() - done);
    if (n > 0) done += static_cast<std::size_t>(n);
    else if (n < 0 && errno != EINTR && errno != EAGAIN) return;
  }
}

}  // namespace

UnitOutput::UnitOutput(const std::string& name, const std::string& log_path, bool to_terminal, int colour_index)
    : log_path_(log_path), to_terminal_(to_terminal) {
  log_fd_ = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (log_fd_ < 0) throw std::system_error(errno, std::generic_category(), "cannot open log " + log_path);
  static const int kColours[] = {36, 33, 32, 35, 34, 31, 96, 93, 92, 95, 94, 91};
  if (to_terminal_ && ::isatty(STDOUT_FILENO) == 1) {
    prefix_ = "\033[" + std::to_string(kColours[colour_index % 12]) + "m[" + name + "]\033[0m ";
  } else {
    prefix_ = "[" + name + "] ";
  }
}

UnitOutput::~UnitOutput() {
  if (log_fd_ >= 0) ::close(log_fd_);
}

bool UnitOutput::drain(int fd) {
  char buffer[16384];
  for (int rounds = 0; rounds < 64; ++rounds) {  // bounded: a chatty child cannot starve the loop
    const ssize_t n = ::read(fd, buffer, sizeof buffer);
    if (n == 0) return false;
    if (n < 0) return errno == EAGAIN || errno == EINTR;
    const std::string chunk(buffer, static_cast<std::size_t>(n));
    write_all(log_fd_, chunk);
    if (!to_terminal_) continue;
    partial_ += chunk;
    std::size_t start = 0;
    for (auto nl = partial_.find('\n'); nl != std::string::npos; nl = partial_.find('\n', start)) {
      terminal_line(partial_.substr(start, nl - start));
      start = nl + 1;
    }
    partial_.erase(0, start);
    if (partial_.size() > 65536) {  // a line that never ends: print what there is
      terminal_line(partial_);
      partial_.clear();
    }
  }
  return true;
}

void UnitOutput::flush() {
  if (to_terminal_ && !partial_.empty()) terminal_line(partial_);
  partial_.clear();
}

void UnitOutput::note(const std::string& text) { write_all(log_fd_, "[egomi] " + text + "\n"); }

std::vector<std::string> UnitOutput::tail(std::size_t n) const {
  std::ifstream in(log_path_);
  std::deque<std::string> lines;
  for (std::string line; std::getline(in, line);) {
    lines.push_back(line);
    if (lines.size() > n) lines.pop_front();
  }
  return {lines.begin(), lines.end()};
}

void UnitOutput::terminal_line(const std::string& line) { write_all(STDOUT_FILENO, prefix_ + line + "\n"); }

}  // namespace egomi::launch
