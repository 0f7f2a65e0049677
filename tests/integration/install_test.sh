#!/usr/bin/env bash
# `cmake --install` gives a self-contained tree: the egomi front-end, the executables, the
# DDS profiles and the configs, found relative to each other (no source tree needed).
set -euo pipefail
build_dir=$1
prefix=$(mktemp -d /tmp/egomi-install-test.XXXXXX)
trap 'rm -rf "$prefix"' EXIT
cmake --install "$build_dir" --prefix "$prefix" >/dev/null
for f in bin/egomi bin/egomi_topic bin/egomi_demo_source share/egomi/dds/egomi_profiles.xml \
         share/egomi/config/demo.yaml share/egomi/idl/Common.idl; do
  [[ -e $prefix/$f ]] || { echo "missing after install: $f"; exit 1; }
done
out=$(cd / && "$prefix/bin/egomi" topic --domain 0 list)
grep -q 'egomi/state/ee *EeState' <<<"$out" || { echo "installed egomi topic list failed: $out"; exit 1; }
# Captured first: `egomi help | grep -q` would race (grep exits, egomi gets SIGPIPE).
help_out=$("$prefix/bin/egomi" help)
grep -q '^  demo ' <<<"$help_out" || { echo "installed egomi help lacks demo: $help_out"; exit 1; }
echo "install tree OK"
