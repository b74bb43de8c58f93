#!/usr/bin/env bash
# Runs the libFuzzer targets of a HANDPLAN_FUZZ build (docs/FUZZING.md).
#   tests/fuzz/run_fuzz.sh BUILD_DIR 0 [TARGET...]        every seed and regression input once
#   tests/fuzz/run_fuzz.sh BUILD_DIR SECONDS [TARGET...]  fuzz each target for SECONDS
#   tests/fuzz/run_fuzz.sh BUILD_DIR cpuSECONDS [TARGET...]  fuzz each until its process has
#                                                         used SECONDS of CPU time (a busy machine)
# Without targets: all of them. A timed run starts from a scratch copy of the
# seeds (BUILD_DIR/fuzz-work/TARGET; the committed corpus is never written),
# writes a crashing input to BUILD_DIR/fuzz-artifacts/TARGET/ and prints per
# target one line: executions, seconds, coverage (libFuzzer's cov and ft),
# corpus size. Exit 1 if any target crashed, leaked or timed out.
set -euo pipefail
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=$(cd "$1" && pwd)
seconds=$2
shift 2
all=(scenario robot geometry pmd limits result validate c_api)
targets=("$@")
[ ${#targets[@]} -eq 0 ] && targets=("${all[@]}")

# The seeds of each target: its own folder, plus the repository's files of its format.
seeds() {
  local t=$1
  if [ -d "$here/corpus/$t" ]; then echo "$here/corpus/$t"; fi
  case $t in
    scenario) echo "$src/config/scenarios" ;;
    robot | geometry | limits) echo "$src/config/robots" ;;
  esac
  if [ -d "$here/regressions/$t" ] && [ -n "$(ls -A "$here/regressions/$t")" ]; then echo "$here/regressions/$t"; fi
}

failed=0
for t in "${targets[@]}"; do
  bin="$build/tests/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "run_fuzz: $bin not built (HANDPLAN_FUZZ=ON)"; exit 2; }
  mapfile -t dirs < <(seeds "$t")
  if [ "$seconds" = "0" ]; then
    "$bin" -runs=0 "${dirs[@]}" >"$build/fuzz-$t-inputs.log" 2>&1 || { echo "fuzz $t: an input failed"; tail -40 "$build/fuzz-$t-inputs.log"; failed=1; continue; }
    echo "fuzz $t: $(grep -c . <(find "${dirs[@]}" -type f)) seed and regression inputs ran clean"
    continue
  fi
  work="$build/fuzz-work/$t"
  artifacts="$build/fuzz-artifacts/$t"
  rm -rf "$work"
  mkdir -p "$work" "$artifacts"
  log="$build/fuzz-$t.log"
  start=$(date +%s)
  cpu_limit=""
  wall=$seconds
  if [[ $seconds == cpu* ]]; then cpu_limit=${seconds#cpu}; wall=864000; fi
  # -timeout: one input longer than 25 s is a hang; -rss_limit_mb: a leak or a blow-up.
  "$bin" -max_total_time="$wall" -timeout=25 -rss_limit_mb=2048 -print_final_stats=1 \
    -artifact_prefix="$artifacts/" "$work" "${dirs[@]}" >"$log" 2>&1 &
  pid=$!
  cpu_used=0
  if [ -n "$cpu_limit" ]; then
    # SIGINT once the process has used its CPU time: libFuzzer stops and prints its stats.
    tick=$(getconf CLK_TCK)
    while kill -0 "$pid" 2>/dev/null; do
      read -r -a st <"/proc/$pid/stat" || break
      cpu_used=$(( (st[13] + st[14]) / tick ))
      if [ "$cpu_used" -ge "$cpu_limit" ]; then kill -INT "$pid"; break; fi
      sleep 5
    done
  fi
  if wait "$pid"; then
    status=ok
  elif [ -n "$cpu_limit" ] && [ "$cpu_used" -ge "$cpu_limit" ] && grep -q "run interrupted" "$log"; then
    status=ok  # stopped by the CPU limit, not by a finding
  else
    status=FAILED
    failed=1
  fi
  end=$(date +%s)
  execs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || echo "?")
  last=$(grep -E '^#[0-9]+' "$log" | tail -1 || true)
  cov=$(sed -n 's/.*cov: \([0-9]*\).*/\1/p' <<<"$last")
  ft=$(sed -n 's/.*ft: \([0-9]*\).*/\1/p' <<<"$last")
  corpus=$(find "$work" -type f | wc -l)
  echo "fuzz $t: $status, $execs executions in $((end - start)) s${cpu_limit:+ ($cpu_used s of CPU)}, cov $cov, ft $ft, corpus $corpus new"
  if [ "$status" != ok ]; then tail -60 "$log"; ls -la "$artifacts"; fi
done
exit $failed
