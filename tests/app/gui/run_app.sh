# Sourced by the GUI test scripts: run_app ARGS... runs "$app" with ARGS on the X display there is, or under
# xvfb-run (1280x720), and exits the script: 77 (skipped) when neither can be had or no OpenGL window could be made,
# 1 when the app failed; it returns when the app exited 0.
run_app() {
  if [ -n "${DISPLAY:-}" ] && [ -z "${FLUOROSIM_FORCE_XVFB:-}" ]; then
    "$app" "$@"
    rc=$?
  elif command -v xvfb-run >/dev/null 2>&1; then
    xvfb-run -a -s "-screen 0 1280x720x24" "$app" "$@"
    rc=$?
  else
    echo "no X server and no xvfb-run: skipped"
    exit 77
  fi
  if [ $rc -eq 77 ]; then echo "no OpenGL window could be made: skipped"; exit 77; fi
  [ $rc -eq 0 ] || { echo "fluorosim exited with $rc"; exit 1; }
}
