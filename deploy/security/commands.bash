# deploy/security: `./egomi security init|verify`. Makes the DDS Security files of every host
# (identity and permissions CAs, per-host ECDSA P-256 identities, signed governance and
# least-privilege permissions, a Fast DDS profiles file with participant profile
# `egomi.secure`) and the TLS certificate, API key and nginx config of the policy server's
# wss:// front, all with Debian's openssl CLI. Sourced by ./egomi (docs/security.md).

security_usage() {
  cat <<'EOF'
usage: ./egomi security init --out DIR --hosts NAME[:ROLE],... [options]
       ./egomi security verify HOST_DIR
init options:
  --out DIR             output folder (must be new or empty, unless --force)
  --hosts LIST          hosts, comma separated; ROLE (robot, gpu, rig, operator, sim, all)
                        defaults to the host's name when that is a role
  --days N              validity of every certificate and permissions file (default 365)
  --domain-id N         restrict governance and permissions to DDS domain N (default: 0..232)
  --topic-prefix P      topic prefix of the deployment (default egomi/)
  --tls-host NAME       host of the policy server's TLS front (default: gpu when listed)
  --server-san LIST     subjectAltName of its server certificate, e.g. IP:10.77.0.2,DNS:gpu
                        (default DNS:NAME,DNS:localhost,IP:127.0.0.1)
  --api-key KEY         the policy server's API key (default: 32 random bytes, hex)
  --deploy-dir PATH     where each host's files will live, as written into its profiles
                        (default: DIR/<host> itself; on hosts /etc/egomi/security)
  --ca DIR              reuse the CAs of an earlier init (DIR/ca) instead of making new ones
  --force               write into a non-empty DIR (files are replaced)
verify: checks HOST_DIR's certificate chain, signatures, key match, key modes and expiry.
EOF
}

security_die() { die "security: $*"; }

# Runs openssl, keeping its output for the error message when it fails.
security_openssl() {
  local out
  if ! out=$(openssl "$@" 2>&1); then
    security_die "openssl $1 failed: $out"
  fi
}

# The topics (prefixed) that ROLE may publish or subscribe, one per line.
security_role_topics() {  # ROLES_FILE ROLE publish|subscribe PREFIX
  awk -v role="$2" -v dir="$3" -v prefix="$4" '
    /^[[:space:]]*#/ || NF < 3 { next }
    $1 == role && $2 == dir { for (i = 3; i <= NF; ++i) print prefix $i }' "$1"
}

security_role_names() {  # ROLES_FILE
  awk '!/^[[:space:]]*#/ && NF >= 3 { print $1 }' "$1" | sort -u | tr '\n' ' '
}

# Replaces @NAME@ in a template with the contents of a file (multi-line values).
security_fill_file() {  # TEMPLATE_TEXT NAME FILE
  awk -v key="@$2@" -v file="$3" '
    index($0, key) { while ((getline line < file) > 0) print line; close(file); next }
    { print }' <<<"$1"
}

security_domains_xml() {  # DOMAIN_ID|"" INDENT
  if [[ -n $1 ]]; then echo "$2<id>$1</id>"; else echo "$2<id_range><min>0</min><max>232</max></id_range>"; fi
}

# A self-signed ECDSA P-256 CA: DIR/NAME.pem and DIR/NAME.key (0600).
security_make_ca() {  # DIR NAME CN DAYS
  security_openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$1/$2.key"
  chmod 0600 "$1/$2.key"
  security_openssl req -x509 -new -sha256 -key "$1/$2.key" -out "$1/$2.pem" -days "$4" \
    -subj "/O=EgoMI/CN=$3" \
    -addext "basicConstraints=critical,CA:TRUE" -addext "keyUsage=critical,keyCertSign,cRLSign,digitalSignature"
}

# A key (0600) and a certificate signed by CA: OUT_KEY, OUT_CERT. EXT: x509v3 extension lines.
security_make_cert() {  # CA_DIR CA_NAME SUBJECT DAYS OUT_KEY OUT_CERT EXT
  local ext_file csr
  ext_file=$(mktemp) csr=$(mktemp)
  printf '%s\n' "$7" > "$ext_file"
  security_openssl genpkey -algorithm EC -pkeyopt ec_paramgen_curve:P-256 -out "$5"
  chmod 0600 "$5"
  security_openssl req -new -sha256 -key "$5" -out "$csr" -subj "$3"
  security_openssl x509 -req -sha256 -in "$csr" -CA "$1/$2.pem" -CAkey "$1/$2.key" \
    -set_serial "0x$(openssl rand -hex 16)" -days "$4" -extfile "$ext_file" -out "$6"
  rm -f "$ext_file" "$csr"
}

# Signs XML with the permissions CA as an S/MIME text message (what Fast DDS reads).
security_sign() {  # CA_DIR IN OUT
  security_openssl smime -sign -text -in "$2" -out "$3" \
    -signer "$1/permissions_ca.pem" -inkey "$1/permissions_ca.key"
}

cmd_security_init() {
  local out="" hosts="" days=365 domain_id="" prefix="egomi/" tls_host="" server_san=""
  local api_key="" deploy_dir="" ca_from="" force=0
  while (($# > 0)); do
    case $1 in
      --out|--hosts|--days|--domain-id|--topic-prefix|--tls-host|--server-san|--api-key|--deploy-dir|--ca)
        [[ $# -ge 2 && -n $2 ]] || security_die "$1 needs a value"
        case $1 in
          --out) out=$2 ;; --hosts) hosts=$2 ;; --days) days=$2 ;; --domain-id) domain_id=$2 ;;
          --topic-prefix) prefix=$2 ;; --tls-host) tls_host=$2 ;; --server-san) server_san=$2 ;;
          --api-key) api_key=$2 ;; --deploy-dir) deploy_dir=$2 ;; --ca) ca_from=$2 ;;
        esac
        shift 2 ;;
      --force) force=1; shift ;;
      -h|--help) security_usage; return 0 ;;
      *) security_usage >&2; security_die "init: unknown argument '$1'" ;;
    esac
  done
  command -v openssl >/dev/null || security_die "openssl not found (Debian package openssl)"
  [[ -n $out ]] || security_die "init: --out DIR is required"
  [[ -n $hosts ]] || security_die "init: --hosts NAME[:ROLE],... is required"
  [[ $days =~ ^[0-9]+$ && $days -ge 1 && $days -le 36500 ]] || security_die "--days must be 1..36500, got '$days'"
  if [[ -n $domain_id ]]; then
    [[ $domain_id =~ ^[0-9]+$ && $domain_id -le 232 ]] || security_die "--domain-id must be 0..232, got '$domain_id'"
  fi
  [[ $prefix =~ ^[A-Za-z0-9_/]*$ ]] || security_die "--topic-prefix may hold letters, digits, _ and /, got '$prefix'"
  [[ -z $api_key || $api_key =~ ^[A-Za-z0-9._~+-]{16,}$ ]] ||
    security_die "--api-key: at least 16 characters of A-Z a-z 0-9 . _ ~ + - (it goes into an HTTP header and nginx's config)"
  local share="$EGOMI_SHARE/security" profiles="$EGOMI_SHARE/dds/egomi_profiles.xml"
  local f
  for f in governance.xml.in permissions.xml.in secure_participant.xml.in roles.topics nginx-policy.conf; do
    [[ -f $share/$f ]] || security_die "template $share/$f missing"
  done
  [[ -f $profiles ]] || security_die "shipped profiles $profiles missing"
  local roles_file="$share/roles.topics"

  # Hosts and roles.
  local -a names=() roles=()
  local entry name role
  local -a entries=()
  IFS=',' read -r -a entries <<<"$hosts"
  for entry in "${entries[@]}"; do
    name=${entry%%:*}
    role=${entry#*:}; [[ $entry == *:* ]] || role=$name
    [[ $name =~ ^[a-z0-9][a-z0-9-]{0,30}$ ]] ||
      security_die "host name '$name': use 1-31 characters of a-z 0-9 - (it becomes CN=egomi-$name)"
    [[ " ${names[*]} " != *" $name "* ]] || security_die "host '$name' listed twice"
    [[ -n $(security_role_topics "$roles_file" "$role" publish "") ]] ||
      security_die "host '$name': unknown role '$role' (roles: $(security_role_names "$roles_file")); write $name:ROLE"
    names+=("$name"); roles+=("$role")
  done
  if [[ -z $tls_host && " ${names[*]} " == *" gpu "* ]]; then tls_host=gpu; fi
  [[ -z $tls_host || " ${names[*]} " == *" $tls_host "* ]] || security_die "--tls-host '$tls_host' is not in --hosts"
  [[ -z $server_san || -n $tls_host ]] || security_die "--server-san needs a --tls-host (or a host named gpu)"
  [[ -n $tls_host && -z $server_san ]] && server_san="DNS:$tls_host,DNS:localhost,IP:127.0.0.1"
  [[ -z $server_san || $server_san =~ ^((DNS|IP):[A-Za-z0-9.:-]+,?)+$ ]] ||
    security_die "--server-san: a list like IP:10.77.0.2,DNS:gpu, got '$server_san'"

  # The output folder: never mix new keys into an old set silently.
  if [[ -e $out && -n $(ls -A "$out" 2>/dev/null) && $force -eq 0 ]]; then
    security_die "$out exists and is not empty (use a new folder, or --force to replace its files)"
  fi
  mkdir -p "$out" || security_die "cannot create $out"
  out=$(cd "$out" && pwd)
  local old_umask
  old_umask=$(umask)
  umask 077   # keys are born 0600; public files are chmod 0644 below
  mkdir -p "$out/ca"

  # 1. The CAs (or the earlier ones, for rotating host identities under the same trust).
  local ca="$out/ca"
  if [[ -n $ca_from ]]; then
    for f in identity_ca permissions_ca tls_ca; do
      [[ -f $ca_from/ca/$f.pem && -f $ca_from/ca/$f.key ]] || security_die "--ca $ca_from: $ca_from/ca/$f.pem or .key missing"
      [[ $ca_from/ca/$f.pem -ef $ca/$f.pem ]] || cp "$ca_from/ca/$f.pem" "$ca_from/ca/$f.key" "$ca/"
    done
    log "security: reusing the CAs of $ca_from"
  else
    security_make_ca "$ca" identity_ca "EgoMI identity CA" "$days"
    security_make_ca "$ca" permissions_ca "EgoMI permissions CA" "$days"
    security_make_ca "$ca" tls_ca "EgoMI TLS CA" "$days"
    log "security: made the identity, permissions and TLS CAs (ECDSA P-256, $days days) in $ca"
  fi

  # 2. Governance, signed once for every host.
  local tmp domains_file
  tmp=$(mktemp -d)
  domains_file="$tmp/domains"
  security_domains_xml "$domain_id" "        " > "$domains_file"
  security_fill_file "$(cat "$share/governance.xml.in")" DOMAINS "$domains_file" > "$out/governance.xml"
  security_sign "$ca" "$out/governance.xml" "$out/governance.p7s"

  # 3. Per host: identity, permissions, profiles.
  local i host dir xml_dir subject not_before not_after text t
  not_before=$(date -u +%Y-%m-%dT%H:%M:%S)
  not_after=$(date -u -d "+$days days" +%Y-%m-%dT%H:%M:%S)
  security_domains_xml "$domain_id" "          " > "$domains_file"
  for i in "${!names[@]}"; do
    host=${names[$i]} role=${roles[$i]}
    dir="$out/$host"
    mkdir -p "$dir"
    xml_dir=${deploy_dir:-$dir}
    security_make_cert "$ca" identity_ca "/O=EgoMI/CN=egomi-$host" "$days" "$dir/key.pem" "$dir/cert.pem" \
      "basicConstraints=critical,CA:FALSE
keyUsage=critical,digitalSignature,keyAgreement"
    subject=$(openssl x509 -in "$dir/cert.pem" -noout -subject -nameopt RFC2253 | sed 's/^subject=//')
    for t in publish subscribe; do
      security_role_topics "$roles_file" "$role" "$t" "$prefix" |
        sed 's|.*|            <topic>&</topic>|' > "$tmp/$t"
    done
    text=$(cat "$share/permissions.xml.in")
    text=$(security_fill_file "$text" DOMAINS "$domains_file")
    text=$(security_fill_file "$text" PUBLISH "$tmp/publish")
    text=$(security_fill_file "$text" SUBSCRIBE "$tmp/subscribe")
    text=${text//@GRANT@/egomi-$host-$role}
    text=${text//@SUBJECT@/$subject}
    text=${text//@NOT_BEFORE@/$not_before}
    text=${text//@NOT_AFTER@/$not_after}
    printf '%s\n' "$text" > "$dir/permissions.xml"
    security_sign "$ca" "$dir/permissions.xml" "$dir/permissions.p7s"
    cp "$ca/identity_ca.pem" "$ca/permissions_ca.pem" "$ca/tls_ca.pem" "$out/governance.p7s" "$dir/"
    sed -e "s|@DIR@|$xml_dir|g" -e "s|@HOST@|$host|g" "$share/secure_participant.xml.in" > "$tmp/participant"
    awk -v file="$tmp/participant" '
      /<\/profiles>/ { while ((getline line < file) > 0) print line; close(file) }
      { print }' "$profiles" > "$dir/egomi_profiles.xml"
    grep -q 'profile_name="egomi.secure"' "$dir/egomi_profiles.xml" ||
      security_die "$profiles has no </profiles> line to add egomi.secure before"
    echo "$role" > "$dir/role"
    log "security: host $host (role $role): $dir (CN=egomi-$host, profile egomi.secure)"
  done

  # 4. The policy server's TLS front (wss://): server certificate, API key, nginx config.
  if [[ -n $tls_host ]]; then
    dir="$out/$tls_host"
    xml_dir=${deploy_dir:-$dir}
    security_make_cert "$ca" tls_ca "/O=EgoMI/CN=egomi-$tls_host-policy" "$days" \
      "$dir/server_key.pem" "$dir/server_cert.pem" \
      "basicConstraints=critical,CA:FALSE
keyUsage=critical,digitalSignature
extendedKeyUsage=serverAuth
subjectAltName=$server_san"
    [[ -n $api_key ]] || api_key=$(openssl rand -hex 32)
    printf '%s\n' "$api_key" > "$dir/api_key"
    sed -e "s|@TLS_CERT@|$xml_dir/server_cert.pem|g" -e "s|@TLS_KEY@|$xml_dir/server_key.pem|g" \
        -e "s|@API_KEY@|$api_key|g" -e "s|@LISTEN@|8443|g" -e "s|@UPSTREAM@|127.0.0.1:8000|g" \
        "$share/nginx-policy.conf" > "$dir/nginx-policy.conf"
    log "security: TLS front on $tls_host: server_cert.pem ($server_san), api_key, nginx-policy.conf"
  fi

  # Public files world-readable; keys, the API key and the nginx config (it holds the key) 0600.
  find "$out" -type d -exec chmod 0755 {} +
  find "$out" -type f -exec chmod 0644 {} +
  find "$out" -type f \( -name '*.key' -o -name 'key.pem' -o -name 'server_key.pem' -o -name api_key \
    -o -name nginx-policy.conf \) -exec chmod 0600 {} +
  rm -rf "$tmp"
  umask "$old_umask"
  log "security: done. Deploy DIR/<host>/ to each host's /etc/egomi/security/ (owner egomi, keys 0600);"
  log "  keep $ca/*.key offline. Services: EGOMI_DDS_PROFILES=<dir>/egomi_profiles.xml --dds-profile egomi.secure"
}

# Checks one host's folder as a service would load it.
cmd_security_verify() {
  (($# == 1)) || security_die "usage: ./egomi security verify HOST_DIR"
  local dir=$1 f problems=0 out
  [[ -d $dir ]] || security_die "$dir is not a directory"
  for f in identity_ca.pem permissions_ca.pem governance.p7s cert.pem key.pem permissions.p7s egomi_profiles.xml; do
    [[ -f $dir/$f ]] || security_die "$dir/$f missing"
  done
  check() {  # WHAT CMD...
    if out=$("${@:2}" 2>&1); then echo "ok    $1"; else echo "FAIL  $1: $out"; problems=$((problems + 1)); fi
  }
  check "identity certificate signed by identity_ca.pem" openssl verify -CAfile "$dir/identity_ca.pem" "$dir/cert.pem"
  check "private key matches the certificate" bash -c \
    "[[ \$(openssl pkey -in '$dir/key.pem' -pubout) == \$(openssl x509 -in '$dir/cert.pem' -noout -pubkey) ]]"
  check "governance signed by permissions_ca.pem" openssl smime -verify -in "$dir/governance.p7s" \
    -CAfile "$dir/permissions_ca.pem" -out /dev/null
  check "permissions signed by permissions_ca.pem" openssl smime -verify -in "$dir/permissions.p7s" \
    -CAfile "$dir/permissions_ca.pem" -out /dev/null
  check "certificate valid now" openssl x509 -in "$dir/cert.pem" -noout -checkend 0
  if ! openssl x509 -in "$dir/cert.pem" -noout -checkend 2592000 >/dev/null; then
    echo "WARN  the certificate expires within 30 days: rotate it (docs/security.md)"
  fi
  for f in key.pem server_key.pem api_key nginx-policy.conf; do
    [[ -f $dir/$f ]] || continue
    check "$f is mode 0600" test "$(stat -c %a "$dir/$f")" = 600
  done
  if [[ -f $dir/server_cert.pem ]]; then
    check "TLS server certificate signed by tls_ca.pem" openssl verify -CAfile "$dir/tls_ca.pem" "$dir/server_cert.pem"
  fi
  echo "certificate: $(openssl x509 -in "$dir/cert.pem" -noout -subject -enddate -nameopt RFC2253 | tr '\n' ' ')"
  ((problems == 0)) || security_die "$problems check(s) failed for $dir"
}

cmd_security() {
  local sub=${1:-}
  (($# > 0)) && shift
  case $sub in
    init) cmd_security_init "$@" ;;
    verify) cmd_security_verify "$@" ;;
    -h|--help|help) security_usage ;;
    "") security_usage >&2; security_die "a subcommand is required (init, verify)" ;;
    *) security_usage >&2; security_die "unknown subcommand '$sub' (init, verify)" ;;
  esac
}

egomi_command security "DDS Security files and the policy server's wss:// front: init --out DIR --hosts robot,gpu,rig | verify HOST_DIR" cmd_security
