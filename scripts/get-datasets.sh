#!/usr/bin/env bash
# Fetches the public robot logs that the real-data sessions in configs/ replay, from the
# repositories that publish them, into DIR (default: datasets/ of this source tree, which a
# build-tree `gridfuse` searches; for an installed one use <prefix>/share/gridfuse/data, or point
# GRIDFUSE_DATA_PATH at DIR). Needs curl and gunzip and a network; nothing else in GridFuse does
# (the tests use the excerpts in tests/data/). Every file is checked against its SHA-256.
#
#   scripts/get-datasets.sh [DIR]
#
# What comes from where (about 33 MB in all):
#   carmen_gmapping_corrected/  Intel Research Lab (Seattle, D. Hähnel), ACES building (UT Austin,
#     P. Beeson) and Freiburg building 079 (University of Freiburg) CARMEN logs with poses
#     corrected by GMapping (C. Stachniss, G. Grisetti), as redistributed in the GitHub repository
#     acschaefer/ple from the Radish repository. Shared for research use with attribution to the
#     contributors; no separate data licence is stated.
#   uob_pioneer3dx_lgfloor/  ROS 1 bags of a Pioneer 3-DX at the University of Birmingham (teaching
#     material of its Intelligent Robotics module: IRUOB/socspioneer and a copy of
#     pf_localisation). No licence is stated: use internally and credit the authors.
set -euo pipefail
cd "$(dirname "$0")/.."
dir=${1:-datasets}
command -v curl > /dev/null || { echo "get-datasets: needs curl (apt-get install curl)" >&2; exit 1; }

ple=https://raw.githubusercontent.com/acschaefer/ple/8af88b28759f8a48b1bf33083a85f2013907c41d/data/carmen
socs=https://raw.githubusercontent.com/IRUOB/socspioneer/1c73f636f782f0d4d28b9c6c25cd20fedbc10cbd/data
pfl=https://raw.githubusercontent.com/olivergrubb/pf_localisation/457e2da6748932ef2e5197e5519f25ee61a9751b/data/real_data

# target path | URL | sha256 of the target
files=(
  "carmen_gmapping_corrected/intel-corrected.log|$ple/intel-corrected.log.gz|04782db2efffbdd699090fe34a66a2be49641cb20c3913bd50ebaec4b0a9cc5c"
  "carmen_gmapping_corrected/aces-corrected.log|$ple/aces-corrected.log.gz|92b4de2ae8fea075a7b2cec4b95108eb00af5bbb9397d194201bdd81dc4cdfee"
  "carmen_gmapping_corrected/freiburg-079-corrected.log|$ple/freiburg-079-corrected.log.gz|63eb394afca18241e153946c3e718ca1eb9dc7c350ecd2579d45c22cb3bf2113"
  "uob_pioneer3dx_lgfloor/lgfloor2.bag|$socs/lgfloor2.bag|d6309b83ebcd799fec4b3e2a739682fc7dfe46b117283c9e51e6efc14aa37fde"
  "uob_pioneer3dx_lgfloor/lgfloor.pgm|$socs/lgfloor.pgm|646463c8b40017b9db8600b4e58bd9742c9a60f45117c0d0d9fa8987e9778e37"
  "uob_pioneer3dx_lgfloor/lgfloor.yaml|$socs/lgfloor.yaml|d4ffd558e53149e625535c2216de2992a54a1bbaccae193e2692008f17fa8675"
  "uob_pioneer3dx_lgfloor/trace0.bag|$pfl/trace0.bag|964130032cfefa836b8ebe766844c6b2726ad4613be7a6bb45de47d66ce30b15"
  "uob_pioneer3dx_lgfloor/trace1.bag|$pfl/trace1.bag|89cd3f0c1d81f87594ac8bf6378d76f41af8671cc8767bbb58648e9647a3d397"
)

for entry in "${files[@]}"; do
  IFS='|' read -r target url sum <<< "$entry"
  out="$dir/$target"
  if [ -f "$out" ] && echo "$sum  $out" | sha256sum --check --status; then
    echo "get-datasets: $target present"
    continue
  fi
  mkdir -p "$(dirname "$out")"
  tmp="$out.part.$$"
  trap 'rm -f "$tmp"' EXIT
  echo "get-datasets: $url"
  if [[ "$url" == *.gz ]]; then
    curl -fsSL "$url" | gunzip > "$tmp"
  else
    curl -fsSL "$url" -o "$tmp"
  fi
  if ! echo "$sum  $tmp" | sha256sum --check --status; then
    echo "get-datasets: $target: checksum mismatch (the source changed?); not kept" >&2
    exit 1
  fi
  mv "$tmp" "$out"
done
echo "get-datasets: all files in $dir (set GRIDFUSE_DATA_PATH=$dir for an installed gridfuse)"
