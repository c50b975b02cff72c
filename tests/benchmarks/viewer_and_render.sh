#!/usr/bin/env bash
# The live viewer's and the headless renderer's speed (docs/benchmarks.md,
# "Viewer and render"), in interleaved rounds: for each N, the viewer in its
# default window (1600x1000, Mesa's software GL under Xvfb, --max-fps 30) and
# `granmix run` over the same simulated time on the same config, then the
# run-length check at N = 10,000 and `granmix render` of one snapshot at
# 1280x720. Prints one line per measurement and the load average.
#   tests/benchmarks/viewer_and_render.sh [BUILD_DIR] [ROUNDS] [PARTS]
# PARTS: any of share run_time paper render rough (default the first four;
# rough: the share at N = 20,000 with rough spheres, beta = 0.5, so that the
# viewer also colours by spin and draws the T_rot / T_tr plot).
set -euo pipefail
src=$(cd "$(dirname "$0")/../.." && pwd)
build=$(cd "${1:-$src/build}" && pwd)
rounds=${2:-2}
parts=${3:-share run_time paper render}
viewer=$build/src/granmix-viewer
granmix=$build/src/granmix
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
export LIBGL_ALWAYS_SOFTWARE=1
xvfb() { xvfb-run -a -s "-screen 0 1600x1000x24" "$@"; }
key() { awk -v k="$1" '$1 == k { print $2 }' "$2"; }
load() { cut -d' ' -f1-3 /proc/loadavg; }

# viewer CONFIG FRAMES NAME [--set ...]: the scripted summary in $work/NAME.txt
viewer_run() {
  local config=$1 frames=$2 name=$3; shift 3
  xvfb "$viewer" "$config" "$@" --frames "$frames" --timeout 900 > "$work/$name.txt"
}

# engine share at N: the viewer's mean rate against granmix run's over the
# simulated time the viewer reached (more --set options after N and FRAMES
# go to both)
share() {
  local n=$1 frames=$2; shift 2
  viewer_run "$src/assets/viewer_small.toml" "$frames" v$n --set system.particles=$n --set run.time=100000 "$@"
  local tau; tau=$(key tau "$work/v$n.txt")
  local time; time=$(awk -v t="$tau" 'BEGIN { t = int(t) + 1; print (t < 10 ? 10 : t) }')
  "$granmix" run "$src/assets/viewer_small.toml" --set system.particles=$n --set run.time="$time" "$@" -q \
    -o "$work/r$n.h5" > "$work/r$n.txt"
  local standalone; standalone=$(awk '/collisions\/s/ { for (i = 1; i < NF; ++i) if ($(i + 1) == "collisions/s") print $i }' "$work/r$n.txt")
  local mean; mean=$(key collisions_per_second_mean "$work/v$n.txt")
  printf 'share%s N=%s viewer_tau=%s viewer_collisions_per_s=%s cpu_rate=%s run_collisions_per_s=%s share=%s fps=%s scene_ms=%s peak_rss_mb=%s load=%s\n' \
    "${1:+ ($*)}" "$n" "$tau" "$mean" "$(key collisions_per_cpu_second "$work/v$n.txt")" "$standalone" \
    "$(awk -v a="$mean" -v b="$standalone" 'BEGIN { printf "%.2f", a / b }')" \
    "$(key frames_per_second "$work/v$n.txt")" "$(key scene_render_ms_last "$work/v$n.txt")" \
    "$(key peak_rss_mb "$work/v$n.txt")" "$(load)"
}

# the viewer at run.time = T, N = 10,000, 40 frames: its rate and memory
run_length() {
  local t=$1
  viewer_run "$src/assets/viewer_small.toml" 40 t$t --set system.particles=10000 --set run.time="$t"
  printf 'run_time T=%s collisions_per_s=%s peak_rss_mb=%s fps=%s load=%s\n' "$t" \
    "$(key collisions_per_second_mean "$work/t$t.txt")" "$(key peak_rss_mb "$work/t$t.txt")" \
    "$(key frames_per_second "$work/t$t.txt")" "$(load)"
}

# the paper's own config at full size: frames/s in the default window
paper() {
  viewer_run "$src/assets/paper.toml" 20 paper
  printf 'paper N=500000 fps=%s frame_ms_median=%s scene_ms=%s collisions_per_s=%s peak_rss_mb=%s load=%s\n' \
    "$(key frames_per_second "$work/paper.txt")" "$(key frame_ms_median "$work/paper.txt")" \
    "$(key scene_render_ms_last "$work/paper.txt")" "$(key collisions_per_second_mean "$work/paper.txt")" \
    "$(key peak_rss_mb "$work/paper.txt")" "$(load)"
}

# granmix render of one snapshot of N particles at 1280x720 (--msaa auto,
# the default, then 4 and off): seconds per frame and for the whole command
render() {
  local n=$1
  [ -f "$work/s$n.h5" ] || "$granmix" run "$src/assets/paper.toml" --set system.particles="$n" \
    --set run.relax_time=0 --set run.time=0.5 --set run.sample_interval=0.25 --set 'vacf.waiting_times=[0.25]' \
    --set run.snapshot_interval=1 -q -o "$work/s$n.h5" > /dev/null
  for msaa in auto 4 0; do
    /usr/bin/time -f '%e %U %S' -o "$work/time$n" \
      "$granmix" render "$work/s$n.h5" --out "$work/frames$n" --size 1280x720 --msaa $msaa > "$work/render$n.txt"
    printf 'render N=%s msaa=%s %s command_wall_s=%s cpu_s=%s load=%s\n' "$n" "$msaa" \
      "$(grep 'per frame' "$work/render$n.txt" | sed 's/^ *//; s/ (.*//')" "$(cut -d' ' -f1 "$work/time$n")" \
      "$(awk '{ print $2 + $3 }' "$work/time$n")" "$(load)"
    rm -rf "$work/frames$n"
  done
}

echo "machine: $(nproc) cores, $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2- | sed 's/^ //'), load $(load)"
for round in $(seq "$rounds"); do
  echo "round $round"
  if [[ " $parts " == *" share "* ]]; then share 20000 150; share 100000 60; share 500000 20; fi
  if [[ " $parts " == *" run_time "* ]]; then run_length 2000; run_length 100000; fi
  if [[ " $parts " == *" paper "* ]]; then paper; fi
  if [[ " $parts " == *" render "* ]]; then for n in 20000 100000 500000; do render $n; done; fi
  if [[ " $parts " == *" rough "* ]]; then share 20000 150; share 20000 150 --set collisions.tangential_restitution=0.5; fi
done
