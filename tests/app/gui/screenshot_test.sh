#!/bin/sh
# Starts the real app under Xvfb on a scene, takes a screenshot and checks both views.
# Exit 77 (skipped) when no X server or OpenGL context can be had.
# usage: screenshot_test.sh FLUOROSIM FLUOROSIM_CLI CHECKER SCENE.json WORKDIR
set -u
app=$1 cli=$2 check=$3 scene=$4 work=$5
. "$(dirname "$0")/run_app.sh"
mkdir -p "$work"
rm -f "$work/shot.png" "$work/shot.png.json" "$work/ref.tif"
"$cli" render "$scene" --no-noise -o "$work/ref.tif" || exit 1
export XDG_STATE_HOME="$work/state"
# Mesa and GLFW keep driver allocations until exit: not ours to report under ASan.
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
run_app --scene "$scene" --screenshot "$work/shot.png" --frames 5 --size 1280x720
exec "$check" "$work/shot.png" "$work/ref.tif"
