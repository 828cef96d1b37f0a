#!/usr/bin/env bash
# A FreeCAD user home for the tests, passed as FREECAD_USER_HOME (FreeCAD 0.20 and 1.0 read
# it): its Mod/ links this clone, so `make test` never touches the user's own Mod folder or
# settings, and the windows it starts open with FreeCAD's default preferences.
#     tools/freecad_home.sh HOME_DIR
set -euo pipefail
home="$1"
repo="$(cd "$(dirname "$0")/.." && pwd)"
mkdir -p "$home/data" "$home/temp"  # FreeCAD ignores a FREECAD_USER_* folder that is missing
home="$(cd "$home" && pwd)"
moddir="$(FREECAD_USER_HOME="$home" FREECAD_USER_DATA="$home/data" FREECAD_USER_TEMP="$home/temp" freecadcmd -c \
  'import FreeCAD; print("MODDIR=" + FreeCAD.getUserAppDataDir() + "Mod")' 2>/dev/null |
  sed -n 's/^MODDIR=//p')"
case "$moddir" in
  "$home"/*) ;;
  *) echo "freecadcmd put its Mod folder at '$moddir', not under $home" >&2; exit 1 ;;
esac
mkdir -p "$moddir"
ln -sfn "$repo" "$moddir/UrbanWB"
