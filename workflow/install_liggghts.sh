#!/bin/sh
# Install LIGGGHTS 3.8 and the OpenMPI launcher it is linked against, from
# Debian's packages, when either is missing.
set -eu
if [ -x /usr/bin/liggghts ] && [ -x /usr/bin/mpirun.openmpi ]; then
    exit 0
fi
SUDO=""
if [ "$(id -u)" -ne 0 ]; then
    SUDO="sudo"
fi
$SUDO apt-get update -qq
DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends \
    liggghts openmpi-bin coreutils
