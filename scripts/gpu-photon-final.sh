. scripts/gpu-env.sh
S=scenes/cornell-spheres.xml
{ date -u; nvidia-smi -L; } >>"$log" 2>&1
for bin in caustic-base caustic; do
  run timeout 60 "$b/$bin" bench tables $S --backend cuda --tables 6 --csv "$out/$bin-512.csv"
  run timeout 90 "$b/$bin" bench tables $S --backend cuda --tables 6 --width 1024 --height 1024 --k 100 --photons 2097152 --csv "$out/$bin-1024.csv"
done
run timeout 60 "$b/caustic" bench tables $S --backend cuda --tables 1 --csv "$out/caustic-512-t1.csv"
for f in "$out"/*.csv; do echo "## $(basename $f)"; cut -d, -f2,7,8,9,10,11,13 "$f"; done
