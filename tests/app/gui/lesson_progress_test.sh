#!/bin/sh
# Lessons in the real app (issue 23): the lesson panel docks beside the views (the 3D view starts right of it), and
# the progress kept in the settings reopens a lesson at the step the student reached when no --step is given.
# Exit 77 (skipped) when no X server or OpenGL context can be had.
# usage: lesson_progress_test.sh FLUOROSIM WORKDIR
set -u
app=$1 work=$2
py=/usr/bin/python3
if [ -z "${LESSON_TEST_INNER:-}" ]; then
  command -v xvfb-run >/dev/null 2>&1 || { echo "no xvfb-run: skipped"; exit 77; }
  LESSON_TEST_INNER=1 exec xvfb-run -a -s "-screen 0 1280x720x24" sh "$0" "$@"
fi
rm -rf "$work"
mkdir -p "$work"
export XDG_STATE_HOME="$work/state" XDG_CONFIG_HOME="$work/config"  # never the user's own settings
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
settings="$XDG_CONFIG_HOME/fluorosim/settings.json" save="$XDG_STATE_HOME/fluorosim/autosave.json"
fail() { echo "FAIL: $*"; exit 1; }

# The docked panel: with a lesson open the 3D view is moved right, without one it starts at the window's edge.
"$app" --lesson bead-top --step 0 --size 1280x720 --screenshot "$work/lesson.png" --frames 5 >"$work/app.log" 2>&1
rc=$?
[ $rc -eq 77 ] && { echo "no OpenGL window: skipped"; exit 77; }
[ $rc -eq 0 ] || fail "screenshot with a lesson exited $rc: $(cat "$work/app.log")"
$py -c "import json,sys; r=json.load(open(sys.argv[1])); x=r['view3d'][0]; sys.exit(0 if x>=200 else 1)" \
  "$work/lesson.png.json" || fail "the 3D view starts at x < 200 px with a lesson open: the panel covers it"

# Starts the app with its arguments, waits until FILE holds TEXT (60 s at most), kills it with SIGKILL.
run_until() {
  file=$1 text=$2
  shift 2
  "$app" --size 1280x720 --autosave-s 0.2 "$@" >"$work/app.log" 2>&1 &
  pid=$!
  n=0
  until [ -f "$file" ] && grep -q "$text" "$file"; do
    kill -0 $pid 2>/dev/null || fail "the app exited before '$text' reached $file: $(cat "$work/app.log")"
    n=$((n + 1))
    [ $n -gt 600 ] && { kill -9 $pid; fail "no '$text' in $file after 60 s"; }
    sleep 0.1
  done
  kill -9 $pid
  wait $pid 2>/dev/null
}

# A student at step 3 of bead-top: the settings keep it for that lesson file.
run_until "$settings" '"step": 2' --lesson bead-top --step 2
$py -c "import json,sys; p=json.load(open(sys.argv[1]))['lesson_progress']; k=[f for f in p if f.endswith('/bead-top.json')]; sys.exit(0 if k and p[k[0]]['step']==2 else 1)" \
  "$settings" || fail "settings.json keeps no step 2 for bead-top: $(cat "$settings")"
# Opened again without --step: at step 3 (the autosave records the step the app opened at).
rm -f "$save"
run_until "$save" '"lesson"' --lesson bead-top
$py -c "import json,sys; a=json.load(open(sys.argv[1])); sys.exit(0 if a['lesson']['step']==2 else 1)" "$save" ||
  fail "bead-top reopened at another step than the one reached: $(cat "$save")"
echo "lesson panel docked; progress kept and reopened at step 3"
