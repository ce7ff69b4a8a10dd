#!/usr/bin/env bash
# The README's first command: install what is needed, build, and run the main job on a bundled
# example (main-job.sh): the generated bracket (genus 2) validated and meshed with hexes by the
# whole pipeline.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DPOLYHEX_BUILD_TESTS=OFF
bash scripts/main-job.sh
cat <<MSG

Result: $(pwd)/out/bracket_hex.vtu (all-hex mesh, cell data scaled_jacobian), its boundary quads
out/bracket_quads.vtp, the report out/bracket_report.json, and the stages (polycube domain,
surface map, tets) in out/bracket_stages/.
Open it in ParaView: paraview $(pwd)/out/bracket_hex.vtu   (or File > Open, then Apply; colour by
scaled_jacobian)
MSG
