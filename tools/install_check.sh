#!/bin/bash
# tools/install_check.sh ROOT BUILD: `catkin_make install` into BUILD/install, then the thesis
# scenario (vs_nav_sim/test/install_space.test) with only the install space sourced: no devel
# space, no source tree on any path. Its result goes with the other tests' (run_tests.py counts it).
set -euo pipefail
ROOT=$1
BUILD=$2
INSTALL="$BUILD/install"
RESULTS="$BUILD/build/test_results/install_space"
rm -rf "$INSTALL" "$RESULTS"
(cd "$ROOT" && catkin_make --source "$ROOT" --build "$BUILD/build" -DCMAKE_INSTALL_PREFIX="$INSTALL" \
   -DCATKIN_DEVEL_PREFIX="$BUILD/devel" -DCMAKE_BUILD_TYPE=Release -DPYTHON_EXECUTABLE=/usr/bin/python3 \
   -DCATKIN_ENABLE_TESTING=ON install -j"${JOBS:-2}" > "$BUILD/install.log" 2>&1) ||
  { echo "install_check: catkin_make install failed (see $BUILD/install.log)"; tail -20 "$BUILD/install.log"; exit 1; }
# nothing installed may point into the source tree or the devel space
if grep -rIl -e "$ROOT/vs_nav_" -e "$BUILD/devel" "$INSTALL" --exclude='*.cmake' --exclude=setup.* --exclude=_setup_util.py \
     --exclude=env.sh --exclude=local_setup.* --exclude=.rosinstall > "$BUILD/install_paths.txt"; then
  echo "install_check: installed files point into the source tree or the devel space:"; cat "$BUILD/install_paths.txt"; exit 1
fi
mkdir -p "$RESULTS" "$BUILD/ros_home_install/log"
# only this workspace over the system ROS in /usr, as on a robot
clean=(env -i HOME="$HOME" PATH=/usr/bin:/bin ROS_HOME="$BUILD/ros_home_install" ROS_LOG_DIR="$BUILD/ros_home_install/log"
       EGL_PLATFORM=surfaceless LIBGL_ALWAYS_SOFTWARE=1)
"${clean[@]}" bash -c 'source "$1/local_setup.bash"
  case "$ROS_PACKAGE_PATH:$PYTHONPATH:$LD_LIBRARY_PATH" in *"$2"*|*devel*) echo "install_check: not the install space alone: $ROS_PACKAGE_PATH:$PYTHONPATH:$LD_LIBRARY_PATH"; exit 1;; esac' \
  _ "$INSTALL" "$ROOT/vs_nav_"
"${clean[@]}" bash -c 'source "$1/local_setup.bash"; exec rostest --results-base-dir "$2" "$3/vs_nav_sim/test/install_space.test"' \
  _ "$INSTALL" "$RESULTS" "$ROOT" ||
  exit 3  # the scenario failed: its result file says how (run_tests.py counts it from there)
