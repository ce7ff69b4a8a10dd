#!/usr/bin/env bash
# How far the outcome of `polyhex hex` moves with round-off: each model meshed again from K copies
# of its surface with every vertex moved by up to AMPLITUDE of the bounding-box diagonal (a fixed
# random draw per copy; 1e-9 by default, far below any feature), the first copy unmoved. Columns by
# ../shared/checks/hexcheck.py: the least / median / largest over the K runs. A change to the
# pipeline is a change only when it moves the figures beyond this spread.
#   bash bench/spread.sh [OUT.md] [CELLS] [K] [AMPLITUDE]      (models: POLYHEX_BENCH_MODELS, default all)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/spread.md}
CELLS=${2:-10000}
K=${3:-3}
AMPLITUDE=${4:-1e-9}
rows=()
for name in $MODELS; do
  m="$SHARED/meshes/$name"
  results="$TMP/$name.results"
  : > "$results"
  for copy in $(seq 0 $((K - 1))); do
    surface="$TMP/copy.off"
    /usr/bin/python3 - "$m" "$surface" "$copy" "$AMPLITUDE" <<'PY'
import sys
import numpy as np
src, dst, copy, amplitude = sys.argv[1], sys.argv[2], int(sys.argv[3]), float(sys.argv[4])
points, faces = [], []
if src.endswith(".obj"):
    for line in open(src):
        w = line.split()
        if w and w[0] == "v":
            points.append([float(x) for x in w[1:4]])
        elif w and w[0] == "f":
            ids = [int(x.split("/")[0]) for x in w[1:]]
            faces.append([i - 1 if i > 0 else len(points) + i for i in ids])
else:  # OFF: header, counts, vertices, faces; comments after '#'
    words = " ".join(l.split("#")[0] for l in open(src)).split()
    nv, nf = int(words[1]), int(words[2])
    at = 4
    for _ in range(nv):
        points.append([float(x) for x in words[at:at + 3]])
        at += 3
    for _ in range(nf):
        n = int(words[at])
        faces.append([int(x) for x in words[at + 1:at + 1 + n]])
        at += 1 + n
points = np.array(points)
triangles = [(f[0], f[k], f[k + 1]) for f in faces for k in range(1, len(f) - 1)]
if copy > 0:
    diagonal = np.linalg.norm(points.max(axis=0) - points.min(axis=0))
    points = points + amplitude * diagonal * np.random.RandomState(copy).uniform(-1, 1, points.shape)
with open(dst, "w") as f:
    f.write("OFF\n%d %d 0\n" % (len(points), len(triangles)))
    for p in points:
        f.write("%.17g %.17g %.17g\n" % tuple(p))
    for t in triangles:
        f.write("3 %d %d %d\n" % tuple(t))
PY
    timed /dev/null "$TMP/err" timeout 900 "$BIN" --quiet hex "$surface" -o "$TMP/hex.vtu" --cells "$CELLS" --corners 60
    if [ "$STATUS" = 0 ]; then
      /usr/bin/python3 "$SHARED/checks/hexcheck.py" "$TMP/hex.vtu" --surface "$m" | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
print(d["inverted"], d["min_sj"], d["mean_sj"], d["hausdorff_rel"], sys.argv[1])' "$WALL" >> "$results"
    else
      echo "failed" >> "$results"
    fi
  done
  row=$(/usr/bin/python3 - "$results" <<'PY'
import sys
import numpy as np
lines = [l.split() for l in open(sys.argv[1])]
ok = np.array([[float(x) for x in l] for l in lines if l[0] != "failed"])
failed = sum(1 for l in lines if l[0] == "failed")
if len(ok) == 0:
    print("%d | - | - | - | - | - | %d" % (len(lines), failed))
else:
    cell = lambda c, f: " / ".join(f % v for v in (ok[:, c].min(), np.median(ok[:, c]), ok[:, c].max()))
    print("%d | %s | %s | %s | %s | %.0f | %d" % (len(lines), cell(0, "%d"), cell(1, "%.3f"), cell(2, "%.3f"),
                                                cell(3, "%.4f"), np.median(ok[:, 4]), failed))
PY
)
  rows+=("| $name | $row |")
  echo "${rows[-1]}" >&2
done
{
  echo "# How far polyhex hex moves with round-off"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown), command: bash bench/spread.sh $OUT $CELLS $K $AMPLITUDE (--corners 60); each cell the least / median / largest over the runs, by ../shared/checks/hexcheck.py; the first run is of the surface as it is, the others of copies with every vertex moved by up to $AMPLITUDE of the bounding-box diagonal"
  echo
  echo "| model | runs | inverted | min SJ | mean SJ | Hausdorff / diag | median wall s | failed |"
  echo "| --- | ---: | --- | --- | --- | --- | ---: | ---: |"
  printf '%s\n' "${rows[@]}"
} > "$OUT"
cat "$OUT"
