// The operator console of the simulators (`./egomi gripper-sim`, `./egomi motor-sim`): reads
// commands from stdin line by line until shutdown and hands each to the simulator. A command
// that throws is reported through on_error and the loop goes on; after end of input it only
// waits for shutdown (a simulator started without a terminal keeps running).
#pragma once

#include <exception>
#include <functional>
#include <string>

#include "services/core/shutdown_signal.hpp"

namespace egomi {

void run_stdin_commands(ShutdownSignal& shutdown, const std::function<void(const std::string& line)>& handle,
                        const std::function<void(const std::string& line, const std::exception& e)>& on_error);

}  // namespace egomi
