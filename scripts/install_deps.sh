#!/usr/bin/env bash
# Installs the Debian 12 packages the stack needs, only those still missing.
# Debian 12 ships ROS 1 itself under /usr (no /opt/ros); see README "Set-up".
set -euo pipefail
export PATH=/usr/bin:/bin:/usr/sbin:/sbin:$PATH
export DEBIAN_FRONTEND=noninteractive

PACKAGES=(
  build-essential cmake catkin ros-message-generation ros-message-runtime
  libroscpp-dev python3-rospy python3-roslaunch python3-rosmaster rosout rosbash
  python3-rostest librostest-dev
  python3-rosnode python3-rostopic python3-rosservice python3-rosparam
  ros-std-msgs libstd-msgs-dev python3-std-msgs
  ros-geometry-msgs libgeometry-msgs-dev python3-geometry-msgs
  ros-nav-msgs libnav-msgs-dev python3-nav-msgs
  ros-visualization-msgs libvisualization-msgs-dev python3-visualization-msgs
  ros-tf2-msgs libtf2-ros-dev python3-tf2-ros libtf2-geometry-msgs-dev
  ros-std-srvs libstd-srvs-dev python3-std-srvs
  libopencv-dev libboost-dev libboost-program-options-dev libyaml-cpp-dev libgtest-dev
  libbenchmark-dev
  python3-numpy python3-scipy python3-matplotlib python3-yaml python3-distributed python3-dask
  # the live views (rviz:=true of every launch file, through rviz_view)
  rviz
  # fleet guidance: robots driven through move_base actions
  libactionlib-dev python3-actionlib ros-actionlib-msgs libactionlib-msgs-dev python3-actionlib-msgs
  ros-move-base-msgs libmove-base-msgs-dev python3-move-base-msgs
  # fuzzing of the readers (make fuzz): libFuzzer with AddressSanitizer and UBSan
  clang libfuzzer-14-dev libclang-rt-14-dev
  # the browser study: web server, 3-D page, database, headless browser tests
  python3-tornado libjs-three sqlite3 postgresql python3-psycopg2
  chromium chromium-driver python3-selenium
)

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PACKAGES[@]} Debian packages present"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "install_deps: missing packages (${missing[*]}); run as root or install them with apt-get" >&2
  exit 1
fi
echo "install_deps: installing ${#missing[@]} missing packages: ${missing[*]}"
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
