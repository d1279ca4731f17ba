#!/usr/bin/env bash
# Error against wall time for every method, on dam_break_coarse
# (walls, free surface) and a 64 x 64 perturbed_box (periodic gas).
#
# Each method runs one scene to a fixed simulated time T with n steps
# (dt = T / n, n doubling), on one thread, and its final positions are
# compared with a reference trajectory of the same scene and model (kernel,
# support, density method): the double_double state, kahan_li6, at the finest n
# of the sweep (twice that for the default model, where the high-order
# integrators run). A second reference at twice its n says how good the
# first one is. Also recorded: the energy error max |E(t) - E0| / scale
# over the run (checked every 10 steps, the default). Roundtrip errors are in
# bench/speed/double_divergence.sh and the test suite, not here.
#
#   bash bench/method_accuracy/method_accuracy.sh [REPEATS=3] [OUT=bench/results/method_accuracy.csv]
#
# ONLY=label runs one of the two scenes (dam_break_coarse, perturbed_box_64);
# FILTER=regex runs only the methods whose label matches (grep -E), and
# APPEND=1 adds the rows to an existing OUT instead of starting it afresh.
#
# CSV schema (one row per run):
#   scene, method (label), width, integrator, kernel, support_factor,
#   density_method, steps, dt_s, time_s (T), wall_seconds (median of
#   REPEATS, run only), particle_steps_per_second (at that median),
#   energy_change_max (relative, from the run's energy checks every step),
#   position_error_rms_m and position_error_max_m (fluid particles, against
#   the reference), reference_error_rms_m (the reference against its twice
#   finer twin), reversible (the summary's flag), particles
# Charts: /usr/bin/python3 bench/method_accuracy/plot_method_accuracy.py
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
repeats=${1:-3}
out=${2:-bench/results/method_accuracy.csv}
revsph=${REVSPH:-build/revsph}
python=/usr/bin/python3
work=$(mktemp -d /tmp/revsph-accuracy.XXXXXX)
trap 'rm -rf "$work"' EXIT
mkdir -p "$(dirname "$out")"
[ "${APPEND:-0}" = 1 ] && [ -f "$out" ] || echo "scene,method,width,integrator,kernel,support_factor,density_method,steps,dt_s,time_s,wall_seconds,particle_steps_per_second,energy_change_max,position_error_rms_m,position_error_max_m,reference_error_rms_m,reversible,particles" > "$out"

# scene file, label, T (s), base step count n0, extra --set for the scene
scenes=(
  "cases/dam_break_coarse.toml|dam_break_coarse|0.1|200|"
  "cases/perturbed_box.toml|perturbed_box_64|0.4|50|particles.spacing=0.015625"
)
# method label | --set overrides (space separated) ; the model key decides the reference
methods=(
  "int64 leapfrog|lattice.width=\"int64\""
  "int128 leapfrog|lattice.width=\"int128\""
  "checked128 leapfrog|lattice.width=\"checked128\""
  "int32 leapfrog (dq 2^-20 m)|lattice.width=\"int32\" lattice.position_resolution=1e-6 lattice.velocity_resolution=1e-5 lattice.headroom_bits=2"
  "double leapfrog|lattice.width=\"double\""
  "int64 yoshida4|lattice.width=\"int64\" time.integrator=\"yoshida4\""
  "int64 kahan_li6|lattice.width=\"int64\" time.integrator=\"kahan_li6\""
  "int64 kahan_li6 (dq 2^-40 m)|lattice.width=\"int64\" time.integrator=\"kahan_li6\" lattice.position_resolution=1e-12 lattice.velocity_resolution=1e-12 lattice.headroom_bits=4"
  "int128 kahan_li6 (dq 2^-60 m)|lattice.width=\"int128\" time.integrator=\"kahan_li6\" lattice.position_resolution=1e-18 lattice.velocity_resolution=1e-18"
  "double kahan_li6|lattice.width=\"double\" time.integrator=\"kahan_li6\""
  "int64 leapfrog, Wendland R = 4 dr|lattice.width=\"int64\" kernel.support=4.0"
  "int64 leapfrog, cubic spline|lattice.width=\"int64\" kernel.type=\"cubic_spline\" kernel.support=3.0"
  "int64 leapfrog, continuity density|lattice.width=\"int64\" sph.density=\"continuity\""
)
multiples=(1 2 4 8)

set_args() { # words -> --set word ...
  local word
  for word in "$@"; do printf -- '--set\n%s\n' "$word"; done
}

# run SCENE_FILE STEPS DT OUTDIR SETS... -> prints the JSON summary line
run_once() {
  local file=$1 steps=$2 dt=$3 dir=$4
  shift 4
  local -a sets=()
  mapfile -t sets < <(set_args "$@")
  "$revsph" run "$file" --threads 1 --steps "$steps" --out "$dir" --json \
    --set "time.dt=$dt" --set time.check_stability=false \
    --set output.enabled=true --set "output.every_steps=$steps" "${sets[@]}" 2>/dev/null | tail -1
}

for entry in "${scenes[@]}"; do
  IFS='|' read -r file label horizon base scene_set <<<"$entry"
  [ -n "${ONLY:-}" ] && [ "$ONLY" != "$label" ] && continue
  scene_sets=()
  [ -n "$scene_set" ] && read -r -a scene_sets <<<"$scene_set"
  finest=$((base * multiples[${#multiples[@]} - 1]))
  declare -A reference=() reference_error=()
  for entry_method in "${methods[@]}"; do
    IFS='|' read -r name sets_text <<<"$entry_method"
    if [ -n "${FILTER:-}" ] && ! grep -Eq -- "$FILTER" <<<"$name"; then continue; fi
    read -r -a sets <<<"$sets_text"
    # The model: kernel, support and density (not width or integrator).
    model="summation"
    for word in "${sets[@]}"; do
      case $word in kernel.*|sph.*) model="$model $word";; esac
    done
    if [ -z "${reference[$model]:-}" ]; then
      model_sets=()
      for word in "${sets[@]}"; do case $word in kernel.*|sph.*) model_sets+=("$word");; esac; done
      key=$(echo "$model" | tr -c 'a-zA-Z0-9\n' '_')
      # The summation model, which the high-order runs use, gets a reference
      # at twice the finest n (and its twin at four times); the others at n.
      if [ "$model" = "summation" ]; then factors=(2 4); else factors=(1 2); fi
      for factor in "${factors[@]}"; do
        steps=$((finest * factor))
        dt=$($python -c "print(repr($horizon / $steps))")
        run_once "$file" "$steps" "$dt" "$work/ref_${label}_${key}_$factor" "${scene_sets[@]}" "${model_sets[@]}" \
          lattice.width=\"double_double\" time.integrator=\"kahan_li6\" time.energy_check_every=100 > "$work/ref_${label}_${key}_$factor.json"
      done
      reference[$model]=$(ls "$work/ref_${label}_${key}_${factors[0]}"/*.h5 | tail -1)
      fine=$(ls "$work/ref_${label}_${key}_${factors[1]}"/*.h5 | tail -1)
      reference_error[$model]=$($python tools/trajectory_error.py "${reference[$model]}" "$fine" --field rms)
      echo "$label reference ($model): rms error against its twice finer twin ${reference_error[$model]} m" >&2
    fi
    for multiple in "${multiples[@]}"; do
      steps=$((base * multiple))
      dt=$($python -c "print(repr($horizon / $steps))")
      dir="$work/run"
      walls=()
      summary=""
      for repeat in $(seq 1 "$repeats"); do
        rm -rf "$dir"
        summary=$(run_once "$file" "$steps" "$dt" "$dir" "${scene_sets[@]}" "${sets[@]}") || true
        walls+=("$($python -c 'import json,sys; d=json.loads(sys.argv[1]); print(d.get("wall_seconds", "nan"))' "$summary")")
      done
      last=$(ls "$dir"/*.h5 2>/dev/null | tail -1 || true)
      $python bench/method_accuracy/accuracy_row.py "$summary" "${walls[*]}" "$label" "$name" "$steps" "$dt" "$horizon" \
        "${reference[$model]}" "$last" "${reference_error[$model]}" >> "$out"
      tail -1 "$out" >&2
    done
  done
  unset reference reference_error
done
echo "wrote $out" >&2
