#!/usr/bin/env bash
# The whole pipeline (polyhex hex) on ../shared/meshes: hexes, quality and fidelity by the
# independent ../shared/checks/hexcheck.py (VTK verdict), the surface area the hex boundary leaves
# (polyhex's report), seconds, peak memory.
#   bash bench/hex.sh [OUT.md] [CELLS]      (models: POLYHEX_BENCH_MODELS, default all; more flags
#   of polyhex hex, e.g. --uniform-grid: POLYHEX_BENCH_FLAGS;
#   seconds per model at most: POLYHEX_BENCH_TIMEOUT, default 1200: on the slower of the machines
#   of bench/hex.md armadillo took over 600 s on 2026-12-19, before its local untangling gave up sooner)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/hex.md}
CELLS=${2:-10000}
rows=()
for name in $MODELS; do
  m="$SHARED/meshes/$name"
  timed /dev/null "$TMP/err" timeout "${POLYHEX_BENCH_TIMEOUT:-1200}" "$BIN" --quiet hex "$m" -o "$TMP/$name.vtu" --cells "$CELLS" --corners 60 \
    ${POLYHEX_BENCH_FLAGS:-} --report "$TMP/$name.json"
  if [ "$STATUS" = 0 ]; then
    row=$(/usr/bin/python3 "$SHARED/checks/hexcheck.py" "$TMP/$name.vtu" --surface "$m" | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
far = json.load(open(sys.argv[1]))["hex"]["far_surface_fraction"]
print("%d | %.3f | %.3f | %d | %.4f | %.3f | %.3f" % (d["cells"], d["min_sj"], d["mean_sj"], d["inverted"], d["hausdorff_rel"], far, d["volume_ratio"]))' "$TMP/$name.json")
  else
    why=$(grep 'polyhex' "$TMP/err" | head -1 | sed 's/|/\\|/g' | cut -c1-110)
    row="- | - | - | - | - | - | exit $STATUS: $why"
  fi
  rows+=("| $name | $row | $WALL | $RSS |")
  echo "${rows[-1]}" >&2
done
{
  echo "# polyhex hex on ../shared/meshes"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown), command: bash bench/hex.sh $OUT $CELLS (--corners 60${POLYHEX_BENCH_FLAGS:+ $POLYHEX_BENCH_FLAGS}); columns by ../shared/checks/hexcheck.py but far area: the share of the surface area farther than 0.5% of the diagonal from the hex boundary (polyhex's report, hex.far_surface_fraction)"
  echo
  echo "| model | hexes | min SJ | mean SJ | inverted | Hausdorff / diag | far area | volume ratio | wall s | peak MB |"
  echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
  printf '%s\n' "${rows[@]}"
} > "$OUT"
cat "$OUT"
