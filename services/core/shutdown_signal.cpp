// Implementation of ShutdownSignal: a watcher thread takes blocked signals with sigtimedwait.
#include "services/core/shutdown_signal.hpp"

#include <pthread.h>
#include <signal.h>

#include <cerrno>
#include <cstring>
#include <stdexcept>
#include <string>

namespace egomi {
namespace {

sigset_t shutdown_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  return set;
}

}  // namespace

ShutdownSignal::ShutdownSignal() {
  const sigset_t set = shutdown_signals();
  if (const int rc = pthread_sigmask(SIG_BLOCK, &set, nullptr); rc != 0) {
    throw std::runtime_error(std::string("pthread_sigmask: ") + std::strerror(rc));
  }
  watcher_ = std::thread([this] { watch(); });
}

ShutdownSignal::~ShutdownSignal() {
  stop_watcher_.store(true);
  watcher_.join();
}

void ShutdownSignal::watch() {
  const sigset_t set = shutdown_signals();
  const timespec poll{0, 50'000'000};
  while (!stop_watcher_.load()) {
    const int sig = sigtimedwait(&set, nullptr, &poll);
    if (sig > 0) {
      signal_.store(sig);
      request();
    }
  }
}

void ShutdownSignal::request() {
  {
    std::lock_guard lock(mutex_);
    requested_.store(true, std::memory_order_release);
  }
  cv_.notify_all();
}

bool ShutdownSignal::wait_for(double timeout_s) {
  std::unique_lock lock(mutex_);
  cv_.wait_for(lock, std::chrono::duration<double>(timeout_s), [this] { return requested(); });
  return requested();
}

}  // namespace egomi
