#!/usr/bin/env bash
# The README's first command: install what is needed, build, and run the main job on a bundled
# example. Until the hex stage lands, the main job validates the generated example surface.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DPOLYHEX_BUILD_TESTS=OFF
mkdir -p out
./build/apps/polyhex example bracket -o out/bracket.obj
./build/apps/polyhex example bracket -o out/bracket.vtp
./build/apps/polyhex check out/bracket.obj
cat <<MSG

Result: $(pwd)/out/bracket.obj (and out/bracket.vtp for ParaView).
Open it in ParaView: paraview $(pwd)/out/bracket.vtp   (or File > Open, then Apply)
MSG
