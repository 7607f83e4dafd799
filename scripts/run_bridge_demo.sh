#!/usr/bin/env bash
# Preview of the end-to-end chain on the real Baxter data: trains a model on subject 1, starts
# fabl_dds_node, fabl_baxter_bridge (serving-drinks task) and a simulated Baxter, and replays subject 2 performing the six
# task gestures in order, standing still for FABL_DEMO_HOLD seconds (default 4) after each, as a person waits
# for the arm (the recordings themselves have no pause, and the pour takes the arm 3.16 s). Prints the
# recognised behaviours and the robot actions as they happen. Exit 0 only if the task completed in order.
# Usage: scripts/run_bridge_demo.sh [DATASETS_DIR]   (FABL_DEMO_NO_BUILD=1 skips the build)
set -euo pipefail
cd "$(dirname "$0")/.."
datasets="${1:-${FABL_DATASETS:-../shared/datasets}}"
data="$datasets/baxter_fabl"
if [ ! -d "$data" ]; then echo "run_bridge_demo.sh: skipped: no Baxter data in $data"; exit 0; fi
[ "${FABL_DEMO_NO_BUILD:-0}" = 1 ] || scripts/build.sh >/dev/null
export ROS_LOCALHOST_ONLY=1 ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-43}"
work=$(mktemp -d)
trap 'kill $node_pid $bridge_pid $sim_pid 2>/dev/null || true; rm -rf "$work"' EXIT
install/fabl_core/bin/fabl -q train --data "$data" --subjects 1 -o "$work/model.yaml"
install/fabl_dds_node/bin/fabl_dds_node --config config/fabl_dds_node.yaml -p model:="$work/model.yaml" -p stride:=1 \
  -p log_behaviors:=changes 2> >(grep --line-buffered -v ': none' >&2) &
node_pid=$!
install/fabl_baxter_bridge/bin/fabl_baxter_sim 2> "$work/sim.log" &   # the robot, simulated
sim_pid=$!
install/fabl_baxter_bridge/bin/fabl_baxter_bridge --task config/serving_drinks.yaml 2> >(tee "$work/bridge.log" >&2) &
bridge_pid=$!
sleep 1
# The task's gestures in order: 1 right arm up, 2 left arm up, 3 right pour, 7 right arm down, 6 left serve, 8 left arm down.
person="$data/s2_a1_e2.txt,$data/s2_a2_e2.txt,$data/s2_a3_e2.txt,$data/s2_a7_e2.txt,$data/s2_a6_e2.txt,$data/s2_a8_e2.txt"
install/fabl_dds_node/bin/fabl_replay --format baxter --hold "${FABL_DEMO_HOLD:-4}" --wait-for-subscribers 1 "$person"
sleep 3
kill -INT $bridge_pid; wait $bridge_pid || true
kill -INT $node_pid; wait $node_pid || true
kill -INT $sim_pid; wait $sim_pid || true
sleep 0.5
# Exit 0 only if the task completed in order.
if grep -q "shutting down at step 6/6 (done)" "$work/bridge.log"; then
  echo "[demo] serving drinks completed: $(grep -c '^\[fabl_baxter_bridge\] step' "$work/bridge.log") actions in order"
else
  echo "[demo] serving drinks NOT completed: $(grep 'shutting down' "$work/bridge.log")"
  exit 1
fi
