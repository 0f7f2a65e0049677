# egomi_setup_readers: installs the independent file readers the tests check our writers
# against (DuckDB through @duckdb/node-api, versions pinned in package-lock.json) into
# tests/readers/node_modules. Sourced by `./egomi setup`; needs EGOMI_ROOT.
# Runs `npm ci` only when node_modules is missing or older than package-lock.json.
egomi_setup_readers() {
  local dir="$EGOMI_ROOT/tests/readers"
  if [[ -d "$dir/node_modules" && ! "$dir/package-lock.json" -nt "$dir/node_modules" ]]; then
    return 0
  fi
  if ! command -v npm >/dev/null 2>&1; then
    printf '[egomi] error: npm not found: the Parquet tests read files with DuckDB through Node.js; install Debian packages nodejs and npm, then run ./egomi setup again\n' >&2
    return 1
  fi
  printf '[egomi] installing test readers (npm ci in %s)\n' "$dir" >&2
  npm ci --no-audit --no-fund --prefix "$dir" || {
    printf '[egomi] error: npm ci failed in %s\n' "$dir" >&2
    return 1
  }
  # npm ci keeps the folder's old mtime when nothing changed: mark it as fresh.
  touch "$dir/node_modules"
}
