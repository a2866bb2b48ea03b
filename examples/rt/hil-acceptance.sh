#!/bin/bash
# the HIL acceptance run: 10 minutes of the Seapath log at real time, 20 Hz and 200 Hz
# usage: [RATES="20 200"] examples/rt/hil-acceptance.sh OUT_DIR   (from the repository root, after
#        cargo build --release -p heavecomp-rt -p heavecomp-hil)
set -e
ROOT=$(pwd)
RT=$ROOT/target/release/heavecomp-rt
HIL=$ROOT/target/release/heavecomp-hil
LOG=$ROOT/tests/data/seapath-nbp1406-s330-2014-08-01.nmea.gz
# the plant protocol's key, beside the example configurations (made once, never replaced)
[ -f "$ROOT/examples/rt/plant.key" ] || $RT keygen --out "$ROOT/examples/rt/plant.key"
mkdir -p "$1" && cd "$1"
# real-time priority for the controller and the plant (needs root or CAP_SYS_NICE; else plain)
FIFO="chrt -f"
chrt -f 50 true 2>/dev/null || FIFO=""
for rate in ${RATES:-20 200}; do
  ${FIFO:+$FIFO 70} $HIL plant --config $ROOT/examples/rt/hil-hydraulic.toml --duration-s 602 > hil-$rate.json &
  sleep 0.3
  $RT replay --input $LOG --format psxn23 --rate-hz $rate --duration-s 600 2> replay-$rate.err &
  ${FIFO:+$FIFO 80} $RT run --config $ROOT/examples/rt/rt-${rate}hz.toml --duration-s 600 > summary-$rate.json
  wait
done
# and the real-time loopback test that two rigs at once make sensitive to the machine's load
(cd "$ROOT" && cargo test --release -p heavecomp-hil --test loopback -- --ignored)
