#!/usr/bin/env bash
# Benchmarks the polyhex commands on ../shared/meshes and on generated examples: wall time and
# peak memory per command and model (GNU time -v). Writes a Markdown table to stdout and to
# bench/results.md (or the file given as $1). Timing lives here, never in the tests.
#   bash bench/run.sh [OUT.md]
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/results.md}
[ -x "$BIN" ] || { echo "build first: bash scripts/build.sh" >&2; exit 2; }
[ -x /usr/bin/time ] || { echo "needs GNU time (apt-get install time)" >&2; exit 2; }

rows=()
measure() {  # measure COMMAND-NAME MODEL TRIANGLES ARGS...
  local cmd=$1 model=$2 tris=$3; shift 3
  timed "$TMP/out" "$TMP/time" "$BIN" --quiet "$@"
  rows+=("| $cmd | $model | $tris | $WALL | $RSS | $STATUS |")
  printf '%-8s %-28s %8s tris  %6s s  %6s MB  exit %s\n' "$cmd" "$model" "$tris" "$WALL" "$RSS" "$STATUS" >&2
}

# Generated examples: time to generate, then to validate.
for name in bracket lblock torus sphere; do
  measure example "$name" "-" example "$name" -o "$TMP/$name.obj"
  tris=$(grep -c '^f ' "$TMP/$name.obj")
  measure check "$name (generated)" "$tris" check --json "$TMP/$name.obj"
done
# A large generated surface for the self-intersection budget (100K triangles under 1 s).
measure example "sphere r104" "-" example sphere --resolution 104 -o "$TMP/big.obj"
measure check "sphere r104 (generated)" "$(grep -c '^f ' "$TMP/big.obj")" check --json "$TMP/big.obj"

if [ -d "$SHARED/meshes" ]; then
  for m in "$SHARED"/meshes/*.obj "$SHARED"/meshes/*.off; do
    [ -f "$m" ] || continue
    tris=$(/usr/bin/python3 -c "import json,sys; print(json.load(sys.stdin)['triangles'])" < <("$BIN" --quiet check --json "$m") 2>/dev/null || echo "?")
    measure check "$(basename "$m")" "$tris" check --json "$m"
  done
fi

{
  echo "# polyhex benchmark"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown), command: bash bench/run.sh"
  echo
  echo "| command | model | triangles | wall s | peak MB | exit |"
  echo "| --- | --- | ---: | ---: | ---: | ---: |"
  printf '%s\n' "${rows[@]}"
} | tee "$OUT"
