#!/bin/bash
# The programs load none of PCL's libraries but libpcl_common, libpcl_io (with libpcl_io_ply) and
# libpcl_sample_consensus: perception compiles the other templates it uses from PCL's headers
# (docs/perception.md), and loading libpcl_segmentation with the libpcl_features it needs would
# add ~0.1 s to every start. Fails naming the binary and each other PCL library it loads.
#   tests/app/startup_libs_test.sh BINARY...
set -euo pipefail
status=0
for bin in "$@"; do
  [ -e "$bin" ] || { echo "startup_libs_test: $bin does not exist" >&2; exit 2; }
  libs=$(ldd "$bin") || { echo "startup_libs_test: ldd $bin failed" >&2; exit 2; }
  pcl=$(echo "$libs" | awk '{print $1}' | grep '^libpcl_' || true)
  [ -n "$pcl" ] || { echo "startup_libs_test: $bin loads no PCL library at all" >&2; exit 2; }
  other=$(echo "$pcl" | grep -Ev '^libpcl_(common|io|io_ply|sample_consensus)\.so' || true)
  if [ -n "$other" ]; then
    echo "$bin loads: $(echo "$other" | tr '\n' ' ')" >&2
    status=1
  else
    echo "$bin: of PCL's libraries only $(echo "$pcl" | tr '\n' ' ')"
  fi
done
exit $status
