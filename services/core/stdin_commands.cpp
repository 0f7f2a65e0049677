// run_stdin_commands (stdin_commands.hpp).
#include "services/core/stdin_commands.hpp"

#include <poll.h>
#include <unistd.h>

#include <iostream>

namespace egomi {

void run_stdin_commands(ShutdownSignal& shutdown, const std::function<void(const std::string& line)>& handle,
                        const std::function<void(const std::string& line, const std::exception& e)>& on_error) {
  constexpr int kPollMs = 100;
  bool stdin_open = true;
  std::string line;
  while (!shutdown.requested()) {
    if (!stdin_open) {
      shutdown.wait_for(0.5);
      continue;
    }
    pollfd p{STDIN_FILENO, POLLIN, 0};
    if (::poll(&p, 1, kPollMs) <= 0) continue;
    if (!std::getline(std::cin, line)) {
      stdin_open = false;
      continue;
    }
    try {
      handle(line);
    } catch (const std::exception& e) {
      on_error(line, e);
    }
  }
}

}  // namespace egomi
