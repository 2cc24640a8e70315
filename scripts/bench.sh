#!/usr/bin/env bash
# make bench: runs every benchmark program built from test/benchmarks/ and the study server's
# load test (test/benchmarks/bench_study_load.py: 20 participants for 120 s; STUDY_LOAD_ARGS
# other flags) and collects their tables into docs/benchmarks.md with the machine they ran on. Only the generated section
# between the lines BEGIN_MARK and END_MARK (below) is replaced; the hand-written rest of the
# page is kept (the section is appended when the markers are missing).
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
cd "$(dirname "$0")/.."
BUILD_DIR=${BUILD_DIR:-build}
# The benchmark programs are built outside devel/lib (cmake/core_tests.cmake: rosrun does not
# offer them).
bin_dir="$BUILD_DIR/bench"
if [ ! -f "$BUILD_DIR/devel/setup.bash" ]; then
  echo "bench: $BUILD_DIR/devel/setup.bash not found: run 'make build' first" >&2
  exit 1
fi
# bench_scale draws its buildings with scripts/make_building.py, which imports the package's
# Python modules from the devel space.
set +u
# shellcheck disable=SC1091
source "$BUILD_DIR/devel/setup.bash"
set -u
out=docs/benchmarks.md
BEGIN_MARK='<!-- BEGIN GENERATED: make bench -->'
END_MARK='<!-- END GENERATED -->'
tmp=$(mktemp)
page=$(mktemp "$out.XXXXXX")
trap 'rm -f "$tmp" "$page"' EXIT
{
  echo "Written by \`make bench\` on $(date -u +%Y-%m-%d): $(nproc) cores, $(awk '/MemTotal/ {printf "%.0f GiB", $2/1048576}' /proc/meminfo) memory, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')."
  echo "Each section says what it times (medians of repeated runs inside the program); peak memory is the maximum resident set of the benchmark process."
  echo
} > "$tmp"
found=0
# bench_pipeline's table (the whole job per map) comes first; the detailed ones follow.
for bench in "$bin_dir"/bench_pipeline $(ls "$bin_dir"/bench_* | grep -v '/bench_pipeline$'); do
  [ -x "$bench" ] || continue
  found=1
  name=$(basename "$bench")
  echo "== $name" >&2
  echo "## $name" >> "$tmp"
  echo >> "$tmp"
  "$bench" | tee -a "$tmp"
  echo >> "$tmp"
done
if [ "$found" -eq 0 ]; then
  echo "bench: no benchmark programs in $bin_dir (run make build first)" >&2
  exit 1
fi
# The load test fails (exit 1) on a lost sample, not on a missed speed target; its table (with
# the failing row) is written all the same, and make bench then exits 1.
echo "== bench_study_load" >&2
{ echo "## bench_study_load"; echo; } >> "$tmp"
load_status=0
# shellcheck disable=SC2086
/usr/bin/python3 test/benchmarks/bench_study_load.py --participants 20 --seconds 120 --header \
  ${STUDY_LOAD_ARGS:-} | tee -a "$tmp" || load_status=$?
echo >> "$tmp"
# The page with the generated section replaced: the lines before BEGIN_MARK, the marker, the new
# section, END_MARK and the lines after it.
if [ -f "$out" ] && grep -qxF "$BEGIN_MARK" "$out" && grep -qxF "$END_MARK" "$out"; then
  awk -v begin="$BEGIN_MARK" -v end="$END_MARK" -v section="$tmp" '
    $0 == begin { print; while ((getline line < section) > 0) print line; skipping = 1; next }
    $0 == end { skipping = 0 }
    !skipping { print }' "$out" > "$page"
else
  { [ -f "$out" ] && cat "$out" && echo; echo "$BEGIN_MARK"; cat "$tmp"; echo "$END_MARK"; } > "$page"
fi
chmod 644 "$page"
mv "$page" "$out"
trap 'rm -f "$tmp"' EXIT
echo "bench: table written to $out"
if [ "$load_status" -ne 0 ]; then
  echo "bench: FAILED: bench_study_load exited $load_status (see its message above)" >&2
  exit 1
fi
