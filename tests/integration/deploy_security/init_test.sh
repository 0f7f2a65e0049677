#!/usr/bin/env bash
# `./egomi security init` and `verify` as an operator uses them: the files of every host, their
# modes (keys 0600), the certificate chain and S/MIME signatures (openssl), the subject and
# validity of each permissions file, least privilege by role (robot may write joint commands
# and not cameras, rig the reverse, gpu neither), the egomi.secure profile in a copy of the
# shipped profiles file, the server certificate's SAN, re-issuing under the same CAs (--ca),
# and bad input: a specific error and exit 1, never a half-written key set. Then Fast DDS reads
# the files: a participant of the granted domain starts, one of another domain is refused, and
# expired permissions or an expired certificate stop it.
# Usage: init_test.sh BIN_DIR SOURCE_DIR (the DDS part runs in a private network namespace).
set -euo pipefail
bin=$(cd "$1" && pwd)
SEC_SRC=$(cd "$2" && pwd)
source "$SEC_SRC/tests/integration/deploy_security/netns.bash"
command -v openssl >/dev/null || sec_skip "openssl missing (Debian package openssl)"
SEC_WORK=$(mktemp -d /tmp/egomi-security-init.XXXXXX)
sec_traps
out="$SEC_WORK/sec"

sec_egomi_security init --out "$out" --hosts robot,gpu,rig,laptop:operator --days 10 --domain-id 7 \
  --server-san IP:10.77.0.2,DNS:gpu >"$SEC_WORK/init.log" 2>&1 || sec_fail "init"

# 1. Files and modes.
for host in robot gpu rig laptop; do
  for f in identity_ca.pem permissions_ca.pem tls_ca.pem governance.p7s cert.pem key.pem permissions.xml \
           permissions.p7s egomi_profiles.xml; do
    [[ -s $out/$host/$f ]] || sec_fail "$host/$f missing"
  done
  [[ $(stat -c %a "$out/$host/key.pem") == 600 ]] || sec_fail "$host/key.pem is not 0600"
  [[ $(stat -c %a "$out/$host/cert.pem") == 644 ]] || sec_fail "$host/cert.pem is not 0644"
  sec_egomi_security verify "$out/$host" >"$SEC_WORK/verify_$host.log" 2>&1 ||
    sec_fail "verify $host: $(cat "$SEC_WORK/verify_$host.log")"
done
for f in "$out"/ca/*.key "$out/gpu/server_key.pem" "$out/gpu/api_key" "$out/gpu/nginx-policy.conf"; do
  [[ $(stat -c %a "$f") == 600 ]] || sec_fail "$f is not 0600"
done
[[ ! -e $out/robot/server_key.pem ]] || sec_fail "the TLS server key went to robot too"
echo "ok: files of 4 hosts, keys 0600, verify passes"

# 2. What the files say.
openssl x509 -in "$out/robot/cert.pem" -noout -subject -nameopt RFC2253 | grep -qx 'subject=CN=egomi-robot,O=EgoMI' ||
  sec_fail "robot's certificate subject"
openssl x509 -in "$out/robot/cert.pem" -noout -text | grep -q 'ASN1 OID: prime256v1' || sec_fail "robot's key is not P-256"
openssl x509 -in "$out/ca/identity_ca.pem" -noout -text | grep -q 'CA:TRUE' || sec_fail "identity CA is not a CA"
openssl x509 -in "$out/gpu/server_cert.pem" -noout -ext subjectAltName | grep -q 'IP Address:10.77.0.2, DNS:gpu' ||
  sec_fail "server certificate SAN"
openssl verify -CAfile "$out/ca/identity_ca.pem" "$out/gpu/server_cert.pem" >/dev/null 2>&1 &&
  sec_fail "the TLS server certificate verifies against the DDS identity CA (they must be separate)"
/usr/bin/python3 - "$out" <<'EOF' || sec_fail "XML content (above)"
import sys, xml.etree.ElementTree as ET
out = sys.argv[1]
def topics(host, kind):
    root = ET.parse(f"{out}/{host}/permissions.xml").getroot()
    return {t.text for t in root.iter("topic") if t in list(root.find(f".//{kind}/topics"))}
def need(cond, what):
    if not cond:
        sys.exit(f"FAILED: {what}")
g = ET.parse(f"{out}/governance.xml").getroot()
rule = g.find(".//domain_rule")
need(rule.find("allow_unauthenticated_participants").text == "false", "governance allows unauthenticated")
need(rule.find("enable_join_access_control").text == "true", "no join access control")
need(rule.find("discovery_protection_kind").text == "ENCRYPT", "discovery not protected")
need(rule.find("liveliness_protection_kind").text == "ENCRYPT", "liveliness not protected")
need(rule.find("rtps_protection_kind").text == "SIGN", "RTPS messages not signed (SIGN: docs/security.md)")
need([i.text for i in rule.iter("id")] == ["7"], "governance domains != [7]")
egomi = [r for r in rule.iter("topic_rule") if r.find("topic_expression").text == "egomi/*"]
need(len(egomi) == 1, "no egomi/* topic rule")
for k in ("enable_read_access_control", "enable_write_access_control"):
    need(egomi[0].find(k).text == "true", k)
need(egomi[0].find("data_protection_kind").text == "ENCRYPT", "egomi/* data not encrypted")
need(egomi[0].find("metadata_protection_kind").text == "ENCRYPT", "egomi/* metadata not encrypted")
p = ET.parse(f"{out}/robot/permissions.xml").getroot()
need(p.find(".//subject_name").text == "CN=egomi-robot,O=EgoMI", "robot's subject_name")
need(p.find(".//default").text == "DENY", "default is not DENY")
need(p.find(".//not_after").text > p.find(".//not_before").text, "validity")
robot_pub, rig_pub, gpu_pub = topics("robot", "publish"), topics("rig", "publish"), topics("gpu", "publish")
need("egomi/joints/*/command" in robot_pub and "egomi/camera/*" not in robot_pub, "robot's publish set")
need("egomi/camera/*" in rig_pub and "egomi/joints/*/command" not in rig_pub, "rig's publish set")
need("egomi/target/ee" in gpu_pub and not any("joints" in t or "camera" in t for t in gpu_pub), "gpu's publish set")
need("egomi/camera/*" in topics("gpu", "subscribe"), "gpu cannot read cameras")
need("egomi/policy/prompt" in topics("laptop", "publish"), "operator cannot prompt")
prof = ET.parse(f"{out}/robot/egomi_profiles.xml").getroot()
ns = {"f": "http://www.eprosima.com/XMLSchemas/fastRTPS_Profiles"}
names = [q.get("profile_name") for q in prof.iterfind(".//f:participant", ns)]
need({"egomi.localhost", "egomi.lan", "egomi.secure"} <= set(names), f"profiles: {names}")
sec = [q for q in prof.iterfind(".//f:participant", ns) if q.get("profile_name") == "egomi.secure"][0]
props = {q.find("f:name", ns).text: q.find("f:value", ns).text for q in sec.iterfind(".//f:property", ns)}
transports = [t.text for t in sec.iterfind("f:rtps/f:userTransports/f:transport_id", ns)]
need(transports == ["egomi.udp"], f"egomi.secure's transports are UDP only, no shared memory: {transports}")
need(sec.find("f:rtps/f:useBuiltinTransports", ns).text == "false", "egomi.secure adds no builtin transport")
need(props["dds.sec.auth.plugin"] == "builtin.PKI-DH", "auth plugin")
need(props["dds.sec.access.plugin"] == "builtin.Access-Permissions", "access plugin")
need(props["dds.sec.crypto.plugin"] == "builtin.AES-GCM-GMAC", "crypto plugin")
need(props["dds.sec.auth.builtin.PKI-DH.private_key"] == f"file://{out}/robot/key.pem", "key path")
EOF
echo "ok: governance, permissions by role, profiles, certificates"

# 3. Deploy paths and rotation: --deploy-dir goes into the profiles; --ca re-issues host
#    identities under the old CAs (the old trust anchors stay valid on every host).
sec_egomi_security init --out "$SEC_WORK/rotated" --hosts robot --ca "$out" --deploy-dir /etc/egomi/security \
  >"$SEC_WORK/rotate.log" 2>&1 || sec_fail "init --ca: $(cat "$SEC_WORK/rotate.log")"
openssl verify -CAfile "$out/ca/identity_ca.pem" "$SEC_WORK/rotated/robot/cert.pem" >/dev/null ||
  sec_fail "a re-issued certificate does not verify against the original identity CA"
cmp -s "$out/robot/cert.pem" "$SEC_WORK/rotated/robot/cert.pem" && sec_fail "--ca did not issue a new certificate"
grep -q 'file:///etc/egomi/security/key.pem' "$SEC_WORK/rotated/robot/egomi_profiles.xml" ||
  sec_fail "--deploy-dir is not in the profiles"
echo "ok: --ca re-issues under the same CAs, --deploy-dir names the host's paths"

# 4. Bad input: exit 1 and a message naming the problem.
bad() {  # REGEX ARGS...
  local regex=$1 rc=0
  shift
  sec_egomi_security "$@" >"$SEC_WORK/bad.log" 2>&1 || rc=$?
  ((rc == 1)) || sec_fail "'$*': exit $rc, expected 1"
  grep -qE -e "$regex" "$SEC_WORK/bad.log" || sec_fail "'$*': no /$regex/ in: $(cat "$SEC_WORK/bad.log")"
}
bad 'unknown role .kitchen.' init --out "$SEC_WORK/b1" --hosts robot,kitchen
bad 'exists and is not empty' init --out "$out" --hosts robot
bad '--days must be' init --out "$SEC_WORK/b2" --hosts robot --days 0
bad '--domain-id must be' init --out "$SEC_WORK/b3" --hosts robot --domain-id 300
bad 'host name .Robot_1.' init --out "$SEC_WORK/b4" --hosts Robot_1
bad 'listed twice' init --out "$SEC_WORK/b5" --hosts robot,robot
bad '--server-san' init --out "$SEC_WORK/b6" --hosts gpu --server-san 'IP:1.2.3.4;rm'
bad '--api-key' init --out "$SEC_WORK/b7" --hosts gpu --api-key short
bad 'unknown subcommand' frobnicate
mkdir "$SEC_WORK/empty"
bad 'is not a directory' verify "$SEC_WORK/b1"
bad 'empty/identity_ca.pem missing' verify "$SEC_WORK/empty"
for d in b1 b2 b3 b4 b5 b6 b7; do [[ ! -e $SEC_WORK/$d/ca ]] || sec_fail "a refused init ($d) wrote files"; done
cp -r "$out/robot" "$SEC_WORK/tampered"
sed -i 's|egomi/joints/\*/state|egomi/*|' "$SEC_WORK/tampered/permissions.p7s"
bad 'permissions signed by permissions_ca.pem: Verification failure|check\(s\) failed' verify "$SEC_WORK/tampered"
echo "ok: bad input refused with a reason; a tampered permissions file fails verify"

# 5. Fast DDS reads them (private network namespace, private /dev/shm: nothing leaves).
if [[ $(id -u) -eq 0 && -x $bin/egomi_topic ]] && command -v unshare >/dev/null; then
  dds() {  # DOMAIN TOPIC: egomi_topic on the robot's files for 1 s; prints its exit status
    unshare -n -m --propagation private sh -c 'mount -t tmpfs egomi-test-shm /dev/shm && ip link set lo up &&
      EGOMI_DDS_PROFILES="$1" exec timeout -s INT 10 "$2" --domain "$3" --dds-profile egomi.secure echo "$4" --duration-s 1' \
      dds "$out/robot/egomi_profiles.xml" "$bin/egomi_topic" "$1" "$2" >"$SEC_WORK/dds_$1.log" 2>&1 && echo 0 || echo $?
  }
  [[ $(dds 7 health) == 0 ]] || sec_fail "a participant on the granted domain 7: $(tail -n 3 "$SEC_WORK/dds_7.log")"
  [[ $(dds 8 health) == 1 ]] || sec_fail "a participant on domain 8 (not granted) was not refused: $(tail -n 3 "$SEC_WORK/dds_8.log")"
  grep -q 'could not create' "$SEC_WORK/dds_8.log" || sec_fail "domain 8: no 'could not create' error"
  [[ $(dds 7 camera/head) == 1 ]] || sec_fail "the robot identity may read camera/head: $(tail -n 3 "$SEC_WORK/dds_7.log")"
  grep -q "could not create a reader on 'egomi/camera/head'" "$SEC_WORK/dds_7.log" ||
    sec_fail "robot reading camera/head: no 'could not create a reader' error: $(tail -n 3 "$SEC_WORK/dds_7.log")"
  echo "ok: Fast DDS starts egomi.secure on domain 7, refuses domain 8 and a reader outside the role"

  # 6. Expiry is enforced: permissions re-signed with a validity in the past, then a certificate
  #    issued (openssl ca, which takes explicit dates) for 2020 only. Both stop the participant.
  expired="$SEC_WORK/expired"
  cp -r "$out/robot" "$expired"
  sed -i "s|$out/robot|$expired|g" "$expired/egomi_profiles.xml"
  sed -i -e 's|<not_before>.*</not_before>|<not_before>2020-01-01T00:00:00</not_before>|' \
    -e 's|<not_after>.*</not_after>|<not_after>2021-01-01T00:00:00</not_after>|' "$expired/permissions.xml"
  openssl smime -sign -text -in "$expired/permissions.xml" -out "$expired/permissions.p7s" \
    -signer "$out/ca/permissions_ca.pem" -inkey "$out/ca/permissions_ca.key"
  expired_dds() {  # WHAT
    local rc
    unshare -n -m --propagation private sh -c 'mount -t tmpfs egomi-test-shm /dev/shm && ip link set lo up &&
      EGOMI_DDS_PROFILES="$1" exec timeout -s INT 10 "$2" --domain 7 --dds-profile egomi.secure echo health --duration-s 1' \
      dds "$expired/egomi_profiles.xml" "$bin/egomi_topic" >"$SEC_WORK/expired.log" 2>&1 && rc=0 || rc=$?
    ((rc == 1)) || sec_fail "$1: exit $rc, expected 1"
    grep -q 'could not create the DDS participant' "$SEC_WORK/expired.log" || sec_fail "$1: no participant error"
  }
  expired_dds "expired permissions"
  cp "$out/robot/permissions.p7s" "$expired/permissions.p7s"
  ca_db="$SEC_WORK/ca_db"
  mkdir "$ca_db" && touch "$ca_db/index.txt" && echo 01 >"$ca_db/serial"
  printf '[ca]\ndefault_ca=c\n[c]\ndatabase=%s/index.txt\nnew_certs_dir=%s\nserial=%s/serial\ndefault_md=sha256\npolicy=p\n[p]\norganizationName=optional\ncommonName=supplied\n' \
    "$ca_db" "$ca_db" "$ca_db" >"$ca_db/ca.cnf"
  openssl req -new -key "$expired/key.pem" -subj "/O=EgoMI/CN=egomi-robot" -out "$ca_db/csr.pem"
  openssl ca -batch -config "$ca_db/ca.cnf" -cert "$out/ca/identity_ca.pem" -keyfile "$out/ca/identity_ca.key" \
    -in "$ca_db/csr.pem" -out "$expired/cert.pem" -startdate 20200101000000Z -enddate 20210101000000Z -notext \
    >"$ca_db/ca.log" 2>&1 || sec_fail "openssl ca: $(cat "$ca_db/ca.log")"
  expired_dds "an expired certificate"
  bad 'check\(s\) failed' verify "$expired"
  echo "ok: expired permissions and an expired certificate stop the participant; verify flags them"
else
  echo "note: Fast DDS part skipped (needs root, unshare and $bin/egomi_topic)"
fi
echo "PASSED: deploy_security_init"
