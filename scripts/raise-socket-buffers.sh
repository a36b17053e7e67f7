#!/usr/bin/env bash
# Raises net.core.rmem_max to 64 MB where we may (root) and it is lower. A 9.8 MB camera cloud on
# loopback needs a socket buffer larger than the stock 4 MB (comms/README.md, "Large samples on
# loopback"): with it, the trial's executor lost the clouds of its snapshots in 4 of 5 runs
# (UdpRcvbufErrors), with 64 MB in none of 2. Nothing else depends on it; without root,
# pats-executor says at start-up that clouds may be lost. Used by scripts/run.sh and test.sh.
set -uo pipefail
want=67108864
if [ "$(id -u)" = 0 ] && [ "$(sysctl -n net.core.rmem_max 2>/dev/null || echo 0)" -lt "$want" ]; then
  if sysctl -w net.core.rmem_max="$want" >/dev/null 2>&1; then
    echo "== net.core.rmem_max raised to 64 MB for the loopback camera clouds"
  else
    echo "== could not raise net.core.rmem_max (clouds may be lost on loopback)"
  fi
fi
exit 0
