#!/usr/bin/env bash
# Records what a `handeye` binary prints for every --format, every --method, `check` and `report`, on
# the two recordings in tests/data and on the simulated run beside this script: the fixtures
# tests/contract.rs holds later builds to. Run it with the binary of the release whose behaviour is the
# contract (they were made with the build of commit be21ce9), never with the code under test:
#   crates/handeye-cli/tests/contract/capture.sh path/to/handeye
set -euo pipefail
bin=$(readlink -f "$1")
here=$(cd "$(dirname "$0")" && pwd)
root=$(cd "$here/../../../.." && pwd)
out="$here/outputs"
rm -rf "$out"
mkdir -p "$out"
cd "$root"
# The simulated run: its CSV and truth are fixtures too (simulate's own output is part of the contract).
"$bin" simulate --stations 20 --seed 5 --rot-noise-deg 0.1 --trans-noise-mm 1 --outliers 0.1 \
  --out "$out/sim.csv" --truth "$out/sim.truth.json"
inputs=(
  "moveit tests/data/moveit-eye-to-hand/stations.csv eye-to-hand"
  "camodocal tests/data/camodocal-eye-to-hand/stations.csv eye-to-hand"
  "moveit-as-eye-in-hand tests/data/moveit-eye-to-hand/stations.csv eye-in-hand"
  "sim crates/handeye-cli/tests/contract/outputs/sim.csv eye-in-hand"
)
methods="ml shiu-ahmad tsai park horaud andreff daniilidis shah li all"
# Runs one command; stdout to NAME, exit status and stderr to NAME.status.
record() {
  local name=$1
  shift
  set +e
  "$bin" "$@" >"$out/$name" 2>"$out/$name.stderr"
  echo $? >"$out/$name.status"
  set -e
  cat "$out/$name.stderr" >>"$out/$name.status"
  rm "$out/$name.stderr"
}
for entry in "${inputs[@]}"; do
  read -r name file setup <<<"$entry"
  for m in $methods; do
    for f in text json yaml ros2 urdf; do
      record "$name.$m.$f" solve "$file" --setup "$setup" --method "$m" --format "$f"
    done
  done
  for f in text json yaml; do
    record "$name.check.$f" check "$file" --setup "$setup" --format "$f"
  done
  "$bin" report "$file" --setup "$setup" --html "$out/$name.report.html"
done
# JSON fixtures are kept compact: the tests compare them by value, not by layout.
python3 - "$out" <<'PY'
import json, pathlib, sys
for p in pathlib.Path(sys.argv[1]).glob("*.json"):
    if p.stat().st_size:
        p.write_text(json.dumps(json.loads(p.read_text()), separators=(",", ":")) + "\n")
PY
