#!/usr/bin/env bash
# The whole pipeline on one SLAM-made map: preprocessing + graph (build_graph, stage pictures),
# the sanity rules (check_graph), the policies of every goal (solve_policies, or the Dask runner),
# and simulated guidance episodes (evaluate, the paper's Experiment 1 protocol).
#
# Usage: scripts/real_map_pipeline.sh MAP.yaml OUT_DIR [options]
#   --preset NAME     graph preset (default slam: a SLAM-made map; paper: the paper's algorithm)
#   --config FILE     parameter file (name: value, as build_graph --print-params writes; with
#                     'preset: NAME' in it unless --preset is given), for build_graph and check_graph
#   --model NAME      exp1 (default) or exp2 (30 m range, no placement at the current node)
#   --robots R        maxRobots of the policies; episodes run with 1..R robots (default 5)
#   --episodes N      random problem instances for evaluate (default 50)
#   --seed S          seed of the instances and episodes (default 0)
#   --threads T       threads for solve_policies and evaluate (default 2)
#   --dask-workers N  solve the policies with scripts/dask_solve_policies.py on a local Dask
#                     cluster of N workers instead of one solve_policies run
#   --bin-dir DIR     folder of the built tools (default: found from CMAKE_PREFIX_PATH or build/)
#
# Any map works: no entry per map is needed. The summary is titled by the map file's stem.
# The map is read where it is (reference maps are never copied into the repository). Writes into
# OUT_DIR: graph.yaml, stages/*.png, check.txt + check.png (sanity report; a failed rule is
# reported, not fatal), map_checked.yaml/.pgm (the preprocessed map the graph was built on, used
# for visibility by the later steps), policies/ (goal_<id>.policy + index.yaml), episodes/
# (instances.csv, summary.csv, summary.md), pipeline.log. Exit status 0 when every step ran.
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
repo=$(cd "$(dirname "$0")/.." && pwd)

usage() { sed -n '2,24p' "$0" | sed 's/^# \{0,1\}//'; }
if [ $# -lt 2 ] || [ "${1:-}" = "--help" ] || [ "${1:-}" = "-h" ]; then usage; [ $# -ge 1 ] && [ "$1" != "--help" ] && [ "$1" != "-h" ] && exit 2; [ $# -lt 1 ] && exit 2; exit 0; fi
map=$1
out=$2
shift 2
map_name=$(basename "$map" .yaml)
preset=""
config=""
model=exp1
robots=5
episodes=50
seed=0
threads=2
dask_workers=0
bin_dir=""
while [ $# -gt 0 ]; do
  case "$1" in
    --preset) preset=$2; shift 2 ;;
    --config) config=$2; shift 2 ;;
    --model) model=$2; shift 2 ;;
    --robots) robots=$2; shift 2 ;;
    --episodes) episodes=$2; shift 2 ;;
    --seed) seed=$2; shift 2 ;;
    --threads) threads=$2; shift 2 ;;
    --dask-workers) dask_workers=$2; shift 2 ;;
    --bin-dir) bin_dir=$2; shift 2 ;;
    *) echo "real_map_pipeline: unknown option '$1' (see --help)" >&2; exit 2 ;;
  esac
done
for n in "$robots" "$episodes" "$seed" "$threads" "$dask_workers"; do
  [[ "$n" =~ ^[0-9]+$ ]] || { echo "real_map_pipeline: '$n' is not a non-negative integer" >&2; exit 2; }
done
[ "$robots" -ge 1 ] || { echo "real_map_pipeline: --robots must be >= 1" >&2; exit 2; }
[ -f "$map" ] || { echo "real_map_pipeline: map $map does not exist" >&2; exit 1; }

# The tools: --bin-dir, a catkin devel prefix on CMAKE_PREFIX_PATH, or a build folder here.
find_bin() {
  local c
  if [ -n "$bin_dir" ]; then echo "$bin_dir"; return; fi
  IFS=: read -r -a prefixes <<< "${CMAKE_PREFIX_PATH:-}"
  for c in "${prefixes[@]}"; do
    [ -n "$c" ] && [ -x "$c/lib/multi_robot_guidance/build_graph" ] && { echo "$c/lib/multi_robot_guidance"; return; }
  done
  for c in "$repo"/build/devel/lib/multi_robot_guidance "$repo"/build/*/devel/lib/multi_robot_guidance; do
    [ -x "$c/build_graph" ] && [ -x "$c/check_graph" ] && [ -x "$c/solve_policies" ] && [ -x "$c/evaluate" ] && { echo "$c"; return; }
  done
  echo ""
}
bin=$(find_bin)
for tool in build_graph check_graph solve_policies evaluate; do
  [ -n "$bin" ] && [ -x "$bin/$tool" ] || { echo "real_map_pipeline: $tool not found (build first, or give --bin-dir)" >&2; exit 1; }
done

# The graph parameters: the preset (slam unless --preset or the file's preset: say otherwise),
# then the parameter file; build_graph and check_graph read both the same way.
[ -z "$config" ] || [ -f "$config" ] || { echo "real_map_pipeline: --config $config does not exist" >&2; exit 1; }
[ -n "$preset" ] || [ -n "$config" ] || preset=slam
params=()
[ -z "$preset" ] || params+=(--preset "$preset")
[ -z "$config" ] || params+=(--config "$config")

mkdir -p "$out"
log="$out/pipeline.log"
: > "$log"
step() { echo "== $*" | tee -a "$log"; }
t0=$(date +%s.%N)

step "1. graph: build_graph ${params[*]}"
"$bin/build_graph" --map "$map" --out "$out/graph.yaml" --images "$out/stages" "${params[@]}" >> "$log"
grep -E "G[0-5]:|graph:" "$log" | tail -7

step "2. sanity: check_graph ${params[*]}"
set +e
"$bin/check_graph" --map "$map" --graph "$out/graph.yaml" --image "$out/check.png" \
  --write-map "$out/map_checked.yaml" "${params[@]}" > "$out/check.txt"
sanity_status=$?
set -e
[ "$sanity_status" -le 1 ] || { echo "real_map_pipeline: check_graph failed (status $sanity_status)" >&2; exit 1; }
grep -E "^(PASS|FAIL)" "$out/check.txt" | tee -a "$log"

step "3. policies: every goal, maxRobots $robots, model $model"
if [ "$dask_workers" -gt 0 ]; then
  # The runner imports the Python package multi_robot_guidance: when it is not on PYTHONPATH yet
  # (no sourced setup.bash), take the environment of the tools' devel or install space.
  if ! /usr/bin/python3 -c 'import multi_robot_guidance' 2>/dev/null && [ -f "$bin/../../setup.bash" ]; then
    set +u
    # shellcheck disable=SC1091
    source "$bin/../../setup.bash"
    set -u
  fi
  /usr/bin/python3 "$repo/scripts/dask_solve_policies.py" --map "$out/map_checked.yaml" --graph "$out/graph.yaml" \
    --out "$out/policies" --local-workers "$dask_workers" --max-robots "$robots" --model "$model" \
    --solve-policies "$bin/solve_policies" | tee -a "$log"
else
  "$bin/solve_policies" --map "$out/map_checked.yaml" --graph "$out/graph.yaml" --out "$out/policies" \
    --max-robots "$robots" --model "$model" --threads "$threads" --quiet | tee -a "$log"
fi
echo "$(ls "$out/policies" | grep -c '\.policy$') policy files in $out/policies" | tee -a "$log"

step "4. episodes: evaluate, $episodes instances, robots 1..$robots, seed $seed"
"$bin/evaluate" --map "$out/map_checked.yaml" --graph "$out/graph.yaml" --num-instances "$episodes" \
  --seed "$seed" --robots "1..$robots" --max-robots "$robots" --model "$model" --threads "$threads" \
  --out-dir "$out/episodes" --title "$map_name ($model)" --no-plot >> "$log"
cat "$out/episodes/summary.md" | tee -a "$log"
echo "real_map_pipeline: done in $(echo "$(date +%s.%N) - $t0" | bc -l | xargs printf '%.1f') s; sanity $( [ "$sanity_status" -eq 0 ] && echo 'all rules pass' || echo 'some rules FAIL (see check.txt)' )" | tee -a "$log"
