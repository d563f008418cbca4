#!/usr/bin/env bash
# Drives caustic-view by keyboard and mouse under Xvfb (run inside xvfb-run): waits for the
# window, drags to orbit, presses V (debug view), 2 (path tracer), P (save), 3 (pm) and P, 0
# (ptracer) and P, ] (the next algorithm in the registry's order, wrapping to the first) and P,
# [ (the previous, wrapping back) and P, then Esc, and checks that the saved images appear and the window closes. usage: view_keys.sh VIEW_BINARY SCENE OUTDIR CACHE
set -u
view=$1 scene=$2 out=$3 cache=$4
cd "$out" || exit 1
"$view" "$scene" --backend opencl --width 64 --height 48 --spp 64 --kernel-cache "$cache" &
pid=$!
win=""
for i in $(seq 1 100); do
  win=$(xdotool search --name "caustic-view" 2>/dev/null | head -n 1)
  [ -n "$win" ] && break
  sleep 0.2
done
[ -n "$win" ] || { echo "no window"; kill $pid; exit 1; }
sleep 4   # kernels compile behind the window
xdotool mousemove --window "$win" 20 20 mousedown 1 mousemove --window "$win" 40 25 mouseup 1
xdotool key --window "$win" v
xdotool key --window "$win" 2
sleep 2
xdotool key --window "$win" p
for i in $(seq 1 50); do ls "$out"/*-view-1.exr >/dev/null 2>&1 && break; sleep 0.2; done
# the photon mapper and the light tracer: the save waits for their kernels to compile
xdotool key --window "$win" 3
sleep 0.5
xdotool key --window "$win" p
for i in $(seq 1 300); do ls "$out"/*-view-2.exr >/dev/null 2>&1 && break; sleep 0.2; done
xdotool key --window "$win" 0
sleep 0.5
xdotool key --window "$win" p
for i in $(seq 1 300); do ls "$out"/*-view-3.exr >/dev/null 2>&1 && break; sleep 0.2; done
sleep 0.5
xdotool key --window "$win" bracketright
sleep 0.5
xdotool key --window "$win" p
for i in $(seq 1 300); do ls "$out"/*-view-4.exr >/dev/null 2>&1 && break; sleep 0.2; done
sleep 0.5
xdotool key --window "$win" bracketleft
sleep 0.5
xdotool key --window "$win" p
for i in $(seq 1 300); do ls "$out"/*-view-5.exr >/dev/null 2>&1 && break; sleep 0.2; done
xdotool key --window "$win" Escape
for i in $(seq 1 50); do kill -0 $pid 2>/dev/null || break; sleep 0.2; done
if kill -0 $pid 2>/dev/null; then echo "window did not close on Esc"; kill $pid; exit 1; fi
wait $pid; rc=$?
ls "$out"
[ -f "$out"/cornell-spheres-view-1.exr ] && [ -f "$out"/cornell-spheres-view-1.png ] || { echo "P saved nothing"; exit 1; }
exit $rc
