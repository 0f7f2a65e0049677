# ./egomi commands of sparks_svc (docs/sparks.md): the offline keyframe indexer and the
# memory-task evaluation.
cmd_sparks() {
  local sub="${1:-}"
  shift || true
  case "$sub" in
    index) cmd_build >/dev/null; exec "$EGOMI_BIN/egomi_sparks_index" "$@" ;;
    eval) cmd_build >/dev/null; exec "$EGOMI_BIN/egomi_sparks_eval" "$@" ;;
    *) echo "usage: ./egomi sparks index DATASET [--config FILE] | eval [--episodes N] [--lookback L...] [--output DIR]" >&2; return 2 ;;
  esac
}
egomi_command sparks "SPARKS keyframe memory: index DATASET (keyframe column for training) | eval (recall on the memory task, table + SVG)" cmd_sparks
