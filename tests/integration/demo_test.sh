#!/usr/bin/env bash
# `./egomi demo` as a user runs it: two services over DDS, samples printed, clean stop, and
# nothing left in /dev/shm.
set -euo pipefail
root=$1
# The host-wide /dev/shm accounting lock of the test harness (tests/support/dds_harness.hpp).
exec 9>/tmp/egomi-dev-shm.lock
flock 9
before=$(ls /dev/shm | grep -E '^(fastrtps_|fast_datasharing)' | sort || true)
out=$(EGOMI_DOMAIN_ID=231 "$root/egomi" demo 3 2>&1)
echo "$out" | tail -5
grep -q '^\[state/ee\] seq=' <<<"$out" || { echo "no state/ee sample printed"; exit 1; }
grep -q '^\[health\] demo_source@' <<<"$out" || { echo "no health of demo_source printed"; exit 1; }
grep -q 'stopped cleanly' <<<"$out" || { echo "demo did not stop cleanly"; exit 1; }
after=$(ls /dev/shm | grep -E '^(fastrtps_|fast_datasharing)' | sort || true)
[[ "$before" == "$after" ]] || { echo "demo left files in /dev/shm"; comm -13 <(echo "$before") <(echo "$after"); exit 1; }
