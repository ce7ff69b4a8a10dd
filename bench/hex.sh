#!/usr/bin/env bash
# The whole pipeline (polyhex hex) on ../shared/meshes: hexes, quality and fidelity by the
# independent ../shared/checks/hexcheck.py (VTK verdict), seconds, peak memory.
#   bash bench/hex.sh [OUT.md] [CELLS]      (models: POLYHEX_BENCH_MODELS, default all)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/hex.md}
CELLS=${2:-10000}
rows=()
for name in $MODELS; do
  m="$SHARED/meshes/$name"
  timed /dev/null "$TMP/err" timeout 600 "$BIN" --quiet hex "$m" -o "$TMP/$name.vtu" --cells "$CELLS" --corners 60
  if [ "$STATUS" = 0 ]; then
    row=$(/usr/bin/python3 "$SHARED/checks/hexcheck.py" "$TMP/$name.vtu" --surface "$m" | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
print("%d | %.3f | %.3f | %d | %.4f | %.3f" % (d["cells"], d["min_sj"], d["mean_sj"], d["inverted"], d["hausdorff_rel"], d["volume_ratio"]))')
  else
    why=$(grep 'polyhex' "$TMP/err" | head -1 | sed 's/|/\\|/g' | cut -c1-110)
    row="- | - | - | - | - | exit $STATUS: $why"
  fi
  rows+=("| $name | $row | $WALL | $RSS |")
  echo "${rows[-1]}" >&2
done
{
  echo "# polyhex hex on ../shared/meshes"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown), command: bash bench/hex.sh $OUT $CELLS (--corners 60); columns by ../shared/checks/hexcheck.py"
  echo
  echo "| model | hexes | min SJ | mean SJ | inverted | Hausdorff / diag | volume ratio | wall s | peak MB |"
  echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
  printf '%s\n' "${rows[@]}"
} > "$OUT"
cat "$OUT"
