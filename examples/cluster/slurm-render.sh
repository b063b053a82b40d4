#!/usr/bin/env bash
# Renders a scene on a Slurm cluster: N bands as one job array, then merged into one picture,
# byte for byte the picture `cardray render` would write on one machine (docs/scale.md).
#
#   examples/cluster/slurm-render.sh SCENE OUT N [cardray render flags...]
#   examples/cluster/slurm-render.sh examples/scenes/cornell.toml cornell.png 64 --size 2048
#
# Band I (rows I*H/N .. (I+1)*H/N) is written to OUT.bands/part-I.band by array task I. Each
# band file is written atomically, so it is complete or absent: running the same command
# again after a failure (a node lost, a time limit) submits only the missing bands. Remove
# OUT.bands to start afresh; `cardray merge` refuses bands of another render anyway.
#
# The binary is the repository's target/release/cardray (`cargo build --release`), or
# CARDRAY=path. Paths may be relative to the current directory; the cluster must see them
# at the same place (a shared file system). sbatch reads its usual environment variables
# for everything else: SBATCH_PARTITION, SBATCH_TIMELIMIT, SBATCH_ACCOUNT, ... Slurm limits
# an array's indices to MaxArraySize - 1 (1000 by default): ask the admins for more bands.
set -euo pipefail

if [[ ${1:-} == --task ]]; then
  # One array task (run by sbatch): band $SLURM_ARRAY_TASK_ID of N.
  shift
  cardray=$1 scene=$2 bands=$3 n=$4
  shift 4
  i=${SLURM_ARRAY_TASK_ID:?not run as a Slurm array task}
  part="$bands/part-$i.band"
  if [[ -f $part ]]; then
    echo "$part exists: nothing to do"
    exit 0
  fi
  exec "$cardray" render "$scene" -o "$part" --band "$i/$n" "$@"
fi

if (($# < 3)); then
  echo "usage: $0 SCENE OUT N [cardray render flags...]" >&2
  exit 2
fi
scene=$1 out=$2 n=$3
shift 3
if ! [[ $n =~ ^[1-9][0-9]*$ ]]; then
  echo "$0: N must be a whole number of bands, at least 1 (got '$n')" >&2
  exit 2
fi
repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/../.." && pwd)"
cardray="${CARDRAY:-$repo/target/release/cardray}"
if [[ ! -x $cardray ]]; then
  echo "$0: no cardray binary at $cardray: run 'cargo build --release' in $repo," \
    "or set CARDRAY=path" >&2
  exit 1
fi
if ! command -v sbatch >/dev/null 2>&1; then
  echo "$0: sbatch not found: this needs a Slurm cluster's client commands" >&2
  exit 1
fi
if [[ ! -f $scene ]]; then
  echo "$0: $scene: no such scene file" >&2
  exit 1
fi
cardray=$(realpath "$cardray")
scene=$(realpath "$scene")
out=$(realpath -m "$out")
bands="$out.bands"
mkdir -p "$bands"

missing=()
for ((i = 0; i < n; i++)); do
  [[ -f $bands/part-$i.band ]] || missing+=("$i")
done
if ((${#missing[@]})); then
  indices=$(
    IFS=,
    echo "${missing[*]}"
  )
  echo "$0: rendering ${#missing[@]} of $n bands as a Slurm array (logs in $bands)"
  # --wait: return when every task has ended, non-zero if any failed.
  status=0
  sbatch --wait --array="$indices" --job-name="cardray-$(basename "$out")" \
    --output="$bands/slurm-%A_%a.log" --chdir="$bands" \
    "$(realpath "${BASH_SOURCE[0]}")" --task "$cardray" "$scene" "$bands" "$n" "$@" || status=$?
  left=()
  for ((i = 0; i < n; i++)); do
    [[ -f $bands/part-$i.band ]] || left+=("$i")
  done
  if ((${#left[@]})); then
    echo "$0: ${#left[@]} of $n bands failed (${left[*]}; sbatch status $status): see" \
      "$bands/slurm-*.log, then run the same command again to render only those" >&2
    exit 1
  fi
else
  echo "$0: all $n bands are in $bands already"
fi

parts=()
for ((i = 0; i < n; i++)); do
  parts+=("$bands/part-$i.band")
done
"$cardray" merge -o "$out" "${parts[@]}"
