# Helpers of the shell tests (sourced): the same DDS domain lease as DomainLease in
# tests/support/dds_harness.hpp, and a bounded wait on a condition.

# egomi_lease_domain VAR: the first free DDS domain id in [100, 200], held by an flock on
# /tmp/egomi-dds-domain-ID.lock until the shell exits, stored in the variable named VAR.
# Returns 1 when every id is held.
egomi_lease_domain() {
  local id
  for id in $(seq 100 200); do
    exec {EGOMI_DOMAIN_LOCK_FD}>"/tmp/egomi-dds-domain-$id.lock"
    if flock -n "$EGOMI_DOMAIN_LOCK_FD"; then
      printf -v "$1" '%s' "$id"
      return 0
    fi
    exec {EGOMI_DOMAIN_LOCK_FD}>&-
  done
  return 1
}

# egomi_wait_for TIMEOUT_S CMD...: runs CMD every 0.2 s until it succeeds (0) or TIMEOUT_S
# passes (1).
egomi_wait_for() {
  local timeout_s=$1
  shift
  local deadline=$((SECONDS + timeout_s))
  until "$@" >/dev/null 2>&1; do
    ((SECONDS < deadline)) || return 1
    sleep 0.2
  done
}
