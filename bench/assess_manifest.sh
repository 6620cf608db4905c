#!/usr/bin/env bash
# The manifest benchmark of `assess`: N bridge ends (default 1000) on
# synthetic profiles of 200 m sampled every 25 mm (ISO 8608 class A, two
# wheel paths, a step of 0–36 mm and a slab settlement of 0–57 mm over 8 m
# at the joint, station 100 m), 100 distinct files, assessed on all cores
# with the defaults (5 speeds, both directions, five-dof).
#   bash bench/assess_manifest.sh [N] [THREADS]
set -euo pipefail
n=${1:-1000}
threads=${2:-$(nproc)}
cd "$(dirname "$0")/.."
cargo build --release --quiet
bin=target/release/bridgebump
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
for k in $(seq 0 99); do
  "$bin" profile synth --class A --length 200m --dx 0.025m --tracks 2 --seed "$((k + 1))" \
    --joint 100 --step "$((k % 10 * 4))mm" --slab-settlement "$((k / 10 * 6 + 3))mm" \
    --slab-length 8m --output "$dir/p$k.erd" > /dev/null
done
echo "file,joint_m" > "$dir/bridges.csv"
for i in $(seq 0 $((n - 1))); do echo "p$((i % 100)).erd,100" >> "$dir/bridges.csv"; done
start=$(date +%s.%N)
"$bin" assess --manifest "$dir/bridges.csv" --threads "$threads" --output "$dir/results.csv"
end=$(date +%s.%N)
rows=$(($(wc -l < "$dir/results.csv") - 1))
echo "assess --manifest: $n bridge ends ($rows rows) on $threads thread(s) in $(echo "$end - $start" | bc) s"
