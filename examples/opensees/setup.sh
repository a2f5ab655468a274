#!/usr/bin/env bash
# Installs what examples/opensees needs: openseespy from PyPI, and the BLAS/LAPACK runtime its
# Linux wheel links against (libblas.so.3, liblapack.so.3) when the system lacks them.
set -euo pipefail
python3 -c 'import openseespy' 2>/dev/null || python3 -m pip install --quiet openseespy==3.7.1.2
if ! python3 -c 'import openseespy.opensees' >/dev/null 2>&1; then
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq libblas3 liblapack3 >/dev/null
fi
python3 -c 'import openseespy.opensees' >/dev/null
