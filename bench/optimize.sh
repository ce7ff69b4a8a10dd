#!/usr/bin/env bash
# The thesis's Algorithm 1 (polyhex polycube, default rounds) on ../shared/meshes at budgets 8
# (genus 0), 20 and 60, as its Table 3-3: triangles, corners, angle and area distortion before and
# after, T1 (domain optimization) and T2 (corner optimization) seconds, and the verdict of
# ../shared/checks/mapcheck.py on the final map; then its Table 3-4: alpha 0.1 .. 1.5 on one model.
#   bash bench/optimize.sh [OUT.md] [ALPHA_MODEL] [ALPHA_BUDGET]   (models: POLYHEX_BENCH_MODELS, default all)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/optimize.md}
AMODEL=${2:-max-planck.obj}
ABUDGET=${3:-8}
summary='
import json, sys
r = json.load(open(sys.argv[1])); c = json.load(open(sys.argv[2])) if len(sys.argv) > 2 else None
s = r["surface_map"]; t = r["timings_s"]; o = s["corner_optimization"]
row = [r["polycube"]["corners"], "%.3f" % s["initial"]["angle_distortion"], "%.3f" % s["initial"]["area_distortion"],
       "%.3f" % s["final"]["angle_distortion"], "%.3f" % s["final"]["area_distortion"], s["iterations"],
       "%d / %d" % (s["domain_steps"], s["corner_steps"]), o["evaluations"],
       "%.3f / %.3f" % (o["seconds_per_evaluation"], o["seconds_from_scratch_map"]),
       "%.3f" % t["domain_optimization"], "%.1f" % t["map_optimization"]]
if c is not None: row.append("valid" if c["valid"] else "INVALID")
print(" | ".join(str(x) for x in row))'
rows=()
for name in $MODELS; do
  m="$SHARED/meshes/$name"
  info=$("$BIN" --quiet check --json "$m")
  genus=$(echo "$info" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["genus"])')
  tris=$(echo "$info" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["triangles"])')
  for b in 8 20 60; do
    [ "$b" = 8 ] && [ "$genus" != 0 ] && continue
    d="$TMP/$name-$b"
    timed /dev/null "$TMP/err" "$BIN" --quiet polycube "$m" -o "$d" --corners "$b"
    [ "$STATUS" = 0 ] || continue  # budgets below what the genus needs: see bench/polycube.md
    /usr/bin/python3 "$SHARED/checks/mapcheck.py" "$d" --budget "$b" > "$TMP/check.json" || true
    rows+=("| $name | $tris | $b | $(/usr/bin/python3 -c "$summary" "$d/report.json" "$TMP/check.json") | $WALL |")
    echo "${rows[-1]}" >&2
  done
done
alpha_rows=()
for a in 0.1 0.5 1.0 1.5; do
  d="$TMP/alpha-$a"
  "$BIN" --quiet polycube "$SHARED/meshes/$AMODEL" -o "$d" --corners "$ABUDGET" --alpha "$a"
  alpha_rows+=("| $a | $(/usr/bin/python3 -c "$summary" "$d/report.json") |")
  echo "${alpha_rows[-1]}" >&2
done
{
  echo "# Algorithm 1 (polyhex polycube) on ../shared/meshes"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown), command: bash bench/optimize.sh"
  echo
  echo "As the thesis's Table 3-3. Distortions are CONTRACT.md's (Tarini et al.), measured on our tessellations of the"
  echo "models, so compare at equal budgets only. Steps: accepted domain / corner optimizations."
  echo "s/eval: mean seconds of one corner-optimization evaluation / of one from-scratch layout and map."
  echo
  echo "| model | triangles | budget | corners | angle0 | area0 | angle | area | rounds | steps | evaluations | s/eval / scratch | T1 s | T2 s | mapcheck | wall s |"
  echo "| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- | ---: |"
  printf '%s\n' "${rows[@]}"
  echo
  echo "As the thesis's Table 3-4: --alpha on $AMODEL at budget $ABUDGET."
  echo
  echo "| alpha | corners | angle0 | area0 | angle | area | rounds | steps | evaluations | s/eval / scratch | T1 s | T2 s |"
  echo "| ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
  printf '%s\n' "${alpha_rows[@]}"
} > "$OUT"
cat "$OUT"
