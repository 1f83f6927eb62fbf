#!/usr/bin/env bash
# Installs every Debian 12 package the build, the tests, the tool and the benchmarks need
# (run as root on a fresh machine; a no-op when they are present).
set -euo pipefail
packages="build-essential cmake ccache libcgal-dev libcgal-demo libeigen3-dev libgmp-dev libmpfr-dev
          libboost-dev libboost-graph-dev nlohmann-json3-dev libcli11-dev libgtest-dev libbenchmark-dev libosd-dev
          libsuitesparse-dev libopenblas0-pthread"
missing=""
for p in $packages; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing="$missing $p"
done
if [ -n "$missing" ]; then
  export DEBIAN_FRONTEND=noninteractive
  apt-get update
  apt-get install -y --no-install-recommends $missing
fi
