#!/usr/bin/env bash
# Every case file shipped in cases/ and bench/ is accepted: a grid plans its runs
# (`oobleck sweep --dry-run`), a single case evaluates its initial configuration (`oobleck
# evaluate`; the case's own packing, generated or read). A key renamed in the schema or a
# configuration path that moved fails here, not in a user's first run.
# Usage: shipped_cases_test.sh OOBLECK SOURCE_DIR
set -euo pipefail
oobleck=$1
src=$2
failed=0
checked=0
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# Cases on LF_DEM's files read ../shared/data beside the checkout; without it they are skipped.
[ -d "$src/../shared/data/lfdem" ] && have_shared=1 || have_shared=0
while IFS= read -r f; do
  if grep -q '^\[grid\]' "$f"; then cmd=(sweep "$f" --dry-run --out "$tmp/$checked"); else cmd=(evaluate "$f"); fi
  if ! out=$("$oobleck" "${cmd[@]}" 2>&1); then
    if [ "$have_shared" = 0 ] && [[ "$out" == *"no such file"*"shared/data/lfdem"* ]]; then
      echo "skipped (no ../shared/data): $f"; continue
    fi
    echo "FAIL: oobleck ${cmd[*]}"; echo "$out" | tail -3; failed=1
  fi
  checked=$((checked + 1))
done < <(find "$src/cases" "$src/bench" -name '*.toml' | sort)
echo "checked $checked case files"
[ "$checked" -gt 10 ] || { echo "FAIL: expected more than 10 case files under $src/cases and $src/bench"; exit 1; }
exit "$failed"
