#!/usr/bin/env bash
# The README's second command: install what is needed, build with the tests, run the main job on
# the bundled example as the first command does (main-job.sh), then every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DPOLYHEX_BUILD_TESTS=ON
bash scripts/main-job.sh
cd build
ctest -j2 --output-on-failure --timeout 900
