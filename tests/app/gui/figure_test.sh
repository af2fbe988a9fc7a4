#!/bin/sh
# File > Save figure from the command line (fluorosim --save-figure) under Xvfb, checked against the CLI's rendering
# of the same scene (figure_check.cpp). Exit 77 (skipped) when no X server or OpenGL context can be had.
# usage: figure_test.sh FLUOROSIM FLUOROSIM_CLI CHECKER SCENE.json WORKDIR
set -u
app=$1 cli=$2 check=$3 scene=$4 work=$5
. "$(dirname "$0")/run_app.sh"
mkdir -p "$work"
rm -f "$work/figure.png" "$work/ref.tif"
"$cli" render "$scene" --no-noise -o "$work/ref.tif" || exit 1
export XDG_STATE_HOME="$work/state" XDG_CONFIG_HOME="$work/config"
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
# A noise-free camera, so the figure's colours follow from the expected image alone (960 pixels: 10 a pixel).
run_app --scene "$scene" --apply '{"camera": {"model": "none"}}' --colormap viridis --save-figure "$work/figure.png" \
  --figure-width 960 --frames 5 --size 1280x720
exec "$check" "$work/figure.png" "$work/ref.tif" 960 0.1
