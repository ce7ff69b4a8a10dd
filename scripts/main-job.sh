#!/usr/bin/env bash
# The main job on the bundled example, with the polyhex of build/ (quickstart.sh and test.sh run
# it after building): the generated bracket (genus 2) validated and meshed with hexes by the whole
# pipeline, its quality printed. Fails if any step fails.
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p out
./build/apps/polyhex example bracket -o out/bracket.obj
./build/apps/polyhex check out/bracket.obj
# 100 corners: the bracket's polycube needs 96 unsimplified (at 60 it is simplified and coarse).
./build/apps/polyhex hex out/bracket.obj -o out/bracket_hex.vtu --corners 100 \
  --report out/bracket_report.json --surface-quads out/bracket_quads.vtp --keep out/bracket_stages
./build/apps/polyhex quality out/bracket_hex.vtu
