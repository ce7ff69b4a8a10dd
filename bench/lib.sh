# Shared by the benchmark scripts (sourced from the repository root): the binary $BIN, the shared
# folder $SHARED, a scratch directory $TMP removed on exit, the models $MODELS, and timed: run a
# command under GNU time -v and read its wall time and peak memory.
#   Usage: timed OUTFILE ERRFILE command...; then $WALL (s), $RSS (MB), $STATUS.
BIN=${POLYHEX:-build/apps/polyhex}
SHARED=${POLYHEX_SHARED_DIR:-../shared}
TMP=$(mktemp -d)
# The meshes of $SHARED/meshes a benchmark runs on: POLYHEX_BENCH_MODELS (names, or none) or all.
MODELS=${POLYHEX_BENCH_MODELS:-$(cd "$SHARED/meshes" && ls *.obj *.off)}
[ "$MODELS" = none ] && MODELS=""
trap 'rm -rf "$TMP"' EXIT

timed() {
  local out=$1 err=$2
  shift 2
  STATUS=0
  /usr/bin/time -v "$@" >"$out" 2>"$err" || STATUS=$?
  WALL=$(awk -F': ' '/Elapsed \(wall clock\)/ {print $2}' "$err" | awk -F: '{ if (NF == 3) print $1*3600+$2*60+$3; else print $1*60+$2 }')
  RSS=$(awk -F': ' '/Maximum resident set size/ {printf "%.0f", $2/1024}' "$err")
}
