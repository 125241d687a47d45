#!/usr/bin/env bash
# Manual check (not CI), the way scripts/kicad_gui_check.sh takes its screenshots: a routed
# board that `build --pcb` wrote opened in KiCad 6's pcbnew, as a person would open it, and
# a screenshot of the whole board (zoom to fit). Needs Debian's kicad, xvfb, xdotool,
# imagemagick:
#   apt-get install -y kicad xvfb xdotool imagemagick
# usage: scripts/pcbnew_screenshot.sh BOARD.kicad_pcb OUT.png
#   The window title must name the board ("NAME — PCB Editor"), else it failed.
set -euo pipefail
board=$(realpath "$1"); out=$(realpath -m "$2"); mkdir -p "$(dirname "$out")"
name=$(basename "$board" .kicad_pcb)
home=$(mktemp -d); export HOME=$home
mkdir -p "$home/.config/kicad/6.0"
cp /usr/share/kicad/template/{sym,fp}-lib-table "$home/.config/kicad/6.0/"
echo '{}' > "$home/.config/kicad/6.0/kicad_common.json"   # skips the first-run dialog
cp "$board" "$home/"                                      # pcbnew writes no backup next to the build
display=:59
Xvfb $display -screen 0 1920x1080x24 >/dev/null 2>&1 & xvfb=$!
trap 'kill $xvfb 2>/dev/null; rm -rf "$home"' EXIT
export DISPLAY=$display; sleep 2

pcbnew "$home/$name.kicad_pcb" >/dev/null 2>&1 & app=$!; sleep 20
window=$(xdotool search --name "^$name.*PCB Editor" | head -1)
[ -n "$window" ] || { echo "pcbnew: FAILED (no window names $name)"; exit 1; }
xdotool windowsize "$window" 1920 1080; sleep 2
title=$(xdotool getwindowname "$window"); echo "pcbnew window: $title"
xdotool mousemove 960 540; sleep 0.5; xdotool key Home; sleep 4   # zoom to fit
import -window root "$out"
kill $app
case $title in "$name"*"PCB Editor") echo "pcbnew: opened $name";; *) echo "pcbnew: FAILED"; exit 1;; esac
