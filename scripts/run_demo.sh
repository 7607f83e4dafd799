#!/usr/bin/env bash
# The end-to-end demo, on a machine with no camera and no robot: generates synthetic people performing the
# serving-drinks gestures, trains a model on four of them, starts fabl_dds_node, fabl_baxter_bridge and a
# simulated Baxter (fabl_baxter_sim), and
# replays a fifth person's scripted session (the task's gestures in order, with idle, random and
# distracting motion between them). Prints the recognised gestures and the robot actions as they happen,
# then a summary. Exit 0 only if the task completed in order. All traffic stays on 127.0.0.1.
# Usage: scripts/run_demo.sh [--secure] [--baxter-data [DATASETS_DIR]]
#   --secure: the same chain under DDS-Security, as ROS 2 runs it (ROS_SECURITY_ENABLE=true,
#   ROS_SECURITY_STRATEGY=Enforce, a fresh keystore of scripts/create_keystore.sh; each executable in its
#   enclave /fabl/<executable>): only the recogniser may publish behaviours, only the bridge Baxter's commands.
#   --baxter-data: the same chain on the real recordings in ../shared/datasets/baxter_fabl instead, the
#   person standing still FABL_DEMO_HOLD seconds (default 4) after each gesture (scripts/run_bridge_demo.sh).
#   Environment (FABL_DEMO_SPEED=2 replays twice as fast, but the robot's motions keep their own speed, so the
#   person then gestures while the arm still moves and the task falls behind: the bridge ignores those triggers
#   and pauses at step 3 of 6, exit 1; FABL_DEMO_NO_BUILD=1 skips the build; FABL_DEMO_COMPOSED=1 runs the
#   recogniser inside fabl_baxter_bridge, `--recognizer`, instead of as a fabl_dds_node process;
#   FABL_DEMO_CAMERA, FABL_DEMO_PERCEPTION, FABL_DEMO_ROBOT: command prefixes that run the replay, the
#   node and the bridge on hosts of their own, e.g. "ip netns exec camera", as test/multi_host.sh does;
#   FABL_DEMO_NETWORK=hosts then leaves discovery to the environment instead of keeping it on 127.0.0.1)
set -euo pipefail
cd "$(dirname "$0")/.."
secure=0
if [ "${1:-}" = "--secure" ]; then secure=1; shift; fi
if [ "${1:-}" = "--baxter-data" ]; then shift; exec scripts/run_bridge_demo.sh "$@"; fi
[ "${FABL_DEMO_NO_BUILD:-0}" = 1 ] || scripts/build.sh >/dev/null
if [ "${FABL_DEMO_NETWORK:-localhost}" = localhost ]; then export ROS_LOCALHOST_ONLY=1; fi
export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-44}"
camera=${FABL_DEMO_CAMERA:-} perception=${FABL_DEMO_PERCEPTION:-} robot=${FABL_DEMO_ROBOT:-}
speed="${FABL_DEMO_SPEED:-1}"
bin=install
work=$(mktemp -d)
node_pid=""; bridge_pid=""; sim_pid=""
trap 'kill $node_pid $bridge_pid $sim_pid 2>/dev/null || true; rm -rf "$work"' EXIT
if [ "$secure" = 1 ]; then
  scripts/create_keystore.sh "$work/keystore" | sed 's/^/[demo] /'
  export ROS_SECURITY_ENABLE=true ROS_SECURITY_STRATEGY=Enforce ROS_SECURITY_KEYSTORE="$work/keystore"
  echo "[demo] DDS-Security on: authentication, access control and encryption of every topic"
fi
echo "[demo] generating 4 synthetic people x (8 gestures + idle) x 10 repetitions and training a model"
$bin/fabl_core/bin/fabl -q synth --out "$work/train" --subjects 1,2,3,4 --repetitions 10 --idle-class
$bin/fabl_core/bin/fabl -q train --data "$work/train" -o "$work/model.yaml"
$bin/fabl_core/bin/fabl -q synth --session "$work/session.txt" --session-subject 9 > "$work/schedule.json"
# The robot: a simulated Baxter (fabl_baxter_sim), its arms raised, not at the task's home; the bridge moves
# them from where they are measured to be.
$robot $bin/fabl_baxter_bridge/bin/fabl_baxter_sim 2> "$work/sim.log" &
sim_pid=$!
if [ "${FABL_DEMO_COMPOSED:-0}" = 1 ]; then
  echo "[demo] composed: the recogniser runs inside fabl_baxter_bridge (one DDS hop less)"
  $robot $bin/fabl_baxter_bridge/bin/fabl_baxter_bridge --task config/serving_drinks.yaml \
    --recognizer config/fabl_dds_node.yaml --recognizer-param model:="$work/model.yaml" \
    2> >(tee "$work/bridge.log" | grep --line-buffered -v ': none' >&2) &
  bridge_pid=$!
else
  $perception $bin/fabl_dds_node/bin/fabl_dds_node --config config/fabl_dds_node.yaml -p model:="$work/model.yaml" \
    2> >(grep --line-buffered -v ': none' | tee "$work/node.log" >&2) &
  node_pid=$!
  $robot $bin/fabl_baxter_bridge/bin/fabl_baxter_bridge --task config/serving_drinks.yaml 2> >(tee "$work/bridge.log" >&2) &
  bridge_pid=$!
fi
echo "[demo] replaying person 9: $(/usr/bin/python3 -c "import json,sys; print(', '.join(g['gesture'] for g in json.load(open(sys.argv[1]))))" "$work/schedule.json")"
$camera $bin/fabl_dds_node/bin/fabl_replay --format baxter --speed "$speed" --wait-for-subscribers 1 "$work/session.txt" \
  2> >(tee "$work/replay.log" >&2)
sleep 3
kill -INT $bridge_pid; wait $bridge_pid || true
if [ -n "$node_pid" ]; then kill -INT $node_pid; wait $node_pid || true; fi
kill -INT $sim_pid; wait $sim_pid || true
sleep 0.5
# Summary: steps done, wrong triggers, and for each step how long after the gesture's last frame the
# triggering decision came (stamp time: the replay stamps frames 1/30 s apart from its first stamp).
/usr/bin/python3 - "$work" <<'PY'
import json, re, sys
work = sys.argv[1]
schedule = json.load(open(f"{work}/schedule.json"))
t0, rate = map(float, re.search(r"first frame stamp ([\d.]+), ([\d.]+) Hz", open(f"{work}/replay.log").read()).groups())
bridge = open(f"{work}/bridge.log").read()
steps = re.findall(r"step (\d+)/(\d+): '([^']+)' -> (\S+) .*decision stamp ([\d.]+)", bridge)
end = re.search(r"shutting down at step (\d+)/(\d+) \((\w+)\), wrong triggers (\d+)", bridge)
print("[demo] summary:")
used = -1
for n, total, trigger, action, stamp in steps:
    # the first scheduled performance of the trigger after the previous step's
    k = next(i for i, g in enumerate(schedule) if i > used and g["gesture"] == trigger)
    used = k
    latency = (float(stamp) - (t0 + schedule[k]["end_frame"] / rate)) * 1000
    print(f"  step {n}/{total}: {trigger:15s} -> {action:16s} decision {latency:+7.0f} ms after the gesture's last frame")
done, total, phase, wrong = end.groups()
print(f"  steps done {done}/{total} ({phase}), wrong triggers {wrong}")
sys.exit(0 if phase == "done" and done == total else 1)
PY
