#!/usr/bin/env bash
# Where each method breaks: a sweep of the time step, as the Courant number
# courant = dt c / R (R the kernel support, c the sound speed), against the
# resolution, per method, for dam_break_coarse (walls, free surface, gravity)
# and a small perturbed_box (periodic gas, no walls). Each run covers the same
# simulated time (--until) and ends either stable or with the engine's own
# one-line failure (energy blow-up, particle entered the wall, left the box,
# overflow, non-finite pressure). The energy check runs every step here
# (time.energy_check_every = 1), so the failure step is exact; the tolerance
# is the default 0.01. A run stopped by the energy check is run again with
# the check off (time.energy_tolerance = 0), to record what it would have
# done instead. One thread, --json --no-output.
#
#   bash bench/stability_map/stability_map.sh [OUT=bench/results/stability_map.csv]
#
# COURANTS, METHODS (integrator:kernel:support ...) and SCENES
# (scene:until_s:spacing,spacing ...) override the lists below, for a
# smaller sweep.
#
# CSV schema, one row per run:
#   scene               dam_break_coarse or perturbed_box
#   spacing_m           particle spacing dr (m)
#   particles           fluid + wall particles
#   integrator          leapfrog, yoshida4, kahan_li6
#   kernel              wendland_c2, cubic_spline
#   support             R / dr
#   courant             dt c / R
#   dt_s                dt (s)
#   until_s             simulated time asked for (s)
#   steps_planned       steps to reach until_s
#   status              stable (reached until_s) or failed
#   failure_cause       the engine's cause, empty when stable
#   failure_step        step at which the failure was found, empty when stable
#   failure_time_s      failure_step * dt_s, empty when stable
#   failure_particle    particle id named by the failure, empty when stable
#   steps_done          steps in the state kept (the last good state on failure)
#   energy_change_max   largest |E - E0| / scale seen at an energy check
#   max_speed_run_m_per_s largest fluid speed at any drift
#   unchecked_status    energy blow-ups only, the same run with the check off:
#                       finished (it reached until_s, silently) or failed
#   unchecked_cause     its failure cause (entered the wall, left the domain, ...)
#   unchecked_step      its failure step
#   unchecked_energy_ratio  energy_final / energy_initial when it reached until_s
#   wall_seconds        run time of the revsph calls (s), for the budget only
#   density             sph.density: summation or continuity
set -euo pipefail
cd "$(dirname "$0")/../.."
export PYTHONPATH="$PWD/tools${PYTHONPATH:+:$PYTHONPATH}"
out=${1:-bench/results/stability_map.csv}
mkdir -p "$(dirname "$out")"
revsph=build/revsph
courants=${COURANTS:-"0.1 0.2 0.3 0.4 0.5 0.6 0.7 0.8 0.9 1.0 1.2 1.5"}
# method = integrator:kernel:support[:density] (density: summation, the default, or continuity)
methods=${METHODS:-"leapfrog:wendland_c2:3 yoshida4:wendland_c2:3 kahan_li6:wendland_c2:3 leapfrog:wendland_c2:4 leapfrog:cubic_spline:3"}
# scene:until:spacings. dam_break_coarse: 0.25 s, the column's first collapse
# (1042 steps at courant 0.1 and dr = 0.04 m), at dr = 0.08, 0.04, 0.02 m;
# perturbed_box: 2 s, 55 sound crossings of a kernel support at 64 x 64, at
# 32 x 32 and 64 x 64 (128 x 128 would take longer than the rest together).
scenes=${SCENES:-"dam_break_coarse:0.25:0.08,0.04,0.02 perturbed_box:2.0:0.03125,0.015625"}

echo "scene,spacing_m,particles,integrator,kernel,support,courant,dt_s,until_s,steps_planned,status,failure_cause,failure_step,failure_time_s,failure_particle,steps_done,energy_change_max,max_speed_run_m_per_s,unchecked_status,unchecked_cause,unchecked_step,unchecked_energy_ratio,wall_seconds,density" > "$out"
# One revsph run: its JSON summary on stdout; exit 0 (stable) and 3 (failed)
# are results, anything else (bad input) stops the sweep.
run_one() {
  local line code
  set +e
  line=$("$revsph" run "cases/$scene.toml" --until "$until" --threads 1 --no-output --json "$@" 2>/dev/null | tail -1)
  code=${PIPESTATUS[0]}
  set -e
  if [ "$code" -ne 0 ] && [ "$code" -ne 3 ]; then
    echo "stability_map: revsph exited $code for $scene $*" >&2
    return 1
  fi
  echo "$line"
}

started=$(date +%s)
for scene_entry in $scenes; do
  IFS=: read -r scene until spacings <<< "$scene_entry"
  for spacing in ${spacings//,/ }; do
    for method in $methods; do
      IFS=: read -r integrator kernel support density <<< "$method"
      density=${density:-summation}
      for courant in $courants; do
        run_started=$(date +%s.%N)
        settings=(--set particles.spacing="$spacing" --set kernel.type="$kernel" --set kernel.support="$support"
          --set time.integrator="$integrator" --set time.courant="$courant" --set time.check_stability=false
          --set sph.density="$density")
        checked=$(run_one "${settings[@]}" --set time.energy_check_every=1) || exit 1
        unchecked='{}'
        if echo "$checked" | grep -q '"failure_cause":"energy blow-up'; then
          unchecked=$(run_one "${settings[@]}" --set time.energy_tolerance=0) || exit 1
        fi
        seconds=$(python3 -c "import time; print(f'{time.time() - $run_started:.2f}')")
        python3 -c "
import csv, json, math, sys
d, u = json.loads(sys.argv[1]), json.loads(sys.argv[2])
dt = d['dt']
failed = d['failed']
planned = math.ceil($until / dt - 1e-9)
unchecked = ['', '', '', '']
if u:
    unchecked = ['failed' if u['failed'] else 'finished', u.get('failure_cause', ''), u.get('failure_step', ''),
                 '' if u['failed'] else f\"{u['energy_final'] / u['energy_initial']:.4g}\"]
row = ['$scene', $spacing, d['particles'], '$integrator', '$kernel', $support, $courant, f'{dt:.6g}', $until, planned,
       'failed' if failed else 'stable',
       d.get('failure_cause', ''), d.get('failure_step', ''), f\"{d['failure_step'] * dt:.6g}\" if failed else '',
       d.get('failure_particle', ''), d['steps_done'], f\"{d['energy_change_max']:.4g}\", f\"{d['max_speed_run']:.4g}\",
       *unchecked, $seconds, '$density']
csv.writer(sys.stdout, lineterminator='\\n').writerow(row)" "$checked" "$unchecked" >> "$out"
        tail -1 "$out"
      done
    done
  done
done
echo "stability_map: $(( $(date +%s) - started )) s, $(( $(wc -l < "$out") - 1 )) runs -> $out" >&2
