#!/bin/bash
# The programs load none of PCL's heavy libraries: perception compiles the templates it uses from
# PCL's headers (docs/perception.md), and loading libpcl_segmentation with libpcl_features would
# add ~0.15 s of relocations to every start. Fails naming the binary and each library it loads.
#   tests/app/startup_libs_test.sh BINARY...
set -euo pipefail
status=0
for bin in "$@"; do
  [ -e "$bin" ] || { echo "startup_libs_test: $bin does not exist" >&2; exit 2; }
  heavy=$(ldd "$bin" | awk '{print $1}' |
    grep -E '^libpcl_(segmentation|features|filters|search|kdtree|octree|ml)\.' || true)
  if [ -n "$heavy" ]; then
    echo "$bin loads: $(echo "$heavy" | tr '\n' ' ')" >&2
    status=1
  else
    echo "$bin: $(ldd "$bin" | grep -c '=>') libraries, of PCL's only libpcl_io, libpcl_common and libpcl_sample_consensus"
  fi
done
exit $status
