// run_supervisor (supervisor.hpp): the event loop and each unit's state machine.
#include "deploy/launcher/supervisor.hpp"

#include <poll.h>
#include <sys/prctl.h>
#include <sys/signalfd.h>
#include <sys/wait.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <deque>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>

#include "deploy/launcher/child_process.hpp"
#include "deploy/launcher/notify_socket.hpp"
#include "deploy/launcher/unit_output.hpp"
#include "services/core/clock.hpp"

namespace egomi::launch {

namespace {

std::string seconds(double s) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f s", s);
  return b;
}

enum class State { kWaiting, kStarting, kReady, kRestartWait, kStopping, kStopped, kExited, kFailed };

const char* state_name(State s) {
  switch (s) {
    case State::kWaiting: return "waiting";
    case State::kStarting: return "starting";
    case State::kReady: return "ready";
    case State::kRestartWait: return "restart-wait";
    case State::kStopping: return "stopping";
    case State::kStopped: return "stopped";
    case State::kExited: return "exited";
    case State::kFailed: return "failed";
  }
  return "?";
}

struct Unit {
  const PlannedUnit* plan = nullptr;
  std::unique_ptr<UnitOutput> output;
  State state = State::kWaiting;
  pid_t pid = -1;
  pid_t pgid = -1;
  std::string stdin_fifo;  // LOG_DIR/<unit>.stdin, "" if it could not be made
  int output_fd = -1;
  int64_t started_ns = 0;
  int64_t ready_ns = 0;        // 0: not ready (this start)
  int64_t last_ping_ns = 0;
  int64_t restart_at_ns = 0;
  int64_t kill_at_ns = 0;      // SIGKILL deadline after a SIGTERM or SIGABRT; 0: none
  bool stop_requested = false; // our SIGTERM of the stop
  bool killed = false;         // our SIGKILL
  bool watchdog_fired = false;
  bool start_timed_out = false;
  bool ever_ready = false;
  bool clean = true;
  int restarts = 0;
  std::deque<int64_t> start_times_ns;
  std::string last_exit;
};

enum class Phase { kStarting, kUp, kStopping, kStopped };

class Supervisor {
 public:
  Supervisor(const LaunchPlan& plan, const SupervisorOptions& o) : plan_(plan), o_(o) {
    for (std::size_t i = 0; i < plan.units.size(); ++i) {
      Unit u;
      u.plan = &plan.units[i];
      const std::string log = (std::filesystem::path(o.log_dir) / (u.plan->name + ".log")).string();
      u.output = std::make_unique<UnitOutput>(u.plan->name, log, !o.quiet, static_cast<int>(i));
      // LOG_DIR/<unit>.stdin: what is written there reaches the unit's stdin (the simulators'
      // fault-injection commands); removed when the launcher ends.
      u.stdin_fifo = (std::filesystem::path(o.log_dir) / (u.plan->name + ".stdin")).string();
      ::unlink(u.stdin_fifo.c_str());
      if (::mkfifo(u.stdin_fifo.c_str(), 0600) != 0) u.stdin_fifo.clear();
      units_.push_back(std::move(u));
    }
    dependents_.resize(units_.size());
    for (std::size_t i = 0; i < units_.size(); ++i) {
      for (std::size_t d : plan.units[i].after) dependents_[d].push_back(i);
    }
  }

  ~Supervisor() {
    for (const auto& u : units_) {
      if (!u.stdin_fifo.empty()) ::unlink(u.stdin_fifo.c_str());
    }
  }

  int run();

 private:
  double start_timeout_s(const Unit& u) const { return o_.ready_timeout_s.value_or(u.plan->file.timeout_start_s); }
  bool running(const Unit& u) const { return u.pid > 0; }
  void start(std::size_t i, int64_t now);
  void on_exit(std::size_t i, int status, int64_t now);
  void on_notify(const NotifyMessage& m, int64_t now);
  void timers(int64_t now);
  void advance_stop(int64_t now);
  void fatal(int code, const std::string& why, const Unit* culprit);
  void begin_stop(const std::string& why);
  void signal_group(Unit& u, int sig);
  void reap(int64_t now);
  void start_job();
  void print_tail(const Unit& u);
  void write_state();
  std::vector<std::string> unit_env(const Unit& u) const;

  const LaunchPlan& plan_;
  const SupervisorOptions& o_;
  std::vector<Unit> units_;
  std::vector<std::vector<std::size_t>> dependents_;
  NotifySocket notify_;
  Phase phase_ = Phase::kStarting;
  int64_t t0_ns_ = 0;
  std::optional<int> exit_code_;       // set by fatal()
  std::string stack_failure_;          // why the stack failed while up (JOB mode)
  bool dirty_ = true;
  int signals_ = 0;
  pid_t job_pid_ = -1;
  std::optional<int> job_status_;
  int64_t job_kill_at_ns_ = 0;
};

std::vector<std::string> Supervisor::unit_env(const Unit& u) const {
  std::vector<std::string> env = o_.env;
  env.push_back("NOTIFY_SOCKET=" + notify_.address());
  if (u.plan->file.watchdog_s > 0) {
    env.push_back("WATCHDOG_USEC=" + std::to_string(static_cast<int64_t>(u.plan->file.watchdog_s * 1e6)));
  }
  return env;
}

void Supervisor::start(std::size_t i, int64_t now) {
  Unit& u = units_[i];
  SpawnRequest r;
  r.argv = u.plan->argv;
  r.env = unit_env(u);
  r.working_dir = o_.working_dir;
  r.set_watchdog_pid = u.plan->file.watchdog_s > 0;
  r.stdin_fifo = u.stdin_fifo;
  const auto s = spawn_child(r);
  u.start_times_ns.push_back(now);
  u.started_ns = now;
  u.ready_ns = 0;
  u.stop_requested = u.killed = u.watchdog_fired = u.start_timed_out = false;
  u.kill_at_ns = 0;
  dirty_ = true;
  if (s.pid < 0) {
    u.output->note(s.error);
    u.last_exit = s.error;
    if (phase_ == Phase::kStarting) return fatal(1, u.plan->name + ": " + s.error, nullptr);
    u.state = State::kFailed;
    stack_failure_ = u.plan->name + ": " + s.error;
    say(stack_failure_);
    return;
  }
  u.pid = u.pgid = s.pid;
  u.output_fd = s.output_fd;
  std::string cmd;
  for (const auto& a : u.plan->argv) cmd += (cmd.empty() ? "" : " ") + a;
  u.output->note("started pid " + std::to_string(s.pid) + ": " + cmd);
  if (!o_.quiet) say("start " + u.plan->name + " (pid " + std::to_string(s.pid) + ")");
  if (u.plan->file.type == StartType::kNotify) {
    u.state = State::kStarting;
  } else {
    u.state = State::kReady;
    u.ready_ns = now;
    u.ever_ready = true;
  }
  u.last_ping_ns = now;
}

void Supervisor::signal_group(Unit& u, int sig) {
  if (u.pgid > 0) {
    ::kill(-u.pgid, sig);
    if (sig != SIGKILL && sig != SIGCONT) ::kill(-u.pgid, SIGCONT);  // a stopped process must see it
  }
}

void Supervisor::print_tail(const Unit& u) {
  const auto lines = u.output->tail(15);
  say("last lines of " + u.output->log_path() + ":");
  for (const auto& l : lines) {
    const std::string text = "    " + l + "\n";
    (void)!::write(STDERR_FILENO, text.data(), text.size());
  }
}

void Supervisor::fatal(int code, const std::string& why, const Unit* culprit) {
  if (!exit_code_) exit_code_ = code;
  say("error: " + why);
  if (culprit != nullptr) print_tail(*culprit);
  begin_stop("a fatal error");
}

void Supervisor::begin_stop(const std::string& why) {
  if (phase_ == Phase::kStopping) return;
  phase_ = Phase::kStopping;
  dirty_ = true;
  say("stopping " + std::to_string(units_.size()) + " units (" + why + ")");
  if (job_pid_ > 0) {
    ::kill(job_pid_, SIGTERM);
    job_kill_at_ns_ = monotonic_ns() + s_to_ns(10.0);
  }
}

void Supervisor::on_notify(const NotifyMessage& m, int64_t now) {
  for (auto& u : units_) {
    if (u.pid != m.pid) continue;  // NotifyAccess=main: only the main process counts
    for (const auto& f : m.fields) {
      if (f == "READY=1" && u.state == State::kStarting) {
        u.state = State::kReady;
        u.ready_ns = now;
        u.last_ping_ns = now;
        dirty_ = true;
        if (u.ever_ready) say(u.plan->name + " is ready again (restart " + std::to_string(u.restarts) + ")");
        u.ever_ready = true;
      } else if (f == "WATCHDOG=1") {
        u.last_ping_ns = now;
      } else if (f == "WATCHDOG=trigger") {
        u.last_ping_ns = 0;
      }
    }
  }
}

void Supervisor::on_exit(std::size_t i, int status, int64_t now) {
  Unit& u = units_[i];
  if (u.output_fd >= 0) {
    u.output->drain(u.output_fd);
    ::close(u.output_fd);
    u.output_fd = -1;
  }
  u.output->flush();
  u.pid = -1;
  u.last_exit = describe_wait_status(status);
  u.output->note("pid exited: " + u.last_exit);
  dirty_ = true;
  const bool exited = WIFEXITED(status);
  const int code = exited ? WEXITSTATUS(status) : -1;
  const bool by_our_term = WIFSIGNALED(status) && WTERMSIG(status) == SIGTERM;

  if (phase_ == Phase::kStopping) {
    u.state = State::kStopped;
    u.clean = u.stop_requested && !u.killed && ((exited && code == 0) || by_our_term);
    if (!u.clean) say(u.plan->name + " did not stop cleanly: " + u.last_exit + (u.killed ? " (killed)" : ""));
    else if (!o_.quiet) say(u.plan->name + " stopped (" + u.last_exit + ")");
    return;
  }
  if (exited && code == 2) {
    u.state = State::kFailed;
    return fatal(2, u.plan->name + " exited with status 2 (bad command line or configuration): stopping everything",
                 &u);
  }
  if (phase_ == Phase::kStarting) {  // no restarts before the stack is up
    u.state = State::kFailed;
    const std::string why = u.start_timed_out
                                ? "not ready within " + seconds(start_timeout_s(u))
                                : "exited during start-up (" + u.last_exit + ")";
    return fatal(1, u.plan->name + " " + why, &u);
  }
  const bool failure = !exited || code != 0 || u.watchdog_fired || u.start_timed_out;
  const auto& prevent = u.plan->file.restart_prevent_exit_status;
  const bool prevented = exited && std::find(prevent.begin(), prevent.end(), code) != prevent.end();
  const auto policy = u.plan->file.restart;
  const bool restart = !prevented && (policy == RestartPolicy::kAlways || (policy == RestartPolicy::kOnFailure && failure));
  const std::string what = u.watchdog_fired ? "killed by the watchdog (" + u.last_exit + ")"
                           : u.start_timed_out ? "not ready within " + seconds(start_timeout_s(u))
                                               : "exited (" + u.last_exit + ")";
  if (!restart) {
    u.state = failure ? State::kFailed : State::kExited;
    say(u.plan->name + " " + what + (failure ? ": failed, not restarted" : ": not restarted"));
    if (failure) stack_failure_ = u.plan->name + " " + what;
    return;
  }
  const int64_t window = s_to_ns(u.plan->file.start_limit_interval_s);
  while (!u.start_times_ns.empty() && window > 0 && now - u.start_times_ns.front() > window) u.start_times_ns.pop_front();
  const int burst = u.plan->file.start_limit_burst;
  if (burst > 0 && window > 0 && static_cast<int>(u.start_times_ns.size()) >= burst) {
    u.state = State::kFailed;
    stack_failure_ = u.plan->name + " " + what + " and started " + std::to_string(burst) + " times within " +
                     seconds(u.plan->file.start_limit_interval_s) + " (StartLimitBurst): giving up";
    return fatal(1, stack_failure_, &u);
  }
  ++u.restarts;
  u.state = State::kRestartWait;
  u.restart_at_ns = now + s_to_ns(u.plan->file.restart_s);
  say(u.plan->name + " " + what + ": restarting in " + seconds(u.plan->file.restart_s) + " (restart " +
      std::to_string(u.restarts) + ")");
}

void Supervisor::timers(int64_t now) {
  for (auto& u : units_) {
    if (u.state == State::kStarting && !u.start_timed_out) {
      const double t = start_timeout_s(u);
      if (t > 0 && now - u.started_ns > s_to_ns(t)) {
        u.start_timed_out = true;
        u.output->note("not ready within " + seconds(t));
        if (phase_ == Phase::kStarting) {
          u.state = State::kFailed;
          fatal(1, u.plan->name + " not ready within " + seconds(t) + " (TimeoutStartSec / --ready-timeout-s)", &u);
        } else {
          say(u.plan->name + " not ready within " + seconds(t) + ": killing it");
          signal_group(u, SIGKILL);
          u.killed = true;
        }
      }
    }
    const double wd = u.plan->file.watchdog_s;
    if (u.state == State::kReady && wd > 0 && !u.watchdog_fired && running(u) && now - u.last_ping_ns > s_to_ns(wd)) {
      u.watchdog_fired = true;
      say(u.plan->name + ": watchdog timeout (no WATCHDOG=1 for " + seconds(wd) + "): SIGABRT");
      u.output->note("watchdog timeout: SIGABRT");
      signal_group(u, SIGABRT);
      u.kill_at_ns = now + s_to_ns(u.plan->file.timeout_stop_s > 0 ? u.plan->file.timeout_stop_s : 90.0);
    }
    if (u.state == State::kRestartWait && phase_ == Phase::kUp && now >= u.restart_at_ns) {
      start(static_cast<std::size_t>(&u - units_.data()), now);
    }
    if (u.kill_at_ns != 0 && running(u) && !u.killed && now > u.kill_at_ns) {
      say(u.plan->name + " did not exit within its TimeoutStopSec: SIGKILL");
      u.output->note("SIGKILL after TimeoutStopSec");
      signal_group(u, SIGKILL);
      u.killed = true;
    }
  }
}

void Supervisor::advance_stop(int64_t now) {
  if (job_pid_ > 0) {
    if (job_kill_at_ns_ != 0 && now > job_kill_at_ns_) {
      say("the JOB did not exit within 10 s of SIGTERM: SIGKILL");
      ::kill(job_pid_, SIGKILL);
      job_kill_at_ns_ = 0;
    }
    return;  // the JOB first: it uses the stack
  }
  for (std::size_t k = units_.size(); k-- > 0;) {
    Unit& u = units_[k];
    if (u.state == State::kWaiting || u.state == State::kRestartWait) {
      u.state = State::kStopped;
      dirty_ = true;
      continue;
    }
    if (!running(u) || u.stop_requested) continue;
    const bool dependents_down = std::all_of(dependents_[k].begin(), dependents_[k].end(),
                                             [&](std::size_t d) { return !running(units_[d]); });
    if (!dependents_down) continue;
    u.stop_requested = true;
    u.state = State::kStopping;
    dirty_ = true;
    u.output->note("SIGTERM (stop)");
    if (!o_.quiet) say("stop " + u.plan->name + " (pid " + std::to_string(u.pid) + ")");
    signal_group(u, SIGTERM);
    const double t = u.plan->file.timeout_stop_s > 0 ? u.plan->file.timeout_stop_s : 90.0;
    if (u.kill_at_ns == 0 || u.kill_at_ns > now + s_to_ns(t)) u.kill_at_ns = now + s_to_ns(t);
  }
}

void Supervisor::reap(int64_t now) {
  for (int n = 0; n < 4096; ++n) {
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid <= 0) return;
    if (pid == job_pid_) {
      job_pid_ = -1;
      job_status_ = status;
      begin_stop("the JOB finished: " + describe_wait_status(status));
      continue;
    }
    for (std::size_t i = 0; i < units_.size(); ++i) {
      if (units_[i].pid == pid) on_exit(i, status, now);
    }
  }
}

void Supervisor::start_job() {
  SpawnRequest r;
  r.argv = o_.job;
  r.env = o_.env;
  r.own_process_group = false;
  r.capture_output = false;
  const auto s = spawn_child(r);
  if (s.pid < 0) {
    job_status_ = 127 << 8;
    return fatal(1, "JOB: " + s.error, nullptr);
  }
  job_pid_ = s.pid;
}

void Supervisor::write_state() {
  nlohmann::json j;
  j["role"] = plan_.role;
  j["domain"] = o_.domain_text;
  j["launcher_pid"] = ::getpid();
  j["phase"] = phase_ == Phase::kStarting ? "starting"
               : phase_ == Phase::kUp     ? "up"
               : phase_ == Phase::kStopping ? "stopping"
                                            : "stopped";
  j["units"] = nlohmann::json::array();
  for (const auto& u : units_) {
    j["units"].push_back({{"unit", u.plan->unit},
                          {"name", u.plan->name},
                          {"argv", u.plan->argv},
                          {"pid", u.pid},
                          {"state", state_name(u.state)},
                          {"restarts", u.restarts},
                          {"start_s", u.started_ns == 0 ? -1.0 : 1e-9 * double(u.started_ns - t0_ns_)},
                          {"ready_s", u.ready_ns == 0 ? -1.0 : 1e-9 * double(u.ready_ns - t0_ns_)},
                          {"last_exit", u.last_exit},
                          {"log", u.output->log_path()}});
  }
  const auto path = std::filesystem::path(o_.log_dir) / "launch.json";
  const auto tmp = std::filesystem::path(o_.log_dir) / ".launch.json.tmp";
  {
    std::ofstream out(tmp);
    out << j.dump(2) << "\n";
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  dirty_ = false;
}

int Supervisor::run() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  sigaddset(&set, SIGCHLD);
  const int sfd = ::signalfd(-1, &set, SFD_CLOEXEC | SFD_NONBLOCK);
  if (sfd < 0) {
    say(std::string("error: signalfd: ") + std::strerror(errno));
    return 1;
  }
  ::prctl(PR_SET_CHILD_SUBREAPER, 1);
  t0_ns_ = monotonic_ns();
  for (;;) {
    const int64_t now = monotonic_ns();
    if (phase_ == Phase::kStarting) {
      for (std::size_t i = 0; i < units_.size() && phase_ == Phase::kStarting; ++i) {
        Unit& u = units_[i];
        if (u.state != State::kWaiting) continue;
        const auto& deps = u.plan->after;
        if (std::all_of(deps.begin(), deps.end(), [&](std::size_t d) { return units_[d].state == State::kReady; })) {
          start(i, now);
        }
      }
      const bool all_ready =
          std::all_of(units_.begin(), units_.end(), [](const Unit& u) { return u.state == State::kReady; });
      if (phase_ == Phase::kStarting && all_ready) {
        phase_ = Phase::kUp;
        dirty_ = true;
        say("up: " + std::to_string(units_.size()) + " processes ready in " + seconds(1e-9 * double(now - t0_ns_)) +
            " (role " + plan_.role + ", domain " + o_.domain_text + ")");
        if (!o_.job.empty()) start_job();
      }
    }
    timers(now);
    if (phase_ == Phase::kStopping) {
      advance_stop(now);
      const bool done = job_pid_ < 0 && std::none_of(units_.begin(), units_.end(),
                                                      [&](const Unit& u) { return running(u); });
      if (done) break;
    }
    if (dirty_) write_state();

    std::vector<pollfd> fds;
    fds.push_back({sfd, POLLIN, 0});
    fds.push_back({notify_.fd(), POLLIN, 0});
    std::vector<std::size_t> owner;
    for (std::size_t i = 0; i < units_.size(); ++i) {
      if (units_[i].output_fd >= 0) {
        fds.push_back({units_[i].output_fd, POLLIN, 0});
        owner.push_back(i);
      }
    }
    const int n = ::poll(fds.data(), fds.size(), 50);
    if (n < 0 && errno != EINTR) {
      say(std::string("error: poll: ") + std::strerror(errno));
      fatal(1, "poll failed", nullptr);
    }
    const int64_t t = monotonic_ns();
    if (n > 0 && (fds[1].revents & POLLIN)) {
      for (const auto& m : notify_.receive()) on_notify(m, t);
    }
    for (std::size_t k = 2; n > 0 && k < fds.size(); ++k) {
      if (fds[k].revents == 0) continue;
      Unit& u = units_[owner[k - 2]];
      if (!u.output->drain(u.output_fd)) {
        u.output->flush();
        ::close(u.output_fd);
        u.output_fd = -1;
      }
    }
    if (n > 0 && (fds[0].revents & POLLIN)) {
      signalfd_siginfo si{};
      while (::read(sfd, &si, sizeof si) == static_cast<ssize_t>(sizeof si)) {
        if (si.ssi_signo == SIGCHLD) continue;
        ++signals_;
        if (signals_ == 1) {
          begin_stop(std::string("got ") + (si.ssi_signo == SIGINT ? "SIGINT" : "SIGTERM"));
        } else if (signals_ == 2) {
          say("second signal: killing everything now (SIGKILL)");
          for (auto& u : units_) {
            if (running(u)) {
              signal_group(u, SIGKILL);
              u.killed = true;
            }
          }
          if (job_pid_ > 0) ::kill(job_pid_, SIGKILL);
        }
      }
    }
    reap(t);
  }
  ::close(sfd);
  for (auto& u : units_) {
    if (u.output_fd >= 0) {
      u.output->drain(u.output_fd);
      u.output->flush();
      ::close(u.output_fd);
      u.output_fd = -1;
    }
  }
  const int leftovers = kill_descendants(5.0);
  if (leftovers > 0) say("killed " + std::to_string(leftovers) + " leftover process(es)");
  phase_ = Phase::kStopped;
  write_state();

  const bool all_clean = std::all_of(units_.begin(), units_.end(), [](const Unit& u) { return u.clean; });
  if (exit_code_) return *exit_code_;
  if (job_status_) {
    if (!stack_failure_.empty()) {
      say("the stack failed while the JOB ran: " + stack_failure_);
      return 1;
    }
    if (!all_clean) {
      say("the stack did not stop cleanly after the JOB (see above)");
      return 1;
    }
    const int s = *job_status_;
    say("stopped cleanly; the JOB's " + describe_wait_status(s));
    return WIFEXITED(s) ? WEXITSTATUS(s) : 128 + WTERMSIG(s);
  }
  if (!all_clean) return 1;
  if (!stack_failure_.empty()) {
    say("stopped, but the stack had failed: " + stack_failure_);
    return 1;
  }
  say("stopped cleanly");
  return 0;
}

}  // namespace

int run_supervisor(const LaunchPlan& plan, const SupervisorOptions& options) {
  Supervisor s(plan, options);
  return s.run();
}

void say(const std::string& text) {
  const bool tty = ::isatty(STDERR_FILENO) == 1;
  const std::string line = (tty ? "\033[1m[egomi]\033[0m " : "[egomi] ") + text + "\n";
  (void)!::write(STDERR_FILENO, line.data(), line.size());
}

}  // namespace egomi::launch
