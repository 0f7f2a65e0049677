#!/usr/bin/env bash
# The policy server behind its wss:// front, across two network namespaces (robot 10.77.0.1,
# gpu 10.77.0.2): on gpu egomi_replay_server speaks plain ws on 127.0.0.1:8000 only, and
# Debian's nginx (config and TLS certificate from `./egomi security init`, foreground, logs in
# the test's folder) terminates TLS on 8443, checks `Authorization: Api-Key <key>` and proxies
# the websocket. From robot: egomi_policy_check over wss:// succeeds with the right key and CA
# and fails with a wrong key, without a key (nginx: 401), with an untrusted CA (certificate
# verify failed) and on the server's plain port (not reachable from another host); egomi_policy_gateway connects through the proxy (metadata on its
# log) and nginx logged the upgrades (101) and never the key.
# Usage: wss_netns_test.sh BIN_DIR SOURCE_DIR. Exit 77 (ctest: skipped) without root, nginx
# (Debian package nginx-light or nginx) or the tools.
set -euo pipefail
bin=$(cd "$1" && pwd)
SEC_SRC=$(cd "$2" && pwd)
source "$SEC_SRC/tests/integration/deploy_security/netns.bash"

nginx_exe=$(command -v nginx || echo /usr/sbin/nginx)
[[ -x $nginx_exe ]] || sec_skip "nginx missing (Debian package nginx-light)"
sec_require_tools
for exe in egomi_replay_server egomi_policy_check egomi_policy_gateway; do
  [[ -x $bin/$exe ]] || sec_fail "$bin/$exe not built"
done
SEC_WORK=$(mktemp -d /tmp/egomi-security-wss.XXXXXX)
sec_traps
sec_lease_domain

# 1. Credentials: the deployment's (server certificate for the gpu's address) and a stranger's CA.
sec_egomi_security init --out "$SEC_WORK/sec" --hosts robot,gpu --server-san IP:10.77.0.2,DNS:gpu --days 2 \
  >"$SEC_WORK/init.log" 2>&1 || sec_fail "security init"
sec_egomi_security init --out "$SEC_WORK/other" --hosts gpu --days 2 >"$SEC_WORK/init_other.log" 2>&1 ||
  sec_fail "security init (other CA)"
key=$(cat "$SEC_WORK/sec/gpu/api_key")
[[ $key =~ ^[0-9a-f]{64}$ ]] || sec_fail "api_key is not 32 random bytes in hex: '$key'"

# 2. Hosts; on gpu the replay server (loopback only) and nginx in front of it.
sec_bridge
sec_host robot 10.77.0.1
sec_host gpu 10.77.0.2
sec_start gpu replay_server.log "$bin/egomi_replay_server" --host 127.0.0.1 --port 8000
replay=$SEC_LAST_PID
prefix="$SEC_WORK/nginx"
mkdir -p "$prefix/logs" "$prefix/tmp"
sec_run gpu "$nginx_exe" -t -p "$prefix" -e "$prefix/logs/error.log" -c "$SEC_WORK/sec/gpu/nginx-policy.conf" \
  >"$SEC_WORK/nginx_check.log" 2>&1 || sec_fail "nginx -t rejects the generated config: $(cat "$SEC_WORK/nginx_check.log")"
sec_start gpu nginx.log "$nginx_exe" -p "$prefix" -e "$prefix/logs/error.log" \
  -c "$SEC_WORK/sec/gpu/nginx-policy.conf" -g 'daemon off;'
nginx=$SEC_LAST_PID
sec_wait_for 20 "nginx listening on 10.77.0.2:8443" sec_run gpu bash -c 'exec 3<>/dev/tcp/127.0.0.1/8443'
sec_wait_for 20 "the replay server on 127.0.0.1:8000" sec_run gpu bash -c 'exec 3<>/dev/tcp/127.0.0.1/8000'

# policy_check CONFIG_NAME API_KEY CA_FILE [URL]: its exit status, output in check_CONFIG_NAME.log.
policy_check() {
  local name=$1 api_key=$2 ca=$3 url=${4:-wss://10.77.0.2:8443}
  {
    echo "policy_gateway:"
    echo "  server:"
    echo "    url: \"$url\""
    [[ -n $api_key ]] && echo "    api_key: \"$api_key\""
    echo "    tls_ca_file: \"$ca\""
    echo "    connect_timeout_s: 5"
  } >"$SEC_WORK/$name.yaml"
  local rc=0
  sec_run robot timeout 60 "$bin/egomi_policy_check" --server "$url" --config "$SEC_WORK/$name.yaml" --n 3 \
    >"$SEC_WORK/check_$name.log" 2>&1 || rc=$?
  return "$rc"
}
expect_failure() {  # NAME REGEX_OF_THE_REASON ARGS...
  local name=$1 reason=$2 rc=0
  shift 2
  policy_check "$name" "$@" || rc=$?
  ((rc == 1)) || sec_fail "policy-check $name: exit $rc, expected 1: $(tail -n 5 "$SEC_WORK/check_$name.log")"
  grep -qiE "$reason" "$SEC_WORK/check_$name.log" ||
    sec_fail "policy-check $name: no /$reason/ in its output: $(tail -n 5 "$SEC_WORK/check_$name.log")"
  echo "ok: $name refused: $(grep -m1 -iE "$reason" "$SEC_WORK/check_$name.log" | cut -c1-160)"
}

# 3. The right key and CA pass; every other combination fails with its reason.
policy_check good "$key" "$SEC_WORK/sec/robot/tls_ca.pem" ||
  sec_fail "policy-check with the right key and CA: $(tail -n 5 "$SEC_WORK/check_good.log")"
echo "ok: policy-check over wss:// with the key: $(grep -m1 -i 'rtt\|p50' "$SEC_WORK/check_good.log" | cut -c1-160)"
# The client reports a refused upgrade as "handshake was declined" (it does not print the HTTP
# status); nginx's access log shows that each refusal was a 401 from the key check.
unauthorised() { grep -c '" 401 ' "$prefix/logs/access.log" || true; }
before=$(unauthorised)
expect_failure wrong_key 'handshake was declined' "0123456789abcdef0123456789abcdef" "$SEC_WORK/sec/robot/tls_ca.pem"
(($(unauthorised) == before + 1)) || sec_fail "nginx did not answer the wrong key with 401"
expect_failure no_key 'handshake was declined' "" "$SEC_WORK/sec/robot/tls_ca.pem"
(($(unauthorised) == before + 2)) || sec_fail "nginx did not answer the missing key with 401"
expect_failure untrusted_ca 'certificate verify failed|verify' "$key" "$SEC_WORK/other/gpu/tls_ca.pem"
expect_failure plain_port 'connect_failed|refused' "$key" "$SEC_WORK/sec/robot/tls_ca.pem" ws://10.77.0.2:8000

# 4. The gateway itself through the proxy: it connects and reads the server's metadata.
cat >"$SEC_WORK/gateway.yaml" <<EOF
common: {dds: {participant_profile: egomi.localhost}}
policy_gateway:
  robot: {wait_for_home: []}   # no drivers in this test
  server:
    url: "wss://10.77.0.2:8443"
    api_key: "$key"
    tls_ca_file: "$SEC_WORK/sec/robot/tls_ca.pem"
EOF
sec_start robot gateway.log "$bin/egomi_policy_gateway" --domain "$SEC_DOMAIN" --config "$SEC_WORK/gateway.yaml"
gateway=$SEC_LAST_PID
sec_wait_for 30 "the gateway's log shows the connection through the proxy" \
  grep -qiE 'connected.*wss://10.77.0.2:8443|metadata' "$SEC_WORK/gateway.log"
sec_alive "$gateway" || sec_fail "the gateway exited"
echo "ok: gateway: $(grep -m1 -iE 'connected|metadata' "$SEC_WORK/gateway.log" | cut -c1-200)"
rc=0
sec_stop "$gateway" 10 || rc=$?
((rc == 0)) || sec_fail "the gateway exited $rc on SIGTERM"

# 5. What nginx saw: upgrades for the keyed clients, 401 for the others.
access="$prefix/logs/access.log"
grep -q '" 101 ' "$access" || sec_fail "no websocket upgrade (101) in nginx's access log"
grep -q "$key" "$access" "$prefix/logs/error.log" && sec_fail "the API key appears in nginx's logs"
for pid in "$nginx" "$replay"; do
  sec_alive "$pid" || sec_fail "nginx or the replay server (pid $pid) died"
done
echo "PASSED: deploy_security_wss"
