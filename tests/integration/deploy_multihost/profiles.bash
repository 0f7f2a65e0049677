# The site profiles file of the multi-host tests, written the way an operator writes one:
# `./egomi dds-profiles` with the two discovery servers (robot, gpu) and the three hosts as
# static peers.
# Sourced by *_test.sh here after netns.bash (needs MH_ADDR, fail).

mh_write_profiles() {  # SOURCE_DIR OUT_FILE; prints OUT_FILE
  local src=$1 out=$2
  local servers="${MH_ADDR[robot]}:11811,${MH_ADDR[gpu]}:11811"
  local peers="${MH_ADDR[robot]},${MH_ADDR[gpu]},${MH_ADDR[rig]}"
  local -a args=(--discovery-servers "$servers" --static-peers "$peers" --out "$out")
  "$src/egomi" dds-profiles "${args[@]}" 2>"$out.log" || fail "./egomi dds-profiles failed: $(cat "$out.log")"
  echo "$out"
}
