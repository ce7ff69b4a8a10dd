#!/usr/bin/env bash
# The surface stage's initial map (--no-optimize; bench/optimize.sh runs Algorithm 1) on ../shared/meshes
# at budgets 8 (genus 0), 20 and 60: corners, facets,
# distortion, seconds, peak memory, and the verdict of the independent ../shared/checks/mapcheck.py;
# where budget 60 is refused, also at the smallest budget the refusal names.
#   bash bench/polycube.sh [OUT.md] [DIR]   (DIR: the surfaces, default ../shared/meshes; the
#   holdouts: bash bench/polycube.sh bench/holdout.md ../shared/peers/livesu2015, its *-boundary.off)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/polycube.md}
DIR=${2:-$SHARED/meshes}
rows=()
for m in "$DIR"/*.obj "$DIR"/*.off; do
  [ -e "$m" ] || continue
  case "$DIR" in *livesu2015*) case "$m" in *-boundary.off) ;; *) continue ;; esac ;; esac
  name=$(basename "$m")
  genus=$("$BIN" --quiet check --json "$m" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["genus"])')
  tris=$("$BIN" --quiet check --json "$m" | /usr/bin/python3 -c 'import json,sys; print(json.load(sys.stdin)["triangles"])')
  smallest=""
  for b in 8 20 60 next; do
    if [ "$b" = next ]; then
      [ -n "$smallest" ] || continue
      b=$smallest
    fi
    [ "$b" = 8 ] && [ "$genus" != 0 ] && continue
    d="$TMP/$name-$b"
    timed /dev/null "$TMP/err" "$BIN" --quiet polycube "$m" -o "$d" --corners "$b" --no-optimize
    if [ "$STATUS" = 0 ]; then
      row=$(/usr/bin/python3 "$SHARED/checks/mapcheck.py" "$d" --budget "$b" | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
print("%d | %d | %.3f | %.3f | %s" % (d["corners"], d["facets"], d["angle_distortion"], d["area_distortion"], "valid" if d["valid"] else "INVALID"))')
    else
      why=$(grep -v '^\s' "$TMP/err" | grep 'polyhex' | head -1 | sed 's/|/\\|/g' | cut -c1-120)
      row="- | - | - | - | exit $STATUS: $why"
      # Refused at 60: the budget the refusal names is run next.
      [ "$b" = 60 ] && smallest=$(grep -o 'the smallest has [0-9]*' "$TMP/err" | head -1 | grep -o '[0-9]*$' || true)
    fi
    rows+=("| $name | $tris | $genus | $b | $row | $WALL | $RSS |")
    echo "${rows[-1]}" >&2
  done
done
{
  echo "# polyhex polycube on $DIR"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown), command: bash bench/polycube.sh $OUT $DIR; verdict by ../shared/checks/mapcheck.py"
  echo
  echo "| model | triangles | genus | budget | corners | facets | angle | area | mapcheck | wall s | peak MB |"
  echo "| --- | ---: | :-: | ---: | ---: | ---: | ---: | ---: | --- | ---: | ---: |"
  printf '%s\n' "${rows[@]}"
} > "$OUT"
cat "$OUT"
