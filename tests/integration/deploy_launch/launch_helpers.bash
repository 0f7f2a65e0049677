# Helpers of the deploy_launch shell tests (sourced): a leased DDS domain id, the /dev/shm
# accounting lock, bounded waits, reading LOG_DIR/launch.json, and cleanup of every process the
# launcher started (also when a check fails).

# shellcheck source=../../support/shell_helpers.bash
source "$(dirname "${BASH_SOURCE[0]}")/../../support/shell_helpers.bash"

# A DDS domain id no other test holds (DomainLease's flock scheme), in DOMAIN.
lease_domain() { egomi_lease_domain DOMAIN || { echo "no free DDS domain id in [100, 200]"; exit 1; }; }

# The host-wide /dev/shm accounting lock (tests/support/dds_harness.hpp).
lock_dev_shm() { exec {shm_fd}>/tmp/egomi-dev-shm.lock; flock "$shm_fd"; }
fastdds_files() { ls /dev/shm 2>/dev/null | grep -E '^(fastrtps_|fast_datasharing)' | sort || true; }

failures=0
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }

# wait_for TIMEOUT_S COMMAND...: polls every 0.1 s, true as soon as COMMAND is.
wait_for() {
  local timeout_s=$1; shift
  local n=$(( ${timeout_s%.*} * 10 + 1 )) i
  for ((i = 0; i < n; i++)); do "$@" && return 0; sleep 0.1; done
  "$@"
}

# json_get LOG_DIR PYTHON_EXPR: evaluates EXPR with j = launch.json, u = {name: unit}.
json_get() {
  /usr/bin/python3 - "$1/launch.json" "$2" <<'PY' 2>/dev/null
import json, sys
try:
    j = json.load(open(sys.argv[1]))
except Exception:
    sys.exit(1)
u = {x["name"]: x for x in j["units"]}
v = eval(sys.argv[2])
if isinstance(v, bool):
    sys.exit(0 if v else 1)
print(v)
PY
}
phase_is() { json_get "$1" "j['phase'] == '$2'"; }
# up_or_gone LOG_DIR PID: the launch is up, or the launcher PID has exited (then false).
up_or_gone() { phase_is "$1" up || ! kill -0 "$2" 2>/dev/null; }
wait_up() {  # TIMEOUT_S LOG_DIR PID: true once up; false at the timeout or when the launcher exits
  wait_for "$1" up_or_gone "$2" "$3" && phase_is "$2" up
}

# Every pid the launcher recorded, for the final check and the cleanup.
launch_pids() { json_get "$1" "' '.join(str(x['pid']) for x in j['units'] if x['pid'] > 0)" || true; }
alive() { local p; for p in "$@"; do kill -0 "$p" 2>/dev/null && return 0; done; return 1; }

# Runs at exit: stop a launcher still running (SIGKILL its process groups), then its children.
launcher_pids=()
cleanup_launchers() {
  local p
  for p in "${launcher_pids[@]}"; do
    if kill -0 "$p" 2>/dev/null; then
      kill -TERM "$p" 2>/dev/null || true
      wait_for 15 bash -c "! kill -0 $p 2>/dev/null" || kill -KILL "$p" 2>/dev/null || true
    fi
  done
}
