#!/usr/bin/env bash
# `./egomi demo` as a user runs it: the whole robot in simulation, one episode, the summary,
# report.html and summary.json; exit 0 only when every threshold was met; afterwards no
# process of the run is left and nothing of it in /dev/shm.
set -euo pipefail
root=$1
# The host-wide /dev/shm accounting lock of the test harness (tests/support/dds_harness.hpp).
exec 9>/tmp/egomi-dev-shm.lock
flock 9
# One simulated robot per host (fixed CAN groups, ports, pty links): the same lock as every
# test that starts the sim role.
exec 8>/tmp/egomi-sim-robot.lock
flock 8
shm_files() { ls /dev/shm | grep -E '^(fastrtps_|fast_datasharing|egomi-sim-)' | sort || true; }
before=$(shm_files)
rc=0
# The test's runs go to a folder of its own, so a user's build/demo/latest stays as it was.
runs=$(mktemp -d /tmp/egomi-demo-test.XXXXXX)
trap 'rm -rf "$runs"' EXIT
out=$(EGOMI_DOMAIN_ID=231 EGOMI_DEMO_RUNS_DIR="$runs" "$root/egomi" demo --duration-s 8 2>&1) || rc=$?
echo "$out" | tail -45
report=$(sed -n 's/^report: //p' <<<"$out" | tail -n 1)
[[ -n $report && -f $report ]] || { echo "no report.html written"; exit 1; }
run_dir=$(dirname "$report")
[[ "$(readlink "$runs/latest")" == "$run_dir" ]] || { echo "$runs/latest does not point at the run ($run_dir)"; exit 1; }
grep -q '<svg' "$report" || { echo "report.html has no plots"; exit 1; }
grep -q '"passed": true' "$run_dir/summary.json" || { echo "summary.json does not say passed (exit $rc)"; exit 1; }
((rc == 0)) || { echo "./egomi demo exited $rc"; exit 1; }
grep -q 'result: PASS' <<<"$out" || { echo "no PASS line in the summary"; exit 1; }
grep -q 'stopped cleanly' <<<"$out" || { echo "the stack did not stop cleanly"; exit 1; }
for check in 'hand position error p95 (vs target)' 'IK saturation, body solver' 'inference latency p99' \
             'control jitter p99' 'dropped messages'; do
  grep -qF "$check" <<<"$out" || { echo "summary lacks '$check'"; exit 1; }
done
# Every process the launcher started is gone.
left=$(sed -n 's/.*"pid": \([0-9][0-9]*\).*/\1/p' "$run_dir/logs/launch.json" | while read -r pid; do
  ((pid > 0)) && kill -0 "$pid" 2>/dev/null && echo "$pid"; done || true)
[[ -z $left ]] || { echo "processes left running: $left"; exit 1; }
after=$(shm_files)
[[ "$before" == "$after" ]] || { echo "demo left files in /dev/shm"; comm -13 <(echo "$before") <(echo "$after"); exit 1; }
exit 0
