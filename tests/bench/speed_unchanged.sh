#!/usr/bin/env bash
# Is a change free when it is not used? Two builds of tessera (before and after the change) render
# the same scenes with `tessera render --repeat`, alternating, several rounds, on the same
# machine and thread count; prints each scene's median frame time for both and their ratio.
# Run it on a quiet machine: this VM drifts by ~15% within minutes, which the alternation and the
# medians absorb, but another process on a core does not.
#
#   tests/bench/speed_unchanged.sh OLD/bin/tessera NEW/bin/tessera [ROUNDS] [SCENE.json ...]
#   (default: 3 rounds of flighthelmet, normaltangentmirror-venice, uvsphere-relief and
#   uvsphere-sphere-trace from scenes/defaults, 1280x720, 2 threads)
set -euo pipefail
cd "$(dirname "$0")/../.."
old=${1:?usage: speed_unchanged.sh OLD_TESSERA NEW_TESSERA [ROUNDS] [SCENES...]}
new=${2:?usage: speed_unchanged.sh OLD_TESSERA NEW_TESSERA [ROUNDS] [SCENES...]}
rounds=${3:-3}
shift $(( $# < 3 ? $# : 3 ))
scenes=("$@")
[ ${#scenes[@]} -gt 0 ] || scenes=(scenes/defaults/flighthelmet.json
  scenes/defaults/normaltangentmirror-venice.json scenes/defaults/uvsphere-relief.json
  scenes/defaults/uvsphere-sphere-trace.json)
out=$(mktemp -d /tmp/tessera-speed.XXXXXX)
trap 'rm -rf "$out"' EXIT
ms() {  # the frame time (median of 6 frames) of one run
  "$1" render "$2" --size 1280x720 --threads 2 --repeat 6 --quiet -o "$out/frame.png" |
    sed -n 's/.*"ms_median":\([0-9.]*\).*/\1/p'
}
median() { sort -g | awk '{v[NR] = $1} END {print (NR % 2) ? v[(NR + 1) / 2] : (v[NR / 2] + v[NR / 2 + 1]) / 2}'; }
printf '%-44s %10s %10s %8s\n' scene "old ms" "new ms" new/old
for s in "${scenes[@]}"; do
  : > "$out/old" && : > "$out/new"
  for ((r = 0; r < rounds; ++r)); do
    ms "$old" "$s" >> "$out/old"
    ms "$new" "$s" >> "$out/new"
  done
  o=$(median < "$out/old") n=$(median < "$out/new")
  printf '%-44s %10.2f %10.2f %8.3f\n' "$(basename "$s")" "$o" "$n" "$(awk -v a="$n" -v b="$o" 'BEGIN {print a / b}')"
done
