#!/usr/bin/env bash
# The project end to end (make demo calls this; `make demo DEMO_ARGS=--quick` for a short run):
#   1. topological graphs of the project maps, with pictures of every build stage (build_graph)
#   2. value-iteration policies of the live-episode map (solve_policies)
#   3. one live guidance episode through the ROS nodes (own roscore on a free port), each robot
#      placement printed as it happens
#   4. Experiment 1 of the paper on the three evaluation maps (grid, barricades, open_spaces):
#      1000 random instances each (--quick: 100), both policies, 1..5 robots; summary tables
#      and Fig. 4-style plots
#   5. when the reference data is present ($MRG_REFERENCE_DIR, default ../shared/reference beside
#      the checkout): the same on the paper's maps and instances, compared with the paper's table
# Everything goes to results/ (or --results DIR). Needs a built tree (make build).
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}

ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-build}
RESULTS=$ROOT/results
INSTANCES=1000
THREADS=${THREADS:-0}
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) INSTANCES=100 ;;
    --instances) INSTANCES=$2; shift ;;
    --results) RESULTS=$(realpath -m "$2"); shift ;;
    --build-dir) BUILD_DIR=$2; shift ;;
    -h|--help) sed -n '2,13p' "$0"; exit 0 ;;
    *) echo "demo: unknown option '$1' (--quick, --instances N, --results DIR, --build-dir DIR)" >&2; exit 2 ;;
  esac
  shift
done
case "$BUILD_DIR" in /*) ;; *) BUILD_DIR=$ROOT/$BUILD_DIR ;; esac
if [ ! -f "$BUILD_DIR/devel/setup.bash" ]; then
  echo "demo: $BUILD_DIR/devel/setup.bash not found: run 'make build' first" >&2
  exit 1
fi
# setup.bash reads unset variables
set +u
# shellcheck disable=SC1091
source "$BUILD_DIR/devel/setup.bash"
set -u
BIN=$BUILD_DIR/devel/lib/multi_robot_guidance
for tool in build_graph solve_policies evaluate; do
  [ -x "$BIN/$tool" ] || { echo "demo: $BIN/$tool is not built (make build)" >&2; exit 1; }
done
mkdir -p "$RESULTS"
T0=$(date +%s)
step() { echo; echo "=== $* ($(( $(date +%s) - T0 )) s)"; }

# ---- 1. graphs -------------------------------------------------------------------------------
step "1. topological graphs of the project maps (build_graph)"
mkdir -p "$RESULTS/graphs"
for map in grid barricades open_spaces fig1; do
  "$BIN/build_graph" --map "$ROOT/maps/$map.yaml" --out "$RESULTS/graphs/$map.yaml" \
    --images "$RESULTS/graphs/${map}_stages" | tail -n 1
done

# ---- 2. policies -----------------------------------------------------------------------------
LIVE_MAP=grid
step "2. VI policies of every goal of $LIVE_MAP (solve_policies)"
"$BIN/solve_policies" --map "$ROOT/maps/$LIVE_MAP.yaml" --graph "$RESULTS/graphs/$LIVE_MAP.yaml" \
  --out "$RESULTS/policies/$LIVE_MAP" --threads "$THREADS" --quiet
ls "$RESULTS/policies/$LIVE_MAP" | grep -c '\.policy$' | sed 's/^/policy files: /'

# ---- 3. live episode -------------------------------------------------------------------------
step "3. one live guidance episode through the ROS nodes"
PORT=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("localhost", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$PORT
LOG_DIR=$RESULTS/live_episode
mkdir -p "$LOG_DIR"
PIDS=()
cleanup() {
  local pid
  for pid in "${PIDS[@]:-}"; do
    [ -n "$pid" ] && kill "$pid" 2>/dev/null || true
  done
  for pid in "${PIDS[@]:-}"; do
    [ -n "$pid" ] && wait "$pid" 2>/dev/null || true
  done
  PIDS=()
}
trap cleanup EXIT INT TERM
roscore -p "$PORT" >"$LOG_DIR/roscore.log" 2>&1 &
PIDS+=($!)
for _ in $(seq 100); do rostopic list >/dev/null 2>&1 && break; sleep 0.1; done
read -r START GOAL ROBOTS <<<"0 24 2"
roslaunch multi_robot_guidance guidance_episode.launch graph:="$RESULTS/graphs/$LIVE_MAP.yaml" \
  map:="$ROOT/maps/$LIVE_MAP.yaml" policy_dir:="$RESULTS/policies/$LIVE_MAP" goal:=$GOAL \
  auto_start:=false speed:=8.0 >"$LOG_DIR/roslaunch.log" 2>&1 &
PIDS+=($!)
echo "roscore on port $PORT; nodes: map_publisher, policy_solver, guidance_controller, simulated_human"
echo "episode on $LIVE_MAP: start node $START, goal $GOAL, $ROBOTS robots, VI policy (the person walks at 8 m/s):"
/usr/bin/python3 "$ROOT/scripts/watch_guidance.py" --start $START --dir 0 --goal $GOAL --robots $ROBOTS \
  --timeout 180 | tee "$LOG_DIR/episode.txt" || echo "demo: the live episode did not reach the goal (see $LOG_DIR)"
cleanup
trap - EXIT INT TERM
unset ROS_MASTER_URI

# ---- 4. Experiment 1 on the project maps ---------------------------------------------------------
step "4. Experiment 1 on the project maps ($INSTANCES instances each)"
RUNS=()
for map in grid barricades open_spaces; do
  echo "--- $map"
  "$BIN/evaluate" --map "$ROOT/maps/$map.yaml" --graph "$RESULTS/graphs/$map.yaml" \
    --num-instances "$INSTANCES" --seed 0 --threads "$THREADS" --title "$map" \
    --out-dir "$RESULTS/exp1/$map" --plot-script "$ROOT/scripts/plot_experiment.py" >/dev/null
  RUNS+=(--run "$map=$RESULTS/exp1/$map")
done
/usr/bin/python3 "$ROOT/scripts/summarize_experiment.py" tables "${RUNS[@]}" --out "$RESULTS/exp1/summary.md"
/usr/bin/python3 "$ROOT/scripts/plot_experiment.py" \
  --summary "$RESULTS/exp1/grid" --summary "$RESULTS/exp1/barricades" --summary "$RESULTS/exp1/open_spaces" \
  --title "Experiment 1 on the project maps ($INSTANCES instances each)" --out "$RESULTS/exp1/exp1_project_maps.png"
cat "$RESULTS/exp1/summary.md"

# ---- 5. the paper's maps -----------------------------------------------------------------------
# The reference data (the authors' maps, graphs, instances), read where it is.
REF=${MRG_REFERENCE_DIR:-$ROOT/../shared/reference}
if [ -f "$REF/README.md" ] && [ -d "$REF/exp1" ]; then
  step "5. Experiment 1 on the paper's maps, graphs and first 200 instances (reference data)"
  REF_RUNS=()
  REF_INST=()
  for map in map1 map2 map3; do
    "$BIN/evaluate" --map "$REF/maps/$map.yaml" --graph "$REF/graphs/$map.yaml" \
      --instances "$REF/exp1/${map}_instances_000-199.csv" --seed 0 --threads "$THREADS" \
      --title "$map (paper)" --out-dir "$RESULTS/reference/$map" \
      --plot-script "$ROOT/scripts/plot_experiment.py" >/dev/null
    REF_RUNS+=(--run "$map=$RESULTS/reference/$map")
    REF_INST+=(--reference-instances "$map=$REF/exp1/${map}_instances_000-199.csv")
  done
  /usr/bin/python3 "$ROOT/scripts/summarize_experiment.py" compare --reference-readme "$REF/README.md" \
    "${REF_RUNS[@]}" "${REF_INST[@]}" --out "$RESULTS/reference/comparison.md" \
    --reference-summary-dir "$RESULTS/reference/paper"
  /usr/bin/python3 "$ROOT/scripts/plot_experiment.py" \
    --summary "$RESULTS/reference/map1" --summary "$RESULTS/reference/map2" --summary "$RESULTS/reference/map3" \
    --reference "$RESULTS/reference/paper/map1" --reference "$RESULTS/reference/paper/map2" \
    --reference "$RESULTS/reference/paper/map3" \
    --label map1 --label map2 --label map3 --reference-label "paper (1000 instances)" \
    --title "Paper's maps and graphs, their first 200 instances: ours (bars) vs the paper's table (diamonds)" \
    --out "$RESULTS/reference/exp1_reference.png"
  tail -n 1 "$RESULTS/reference/comparison.md"
else
  step "5. skipped: no reference data at $REF (set MRG_REFERENCE_DIR)"
fi

step "done"
echo "results in $RESULTS:"
echo "  graphs/        graph YAML and stage pictures of each project map"
echo "  policies/      VI policy files of $LIVE_MAP"
echo "  live_episode/  the live episode (episode.txt) and the node logs"
echo "  exp1/          Experiment 1: summary.md, exp1_project_maps.png, per map instances.csv, summary.csv/.md, exp1.png"
[ -d "$RESULTS/reference" ] && echo "  reference/     the paper's maps: comparison.md with the paper's table, exp1_reference.png"
exit 0
