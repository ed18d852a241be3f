#!/usr/bin/env bash
# The ros1 driver and the ros1_map sink on a real ROS 1 master: `rosbag play` of the UoB trace0 bag feeds
# `gridfuse run configs/uob_trace0_ros1.yaml`; a rospy subscriber receives the latched /map. The
# map received, and the live run's own files, must equal the offline rosbag1 replay
# (configs/uob_trace0.yaml) cell for cell. Exit 77 (skipped) without ROS 1 or the bag.
# Usage: ros1_test.sh GRIDFUSE SOURCE_DIR DATA_DIR WORK
set -euo pipefail
gridfuse=$1 src=$2 data=$3 work=$4
bag=$data/uob_pioneer3dx_lgfloor/trace0.bag
py=/usr/bin/python3  # Debian's, where rospy is (not another python3 earlier in PATH)
for tool in rosmaster rosbag $py; do
  command -v "$tool" > /dev/null || { echo "ros1_test: $tool not found (scripts/install-deps.sh)"; exit 77; }
done
[ -f "$bag" ] || { echo "ros1_test: $bag not found"; exit 77; }
case "$("$gridfuse" plugins --json)" in *'"name": "ros1"'*) ;; *) echo "ros1_test: the ros1 plugins are not built"; exit 77 ;; esac

rm -rf "$work" && mkdir -p "$work/ros/log"
port=$((20000 + $$ % 20000))
export ROS_MASTER_URI=http://localhost:$port ROS_HOSTNAME=localhost ROS_HOME=$work/ros ROS_LOG_DIR=$work/ros/log
export GRIDFUSE_DATA_PATH=$data
pids=()
cleanup() { for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done; wait 2> /dev/null || true; }
trap cleanup EXIT

rosmaster --core -p "$port" > "$work/master.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do $py -c "import rosgraph,sys; sys.exit(0 if rosgraph.is_master_online() else 1)" 2> /dev/null && break; sleep 0.1; done

"$gridfuse" run "$src/configs/uob_trace0.yaml" --out "$work/offline" > /dev/null

# Nothing publishing: a clear error naming the topic, not an empty run.
if "$gridfuse" run "$src/configs/uob_trace0_ros1.yaml" --out "$work/silent" \
  --set 'drivers[robot].params.first_message_s=1' > "$work/silent.log" 2>&1; then
  echo "ros1_test: a run with no scans succeeded"; exit 1
fi
grep -q "no sensor_msgs/LaserScan on '/base_scan' within 1 s" "$work/silent.log" ||
  { echo "ros1_test: unexpected message for a silent feed:"; cat "$work/silent.log"; exit 1; }
[ ! -e "$work/silent/manifest.json" ] || { echo "ros1_test: the failed run left a manifest"; exit 1; }
echo "ok   a silent feed is an error naming the topic"

$py "$src/tests/ros1_listener.py" /map "$work/map.json" > "$work/listener.log" 2>&1 &
pids+=($!)
"$gridfuse" run "$src/configs/uob_trace0_ros1.yaml" --out "$work/live" \
  --set 'sinks[map].params.linger_s=3' --set 'drivers[robot].params.idle_s=2' > "$work/live.log" 2>&1 &
live=$!
for _ in $(seq 100); do [ -f "$work/map.json.ready" ] && break; sleep 0.1; done
[ -f "$work/map.json.ready" ] || { echo "ros1_test: the listener did not start:"; cat "$work/listener.log"; exit 1; }
rosbag play --quiet --wait-for-subscribers -r 4 "$bag" > "$work/play.log" 2>&1
if ! wait "$live"; then echo "ros1_test: the live run failed:"; cat "$work/live.log"; exit 1; fi

$py - "$work" <<'PY'
import json, sys
work = sys.argv[1]
def csv(path):
    return [[int(v) for v in line.split(",")] for line in open(path).read().split()]
offline = csv(f"{work}/offline/global/OR.csv")
fail = 0
def check(ok, what):
    global fail
    print(("ok   " if ok else "FAIL ") + what)
    fail += 0 if ok else 1
for f in ["global/OR.csv", "global/LogOdds.csv", "global/LogOdds.probability.csv", "ls/LASER1.csv", "measures/OR.csv"]:
    check(open(f"{work}/live/{f}").read() == open(f"{work}/offline/{f}").read(), f"live {f} = offline replay's")
m = json.load(open(f"{work}/map.json"))
rows, cols = len(offline), len(offline[0])
check(m["width"] == rows and m["height"] == cols, f"/map is {m['width']} x {m['height']} (offline {rows} x {cols})")
want = [(100 if offline[i][j] > 0 else 0 if offline[i][j] < 0 else -1) for j in range(cols) for i in range(rows)]
check(m["data"] == want, f"/map (message {m['count']}) equals the offline replay's OR map cell for cell")
check(abs(m["resolution"] - 0.05) < 1e-6 and m["frame_id"] == "map", "resolution 0.05 m, frame map")
man = json.load(open(f"{work}/live/manifest.json"))
check(man["sinks"][0]["failed"] is False, "the ros1_map sink did not fail")
sys.exit(1 if fail else 0)
PY
