# deploy: `./egomi install-systemd --role NAME [--prefix P] [--root DIR] [--dry-run]`.
# Installs one host role's systemd units (deploy/roles/NAME.role lists them, deploy/systemd/
# holds them), the `egomi` system user and the config files, and enables egomi.target.
# Also `./egomi up` (a role's units in the foreground, egomi_launch) and `./egomi status` (the
# health table, egomi_status), and the verbs of security/ and dds/, at the end of this file.
# Sourced by ./egomi (see docs/egomi-cli.md); docs/deploy.md explains the units.

deploy_systemd_usage() {
  echo "usage: ./egomi install-systemd --role NAME [--prefix P] [--root DIR] [--dry-run]"
  echo "  --role NAME   one of: $(deploy_role_names | tr '\n' ' ')"
  echo "  --prefix P    where \`./egomi install P\` put the executables (default: this front-end's"
  echo "                own prefix when it is installed; required from a source tree)"
  echo "  --root DIR    install into DIR instead of / (an image or container root; for tests)"
  echo "  --dry-run     print what would be done, change nothing"
}

deploy_role_names() {
  local f
  for f in "$EGOMI_SHARE"/roles/*.role; do [[ -f $f ]] && basename "$f" .role; done
}

# The units of a role file: one per line, '#' comments and blank lines skipped.
deploy_role_units() {  # ROLE_FILE
  sed -e 's/#.*//' -e 's/[[:space:]]//g' -e '/^$/d' "$1"
}

# egomi_gripper_driver@left.service -> egomi_gripper_driver@.service
deploy_unit_file_name() {  # UNIT
  local unit=$1
  if [[ $unit == *@*.* ]]; then echo "${unit%%@*}@.${unit##*.}"; else echo "$unit"; fi
}

# The value of the first KEY= line of a unit file (ExecStart, Environment=EGOMI_CONFIG, ...).
deploy_unit_key() {  # FILE KEY
  sed -n "s/^$2=//p" "$1" | head -n 1
}

cmd_install_systemd() {
  local role="" prefix="" root="/" dry_run=0
  while (($# > 0)); do
    case $1 in
      --role) [[ $# -ge 2 ]] || die "--role needs a NAME"; role=$2; shift 2 ;;
      --prefix) [[ $# -ge 2 ]] || die "--prefix needs a path"; prefix=$2; shift 2 ;;
      --root) [[ $# -ge 2 ]] || die "--root needs a directory"; root=$2; shift 2 ;;
      --dry-run) dry_run=1; shift ;;
      -h|--help) deploy_systemd_usage; return 0 ;;
      *) deploy_systemd_usage >&2; die "install-systemd: unknown argument '$1'" ;;
    esac
  done
  [[ -n $role ]] || { deploy_systemd_usage >&2; die "install-systemd: --role NAME is required"; }
  local unit_dir="$EGOMI_SHARE/systemd" role_file="$EGOMI_SHARE/roles/$role.role"
  [[ -d $unit_dir ]] || die "no unit templates in $unit_dir"
  [[ -f $role_file ]] || die "unknown role '$role' (roles: $(deploy_role_names | tr '\n' ' '))"
  if [[ -z $prefix ]]; then
    [[ $EGOMI_INSTALLED -eq 1 ]] || die "install-systemd from a source tree needs --prefix P (install first: ./egomi install P)"
    prefix=$(cd "$EGOMI_BIN/.." && pwd)
  fi
  [[ $prefix == /* ]] || die "--prefix must be an absolute path (units name it), got '$prefix'"
  [[ -d $root ]] || die "--root $root is not a directory"
  root=$(cd "$root" && pwd)
  local r=${root%/}   # "" for the real root, so "$r/etc" is /etc
  local bindir="$prefix/bin"

  local run_prefix="" ; ((dry_run)) && run_prefix="(dry run) "
  deploy_do() {  # print, then run unless --dry-run
    printf '[egomi] %s%s\n' "$run_prefix" "$*" >&2
    ((dry_run)) || "$@"
  }

  local -a units=() files=()
  mapfile -t units < <(deploy_role_units "$role_file")
  ((${#units[@]} > 0)) || die "role file $role_file lists no units"
  local unit file exe missing=0
  for unit in "${units[@]}"; do
    file=$(deploy_unit_file_name "$unit")
    [[ -f $unit_dir/$file ]] || die "role $role names $unit but $unit_dir/$file does not exist"
    exe=$(deploy_unit_key "$unit_dir/$file" ExecStart | awk '{print $1}')
    exe=${exe/@BINDIR@/$bindir}
    if [[ ! -x $r$exe ]]; then
      log "missing executable $r$exe for $unit (run ./egomi install $prefix first)"
      missing=1
    fi
    [[ " ${files[*]} " == *" $file "* ]] || files+=("$file")
  done
  ((missing == 0 || dry_run)) || die "executables missing under $r$prefix: nothing installed"
  log "${run_prefix}installing role '$role' (${#units[@]} units) into ${root} with executables in $bindir"

  # 1. The system user (logind's RemoveIPC spares system users: docs/deploy.md).
  deploy_do install -D -m 0644 "$unit_dir/egomi.sysusers.conf" "$r/etc/sysusers.d/egomi.conf"
  if command -v systemd-sysusers >/dev/null; then
    deploy_do systemd-sysusers --root="$root" "$r/etc/sysusers.d/egomi.conf"
  elif ! grep -q '^egomi:' "$r/etc/passwd" 2>/dev/null; then
    deploy_do useradd --root "$root" --system --user-group --home-dir /var/lib/egomi \
      --shell /usr/sbin/nologin --groups dialout,video egomi
  fi

  # 2. The units, with @BINDIR@ set, and egomi.target.
  deploy_do install -d -m 0755 "$r/etc/systemd/system"
  for file in "${files[@]}" egomi.target; do
    printf '[egomi] %swrite %s\n' "$run_prefix" "$r/etc/systemd/system/$file" >&2
    ((dry_run)) || sed "s|@BINDIR@|$bindir|g" "$unit_dir/$file" > "$r/etc/systemd/system/$file"
  done

  # 3. Config files: a shipped one is copied, otherwise a skeleton of the sections the unit
  #    reads (every key at its default); an existing file is the operator's and is kept.
  deploy_do install -d -m 0755 "$r/etc/egomi"
  local cfg name sections s
  for file in "${files[@]}"; do
    cfg=$(deploy_unit_key "$unit_dir/$file" Environment=EGOMI_CONFIG)
    [[ -n $cfg ]] || continue
    name=$(basename "$cfg")
    if [[ -e $r$cfg ]]; then
      log "${run_prefix}keep $r$cfg (exists)"
    elif [[ -f $EGOMI_SHARE/config/$name ]]; then
      deploy_do install -m 0644 "$EGOMI_SHARE/config/$name" "$r$cfg"
    else
      sections=$(sed -n 's/^# egomi-config-skeleton: *//p' "$unit_dir/$file")
      [[ -n $sections ]] || die "$file names $cfg, which is neither shipped nor described by '# egomi-config-skeleton:'"
      printf '[egomi] %swrite %s (skeleton: sections %s at their defaults; edit it)\n' \
        "$run_prefix" "$r$cfg" "$sections" >&2
      if ((!dry_run)); then
        {
          echo "# $name: written by ./egomi install-systemd (no shipped config); every key takes its"
          echo "# default until set here. Keys: docs/ of the service, --check-config validates."
          echo "common: {}"
          for s in $sections; do echo "$s: {}"; done
        } > "$r$cfg"
      fi
    fi
  done
  if [[ ! -e $r/etc/egomi/egomi.env ]]; then
    printf '[egomi] %swrite %s\n' "$run_prefix" "$r/etc/egomi/egomi.env" >&2
    if ((!dry_run)); then
      {
        echo "# Environment of every EgoMI unit on this host (EnvironmentFile= in deploy/systemd)."
        echo "# EGOMI_DOMAIN_ID=0"
        echo "# EGOMI_DDS_PROFILES=/path/to/egomi_profiles.xml"
      } > "$r/etc/egomi/egomi.env"
    fi
  fi

  # 4. Enable: the units start with egomi.target, and egomi.target at boot.
  if [[ -z $r ]]; then
    deploy_do systemctl enable egomi.target "${units[@]}"
    [[ -d /run/systemd/system ]] && deploy_do systemctl daemon-reload
    log "${run_prefix}done: start with \`systemctl start egomi.target\`, watch with \`journalctl -f -u 'egomi_*'\`"
  else
    deploy_do systemctl --root="$root" enable egomi.target "${units[@]}"
    log "${run_prefix}done: role '$role' installed into $root (starts at its next boot)"
  fi
}

egomi_command install-systemd "install a host role's systemd units, user and configs: --role robot|gpu|rig|sim|demo" cmd_install_systemd

# ---- up / status -----------------------------------------------------------------------------
# `./egomi up [--sim] [--config FILE] [--role NAME] [...] [-- JOB...]`: a role's units in the
# foreground (egomi_launch, docs/deploy.md "Running in the foreground"); `./egomi status`: the
# live health table (egomi_status). `up` builds first when run from a source tree; `status`
# and `up --help` build only when the executable is missing (egomi_tool).
cmd_up() {
  local a
  for a in "$@"; do
    [[ $a == --help || $a == -h ]] && { local bin; bin=$(egomi_tool egomi_launch); exec "$bin" --help; }
    [[ $a == -- ]] && break
  done
  cmd_build --target egomi_runtime
  exec "$EGOMI_BIN/egomi_launch" --share "$EGOMI_SHARE" --bin-dir "$EGOMI_BIN" "$@"
}

cmd_status() {
  local bin quiet=(--log-level warn)
  bin=$(egomi_tool egomi_status)
  [[ " $* " == *" --log-level"* ]] && quiet=()
  exec "$bin" "${quiet[@]}" "$@"
}

egomi_command up "the stack (or one host's role) in the foreground until Ctrl-C: --sim | --role NAME [--config FILE]" cmd_up
egomi_command status "live table of every service's health (rates, latencies, errors): [--once]" cmd_status

# ---- security, several hosts -----------------------------------------------------------------
# `./egomi security init|verify` (deploy/security, docs/security.md) and the multi-host DDS
# profiles (deploy/dds, docs/multi_host.md) keep their verbs next to their files.
for egomi_deploy_plugin in "$EGOMI_SHARE/security/commands.bash" "$EGOMI_SHARE/dds/commands.bash"; do
  if [[ -f $egomi_deploy_plugin ]]; then
    # shellcheck source=/dev/null
    source "$egomi_deploy_plugin"
  fi
done
unset egomi_deploy_plugin
