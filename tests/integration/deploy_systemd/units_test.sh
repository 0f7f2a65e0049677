#!/usr/bin/env bash
# The systemd units and `./egomi install-systemd`, without booting anything:
#   1. every unit in deploy/systemd has the directives docs/deploy.md promises, and the roles
#      name only existing units (sim = robot + gpu + rig + the replay server + the simulators);
#   2. install-systemd --dry-run changes nothing; a real install into a scratch root writes the
#      units, the egomi system user, the configs and the enable links, and a second run keeps
#      the operator's configs;
#   3. every installed config passes its executable's --check-config, as the unit runs it;
#   4. `systemd-analyze verify` on every installed unit prints nothing (no warning at all).
# Usage: units_test.sh BUILD_DIR SOURCE_DIR
set -euo pipefail
build_dir=$(cd "$1" && pwd)
src_dir=$(cd "$2" && pwd)
units_dir="$src_dir/deploy/systemd"
roles_dir="$src_dir/deploy/roles"
work=$(mktemp -d /tmp/egomi-units-test.XXXXXX)
trap 'rm -rf "$work"' EXIT
failures=0
fail() { echo "FAILED: $*"; failures=$((failures + 1)); }
has() { grep -qxF -- "$2" "$1"; }   # FILE LINE: the unit has exactly this line

# ---- 1. the unit files -----------------------------------------------------------------------
for f in "$units_dir"/*.service; do
  u=$(basename "$f")
  for line in "Restart=on-failure" "User=egomi" "Group=egomi" "PartOf=egomi.target" \
              "WantedBy=egomi.target" "Wants=network-online.target" "ProtectSystem=strict" \
              "NoNewPrivileges=yes" "StateDirectory=egomi" "RestartPreventExitStatus=2"; do
    has "$f" "$line" || fail "$u lacks '$line'"
  done
  grep -q '^After=network-online.target' "$f" || fail "$u is not ordered After=network-online.target"
  grep -q '^RestartSec=' "$f" || fail "$u has no RestartSec="
  if [[ $u == egomi_replay_server.service ]]; then
    has "$f" "Type=exec" || fail "$u (no sd_notify) must be Type=exec"
    continue
  fi
  for line in "Type=notify" "ExecStartPre=-/usr/bin/fastdds shm clean" "LimitMEMLOCK=infinity" \
              "EnvironmentFile=-/etc/egomi/egomi.env"; do
    has "$f" "$line" || fail "$u lacks '$line'"
  done
  grep -q '^WatchdogSec=[0-9]\+s$' "$f" || fail "$u has no WatchdogSec=Ns"
  grep -q '^Environment=EGOMI_CONFIG=/etc/egomi/[a-z_]*\.yaml$' "$f" || fail "$u has no Environment=EGOMI_CONFIG=/etc/egomi/X.yaml"
  grep -q '^ExecStart=@BINDIR@/egomi_[a-z_]* --config ${EGOMI_CONFIG}' "$f" || fail "$u does not start @BINDIR@/egomi_* --config \${EGOMI_CONFIG}"
done
for u in egomi_arm_driver egomi_neck_driver; do   # SCHED_FIFO control threads
  for line in "AmbientCapabilities=CAP_SYS_NICE" "LimitRTPRIO=95"; do
    has "$units_dir/$u.service" "$line" || fail "$u.service lacks '$line' (SCHED_FIFO control thread)"
  done
  grep -q '^RestrictAddressFamilies=.*AF_CAN' "$units_dir/$u.service" || fail "$u.service does not allow AF_CAN"
done
has "$units_dir/egomi_gripper_driver@.service" "SupplementaryGroups=dialout" || fail "gripper driver lacks dialout"
after_ik=$(sed -n 's/^After=//p' "$units_dir/egomi_ik_svc.service")
for d in egomi_arm_driver.service egomi_neck_driver.service egomi_gripper_driver@left.service egomi_gripper_driver@right.service; do
  [[ " $after_ik " == *" $d "* ]] || fail "egomi_ik_svc.service is not ordered after $d"
done
grep -q '^After=.* egomi_ik_svc.service' "$units_dir/egomi_policy_gateway.service" || fail "the gateway is not ordered after ik_svc"

role_units() { sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' "$roles_dir/$1.role"; }
for r in "$roles_dir"/*.role; do
  role=$(basename "$r" .role)
  while read -r u; do
    t=$u; [[ $u == *@*.service ]] && t="${u%%@*}@.service"
    [[ -f $units_dir/$t ]] || fail "role $role names $u, but deploy/systemd/$t does not exist"
  done < <(role_units "$role")
done
simulators="egomi_motor_sim@torso.service egomi_motor_sim@arm_left.service egomi_motor_sim@arm_right.service
egomi_motor_sim@neck.service egomi_gripper_sim@left.service egomi_gripper_sim@right.service"
expected_sim=$( (role_units robot; role_units gpu; role_units rig; echo egomi_replay_server.service; tr ' ' '\n' <<<"$simulators") | sort)
[[ $(role_units sim | sort) == "$expected_sim" ]] || fail "role sim is not robot + gpu + rig + the replay server + the simulators"
for f in "$units_dir"/*.service; do
  u=$(basename "$f")
  if [[ $u == *@.service ]]; then
    cat "$roles_dir"/*.role | grep -qE "^${u%@.service}@[a-z_]+\.service\$" || fail "$u is in no role (no instance)"
  else
    grep -qxF "$u" "$roles_dir"/*.role || fail "$u is in no role"
  fi
done

# ---- 2. install-systemd ------------------------------------------------------------------------
root="$work/root"
mkdir -p "$root/opt/egomi"
cmake --install "$build_dir" --prefix "$root/opt/egomi" >/dev/null
before=$(cd "$root" && find . | sort)
"$src_dir/egomi" install-systemd --role sim --root "$root" --prefix /opt/egomi --dry-run 2>"$work/dry.log" ||
  { cat "$work/dry.log"; fail "install-systemd --dry-run failed"; }
[[ $(cd "$root" && find . | sort) == "$before" ]] || fail "install-systemd --dry-run changed files"
grep -q 'dry run' "$work/dry.log" || fail "install-systemd --dry-run printed no plan"
if "$src_dir/egomi" install-systemd --role nope --root "$root" --prefix /opt/egomi 2>"$work/bad.log"; then
  fail "install-systemd accepted an unknown role"
fi
grep -q "unknown role 'nope' (roles: " "$work/bad.log" || fail "unknown role error does not list the roles: $(cat "$work/bad.log")"
for role in sim demo; do
  "$src_dir/egomi" install-systemd --role "$role" --root "$root" --prefix /opt/egomi 2>"$work/install-$role.log" ||
    { cat "$work/install-$role.log"; fail "install-systemd --role $role failed"; }
done
grep -q '^egomi:x:[0-9]*:[0-9]*:.*:/var/lib/egomi:/usr/sbin/nologin$' "$root/etc/passwd" || fail "no egomi system user in $root/etc/passwd"
uid=$(awk -F: '$1 == "egomi" {print $3}' "$root/etc/passwd")
[[ -n $uid ]] && ((uid < 1000)) || fail "egomi uid '$uid' is not a system uid"
grep -q '^dialout:.*egomi' "$root/etc/group" || fail "egomi is not in group dialout"
sysd="$root/etc/systemd/system"
[[ -L $sysd/multi-user.target.wants/egomi.target ]] || fail "egomi.target is not enabled"
while read -r u; do
  [[ -L $sysd/egomi.target.wants/$u ]] || fail "$u is not wanted by egomi.target"
done < <(role_units sim; role_units demo)
grep -q '^ExecStart=/opt/egomi/bin/egomi_ik_svc --config ${EGOMI_CONFIG}$' "$sysd/egomi_ik_svc.service" || fail "@BINDIR@ not replaced in egomi_ik_svc.service"
cmp -s "$src_dir/deploy/config/arm_driver.yaml" "$root/etc/egomi/arm_driver.yaml" || fail "arm_driver.yaml not installed as shipped"
grep -qx 'gripper_left: {}' "$root/etc/egomi/gripper_driver.yaml" || fail "gripper_driver.yaml skeleton lacks gripper_left"
echo "# operator's edit" >> "$root/etc/egomi/ik_svc.yaml"
"$src_dir/egomi" install-systemd --role robot --root "$root" --prefix /opt/egomi 2>"$work/again.log" || fail "second install failed"
grep -q "operator's edit" "$root/etc/egomi/ik_svc.yaml" || fail "a second install overwrote /etc/egomi/ik_svc.yaml"

# ---- 3. --check-config of every installed config, with the unit's own arguments ----------------------
installed_units=$( (role_units sim; role_units demo) | sort -u)
while read -r u; do
  t=$u instance=""
  if [[ $u == *@*.service ]]; then t="${u%%@*}@.service"; instance=${u#*@}; instance=${instance%.service}; fi
  [[ $t == egomi_replay_server.service ]] && continue
  cfg=$(sed -n 's/^Environment=EGOMI_CONFIG=//p' "$sysd/$t")
  cmd=$(sed -n 's/^ExecStart=//p' "$sysd/$t" | sed -e "s|/opt/egomi/|$root/opt/egomi/|" \
        -e "s|\${EGOMI_CONFIG}|$root$cfg|" -e "s|%i|$instance|g")
  # shellcheck disable=SC2086
  out=$($cmd --check-config 2>&1) || fail "$u: its installed config fails --check-config: $out"
done <<<"$installed_units"

# ---- 4. systemd-analyze verify, against the installed executables ------------------------------
vdir="$work/verify"
mkdir -p "$vdir"
for f in "$sysd"/*.service "$sysd"/egomi.target; do
  sed "s|/opt/egomi/bin/|$root/opt/egomi/bin/|" "$f" > "$vdir/$(basename "$f")"
done
paths=()
while read -r u; do paths+=("$vdir/$u"); done <<<"$installed_units"
paths+=("$vdir/egomi.target")
out=$(SYSTEMD_LOG_LEVEL=notice systemd-analyze verify --man=no "${paths[@]}" 2>&1) || fail "systemd-analyze verify failed"
[[ -z $out ]] || fail "systemd-analyze verify printed warnings:
$out"

if ((failures > 0)); then echo "$failures check(s) failed"; exit 1; fi
echo "units, roles, install-systemd, --check-config and systemd-analyze verify: ok"
