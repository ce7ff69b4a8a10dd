#!/usr/bin/env bash
# polyhex common on pairs of surfaces of one genus: the common polycube, the sum of the energies
# before and after the joint optimization, each map's angle / area distortion, and each map checked
# by the independent ../shared/checks/mapcheck.py (valid, facet coverage error), seconds, peak memory.
#   bash bench/common.sh [OUT.md]      (pairs: POLYHEX_BENCH_PAIRS, "A,B A,B ..." of paths under
#   ../shared, default the thesis's horse and cow and two bunnies)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/common.md}
PAIRS=${POLYHEX_BENCH_PAIRS:-"meshes/horse.off,meshes/spot.obj meshes/bunny.obj,peers/livesu2015/bunny-boundary.off"}
rows=()
for pair in $PAIRS; do
  a="$SHARED/${pair%%,*}" b="$SHARED/${pair##*,}"
  name="$(basename "${pair%%,*}") + $(basename "${pair##*,}")"
  timed /dev/null "$TMP/err" timeout 1200 "$BIN" --quiet common "$a" "$b" -o "$TMP/out"
  if [ "$STATUS" = 0 ]; then
    checks=""
    for k in 1 2; do
      rm -rf "$TMP/check" && mkdir "$TMP/check"
      cp "$TMP/out/domain.vtp" "$TMP/check/" && cp "$TMP/out/surface_map_$k.vtp" "$TMP/check/surface_map.vtp"
      checks+=$(/usr/bin/python3 "$SHARED/checks/mapcheck.py" "$TMP/check" | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
print("%s %.0e" % ("valid" if d["valid"] else "INVALID", d["coverage_error"]), end="")')" | "
    done
    row=$(/usr/bin/python3 -c '
import json, sys
r = json.load(open(sys.argv[1]))
o = r["optimization"]; s = r["surfaces"]
d = lambda m: "%.2f / %.2f -> %.2f / %.2f" % (m["initial"]["angle_distortion"], m["initial"]["area_distortion"],
                                              m["final"]["angle_distortion"], m["final"]["area_distortion"])
print("%d | %.2f -> %.2f | %s | %s" % (r["polycube"]["corners"], o["energy"]["initial"], o["energy"]["final"], d(s[0]), d(s[1])))' "$TMP/out/report.json")
    rows+=("| $name | $row | $checks$WALL | $RSS |")
  else
    why=$(grep 'polyhex' "$TMP/err" | head -1 | sed 's/|/\\|/g' | cut -c1-110)
    rows+=("| $name | exit $STATUS: $why | - | - | - | - | - | $WALL | $RSS |")
  fi
  echo "${rows[-1]}" >&2
done
{
  echo "# polyhex common"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD), command: \`bash bench/common.sh OUT\`"
  echo
  echo "| pair | corners | energy sum | first: angle / area | second: angle / area | first map | second map | wall s | peak MB |"
  echo "| --- | ---: | --- | --- | --- | --- | --- | ---: | ---: |"
  printf '%s\n' "${rows[@]}"
} >"$OUT"
echo "wrote $OUT" >&2
