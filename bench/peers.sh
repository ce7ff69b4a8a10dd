#!/usr/bin/env bash
# polyhex against its peers, every column by the independent ../shared/checks/hexcheck.py:
#  1. each mesh of ../shared/meshes: polyhex hex (--cells CELLS, --corners 60) versus Gmsh's
#     all-hex subdivision of the same surface at a size giving about as many hexes (Gmsh from
#     Debian: ClassifySurfaces, CreateGeometry, a volume from the surface loop,
#     Mesh.SubdivisionAlgorithm = 2; the size is calibrated by one trial run);
#  2. each published polycube hex mesh of ../shared/peers/livesu2015 (Livesu et al. 2015) versus
#     polyhex hex on its NAME-boundary.off at about the published hex count.
#   bash bench/peers.sh [OUT.md] [CELLS]
#   (POLYHEX_BENCH_MODELS / POLYHEX_PEER_MODELS choose the models; =none skips part 1 / part 2)
set -euo pipefail
cd "$(dirname "$0")/.."
. bench/lib.sh
OUT=${1:-bench/peers.md}
CELLS=${2:-10000}
PY=/usr/bin/python3
CHECK="$SHARED/checks/hexcheck.py"

# "hexes | min | mean | inverted | Hausdorff" of a hex mesh against its surface (Gmsh 4.8's
# subdivision leaves some nodes at 1e21, used by its hexes, when a reparametrized surface fails:
# such a Hausdorff distance is printed as is)
quality() {
  "$PY" "$CHECK" "$1" --surface "$2" | "$PY" -c '
import json, sys
d = json.load(sys.stdin)
h = d["hausdorff_rel"]
print("%d | %.3f | %.3f | %d | %s" % (d["cells"], d["min_sj"], d["mean_sj"], d["inverted"], "%.4f" % h if h < 10 else "%.1e" % h))'
}

# Gmsh's subdivision hex mesh of surface $1 (STL in $2) at size $3 into $4
gmsh_hex() {
  cat > "$TMP/g.geo" <<EOF
Merge "$2";
ClassifySurfaces{40*Pi/180, 1, 1, Pi};
CreateGeometry;
Surface Loop(1) = Surface{:};
Volume(1) = {1};
Mesh.SubdivisionAlgorithm = 2;
Mesh.MeshSizeMin = $3;
Mesh.MeshSizeMax = $3;
EOF
  timed "$TMP/gmsh.out" "$TMP/gmsh.err" timeout 600 gmsh "$TMP/g.geo" -3 -o "$4" -format msh4
}

# The hexes of Gmsh's $1 without the nodes no hex uses (Gmsh keeps the reparametrization's
# nodes, some far off, which would count in the Hausdorff distance), as VTU $2.
gmsh_clean() {
  "$PY" -c '
import sys, meshio, numpy as np
m = meshio.read(sys.argv[1])
H = np.concatenate([c.data for c in m.cells if c.type == "hexahedron"]) if any(c.type == "hexahedron" for c in m.cells) else None
if H is None or len(H) == 0: sys.exit(1)
used = np.unique(H); remap = -np.ones(len(m.points), dtype=np.int64); remap[used] = np.arange(len(used))
meshio.write(sys.argv[2], meshio.Mesh(m.points[used], [("hexahedron", remap[H])]))' "$1" "$2"
}

gmsh_rows=()
for name in $MODELS; do
  m="$SHARED/meshes/$name"
  timed /dev/null "$TMP/err" timeout 600 "$BIN" --quiet hex "$m" -o "$TMP/p.vtu" --cells "$CELLS" --corners 60
  if [ "$STATUS" = 0 ]; then
    prow="$(quality "$TMP/p.vtu" "$m") | $WALL | $RSS"
    target=$("$PY" "$CHECK" "$TMP/p.vtu" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["cells"])')
  else
    prow="exit $STATUS | - | - | - | - | $WALL | $RSS"
    target=$((CELLS * 137 / 100))  # the hex count of --cells with padding, as measured on bunny
  fi
  # Gmsh: a first run at 1/20 of the diagonal, then the size scaled to the target hex count
  # (up to 3 more runs, until within 15%).
  "$PY" -c '
import sys, vtk
sys.path.insert(0, sys.argv[3])
import hexcheck
s = hexcheck.read_surface(sys.argv[1])
w = vtk.vtkSTLWriter(); w.SetFileName(sys.argv[2]); w.SetInputData(s); w.SetFileTypeToBinary(); w.Write()
b = s.GetBounds()
print(((b[1]-b[0])**2 + (b[3]-b[2])**2 + (b[5]-b[4])**2) ** 0.5)' "$m" "$TMP/s.stl" "$SHARED/checks" > "$TMP/diag"
  size=$("$PY" -c "print(float(open('$TMP/diag').read()) / 20)")
  grow=""
  for trial in 1 2 3 4; do
    gmsh_hex "$m" "$TMP/s.stl" "$size" "$TMP/g.msh"
    if [ "$STATUS" != 0 ] || ! gmsh_clean "$TMP/g.msh" "$TMP/g.vtu"; then
      why=$(cat "$TMP/gmsh.out" "$TMP/gmsh.err" | grep -m1 '^Error' | sed 's/|/\\|/g' | cut -c1-80)
      grow="exit $STATUS: ${why:-no hexes} | - | - | - | - | - | -"
      break
    fi
    count=$("$PY" "$CHECK" "$TMP/g.vtu" | "$PY" -c 'import json,sys; print(json.load(sys.stdin)["cells"])')
    grow="$(quality "$TMP/g.vtu" "$m") | $WALL | $RSS"
    ok=$("$PY" -c "print(int(abs($count / $target - 1) <= 0.15))")
    [ "$ok" = 1 ] && break
    size=$("$PY" -c "print($size * ($count / $target) ** (1 / 3))")
  done
  gmsh_rows+=("| $name | polyhex | $prow |" "| | Gmsh | $grow |")
  printf '%s\n' "${gmsh_rows[-2]}" "${gmsh_rows[-1]}" >&2
done

peer_rows=()
peers=${POLYHEX_PEER_MODELS:-$(cd "$SHARED/peers/livesu2015" && ls *.mesh | sed 's/\.mesh$//')}
[ "$peers" = none ] && peers=""
for name in $peers; do
  s="$SHARED/peers/livesu2015/$name-boundary.off"
  published=$(quality "$SHARED/peers/livesu2015/$name.mesh" "$s")
  count=${published%% *}
  timed /dev/null "$TMP/err" timeout 900 "$BIN" --quiet hex "$s" -o "$TMP/l.vtu" --cells $((count * 100 / 137)) --corners 60
  if [ "$STATUS" = 0 ]; then
    prow="$(quality "$TMP/l.vtu" "$s") | $WALL | $RSS"
  else
    why=$(grep 'polyhex' "$TMP/err" | head -1 | sed 's/|/\\|/g' | cut -c1-90)
    prow="exit $STATUS: $why | - | - | - | - | $WALL | $RSS"
  fi
  peer_rows+=("| $name | Livesu 2015 | $published | - | - |" "| | polyhex | $prow |")
  printf '%s\n' "${peer_rows[-2]}" "${peer_rows[-1]}" >&2
done

{
  echo "# polyhex against its peers"
  echo
  echo "$(date -u +%Y-%m-%d), $(nproc) cores, $(git rev-parse --short HEAD 2>/dev/null || echo unknown), $(gmsh --version 2>&1 | head -1 | sed 's/^/Gmsh /'), command: bash bench/peers.sh $OUT $CELLS; every quality column by ../shared/checks/hexcheck.py (VTK), Hausdorff over the bounding-box diagonal"
  echo
  echo "## Gmsh all-hex subdivision at about polyhex's hex count"
  echo
  echo "| model | mesher | hexes | min SJ | mean SJ | inverted | Hausdorff / diag | wall s | peak MB |"
  echo "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
  printf '%s\n' "${gmsh_rows[@]}"
  if [ ${#peer_rows[@]} -gt 0 ]; then
    echo
    echo "## Published polycube hex meshes (../shared/peers/livesu2015) and polyhex at about their hex count"
    echo
    echo "| model | mesher | hexes | min SJ | mean SJ | inverted | Hausdorff / diag | wall s | peak MB |"
    echo "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"
    printf '%s\n' "${peer_rows[@]}"
  fi
} > "$OUT"
cat "$OUT"
