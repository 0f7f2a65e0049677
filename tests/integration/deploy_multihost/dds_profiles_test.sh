#!/usr/bin/env bash
# `./egomi dds-profiles` (deploy/dds/commands.bash) without root or namespaces: bad arguments
# exit 2 with a message naming the problem, file problems exit 1, --help exits 0; a good
# command line writes the shipped profiles plus egomi.ds.client / egomi.ds.super_client
# (the servers' GUID prefixes and addresses) and egomi.peers; and Fast DDS accepts the file:
# a participant of each generated profile starts (addresses on 127.0.0.1 only, so nothing
# leaves the host).
# Usage: dds_profiles_test.sh BIN_DIR SOURCE_DIR
set -euo pipefail
bin_dir=$(cd "$1" && pwd)
src_dir=$(cd "$2" && pwd)
# shellcheck source=../../support/shell_helpers.bash
source "$src_dir/tests/support/shell_helpers.bash"
work=$(mktemp -d /tmp/egomi-dds-profiles-test.XXXXXX)
declare -a pids=()
cleanup() {
  local pid
  for pid in "${pids[@]}"; do kill -TERM "$pid" 2>/dev/null || true; done
  for pid in "${pids[@]}"; do
    for _ in $(seq 1 50); do kill -0 "$pid" 2>/dev/null || break; sleep 0.2; done
    kill -KILL "$pid" 2>/dev/null || true
    { wait "$pid"; } 2>/dev/null || true
  done
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "FAILED: $*"; exit 1; }
[[ -x $bin_dir/egomi_test_peer ]] || fail "$bin_dir/egomi_test_peer not built"

# The verb as an operator runs it; output in $work/out, status in $rc.
generate() {  # ARGS...
  rc=0
  "$src_dir/egomi" dds-profiles "$@" >"$work/out" 2>&1 || rc=$?
}
expect() {  # STATUS MESSAGE ARGS...
  local status=$1 message=$2; shift 2
  generate "$@"
  ((rc == status)) || fail "dds-profiles $* exited $rc, expected $status: $(cat "$work/out")"
  grep -qF -- "$message" "$work/out" || fail "dds-profiles $* did not say '$message': $(cat "$work/out")"
}

out="$work/site.xml"
expect 0 "--discovery-servers IP:PORT" --help
expect 2 "--out FILE is required" --static-peers 127.0.0.1
expect 2 "give --discovery-servers and/or --static-peers" --out "$out"
expect 2 "unknown argument '--bogus'" --bogus
expect 2 "'10.0.0.1' is not IP:PORT" --discovery-servers 10.0.0.1 --out "$out"
expect 2 "'10.0.0.256' is not an IPv4 address" --discovery-servers 10.0.0.256:11811 --out "$out"
expect 2 "port '65536' is not in 1..65535" --discovery-servers 10.0.0.1:65536 --out "$out"
expect 2 "'10.0.0.1:1' is listed twice" --discovery-servers 10.0.0.1:1,10.0.0.1:1 --out "$out"
expect 2 "static peer 'host.local' is not an IPv4 address" --static-peers 10.0.0.1,host.local --out "$out"
expect 1 "directory $work/missing does not exist" --static-peers 10.0.0.1 --out "$work/missing/site.xml"
[[ ! -e $out ]] || fail "a refused command line wrote $out"
echo "bad arguments: exit 2 with the reason; a missing directory: exit 1; nothing written: ok"

expect 0 "wrote $out" --discovery-servers 127.0.0.1:17811,127.0.0.1:17812 --static-peers 127.0.0.1 --out "$out"
/usr/bin/python3 - "$out" <<'EOF' || fail "the generated file is not what the options asked for"
import sys, xml.etree.ElementTree as E
ns = {"d": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
root = E.parse(sys.argv[1]).getroot()
names = [p.get("profile_name") for p in root.iterfind(".//d:participant", ns)]
for want in ("egomi.localhost", "egomi.lan", "egomi.ds.client", "egomi.ds.super_client", "egomi.peers"):
    assert want in names, f"profile {want} missing: {names}"
def profile(name):
    return next(p for p in root.iterfind(".//d:participant", ns) if p.get("profile_name") == name)
for name, kind in (("egomi.ds.client", "CLIENT"), ("egomi.ds.super_client", "SUPER_CLIENT")):
    p = profile(name)
    assert p.find(".//d:discoveryProtocol", ns).text == kind
    servers = [(s.get("prefix"), s.find(".//d:address", ns).text, s.find(".//d:port", ns).text)
               for s in p.iterfind(".//d:RemoteServer", ns)]
    assert servers == [("44.53.00.5f.45.50.52.4f.53.49.4d.41", "127.0.0.1", "17811"),
                       ("44.53.01.5f.45.50.52.4f.53.49.4d.41", "127.0.0.1", "17812")], servers
    assert p.find(".//d:metatrafficUnicastLocatorList", ns) is not None
peers = profile("egomi.peers")
assert [a.text for a in peers.iterfind(".//d:initialPeersList//d:address", ns)] == ["127.0.0.1"]
assert peers.find(".//d:metatrafficMulticastLocatorList", ns) is None
EOF
generate --static-peers 127.0.0.1 --out "$work/again.xml" --base "$out"
((rc == 1)) || fail "extending a file that already holds generated profiles exited $rc, expected 1"
echo "generated: shipped profiles + egomi.ds.client, egomi.ds.super_client (servers 0 and 1 with their prefixes), egomi.peers: ok"

# Fast DDS takes each generated profile: a participant starts (its reader is up).
egomi_lease_domain domain || fail "no free DDS domain id in 100..200"
for profile in egomi.ds.client egomi.ds.super_client egomi.peers; do
  "$bin_dir/egomi_test_peer" --domain "$domain" --log-level warn --dds-profiles "$out" \
    --dds-profile "$profile" --check EeState --topic profiles_test >"$work/$profile.log" 2>&1 &
  pids+=($!)
  for _ in $(seq 1 100); do
    grep -q '^checking ' "$work/$profile.log" && break
    kill -0 "${pids[-1]}" 2>/dev/null || fail "a participant with $profile exited: $(cat "$work/$profile.log")"
    sleep 0.1
  done
  grep -q '^checking ' "$work/$profile.log" || fail "a participant with $profile did not start within 10 s"
done
echo "Fast DDS accepts every generated profile (a participant of each started): ok"
echo "dds-profiles test passed"
