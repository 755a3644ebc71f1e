#!/bin/sh
# SHA-256 of the flight logs of six reference runs (the missions of this checkout), flown by the
# source tree SRC (default: this checkout). Two trees print the same digests when their
# simulators fly bit for bit alike.
#   tools/log_digests.sh [SRC]        (SRC: a checkout's root, its src/ on PYTHONPATH)
set -eu
here=$(cd "$(dirname "$0")/.." && pwd)
src=$(cd "${1:-$here}" && pwd)
python=${PYTHON:-$here/.venv/bin/python}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
fly() {
    name=$1
    shift
    PYTHONPATH="$src/src" "$python" -c "import sys; from smoothflight.cli.main import main; sys.exit(main())" fly "$@" --log "$out/$name.csv" >/dev/null || true
    printf '%s  %s\n' "$(sha256sum "$out/$name.csv" | cut -d' ' -f1)" "$name"
}
ex="$here/examples"  # the same mission paths for every tree: the log records the path
fly complex-sr "$ex/complex.yaml" --config sr
fly square-30-nn "$ex/square-30.yaml" --config nn
fly hover-manual "$ex/hover.yaml" --manual 12:16
fly square-10-stuck-lat "$ex/square-10.yaml" --stuck-actuator channel=lat,t=20
fly square-30-stuck-col "$ex/square-30.yaml" --stuck-actuator channel=col,t=20
fly hover-ekf "$ex/hover.yaml" --estimator ekf
