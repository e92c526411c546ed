#!/usr/bin/env bash
# Training steps/s across hosts: the coordinator, learner and evaluator on one "host", and 1 or 2
# simulator hosts (a simulator with 2 slots and its own perception each), every host a network
# namespace joined by a bridge (tests/integration/netns_lab.sh), all traffic UDP (profile udp).
# Then, on one host, the same head run under the secure profile against the plain one.
# Needs root. Figures: docs/results/multihost.md.
#   tests/bench/multihost_bench.sh [BUILD_DIR]     (default: build)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
bin="$(cd "${1:-$root/build}" && pwd)/bin"
lab="$root/tests/integration/netns_lab.sh"
work="$(mktemp -d /tmp/pursuit-multihost-bench.XXXXXX)"
prefix="pmb$$"
trap '"$lab" down "$prefix" >/dev/null 2>&1 || true' EXIT

head_args=("$root/deploy/experiments/head-tpm.yaml" --set train.episodes=48
  --set train.episodes_per_batch=8 --set eval.scenarios=[])
snake_args=("$root/deploy/experiments/snake-direct.yaml" --set ppo.iterations=4
  --set eval.scenarios=[])

# "steps/s | end-of-run s" of a run directory: the steps of the last metrics.csv row over its
# wall time, and the seconds from there to the end of training (receipts, last checkpoint).
rate() {
  python3 - "$1" <<'PY'
import csv, json, sys
rows = list(csv.DictReader(open(sys.argv[1] + "/metrics.csv")))
report = json.load(open(sys.argv[1] + "/report.json"))
last = rows[-1]
print("%.0f | %.1f" % (float(last["env_steps"]) / float(last["wall_s"]),
                       report["train_s"] - float(last["wall_s"])))
PY
}

domain=60
across_hosts() {  # robot hosts
  local robot="$1" hosts="$2" names=(ctl)
  for ((i = 1; i <= hosts; ++i)); do names+=("sim$i"); done
  "$lab" down "$prefix" >/dev/null 2>&1 || true
  "$lab" up "$prefix" 10.79.0 "${names[@]}"
  domain=$((domain + 1))
  export PURSUIT_DDS_PROFILE=udp
  local pids=()
  for ((i = 1; i <= hosts; ++i)); do
    "$lab" exec "$prefix" "sim$i" "$bin/pursuit-simulator" --domain $domain --slots 2 \
      --id "simulator-sim$i" >"$work/sim$i.log" 2>&1 &
    pids+=($!)
    "$lab" exec "$prefix" "sim$i" "$bin/pursuit-perception" --domain $domain \
      --simulators "simulator-sim$i" >"$work/perception$i.log" 2>&1 &
    pids+=($!)
  done
  local args
  if [ "$robot" = head ]; then args=("${head_args[@]}"); else args=("${snake_args[@]}"); fi
  # An attached learner learns as its own --experiment says (the snake's 4 PPO iterations).
  "$lab" exec "$prefix" ctl "$bin/pursuit-learner" --domain $domain --experiment "${args[@]}" \
    >"$work/learner.log" 2>&1 &
  pids+=($!)
  "$lab" exec "$prefix" ctl "$bin/pursuit-evaluator" --domain $domain >"$work/evaluator.log" 2>&1 &
  pids+=($!)
  sleep 3
  "$lab" exec "$prefix" ctl "$bin/pursuit" train "${args[@]}" --attach --domain $domain \
    --out "$work/$robot-$hosts" >"$work/$robot-$hosts.log" 2>&1
  echo "| $robot | $hosts | $(rate "$work/$robot-$hosts") |"
  kill -TERM "${pids[@]}" 2>/dev/null || true
  wait "${pids[@]}" 2>/dev/null || true
  "$lab" down "$prefix" >/dev/null
  unset PURSUIT_DDS_PROFILE
}

echo "| robot | simulator hosts (2 slots each) | steps/s over UDP | end of run, s |"
echo "|---|---|---|---|"
for robot in head snake; do
  for hosts in 1 2; do across_hosts "$robot" "$hosts"; done
done

"$root/deploy/security/make-credentials.sh" "$work/credentials" >/dev/null
echo
echo "| head, one host, 2 simulators x 2 slots | steps/s | end of run, s |"
echo "|---|---|---|"
for profile in local udp secure; do
  PURSUIT_DDS_PROFILE=$profile PURSUIT_SECURITY_DIR="$work/credentials" \
    "$bin/pursuit" train "${head_args[@]}" --domain 59 --out "$work/one-host-$profile" \
    >"$work/one-host-$profile.log" 2>&1
  echo "| $profile | $(rate "$work/one-host-$profile") |"
done
echo "logs and run directories: $work"
