#!/usr/bin/env bash
# Runs every fuzz target for SECONDS each (default 20), on the kept corpus, and fails on the first
# crash. Needs the nightly toolchain and cargo-fuzz: .ci/run calls it when both are there.
# Without a sanitizer: the code fuzzed is safe Rust, and it runs about twice as fast.
#
# The kept corpora are one archive per target in corpora/ (a tree of 20,000 small files would drown
# the repository); each run unpacks the missing ones into corpus/, which git ignores.
# `run.sh pack` writes corpus/ back into corpora/ after a `cargo fuzz cmin`.
set -euo pipefail
cd "$(dirname "$0")"
targets=(read_csv read_json read_yaml layouts camera_file target_spec calibrate kinematics pictures picture_files calibration_file touches inverse_kinematics bag_mcap bag_ros1 bag_sqlite bag_messages bag_stations pose_stream)
if [[ "${1:-}" == "pack" ]]; then
  mkdir -p corpora
  for t in "${targets[@]}"; do
    # Sorted, with fixed times and owners, so that the same corpus gives the same bytes.
    tar --sort=name --mtime='2026-01-01' --owner=0 --group=0 --numeric-owner -C corpus -cf - "$t" \
      | gzip -9n >"corpora/$t.tar.gz"
    echo "fuzz: corpora/$t.tar.gz: $(find "corpus/$t" -type f | wc -l) inputs"
  done
  exit 0
fi
seconds="${1:-20}"
for t in "${targets[@]}"; do
  if [[ ! -d "corpus/$t" && -f "corpora/$t.tar.gz" ]]; then
    mkdir -p corpus
    tar -xzf "corpora/$t.tar.gz" -C corpus
  fi
done
cargo +nightly fuzz build -O -s none >/dev/null
# The bag targets write each input to a file (the readers stream from files): in memory, not on a
# disk, they run five times as fast (21,000 a second for bag_mcap, against 4,400).
if [[ -d /dev/shm && -w /dev/shm ]]; then
  export TMPDIR=/dev/shm
fi
for t in "${targets[@]}"; do
  mkdir -p "corpus/$t"
  log="target/fuzz-$t.log"
  mkdir -p target
  # A ROS 1 bag's header record alone is 4 KiB, a SQLite file a few 4 KiB pages, and a recording
  # with stops and moves some hundred messages.
  case "$t" in
    bag_mcap | bag_ros1) max_len=16384 ;;
    bag_sqlite | bag_stations) max_len=40960 ;;
    *) max_len=4096 ;;
  esac
  if ! cargo +nightly fuzz run -O -s none "$t" "corpus/$t" -- -max_total_time="$seconds" -max_len="$max_len" \
      -print_final_stats=1 >"$log" 2>&1; then
    echo "fuzz: $t crashed (see fuzz/$log and fuzz/artifacts/$t)"
    tail -30 "$log"
    exit 1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  echo "fuzz: $t: $runs runs in ${seconds} s, no crash"
done
