#!/usr/bin/env bash
# The README's second command: install what is needed, build with the tests, run every test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
bash scripts/build.sh -DPOLYHEX_BUILD_TESTS=ON
cd build
ctest -j2 --output-on-failure --timeout 900
