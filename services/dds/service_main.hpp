// The common main() of every EgoMI executable: --help, --config, --section, --domain,
// --log-level, --dds-profiles, --dds-profile and --check-config; strict YAML configuration;
// logging; SIGINT/SIGTERM handling; the DDS node; exit codes.
//
// Exit codes: 0 clean stop, 1 runtime failure, 2 bad command line or configuration.
#pragma once

#include <CLI/CLI.hpp>

#include <string>

#include "services/config/config.hpp"
#include "services/core/shutdown_signal.hpp"
#include "services/dds/node.hpp"

namespace egomi::dds {

// A service: reads its configuration, then runs until shutdown is requested.
class Service {
 public:
  virtual ~Service() = default;
  // Adds the service's own command-line options. Called before parsing.
  virtual void add_options(CLI::App& app) { (void)app; }
  // Reads every key of the service's section (unknown keys are rejected afterwards).
  // Throws config::ConfigError on bad values. No DDS, no hardware here.
  virtual void configure(const config::Section& section) = 0;
  // Runs until shutdown.requested(); returns the exit code.
  virtual int run(Node& node, ShutdownSignal& shutdown) = 0;
};

// `name` is the default section and instance name; `description` the --help headline.
int service_main(int argc, char** argv, const std::string& name, const std::string& description,
                 Service& service);

}  // namespace egomi::dds
