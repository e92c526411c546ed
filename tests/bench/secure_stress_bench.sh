#!/usr/bin/env bash
# Secure runs on a saturated CPU: ROUNDS rounds of three secure head runs at once (8 episodes,
# 2 simulators x 2 slots, a 2-episode evaluation), each on its own domain with its own
# credentials, beside two `yes` CPU hogs. One line per run: its exit code, seconds, retried
# attempts and benched simulators, and the error it ended with. Figures: docs/decisions.md.
#   tests/bench/secure_stress_bench.sh [PROFILE] [ROUNDS] [BUILD_DIR]
#       (defaults: secure, 5, build; PROFILE may be an XML file, e.g. a variant of secure.xml)
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
profile="${1:-secure}"
rounds="${2:-5}"
bin="$root/${3:-build}/bin"
work="$(mktemp -d /tmp/pursuit-secure-stress.XXXXXX)"
domains=(176 177 178)
hogs=()
trap 'kill "${hogs[@]}" 2>/dev/null || true' EXIT

for d in "${domains[@]}"; do "$root/deploy/security/make-credentials.sh" "$work/credentials-$d" >/dev/null; done

one_run() {  # round domain
  local out="$work/run-$1-$2" start end rc=0
  start=$(date +%s.%N)
  timeout 100 env PURSUIT_DDS_PROFILE="$profile" PURSUIT_SECURITY_DIR="$work/credentials-$2" \
    "$bin/pursuit" train "$root/deploy/experiments/head-tpm.yaml" --domain "$2" --out "$out" \
    --set train.episodes=8 --set "eval.scenarios=[head/static]" --set eval.episodes=2 \
    >"$out.log" 2>&1 || rc=$?
  end=$(date +%s.%N)
  printf "round %d  domain %d  rc %3d  %5.1f s  retried %2d  benched %d  %s\n" "$1" "$2" "$rc" \
    "$(echo "$end - $start" | bc)" "$(grep -c 'no sample for' "$out.log" || true)" \
    "$(grep -c 'is alive but' "$out.log" || true)" \
    "$(grep -o 'error: .*' "$out.log" | head -1 | cut -c1-70 || true)"
}

echo "profile $profile, $rounds rounds of ${#domains[@]} runs; logs in $work"
for r in $(seq 1 "$rounds"); do
  yes >/dev/null & hogs=($!)
  yes >/dev/null & hogs+=($!)
  pids=()
  for d in "${domains[@]}"; do one_run "$r" "$d" & pids+=($!); done
  wait "${pids[@]}"
  kill "${hogs[@]}" 2>/dev/null || true
  wait "${hogs[@]}" 2>/dev/null || true
done
