#!/usr/bin/env bash
# egomi_launch with real processes, on a test role and unit directory written here (units run
# egomi_demo_source, which sends READY=1 and pings the watchdog, through small wrapper scripts
# that `exec` it, so the notify pid is the main pid):
#   1. start order follows After= and readiness; JOB mode returns the JOB's exit status; the
#      stop goes in reverse order (dependents first) and is clean;
#   2. a start-up failure (a unit never ready) stops everything, exit 1, naming the unit and
#      printing its last log lines;
#   3. SIGKILL of a child restarts it (Restart=on-failure); a SIGSTOPped child is killed by the
#      watchdog (SIGABRT) and restarted; a child exiting with status 2 stops everything, exit 2;
#   4. SIGINT stops everything, exit 0, with no process and no Fast DDS file left;
#   5. a child ignoring SIGTERM is SIGKILLed after TimeoutStopSec (said, exit 1); a second
#      SIGINT kills everything at once.
# Usage: launch_test.sh BUILD_DIR
set -euo pipefail
bin=$(cd "$1/bin" && pwd)
here=$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)
# shellcheck source-path=SCRIPTDIR source=launch_helpers.bash
source "$here/launch_helpers.bash"
work=$(mktemp -d /tmp/egomi-launch-test.XXXXXX)
trap 'cleanup_launchers; rm -rf "$work"' EXIT
ulimit -c 0   # the watchdog's SIGABRT must not write a core
lease_domain
lock_dev_shm
shm_before=$(fastdds_files)

# ---- the test's share dir: roles/ and systemd/ -------------------------------------------------
share="$work/share"
mkdir -p "$share/roles" "$share/systemd"
cat > "$work/demo.yaml" <<YAML
common: {dds: {participant_profile: egomi.localhost}}
first: {}
second: {}
third: {}
solo: {}
slow: {}
YAML
# unit.sh NAME DELAY_S: records "NAME start TIME" in events, waits, becomes egomi_demo_source
# (same pid). With $work/fail-NAME present it exits 2 instead (a bad configuration).
cat > "$work/unit.sh" <<SH
#!/bin/sh
echo "\$1 start \$(date +%s.%N)" >> "$work/events"
[ -e "$work/fail-\$1" ] && { echo "\$1: bad configuration (test)"; exit 2; }
sleep "\$2"
exec "$bin/egomi_demo_source" --config "\$EGOMI_CONFIG_FILE" --section "\$1" --log-level info
SH
chmod +x "$work/unit.sh"
unit() {  # NAME DELAY_S AFTER... : a Type=notify unit with the shipped units' restart policy
  local name=$1 delay=$2; shift 2
  cat > "$share/systemd/egomi_$name.service" <<UNIT
# test unit $name
[Unit]
Description=test unit $name
After=network-online.target $*
StartLimitIntervalSec=60
StartLimitBurst=10

[Service]
Type=notify
NotifyAccess=main
WatchdogSec=2s
Restart=on-failure
RestartSec=500ms
RestartPreventExitStatus=2
TimeoutStartSec=20s
TimeoutStopSec=5s
User=egomi
ExecStartPre=-/usr/bin/fastdds shm clean
ExecStart=$work/unit.sh $name $delay
UNIT
}
unit first 1.5
unit second 0 egomi_first.service
unit third 0 egomi_second.service
unit solo 0
unit slow 30
printf '# test role\negomi_third.service\negomi_second.service\negomi_first.service\n' > "$share/roles/chain.role"
printf 'egomi_solo.service\n' > "$share/roles/solo.role"
printf 'egomi_solo.service\negomi_slow.service\n' > "$share/roles/slow.role"
export EGOMI_CONFIG_FILE="$work/demo.yaml"
launch=("$bin/egomi_launch" --share "$share" --domain "$DOMAIN")

# ---- 1. order, JOB, reverse stop ---------------------------------------------------------------------
rc=0
"${launch[@]}" --role chain --log-dir "$work/run1" -- sh -c 'exit 7' >"$work/run1.out" 2>&1 || rc=$?
[[ $rc == 7 ]] || fail "JOB mode: expected the JOB's status 7, got $rc"
grep -q '^\[egomi\] up: 3 processes ready in .* (role chain, domain '"$DOMAIN"')$' "$work/run1.out" || fail "no 'up: 3 processes ready' line"
grep -q "stopped cleanly; the JOB's exit 7" "$work/run1.out" || fail "no clean stop reported after the JOB"
order=$(awk '{print $1}' "$work/events" | tr '\n' ' ')
[[ $order == "first second third " ]] || fail "start order '$order', expected first second third (After=)"
gap=$(awk '$1=="first"{a=$3} $1=="second"{b=$3} END{print (b-a >= 1.4) ? "ok" : b-a}' "$work/events")
[[ $gap == ok ]] || fail "second started $gap s after first: before first was ready (READY=1 after 1.5 s)"
json_get "$work/run1" "u['second']['start_s'] >= u['first']['ready_s'] and u['third']['start_s'] >= u['second']['ready_s']" ||
  fail "launch.json: a unit started before the unit it is After= was ready"
stops=$(grep -oE '^\[egomi\] (stop [a-z]+|[a-z]+ stopped)' "$work/run1.out" | sed 's/^\[egomi\] //' | tr '\n' ',')
[[ $stops == "stop third,third stopped,stop second,second stopped,stop first,first stopped," ]] ||
  fail "stop order '$stops', expected third, second, first, each stopped before the next is signalled"
grep -q '^\[third\] .*publishing egomi/state/ee' "$work/run1.out" || fail "child output is not on the terminal with a [unit] prefix"
grep -q 'publishing egomi/state/ee' "$work/run1/third.log" || fail "child output is not in LOG_DIR/third.log"

# ---- 2. start-up failure: never ready ------------------------------------------------------------------
rc=0
"${launch[@]}" --role slow --log-dir "$work/run2" --ready-timeout-s 1 --quiet >"$work/run2.out" 2>&1 || rc=$?
[[ $rc == 1 ]] || fail "a unit never ready: expected exit 1, got $rc"
grep -q 'error: slow not ready within 1.0 s' "$work/run2.out" || fail "the start-up failure does not name the unit: $(cat "$work/run2.out")"
grep -q 'last lines of .*slow.log' "$work/run2.out" || fail "the start-up failure does not print the unit's log"
# shellcheck disable=SC2046
alive $(launch_pids "$work/run2") && fail "processes left after a start-up failure"

# ---- 3. restart on failure, watchdog, exit 2 ------------------------------------------------------------------
rm -f "$work/events"
"${launch[@]}" --role solo --log-dir "$work/run3" >"$work/run3.out" 2>&1 &
launcher_pids+=($!); l3=$!
wait_up 20 "$work/run3" "$l3" || fail "role solo did not come up"
pid1=$(json_get "$work/run3" "u['solo']['pid']")
kill -KILL "$pid1"
wait_for 10 json_get "$work/run3" "u['solo']['restarts'] == 1 and u['solo']['state'] == 'ready' and u['solo']['pid'] != $pid1" ||
  fail "SIGKILLed child not restarted and ready again: $(cat "$work/run3/launch.json")"
grep -q 'solo exited (signal 9 (Killed)): restarting in 0.5 s (restart 1)' "$work/run3.out" || fail "no restart line for the SIGKILL"
pid2=$(json_get "$work/run3" "u['solo']['pid']")
kill -STOP "$pid2"
wait_for 10 json_get "$work/run3" "u['solo']['restarts'] == 2 and u['solo']['state'] == 'ready' and u['solo']['pid'] != $pid2" ||
  fail "SIGSTOPped child not killed by the watchdog and restarted: $(cat "$work/run3/launch.json")"
grep -q 'solo: watchdog timeout (no WATCHDOG=1 for 2.0 s): SIGABRT' "$work/run3.out" || fail "no watchdog line"
grep -q 'solo killed by the watchdog (signal 6 (Aborted))' "$work/run3.out" || fail "the watchdog kill was not SIGABRT"
touch "$work/fail-solo"
pid3=$(json_get "$work/run3" "u['solo']['pid']")
kill -KILL "$pid3"
rc=0
wait_for 15 bash -c "! kill -0 $l3 2>/dev/null" || fail "exit 2 of a restarted child did not stop the launcher"
wait "$l3" || rc=$?
[[ $rc == 2 ]] || fail "a child's exit 2 (bad configuration): expected the launcher's exit 2, got $rc"
grep -q 'error: solo exited with status 2 (bad command line or configuration): stopping everything' "$work/run3.out" ||
  fail "no message for the exit 2"
rm -f "$work/fail-solo"

# ---- 4. SIGINT: clean stop, nothing left --------------------------------------------------------------------
"${launch[@]}" --role chain --log-dir "$work/run4" --quiet >"$work/run4.out" 2>&1 &
launcher_pids+=($!); l4=$!
wait_up 20 "$work/run4" "$l4" || fail "role chain did not come up (SIGINT case)"
pids=$(launch_pids "$work/run4")
[[ $(wc -w <<<"$pids") == 3 ]] || fail "launch.json lists pids '$pids', expected 3"
kill -INT "$l4"
rc=0
wait_for 20 bash -c "! kill -0 $l4 2>/dev/null" || fail "SIGINT did not stop the launcher within 20 s"
wait "$l4" || rc=$?
[[ $rc == 0 ]] || { cat "$work/run4.out"; fail "SIGINT: expected exit 0, got $rc"; }
# shellcheck disable=SC2086
alive $pids && fail "processes left after SIGINT: $pids"
json_get "$work/run4" "j['phase'] == 'stopped' and all(x['state'] == 'stopped' for x in j['units'])" ||
  fail "launch.json does not show every unit stopped"
shm_after=$(fastdds_files)
[[ $shm_before == "$shm_after" ]] || fail "Fast DDS files left in /dev/shm: $(comm -13 <(echo "$shm_before") <(echo "$shm_after") | tr '\n' ' ')"

# ---- 5. a child that ignores SIGTERM: SIGKILL after TimeoutStopSec, said, exit 1; a second ---------
#         SIGINT kills at once
printf '#!/bin/sh\ntrap "" TERM\nexec sleep 120\n' > "$work/stubborn.sh"
chmod +x "$work/stubborn.sh"
stubborn() {  # NAME TIMEOUT_STOP
  printf '# test unit %s\n[Service]\nType=exec\nTimeoutStopSec=%s\nExecStart=%s\n' "$1" "$2" "$work/stubborn.sh" \
    > "$share/systemd/egomi_$1.service"
  printf 'egomi_%s.service\n' "$1" > "$share/roles/$1.role"
}
stubborn stubborn 1s
stubborn stubborn_long 60s
"${launch[@]}" --role stubborn --log-dir "$work/run5" >"$work/run5.out" 2>&1 &
launcher_pids+=($!); l5=$!
wait_up 20 "$work/run5" "$l5" || fail "role stubborn did not come up"
spid=$(json_get "$work/run5" "u['stubborn']['pid']")
kill -INT "$l5"
rc=0
wait_for 10 bash -c "! kill -0 $l5 2>/dev/null" || fail "a child ignoring SIGTERM was not killed after TimeoutStopSec=1s"
wait "$l5" || rc=$?
[[ $rc == 1 ]] || fail "an unclean stop (SIGKILL needed): expected exit 1, got $rc"
grep -q 'stubborn did not exit within its TimeoutStopSec: SIGKILL' "$work/run5.out" || fail "the SIGKILL after TimeoutStopSec was not said"
grep -q 'stubborn did not stop cleanly: signal 9' "$work/run5.out" || fail "the unclean stop was not reported"
alive "$spid" && fail "the stubborn child is still alive"

"${launch[@]}" --role stubborn_long --log-dir "$work/run6" >"$work/run6.out" 2>&1 &
launcher_pids+=($!); l6=$!
wait_up 20 "$work/run6" "$l6" || fail "role stubborn_long did not come up"
spid=$(json_get "$work/run6" "u['stubborn_long']['pid']")
kill -INT "$l6"
wait_for 5 grep -q 'stop stubborn_long' "$work/run6.out" || fail "no stop after the first SIGINT"
kill -INT "$l6"
rc=0
wait_for 5 bash -c "! kill -0 $l6 2>/dev/null" || fail "a second SIGINT did not kill everything at once (TimeoutStopSec=60s)"
wait "$l6" || rc=$?
[[ $rc == 1 ]] || fail "second SIGINT: expected exit 1 (killed), got $rc"
grep -q 'second signal: killing everything now (SIGKILL)' "$work/run6.out" || fail "the second SIGINT was not said"
alive "$spid" && fail "the child is still alive after the second SIGINT"

if ((failures > 0)); then echo "$failures check(s) failed"; exit 1; fi
echo "egomi_launch: order, JOB status, reverse stop, start-up failure, restart, watchdog, exit 2, SIGINT, SIGKILL after TimeoutStopSec, second SIGINT: ok"
