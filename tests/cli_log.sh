#!/usr/bin/env bash
# The flight-log commands on logs too short for them (docs/hardware.md): the example flight cut to
# its first samples (written with scipy, as MATLAB would: rt_tout and the rt_yout structure with
# time) must end in exit 2 with a message naming the log or the option, never a crash, and write
# nothing; a --start past the log's end, negative or NaN likewise; a short log that does hold what
# a command needs still runs.
#   tests/cli_log.sh MAMBOSIM SOURCE_DIR WORK_DIR
set -u
MAMBOSIM=$1 SRC=$2 WORK=$3
source "$(dirname "${BASH_SOURCE[0]}")/cli_lib.sh"
rm -rf "$WORK" && mkdir -p "$WORK" && cd "$WORK" || exit 1
MAP=$SRC/configs/logs/rolling_spider.yaml SCN=$SRC/scenarios/rolling_spider_flight.yaml

# The example flight's first n samples, every signal cut alike.
/usr/bin/python3 - "$SRC/tests/data/rolling_spider/RSdata_exampleflight.mat" <<'PY' || exit 1
import sys, copy
import scipy.io
m = scipy.io.loadmat(sys.argv[1], squeeze_me=False)
for n in (2, 400, 1000):
    y = copy.deepcopy(m["rt_yout"])
    y[0, 0]["time"] = m["rt_tout"][:n].copy()
    signals = y[0, 0]["signals"]
    for i in range(signals.shape[1]):
        signals[0, i]["values"] = m["rt_yout"][0, 0]["signals"][0, i]["values"][:n]
    scipy.io.savemat(f"n{n}.mat", {"rt_tout": m["rt_tout"][:n].copy(), "rt_yout": y}, do_compression=False)
PY

expect_refused() {  # expect_refused PATTERN OUT_DIR CMD...: exit 2 matching PATTERN, OUT_DIR not written
  local pattern=$1 out=$2
  shift 2
  run_expect 2 "$pattern" timeout 120 "$@" --mapping "$MAP" --scenario "$SCN" --out "$out"
  [ -e "$out" ] && fail "$* wrote $out"
}
# Two samples (10 ms): no hover window to start from, nothing to predict or fit.
expect_refused "n2.mat: reference: no hover window .* give --start" o/fly2 "$MAMBOSIM" fly-log n2.mat
expect_refused "n2.mat: too short to predict 0.1 s ahead" o/predict2 "$MAMBOSIM" predict n2.mat
expect_refused "n2.mat: too short to fit" o/fit2 "$MAMBOSIM" fit n2.mat
# 2 s, all of it the take-off: still no hover window for fly-log (vibration says the same).
expect_refused "n400.mat: reference: no hover window" o/fly400 "$MAMBOSIM" fly-log n400.mat
expect_refused "n400.mat: reference: no hover window" o/vib400 "$MAMBOSIM" vibration n400.mat
# --start past the end, negative, NaN, infinite.
expect_refused "--start: 1000 s is at or past the log's last sample \(4.995 s after its first\)" o/late \
  "$MAMBOSIM" fly-log n1000.mat --start 1000
for bad in -3 nan inf; do
  expect_refused "--start: must be a finite number ≥ 0" "o/start$bad" "$MAMBOSIM" fly-log n1000.mat --start=$bad
done
# The last period of a 5 s log: one step to fly and compare.
run_expect 0 "wrote o/last/comparison.csv" timeout 120 "$MAMBOSIM" fly-log n1000.mat --start 4.99 \
  --mapping "$MAP" --scenario "$SCN" --out o/last

[ "$failures" -eq 0 ] || { echo "cli_log: $failures failure(s)" >&2; exit 1; }
echo "cli_log: ok"
