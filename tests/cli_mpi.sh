#!/usr/bin/env bash
# Runs on several MPI ranks give the bits of one rank: the same state hash
# after N steps for 1 to 4 ranks on a random gas in 2D and 3D, a
# Taylor-Green vortex, a dam break (walls; with the pair viscosity; with
# the continuity density) and a small T-REX channel (terrain, flow,
# reversible sponge), exact roundtrips at each rank count, a restart
# written on 3 ranks and continued on 2, the same failure step and
# particle on 1 and 3 ranks, and the golden hashes of `revsph verify` on 3
# ranks. The control: a changed seed changes the hash at every rank count.
# A split run holds its slab only (the output rank the whole state at its
# snapshots and hashes): the other ranks' memory is below one rank's.
# The scenes whose terms allow it split the state between the ranks
# (slabs); their particles migrate between ranks, across the periodic
# seam too.
# Skipped (exit 77) when the binary was built without MPI.
. "$(dirname "$0")/cli_helpers.sh" "$@"

if ! "$revsph" --version | grep -q "with MPI"; then
  echo "SKIPPED: this revsph was built without MPI (configure with -DREVSPH_MPI=ON; tools/build.sh does)"
  exit 77
fi
if ! command -v mpirun > /dev/null; then
  echo "SKIPPED: revsph has MPI but mpirun is not installed (Debian: openmpi-bin)"
  exit 77
fi
# The test machine may have fewer cores than ranks, and may run as root.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
on_ranks() { # on_ranks K revsph-arguments...: the command on K ranks, one thread each
  local k=$1
  shift
  timeout 300 mpirun -n "$k" "$revsph" "$@" --threads 1
}
hash_of() { # hash_of SUMMARY [KEY]: the state hash (or KEY) of a JSON summary, or a word no hash equals
  python3 -c "import json,sys; print(json.loads(open('$1').read().strip().splitlines()[-1])['${2:-state_hash}'])" 2> /dev/null ||
    echo "no-hash-in-$1"
}

gas2d=("$cases/perturbed_box.toml" --set particles.spacing=0.015625 --steps 40)
gas3d=("$cases/perturbed_box.toml" --set scene.dimension=3 --set "domain.size=[1.0,1.0,1.0]"
       --set "domain.periodic=[true,true,true]" --set particles.spacing=0.0625 --set kernel.support=2.0 --steps 20)
# The vortex carries particles across the layers that split the pairs
# between the ranks.
vortex=("$cases/taylor_green.toml" --set particles.spacing=0.04 --steps 300)
dam=("$cases/dam_break_coarse.toml" --steps 150)
dam_viscous=("$cases/dam_break_coarse.toml" --set sph.viscosity=0.05 --steps 100)
dam_continuity=("$cases/dam_break_coarse.toml" --set sph.density=\"continuity\" --steps 100)
# (50 density matching sweeps, not 1 000: each sweep is several messages
# between the ranks, slow on oversubscribed cores.)
trex=("$cases/trex_reversible.toml" --set "domain.size=[40000.0, 26000.0]" --set particles.spacing=1000.0
      --set terrain.crest=20000.0 --set terrain.half_width=4000.0 --set initial.relaxation_steps=200
      --set initial.density_matching_sweeps=50 --set lattice.position_resolution=1e-7)
trex_steps=(--steps 40)
# The sponge's channel with the particle-scale damping every 3rd step: both
# buffered dampings, on every rank the same.
trex_damped=("$cases/trex_baseline.toml" --set "domain.size=[60000.0, 26000.0]" --set terrain.crest=30000.0
             --set particles.spacing=1000.0 --set initial.relaxation_steps=20 --set initial.density_matching_sweeps=10
             --set sph.particle_scale_damping=0.05 --set sph.particle_scale_interval=3 --steps 40)

trex_run=("${trex[@]}" "${trex_steps[@]}")
for scene in gas2d gas3d vortex dam dam_viscous dam_continuity trex_run trex_damped; do
  declare -n arguments=$scene
  "$revsph" run "${arguments[@]}" --threads 1 --no-output --json > "$scene.alone.json" 2> "$scene.alone.err"
  check "$scene: runs without mpirun" [ $? -eq 0 ]
  alone=$(hash_of "$scene.alone.json")
  # One roundtrip a rank count: its state at the turn is the run's after N
  # steps (state_hash_turn), and it must come back exactly (exit 0).
  for k in 1 2 3 4; do
    on_ranks "$k" roundtrip "${arguments[@]}" --no-output --json > "$scene.$k.json" 2> "$scene.$k.err"
    check "$scene on $k ranks: the roundtrip is exact (exit 0)" [ $? -eq 0 ]
    check "$scene on $k ranks: the state hash of one rank's run ($alone) at the turn" \
      [ "$(hash_of "$scene.$k.json" state_hash_turn)" = "$alone" ]
  done
  check "$scene on 3 ranks: the summary counts 3 ranks" [ "$(field "$scene.3.json" ranks)" = "3" ]
  unset -n arguments
done
check "gas2d on 3 ranks: every rank has particles" [ "$(field gas2d.3.json rank_particles_min)" -gt 0 ]
# Which runs split the state (each rank owns its slab's particles) and
# which hold it whole on every rank (their terms go in one global order).
for scene in gas2d gas3d vortex dam trex_run; do
  check "$scene on 3 ranks: the state is split in slabs" [ "$(field "$scene.3.json" rank_layout)" = "slabs" ]
done
for scene in dam_viscous dam_continuity trex_damped; do
  check "$scene on 3 ranks: the state is whole on every rank, and says why" \
    grep -q '"rank_layout":"replicated: ' "$scene.3.json"
done
timeout 300 mpirun -n 2 "$revsph" info "$cases/dam_break_coarse.toml" > info2.txt 2> /dev/null
check "info on 2 ranks: says the ranks share the state as slabs" grep -q "^2 ranks share the state as slabs" info2.txt
timeout 300 mpirun -n 2 "$revsph" info "$cases/dam_break_coarse.toml" --set sph.viscosity=0.05 > info2v.txt 2> /dev/null
check "info on 2 ranks: says why the viscous dam break is whole on every rank" \
  grep -q "^2 ranks share the state as replicated: the pair viscosity" info2v.txt
# The vortex's particles change owner, some across the periodic seam,
# and its roundtrips above came back exactly on every rank count.
for k in 2 3 4; do
  check "vortex on $k ranks: particles migrated between ranks" [ "$(field vortex.$k.json rank_migrations)" -gt 0 ]
  check "vortex on $k ranks: particles migrated across the periodic seam" \
    [ "$(field vortex.$k.json rank_migrations_across_seam)" -gt 0 ]
done

# Memory: a split run generates its slab's particles only, so the rank
# that does not write the output peaks well below one rank holding the
# whole state (1M particles: about 75 MB against 95 MB, 21 MB of it the
# program and MPI). The control: the continuity density, replicated,
# holds the whole state on every rank and does not.
big_box=("$cases/perturbed_box.toml" --set particles.spacing=0.0009765625 --steps 2)
"$revsph" run "${big_box[@]}" --threads 1 --no-output --json > big1.json 2> /dev/null
on_ranks 2 run "${big_box[@]}" --no-output --json > big2.json 2> /dev/null
on_ranks 2 run "${big_box[@]}" --set sph.density=\"continuity\" --no-output --json > big2c.json 2> /dev/null
one_rank=$(field big1.json peak_rss_bytes)
check "memory: on 2 ranks the rank without the output peaks below 0.85 of one rank's ($one_rank bytes)" \
  python3 -c "import sys; sys.exit(0 if $(field big2.json peak_rss_bytes_min) < 0.85 * $one_rank else 1)"
check "memory control: replicated on 2 ranks, every rank peaks above 0.85 of one rank's" \
  python3 -c "import sys; sys.exit(0 if $(field big2c.json peak_rss_bytes_min) >= 0.85 * $one_rank else 1)"

# The control: another seed jitters the particles differently.
for k in 1 2 3 4; do
  on_ranks "$k" run "${gas2d[@]}" --set initial.seed=2 --no-output --json > seed2.$k.json 2> /dev/null
  check "control: seed 2 on $k ranks differs from seed 1" [ "$(hash_of seed2.$k.json)" != "$(hash_of gas2d.1.json state_hash_turn)" ]
done

# Restart: written on 3 ranks, continued on 2, equals the run on one.
"$revsph" run "${trex_run[@]}" --threads 1 --no-output --json > whole.json 2> /dev/null
on_ranks 3 run "${trex[@]}" --steps 20 --out first --json > first.json 2> first.err
check "restart: the first half on 3 ranks writes its snapshot" [ -f first/trex_reversible_000000020.h5 ]
on_ranks 2 run --restart first/trex_reversible_000000020.h5 --steps 20 --out first --json > second.json 2> second.err
check "restart: continued on 2 ranks, exit 0" [ $? -eq 0 ]
check "restart: 3 then 2 ranks give the hash of one rank uninterrupted" [ "$(hash_of second.json)" = "$(hash_of whole.json)" ]
"$revsph" run "${trex_run[@]}" --threads 1 --out alone > /dev/null 2>&1
check "restart: the last snapshot of 3 then 2 ranks has the integers of one rank's" \
  "$revsph" diff first/trex_reversible_000000040.h5 alone/trex_reversible_000000040.h5

# A roundtrip with its snapshots on 3 ranks: each snapshot is written by
# rank 0 from the whole state gathered onto it while the other ranks keep
# their slabs; every one has the integers of one rank's, and the time
# series (energies summed exactly over the ranks) has the same bytes.
on_ranks 3 roundtrip "${trex_run[@]}" --out round3 > round3.out 2> round3.err
check "roundtrip with snapshots on 3 ranks: exact (exit 0)" [ $? -eq 0 ]
"$revsph" roundtrip "${trex_run[@]}" --threads 1 --out round1 > /dev/null 2>&1
written=0
for snapshot in round1/*.h5; do
  "$revsph" diff "$snapshot" "round3/$(basename "$snapshot")" > /dev/null 2>&1 || { echo "differs: $snapshot"; written=-1000; }
  written=$((written + 1))
done
check "roundtrip with snapshots on 3 ranks: every snapshot (start, turn, end and between) equals one rank's" \
  [ "$written" -ge 3 -a "$(ls round3/*.h5 | wc -l)" = "$(ls round1/*.h5 | wc -l)" ]
check "roundtrip with snapshots on 3 ranks: the time series of one rank, byte for byte" \
  cmp round1/trex_reversible_timeseries.csv round3/trex_reversible_timeseries.csv

# SIGTERM to mpirun (which passes it to the ranks): the ranks agree on
# the step to stop after, rank 0 writes the checkpoint, and a resume on
# another rank count gives the hash of the run uninterrupted.
# (mpirun itself, not under timeout, which would signal the ranks too)
mpirun -n 2 "$revsph" run "$cases/dam_break_coarse.toml" --steps 100000 --threads 1 --out stopped > stopped.out 2> stopped.err &
runner=$!
# The signal goes once the ranks are stepping (the t = 0 snapshot is
# written), not after a fixed time a loaded machine may not reach.
for _ in $(seq 600); do
  [ -f stopped/dam_break_coarse_000000000.h5 ] && break
  sleep 0.1
done
sleep 1
kill -TERM $runner
wait $runner
checkpoint=$(ls stopped/*_checkpoint.h5 2> /dev/null | head -1)
check "SIGTERM to mpirun: rank 0 writes one checkpoint" [ "$(ls stopped/*_checkpoint.h5 2> /dev/null | wc -l)" = "1" ]
check "SIGTERM to mpirun: one interrupted line" [ "$(grep -c '^revsph: interrupted by' stopped.err)" = "1" ]
if [ -n "$checkpoint" ]; then
  stopped_at=$(basename "$checkpoint" | sed -E 's/.*_0*([0-9]+)_checkpoint.h5/\1/')
  on_ranks 3 run --restart "$checkpoint" --steps 200 --no-output --json > resumed.json 2> resumed.err
  "$revsph" run "$cases/dam_break_coarse.toml" --steps $((stopped_at + 200)) --threads 1 --no-output --json \
    > uninterrupted.json 2> /dev/null
  check "SIGTERM to mpirun: resumed on 3 ranks, the hash of one rank uninterrupted (step $stopped_at + 200)" \
    [ "$(hash_of resumed.json)" = "$(hash_of uninterrupted.json)" ]
fi

# Failure: past the stability edge the energy check stops the run at the
# same step and particle on 1 and 3 ranks; rank 0 keeps the last good state.
past_edge=("$cases/perturbed_box.toml" --until 1.0 --set particles.spacing=0.03125 --set time.courant=0.6
           --set time.check_stability=false --set output.enabled=true)
on_ranks 1 run "${past_edge[@]}" --no-output --json > fail1.json 2> fail1.err
code1=$?
on_ranks 3 run "${past_edge[@]}" --out failed3 --json > fail3.json 2> fail3.err
code3=$?
check "failure: exit 3 on 1 and on 3 ranks" [ $code1 -eq 3 -a $code3 -eq 3 ]
check "failure: the same step on 1 and 3 ranks" [ "$(field fail1.json failure_step)" = "$(field fail3.json failure_step)" ]
check "failure: the same particle on 1 and 3 ranks" \
  [ "$(field fail1.json failure_particle)" = "$(field fail3.json failure_particle)" ]
check "failure: one line on stderr from 3 ranks" [ "$(grep -c '^revsph: run failed' fail3.err)" = "1" ]
check "failure: the last good state written once" [ "$(ls failed3/*_failed.h5 | wc -l)" = "1" ]

# Bad input: every rank refuses, rank 0 prints the one line, exit 2.
on_ranks 3 run "$cases/dam_break_coarse.toml" --set time.courant=-1 --no-output > bad.out 2> bad.err
check "bad input on 3 ranks: exit 2" [ $? -eq 2 ]
check "bad input on 3 ranks: one error line" [ "$(grep -c '^revsph: error' bad.err)" = "1" ]
on_ranks 2 run "${dam[@]}" --set lattice.width=\"double\" --no-output > float.out 2> float.err
check "double on 2 ranks: refused (exit 2)" [ $? -eq 2 ]
check "double on 2 ranks: the refusal names the widths" grep -q "int64 and int128" float.err

# The golden hashes on 3 ranks: the canonical runs of the lattice widths
# that run on several ranks give the bits recorded on one.
on_ranks 3 verify --cases "$cases" --json > verify3.txt 2> verify3.err
check "verify on 3 ranks: exit 0" [ $? -eq 0 ]
check "verify on 3 ranks: every case run passes" [ "$(field verify3.txt all_pass)" = "True" ]
check "verify on 3 ranks: most cases run" [ "$(field verify3.txt passed)" -ge 15 ]

[ $failures -eq 0 ] || { echo "$failures checks failed"; exit 1; }
echo "all MPI checks passed"
