#!/usr/bin/env bash
# Resume a campaign run that spans machines, then reduce it (as batch.sh does):
#
#   nohup workflows/thesis/resume.sh s3.5_r1 > validation/batch.log 2>&1 &
#
# The run continues in validation/raw/runs/<run> from its newest restart file. On a machine
# without that folder it starts from the restart kept in validation/restarts/<run>/ (its
# README.md says up to where the run got, and which of its dumps the reduction needs).
set -uo pipefail
cd "$(dirname "$0")/../.."
run="${1:?usage: resume.sh <run>}"
raw="validation/raw/runs/$run"
kept="validation/restarts/$run"
if [ ! -f "$raw/manifest.json" ]; then
    if [ ! -f "$kept/manifest.json" ]; then
        echo "resume.sh: neither $raw nor $kept holds run $run" >&2
        exit 2
    fi
    mkdir -p "$raw" && cp "$kept"/manifest.json "$kept"/restart.* "$raw"/
fi
read -r t_end last_step < <(python -c "import json, sys; m = json.load(open(sys.argv[1])); \
print(m['parameters']['t_end'], m['derived']['steps'])" "$raw/manifest.json")
if [ -f "$raw/dump.$last_step" ]; then  # the DEM reached t_end already: reduce only
    echo "$(date -u +%FT%TZ) $run is at t = $t_end already"
else
    echo "$(date -u +%FT%TZ) resume $run to t = $t_end"
    if ! granflow run-chute --out "$raw" --resume --t-end "$t_end" --np "${CORES:-2}" -q \
            >> "validation/data/logs/run_chute/$run.log" 2>&1; then
        echo "$(date -u +%FT%TZ) FAILED resuming $run (validation/data/logs/run_chute/$run.log)" >&2
        exit 1
    fi
fi
# reduce it; the DEM is done, so only file times may trigger a rule (a run resumed by hand
# has no Snakemake record of its options, which must not rerun it from the start)
echo "$(date -u +%FT%TZ) reduce $run"
# (the targets come before --rerun-triggers, which takes every word after it as a trigger)
snakemake -s workflows/thesis/Snakefile --directory . --cores "${CORES:-2}" \
    "validation/data/manifests/$run.json" --rerun-triggers mtime --quiet rules \
    || { echo "$(date -u +%FT%TZ) FAILED reducing $run" >&2; exit 1; }
echo "$(date -u +%FT%TZ) done $run"
