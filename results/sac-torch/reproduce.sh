#!/bin/sh
# The runs in this folder: examples/sac_in_pytorch.py (SAC in PyTorch, an independent reference
# for `m3po train --algo sac`; docs/results.md, "SAC on Hopper-v4") at its defaults, the settings
# of sweeps/configs/sac-training.ini, 100k steps, one seed after another on one core. Run from
# the repository's root after `make`; needs Debian's python3-torch and libopenblas0-openmp.
# Usage: results/sac-torch/reproduce.sh OUT ENV:SEED..., e.g. results/sac-torch/reproduce.sh out/sac-torch hopper:0 hopper:1
set -e
out=$1; shift
for pair in "$@"; do
  env=${pair%%:*}; seed=${pair##*:}
  LD_LIBRARY_PATH=/usr/lib/x86_64-linux-gnu/openblas-openmp PYTHONPATH=build/python \
    /usr/bin/python3 examples/sac_in_pytorch.py --env "$env" --seed "$seed" --out "$out/${env}__sac-torch__seed$seed"
done
