// egomi_launch (`./egomi up`): a role's systemd units run in the foreground, like a launch
// file. Reads SHARE/roles/NAME.role and SHARE/systemd (the files `./egomi install-systemd`
// installs), starts the units in After= order as each becomes ready, supervises them (restart,
// watchdog), and stops them all on Ctrl-C, SIGTERM, or when the JOB after `--` ends.
// docs/deploy.md, "Running in the foreground: ./egomi up".
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "deploy/launcher/child_process.hpp"
#include "deploy/launcher/launch_plan.hpp"
#include "deploy/launcher/supervisor.hpp"
#include "services/core/command_line.hpp"

extern char** environ;

namespace {

namespace fs = std::filesystem;
using namespace egomi::launch;

int usage_error(const std::string& text) {
  say("error: " + text);
  return 2;
}

fs::path self_dir() {
  std::error_code ec;
  const auto exe = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::current_path() : exe.parent_path();
}

// The share dir: installed (BIN/../share/egomi) or this source tree's deploy/.
fs::path default_share(const fs::path& bin_dir) {
  const auto installed = bin_dir.parent_path() / "share" / "egomi";
  if (fs::is_directory(installed / "roles")) return installed;
  return fs::path(EGOMI_SOURCE_DIR) / "deploy";
}

fs::path default_log_dir() {
  const char* state = std::getenv("XDG_STATE_HOME");
  const char* home = std::getenv("HOME");
  fs::path base = state != nullptr && *state != '\0' ? fs::path(state)
                  : home != nullptr && *home != '\0' ? fs::path(home) / ".local" / "state"
                                                     : fs::path("/tmp");
  char stamp[32];
  const std::time_t t = std::time(nullptr);
  std::tm utc{};
  gmtime_r(&t, &utc);
  std::strftime(stamp, sizeof stamp, "%Y%m%dT%H%M%SZ", &utc);
  const fs::path runs = base / "egomi" / "runs";
  fs::path dir = runs / stamp;
  for (int n = 2; fs::exists(dir) && n < 1000; ++n) dir = runs / (std::string(stamp) + "-" + std::to_string(n));
  return dir;
}

// `fastdds shm clean`, as the units' ExecStartPre=: removes segments of dead processes.
void shm_clean(const fs::path& log_dir) {
  const char* fastdds = "/usr/bin/fastdds";
  if (::access(fastdds, X_OK) != 0) return;
  SpawnRequest r;
  r.argv = {fastdds, "shm", "clean"};
  for (char** e = environ; *e != nullptr; ++e) r.env.emplace_back(*e);
  r.own_process_group = false;
  const auto s = spawn_child(r);
  if (s.pid < 0) return say("warning: " + s.error);
  FILE* log = std::fopen((log_dir / "fastdds-shm-clean.log").c_str(), "a");
  char buffer[4096];
  for (int rounds = 0; rounds < 600; ++rounds) {  // at most 60 s
    pollfd p{s.output_fd, POLLIN, 0};
    if (::poll(&p, 1, 100) <= 0) continue;
    const ssize_t n = ::read(s.output_fd, buffer, sizeof buffer);
    if (n == 0 || (n < 0 && errno != EAGAIN && errno != EINTR)) break;
    if (n > 0 && log != nullptr) std::fwrite(buffer, 1, static_cast<std::size_t>(n), log);
  }
  ::close(s.output_fd);
  int status = 0;
  if (::waitpid(s.pid, &status, WNOHANG) == 0) {  // still running after its output closed or 60 s
    ::kill(s.pid, SIGKILL);
    ::waitpid(s.pid, &status, 0);
  }
  if (log != nullptr) std::fclose(log);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0) say("warning: fastdds shm clean: " + describe_wait_status(status));
}

}  // namespace

int main(int argc, char** argv) {
  // First: SIGINT, SIGTERM and SIGCHLD are read from a signalfd by the supervisor.
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGCHLD);
  ::sigprocmask(SIG_BLOCK, &set, nullptr);
  std::signal(SIGPIPE, SIG_IGN);

  CLI::App app("EgoMI launcher: a role's systemd units in the foreground (./egomi up)", "egomi_launch");
  std::string role, config, share, bin_dir, log_dir;
  bool sim = false, quiet = false;
  std::optional<int> domain;
  std::optional<double> ready_timeout_s;
  std::vector<std::string> job;
  app.add_option("--role", role, "role NAME (SHARE/roles/NAME.role) or a path to a .role file");
  app.add_flag("--sim", sim, "the simulated robot: role sim unless --role is given");
  app.add_option("--config", config, "replaces ${EGOMI_CONFIG} of every unit (default from a source tree or with --sim: SHARE/config/sim.yaml; else each unit's own)");
  app.add_option("--share", share, "directory holding roles/ and systemd/ (default: share/egomi or the tree's deploy/)")
      ->take_last();
  app.add_option("--bin-dir", bin_dir, "@BINDIR@ of the units (default: this executable's directory)")->take_last();
  app.add_option("--log-dir", log_dir, "where <unit>.log and launch.json go (default: a fresh run folder)");
  app.add_flag("--quiet", quiet, "no child output on the terminal (only in the logs)");
  app.add_option("--domain", domain, "DDS domain id for every child (EGOMI_DOMAIN_ID)")->check(CLI::Range(0, 232));
  app.add_option("--ready-timeout-s", ready_timeout_s, "replaces every unit's TimeoutStartSec=")
      ->check(CLI::PositiveNumber);
  app.add_option("job", job, "after --: a command to run once everything is ready; its exit status is ours");
  if (const auto status = egomi::parse_command_line(app, argc, argv)) return *status;

  if (role.empty()) {
    if (!sim) return usage_error("give --role NAME (or --sim for the simulated robot); --help lists the options");
    role = "sim";
  }
  const fs::path bin = bin_dir.empty() ? self_dir() : fs::absolute(bin_dir);
  const fs::path share_dir = share.empty() ? default_share(bin) : fs::absolute(share);
  if (!fs::is_directory(share_dir / "systemd")) {
    return usage_error("no unit directory " + (share_dir / "systemd").string() + " (--share DIR)");
  }
  std::optional<std::string> config_file;
  if (!config.empty()) {
    if (!fs::is_regular_file(config)) return usage_error("--config: no such file " + config);
    config_file = fs::absolute(config).string();
  } else if ((sim || fs::exists(share_dir / "CMakeLists.txt")) && fs::is_regular_file(share_dir / "config" / "sim.yaml")) {
    config_file = (share_dir / "config" / "sim.yaml").string();  // a source tree, or --sim: everything simulated
  }

  LaunchPlan plan;
  try {
    plan = load_launch_plan(PlanOptions{share_dir.string(), role, bin.string(), config_file});
  } catch (const UnitFileError& e) {
    return usage_error(e.what());
  }

  const fs::path logs = log_dir.empty() ? default_log_dir() : fs::absolute(log_dir);
  std::error_code ec;
  fs::create_directories(logs, ec);
  if (ec || !fs::is_directory(logs)) return usage_error("cannot create log directory " + logs.string() + ": " + ec.message());

  SupervisorOptions o;
  o.log_dir = logs.string();
  o.working_dir = logs.string();
  o.quiet = quiet;
  o.ready_timeout_s = ready_timeout_s;
  o.job = job;
  for (char** e = environ; *e != nullptr; ++e) {
    const std::string kv = *e;
    const std::string key = kv.substr(0, kv.find('='));
    if (key == "NOTIFY_SOCKET" || key == "WATCHDOG_USEC" || key == "WATCHDOG_PID") continue;
    if (domain && key == "EGOMI_DOMAIN_ID") continue;
    o.env.push_back(kv);
  }
  if (domain) {
    o.env.push_back("EGOMI_DOMAIN_ID=" + std::to_string(*domain));
    o.domain_text = std::to_string(*domain);
  } else {
    const char* d = std::getenv("EGOMI_DOMAIN_ID");
    o.domain_text = d != nullptr && *d != '\0' ? d : "from the config";
  }

  say("role " + plan.role + ": " + std::to_string(plan.units.size()) + " units from " + (share_dir / "systemd").string() +
      (config_file ? ", config " + *config_file : ""));
  say("logs: " + logs.string());
  shm_clean(logs);
  int rc = 1;
  try {
    rc = run_supervisor(plan, o);
  } catch (const std::exception& e) {  // the notify socket or a log file could not be made
    say(std::string("error: ") + e.what());
  }
  shm_clean(logs);
  return rc;
}
