#!/usr/bin/env bash
# The browser study on the project's grid map (make study calls this): a roscore of its own on a
# free port, then launch/study.launch (map_publisher, policy_solver, study_server with
# studies/exp2_grid.yaml); study_server prints the participant URL and the preview URL. Ctrl-C stops
# everything. Arguments are passed to roslaunch (e.g. port:=8081 host:=0.0.0.0 db:=postgresql://...).
# Needs a built tree (make build).
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
export ROS_HOSTNAME=${ROS_HOSTNAME:-localhost}
ROOT=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
BUILD_DIR=${BUILD_DIR:-build}
case "${1:-}" in -h|--help) sed -n '2,6p' "$0"; exit 0 ;; esac
# shellcheck disable=SC1090,SC1091
set +u  # the ROS set-up scripts read unset variables
source "$ROOT/$BUILD_DIR/devel/setup.bash"
set -u
PORT=$(/usr/bin/python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])')
export ROS_MASTER_URI=http://localhost:$PORT
echo "study: roscore on port $PORT; the study_server prints the participant and preview URLs"
exec roslaunch -p "$PORT" multi_robot_guidance study.launch "$@"
