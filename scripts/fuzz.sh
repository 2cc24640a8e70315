#!/usr/bin/env bash
# make fuzz: builds the libFuzzer targets of the readers (test/fuzz/fuzz_*.cpp) with clang,
# AddressSanitizer and UndefinedBehaviorSanitizer in their own build folder, then runs each for
# SECONDS seconds on its seed corpus and dictionary; fails on any crash, hang (per-input
# timeout), leak, sanitizer report or out-of-memory, naming the input that did it.
# docs/fuzzing.md describes the targets, the corpus and how to add a failing input to it.
#
#   scripts/fuzz.sh [SECONDS]      (default: $FUZZ_SECONDS, else 60)
# Environment: FUZZ_BUILD_DIR (build-fuzz), FUZZ_TIMEOUT (seconds per input, 10),
# FUZZ_PARALLEL (targets run at once, 1), FUZZ_TARGETS (names, default all), JOBS (build jobs).
# Exit status: 0 clean, 1 a target failed (or the build), 77 clang or libFuzzer is missing
# (ctest counts that as skipped).
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
cd "$(dirname "$0")/.."
seconds=${1:-${FUZZ_SECONDS:-60}}
build=${FUZZ_BUILD_DIR:-build-fuzz}
timeout=${FUZZ_TIMEOUT:-10}
parallel=${FUZZ_PARALLEL:-1}
jobs=${JOBS:-$(nproc)}
if ! [[ "$seconds" =~ ^[1-9][0-9]*$ ]]; then
  echo "fuzz: SECONDS must be a positive integer, got '$seconds'" >&2
  exit 1
fi

# ---- clang with libFuzzer and the sanitizer runtimes, else skip ------------------------------
mkdir -p "$build"
probe_dir=$(mktemp -d "$build/probe.XXXXXX")
trap 'rm -rf "$probe_dir"' EXIT
echo 'extern "C" int LLVMFuzzerTestOneInput(const char*, unsigned long) { return 0; }' > "$probe_dir/probe.cpp"
if ! command -v clang++ > /dev/null ||
   ! clang++ -fsanitize=fuzzer,address,undefined "$probe_dir/probe.cpp" -o "$probe_dir/probe" 2> "$probe_dir/log"; then
  echo "fuzz: skipped: clang++ cannot build a libFuzzer target with AddressSanitizer and UBSan" \
       "(Debian packages clang, libfuzzer-14-dev, libclang-rt-14-dev):" >&2
  head -3 "$probe_dir/log" >&2 2> /dev/null || true
  exit 77
fi

# ---- build (incremental: configured once, then only what changed is rebuilt) ---------------
if [ ! -f "$build/CMakeCache.txt" ]; then
  cmake -S . -B "$build" -DMRG_WITH_ROS=OFF -DMRG_FUZZ=ON -DMRG_BUILD_TESTS=OFF \
    -DCMAKE_BUILD_TYPE=None -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
    "-DCMAKE_CXX_FLAGS=-O1 -g -fno-omit-frame-pointer -fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=all" \
    "-DCMAKE_EXE_LINKER_FLAGS=-fsanitize=address,undefined" > "$build/configure.log" ||
    { cat "$build/configure.log" >&2; exit 1; }
fi
cmake --build "$build" --target fuzz_targets solve_policies -j"$jobs" > "$build/build.log" 2>&1 ||
  { tail -40 "$build/build.log" >&2; echo "fuzz: the build failed (log: $build/build.log)" >&2; exit 1; }

targets=${FUZZ_TARGETS:-$(cd test/fuzz && ls fuzz_*.cpp | sed 's/\.cpp$//')}

# ---- seeds made from the project's own files (rebuilt every run, not committed) ------------
seeds="$build/seeds"
rm -rf "$seeds"
/usr/bin/python3 test/fuzz/make_seeds.py "$seeds"
# Policy files: solve_policies (the sanitized build) for every goal of the small room's graph.
"$build/src/solve_policies" --map "$seeds/inputs/room.yaml" --graph "$seeds/inputs/graph.yaml" \
  --out "$seeds/inputs/policies" --max-robots 1 --quiet > "$build/seed_policies.log" 2>&1 ||
  { cat "$build/seed_policies.log" >&2; echo "fuzz: solve_policies failed on the seed inputs" >&2; exit 1; }
cp "$seeds/inputs/policies"/*.policy "$seeds/fuzz_policy_file/"

# ---- run -------------------------------------------------------------------------------------
export ASAN_OPTIONS=${ASAN_OPTIONS:-detect_leaks=1:allocator_may_return_null=0}
export UBSAN_OPTIONS=${UBSAN_OPTIONS:-print_stacktrace=1:halt_on_error=1}
mkdir -p "$build/logs"
run_target() {
  local target=$1
  local corpus="$build/corpus/$target" artifacts="$build/artifacts/$target"
  mkdir -p "$corpus" "$artifacts"
  # The first corpus folder receives what the run finds (kept for later runs); the seeds and the
  # committed corpus are only read.
  "$build/$target" -max_total_time="$seconds" -timeout="$timeout" -rss_limit_mb=2048 \
    -detect_leaks=1 -print_final_stats=1 -dict="test/fuzz/$target.dict" \
    -artifact_prefix="$artifacts/" "$corpus" "$seeds/$target" "test/fuzz/corpus/$target" \
    > "$build/logs/$target.log" 2>&1
}
declare -A pid_of
failed=()
report() {
  local target=$1 status=$2
  echo "== $target ($seconds s): $(grep -E '^#[0-9]+[[:space:]]+DONE' "$build/logs/$target.log" | tail -1)"
  grep '^stat::' "$build/logs/$target.log" | sed 's/^/   /' || true
  if [ "$status" -ne 0 ]; then
    failed+=("$target")
    echo "fuzz: $target FAILED (exit $status); its log: $build/logs/$target.log" >&2
    grep -E 'ERROR: |SUMMARY: |runtime error|Test unit written' "$build/logs/$target.log" | head -8 >&2 || true
    echo "fuzz: the failing input is in $build/artifacts/$target/ (reproduce: $build/$target FILE;" \
         "once fixed, add it to test/fuzz/corpus/$target/, see docs/fuzzing.md)" >&2
  fi
}
running=()
for target in $targets; do
  run_target "$target" &
  pid_of[$target]=$!
  running+=("$target")
  if [ ${#running[@]} -ge "$parallel" ]; then
    status=0; wait "${pid_of[${running[0]}]}" || status=$?
    report "${running[0]}" "$status"
    running=("${running[@]:1}")
  fi
done
for target in "${running[@]}"; do
  status=0; wait "${pid_of[$target]}" || status=$?
  report "$target" "$status"
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: ${#failed[@]} target(s) failed: ${failed[*]}" >&2
  exit 1
fi
echo "fuzz: every target ran $seconds s clean"
