#!/bin/sh
# The desktop's file dialog in the real app under Xvfb (fluorosim --show open: File > Open scene at start) with a
# fake zenity on PATH: the path it prints is opened; cancelled, the scene stays; absent, disabled by
# FLUOROSIM_NO_NATIVE_DIALOG=1 or by --no-native-dialog, the app's own dialog is open instead. The screenshot's
# OUT.png.json tells which dialog is open ("file_dialog") and which scene is loaded ("document").
# usage: native_dialog_test.sh FLUOROSIM SCENE.json WORKDIR
set -u
command -v python3 >/dev/null 2>&1 || { echo "no python3 to read the screenshots' JSON: skipped"; exit 77; }
app=$1 scene=$2 work=$3
. "$(dirname "$0")/run_app.sh"
rm -rf "$work" && mkdir -p "$work/bin" "$work/nobin"
export XDG_STATE_HOME="$work/state" XDG_CONFIG_HOME="$work/config"
export ASAN_OPTIONS="${ASAN_OPTIONS:+$ASAN_OPTIONS:}detect_leaks=0"
unset FLUOROSIM_NO_NATIVE_DIALOG XDG_CURRENT_DESKTOP
fails=0
check() {  # check WHAT FILE PYTHON-EXPRESSION-ON-j
  if python3 -c "import json,sys; j=json.load(open('$2')); sys.exit(0 if ($3) else 1)"; then
    echo "ok  : $1"
  else
    echo "FAIL: $1 ($(cat "$2"))"; fails=$((fails + 1))
  fi
}
fake() {  # fake STATUS [PATH]: a zenity that records its arguments, prints PATH and exits STATUS
  printf '#!/bin/sh\nprintf "%%s\\n" "$@" > "%s/args"\n%s\nexit %s\n' "$work" "${2:+echo '$2'}" "$1" > "$work/bin/zenity"
  chmod +x "$work/bin/zenity"
}
shot() {  # shot NAME [ARGS]: a screenshot after 30 frames with the Open scene dialog asked for at start
  name=$1; shift
  rm -f "$work/args"
  run_app --show open --screenshot "$work/$name.png" --frames 30 --size 1280x720 "$@"
}
PATH0=$PATH
export PATH="$work/bin:$PATH0"
fake 0 "$scene"
shot chosen
check "a path from zenity opens that scene" "$work/chosen.png.json" \
  "j['document']['scene'].get('name') == 'gui screenshot test' and j['file_dialog'] is None"
grep -qx -- "--title=Open scene" "$work/args" && grep -q -- "--file-filter=Open scene | \*.json \*.JSON" "$work/args" \
  && echo "ok  : zenity was asked for a .json with the dialog's title" || { echo "FAIL: zenity's arguments"; fails=$((fails + 1)); }
fake 1
shot cancelled
check "cancelled: the default scene stays, no dialog open" "$work/cancelled.png.json" \
  "j['document']['scene'].get('name') != 'gui screenshot test' and j['file_dialog'] is None"
[ -f "$work/args" ] && echo "ok  : zenity ran" || { echo "FAIL: zenity did not run"; fails=$((fails + 1)); }
fake 5
shot failed
check "zenity failing (status 5): the app's own dialog instead" "$work/failed.png.json" \
  "j['file_dialog'] == {'title': 'Open scene', 'by': 'imgui'}"
export PATH="$work/nobin:$PATH0"
command -v zenity >/dev/null 2>&1 || command -v kdialog >/dev/null 2>&1 || {
  shot absent
  check "no zenity or kdialog: the app's own dialog" "$work/absent.png.json" \
    "j['file_dialog'] == {'title': 'Open scene', 'by': 'imgui'}"
}
export PATH="$work/bin:$PATH0"
fake 0 "$scene"
(export FLUOROSIM_NO_NATIVE_DIALOG=1; shot disabled)
check "FLUOROSIM_NO_NATIVE_DIALOG=1: the app's own dialog" "$work/disabled.png.json" \
  "j['file_dialog'] == {'title': 'Open scene', 'by': 'imgui'}"
shot flag --no-native-dialog
check "--no-native-dialog: the app's own dialog" "$work/flag.png.json" \
  "j['file_dialog'] == {'title': 'Open scene', 'by': 'imgui'}"
[ $fails -eq 0 ]
