#!/usr/bin/env bash
# The variable-speed study of docs/recordings.md: Scenario 3 of a reproduce folder
# regenerated with the speed varying along each run (the same draws: same scenario name,
# seed and count), scored with that folder's constant-speed models.
#
#   scripts/analysis/variable_speed.sh REPRODUCE_DIR OUT_DIR [RUNS] [SEED]
#
# RUNS and SEED must be the profile's Scenario 3 count and seed (quick: 20, 2022) for the
# draws to pair with its Sc3 scores. Writes OUT_DIR/scores.csv; resumes where it stopped.
set -euo pipefail
models=$1 out=$2 runs=${3:-20} seed=${4:-2022}
here=$(cd "$(dirname "$0")" && pwd)
bin=${PANHEAD:-$here/../../target/release/panhead}
mkdir -p "$out"
echo "variation,speed_kmh,model,rows,rmse_m,aucpr" > "$out/scores.tmp"
# "constant" is the reproduce folder's own Scenario 3: the same draws at constant speed.
for variation in constant ramp_plus10 ramp_plus20 ramp_minus20 sine_10; do
  for speed in 100 200 300; do
    dir=$out/${variation}_$speed
    if [ "$variation" = constant ]; then
      dir=$models/datasets/sc3_$speed
    else
      "$bin" dataset generate --scenario "$here/variable_speed/$variation.toml" \
        --speed "$speed" --count "$runs" --seed "$seed" --out "$dir" >&2
    fi
    for m in st_amp st_ct sa; do
      data=$dir/table3.csv
      [ "$m" = sa ] && data=$dir/table4.csv
      "$bin" ml score --model "$models/models/${m}_$speed.model.json" --data "$data" --json |
        python3 -c "
import json, sys
s = json.load(sys.stdin)
print(','.join(str(v) for v in ['$variation', $speed, '$m', s['rows'], s.get('rmse', ''), s.get('aucpr', '')]))
" >> "$out/scores.tmp"
    done
  done
done
mv "$out/scores.tmp" "$out/scores.csv"
python3 "$here/variable_speed_table.py" "$out/scores.csv"
