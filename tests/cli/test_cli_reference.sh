#!/usr/bin/env bash
# CLI.md is every command's --help as this binary prints it: a change to an option without
# tools/cli_reference.sh run again fails here, naming the first lines that differ.
# usage: test_cli_reference.sh GPRMAP SOURCE_DIR
set -euo pipefail
GPRMAP="$1"
ROOT="$2"
WORK="$(mktemp -d)"
trap 'rm -rf "$WORK"' EXIT
"$ROOT/tools/cli_reference.sh" "$GPRMAP" "$WORK/CLI.md"
grep -q '^### `gprmap train gprnet`$' "$WORK/CLI.md" || { echo "FAILED: no section for train gprnet"; exit 1; }
grep -q -- '--seed UINT:SEED' "$WORK/CLI.md" || { echo "FAILED: the seeds' type is not listed"; exit 1; }
if ! diff -u "$ROOT/CLI.md" "$WORK/CLI.md" >"$WORK/diff.txt"; then
  echo "FAILED: CLI.md is out of date; run tools/cli_reference.sh. First differences:"
  head -40 "$WORK/diff.txt"
  exit 1
fi
echo "ok: CLI.md matches every command's --help ($(grep -c '^#\{2,4\} `gprmap' "$ROOT/CLI.md") commands)"
