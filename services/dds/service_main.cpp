// Implementation of service_main: command line, configuration, logging, node, run, exit code.
#include "services/dds/service_main.hpp"

#include <spdlog/spdlog.h>

#include <cstdlib>
#include <optional>

#include "services/core/command_line.hpp"
#include "services/core/log.hpp"
#include "services/dds/dds_error.hpp"
#include "services/dds/fastdds_log.hpp"

namespace egomi::dds {

namespace {

struct CommonOptions {
  std::string config_file;
  std::string section;
  std::optional<uint32_t> domain_id;
  std::string log_level = "info";
  std::string profiles_file;
  std::string participant_profile;
  bool check_config = false;
};

void add_common_options(CLI::App& app, CommonOptions& o, const std::string& name) {
  app.add_option("--config", o.config_file, "YAML configuration file")->check(CLI::ExistingFile);
  app.add_option("--section", o.section,
                 "configuration section and instance name (default: " + name + ")");
  app.add_option("--domain", o.domain_id,
                 "DDS domain id (default: $EGOMI_DOMAIN_ID, common.dds.domain_id, 0)")
      ->check(CLI::Range(0, 232));
  app.add_option("--log-level", o.log_level, "trace, debug, info, warn, error, critical, off")
      ->capture_default_str();
  app.add_option("--dds-profiles", o.profiles_file,
                 "Fast DDS XML profiles file (default: $EGOMI_DDS_PROFILES, "
                 "common.dds.profiles_file, the installed egomi_profiles.xml)");
  app.add_option("--dds-profile", o.participant_profile,
                 "participant profile name (default: common.dds.participant_profile, "
                 "egomi.localhost)");
  app.add_flag("--check-config", o.check_config, "validate the configuration and exit");
}

std::optional<uint32_t> domain_from_env() {
  const char* env = std::getenv("EGOMI_DOMAIN_ID");
  if (env == nullptr || *env == '\0') return std::nullopt;
  char* end = nullptr;
  const long value = std::strtol(env, &end, 10);
  if (*end != '\0' || value < 0 || value > 232) {
    throw config::ConfigError(config::ConfigIssue{
        "$EGOMI_DOMAIN_ID", "", 0,
        "EGOMI_DOMAIN_ID='" + std::string(env) + "': expected an integer in [0, 232]"});
  }
  return static_cast<uint32_t>(value);
}

// Reads common.dds and applies the precedence flag > environment > file > default.
NodeOptions node_options(const CommonOptions& o, const config::Section& common,
                         const std::string& instance) {
  const config::Section dds = common.optional_child("dds");
  NodeOptions n;
  n.service = instance;
  auto& p = n.participant;
  const auto file_domain = dds.get<int64_t>("domain_id", 0, config::Range{0, 232});
  p.domain_id = o.domain_id ? *o.domain_id
                            : domain_from_env().value_or(static_cast<uint32_t>(file_domain));
  // Every key is read whatever the command line says, so that none counts as unknown.
  const auto file_profile = dds.get<std::string>("participant_profile", "egomi.localhost");
  p.participant_profile = !o.participant_profile.empty() ? o.participant_profile : file_profile;
  const std::string file_profiles = dds.get<std::string>("profiles_file", "");
  p.profiles_file = !o.profiles_file.empty() ? o.profiles_file : file_profiles;
  if (p.profiles_file.empty() && std::getenv("EGOMI_DDS_PROFILES") == nullptr) {
    p.profiles_file = default_profiles_file();
  }
  p.topic_prefix = dds.get<std::string>("topic_prefix", "egomi/");
  n.health_period_s = dds.get<double>("health_period_s", 1.0, config::Range::positive());
  return n;
}

}  // namespace

int service_main(int argc, char** argv, const std::string& name, const std::string& description,
                 Service& service) {
  // First, before any thread exists: signals are delivered to the watcher only.
  ShutdownSignal shutdown;
  CLI::App app(description, name);
  CommonOptions common_options;
  add_common_options(app, common_options, name);
  service.add_options(app);
  if (const auto status = egomi::parse_command_line(app, argc, argv)) return *status;
  const std::string instance = common_options.section.empty() ? name : common_options.section;
  spdlog::level::level_enum log_level{};
  try {
    log_level = parse_log_level(common_options.log_level);
    init_logging(instance, log_level);
  } catch (const std::invalid_argument& e) {
    std::fprintf(stderr, "%s: --log-level: %s\n", name.c_str(), e.what());
    return 2;
  }

  NodeOptions options;
  try {
    if (common_options.config_file.empty()) {
      const auto common = config::Section::from_string("", "<no --config>", "common");
      const auto own = config::Section::from_string("", "<no --config>", instance);
      options = node_options(common_options, common, instance);
      service.configure(own);
      own.finish();
      common.finish();
    } else {
      const auto file = config::ConfigFile::load(common_options.config_file);
      const auto common = file.optional_section("common");
      const auto own = file.section(instance);
      options = node_options(common_options, common, instance);
      service.configure(own);
      own.finish();
      common.finish();
    }
  } catch (const config::ConfigError& e) {
    spdlog::critical("configuration error: {}", e.what());
    return 2;
  }
  if (common_options.check_config) {
    spdlog::info("configuration of '{}' is valid", instance);
    return 0;
  }

  const FastDdsLogRoute fastdds_log(log_level);
  try {
    Node node(options);
    const int rc = service.run(node, shutdown);
    if (shutdown.signal_number() != 0) {
      spdlog::info("stopping on signal {}", shutdown.signal_number());
    }
    return rc;
  } catch (const DdsError& e) {
    spdlog::critical("DDS error: {}", e.what());
    return 1;
  } catch (const std::exception& e) {
    spdlog::critical("fatal: {}", e.what());
    return 1;
  }
}

}  // namespace egomi::dds
