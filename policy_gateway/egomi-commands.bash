# policy_gateway's ./egomi commands (docs/egomi-cli.md): the replay policy server and the
# check of a real policy server.
cmd_replay_server() { cmd_build >/dev/null; exec "$EGOMI_BIN/egomi_replay_server" "$@"; }
egomi_command replay-server "openpi-protocol policy server replaying an episode (default: synthetic demo)" cmd_replay_server
cmd_policy_check() { cmd_build >/dev/null; exec "$EGOMI_BIN/egomi_policy_check" "$@"; }
egomi_command policy-check "check a policy server: --server URL [--config FILE] [--n N] [--json]" cmd_policy_check
