#!/bin/bash
# Every shipped plugin, a symmetry plane and the out-of-tree example on several ranks
# (docs/developer/distributed.md): each case on 3 ranks (an uneven cut) against one process of the
# same build. final.csv identical (tolerance 0), every other CSV file byte for byte, summary.json
# the same but for timings, the run's facts and the plugins' own counters (rank 0's), and the
# walls' contact events (counted by the core on every rank) the same.
# Usage: test_plugins.sh CSPM_BUILD_DIR SCRATCH DECKS_DIR
set -uo pipefail
build=$(cd "$1" && pwd) scratch=$2 decks=$(cd "$3" && pwd)
cspm=$build/bin/cspm
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMP_NUM_THREADS=1
mpi=(mpirun --oversubscribe --mca mpi_yield_when_idle 1 --mca btl self,vader -np 3)
here=$(cd "$(dirname "$0")" && pwd)
rm -rf "$scratch" && mkdir -p "$scratch"
fail=0

case_() {  # NAME DECK [--set ...]; both runs must exit with $expect (default 0)
  local name=$1 deck=$2
  shift 2
  local dir=$scratch/$name ok=1 f rc=0
  mkdir -p "$dir"
  "$cspm" run "$deck" "$@" -o "$dir/single" --no-progress >"$dir/single.log" 2>&1 || rc=$?
  if ((rc != ${expect:-0})); then
    echo "FAIL: $name: the single process exited with $rc: $(tail -3 "$dir/single.log")"
    fail=1
    return
  fi
  rc=0
  timeout 120 "${mpi[@]}" "$cspm" run "$deck" "$@" -o "$dir/np3" --no-progress \
    >"$dir/np3.log" 2>&1 || rc=$?
  if ((rc != ${expect:-0})); then
    echo "FAIL: $name on 3 ranks: exit $rc: $(tail -5 "$dir/np3.log")"
    fail=1
    return
  fi
  /usr/bin/python3 "$here/compare_final.py" "$dir/single/final.csv" "$dir/np3/final.csv" 0 || ok=0
  for f in $(cd "$dir/single" && ls ./*.csv); do
    [[ $f == ./final.csv ]] && continue
    cmp -s "$dir/single/$f" "$dir/np3/$f" || {
      echo "  $f differs"
      ok=0
    }
  done
  /usr/bin/python3 "$here/compare_summary.py" "$dir/single/summary.json" "$dir/np3/summary.json" ||
    ok=0
  if ((ok)); then echo "ok: $name"; else
    echo "FAIL: $name: 3 ranks differ from one process ($deck $*)"
    fail=1
  fi
}

tube=$decks/shock_tube_1d.ini
wall=$decks/shock_tube_1d_fixed_wall.ini
s="--set"
# Approximations, kernels, searches, integrators.
case_ sph "$tube" $s approximation.type=sph
case_ wendland_all_pairs "$tube" $s kernel.type=wendland_c2 $s neighbours.type=all_pairs
case_ euler "$tube" $s integrator.type=euler \
  $s simulation.t_end=0.05
case_ ssp_rk2 "$tube" $s integrator.type=ssp_rk2
# Stabilizers (with the viscosity switch: its alpha is a particle field, and travels).
case_ conservative_conductivity "$decks/shock_tube_1d_conductivity.ini"
case_ riemann_density_summation "$decks/shock_tube_1d_riemann.ini"
case_ switch_velocity_smoothing "$tube" $s stabilizer.artificial_viscosity.switch=morris_monaghan \
  $s "stabilizers.list=initial_smoothing artificial_viscosity velocity_smoothing"
case_ reconstructed_switch "$tube" \
  $s "stabilizers.list=initial_smoothing reconstructed_viscosity" \
  $s stabilizer.reconstructed_viscosity.switch=morris_monaghan
# A numerical breakdown thrown in a rank's step (density_summation's search meets a non-finite
# position; the tube's free ends are a free surface to the pair pressure): every rank ends the
# run unstable (exit 3) at the step one process does, with its last good state.
expect=3 case_ breakdown_thrown "$decks/shock_tube_1d_riemann.ini" $s scene.ends=free \
  $s simulation.cfl=0.2 $s output.frames=false
# An instability the monitor finds (no stabilizer): its particle and position as one process's.
expect=3 case_ monitor_instability "$decks/shock_tube_1d_no_stabilizer.ini"
# Treatments, motions, the wall postprocessors (reflection_probe, wall_pressure, wall_work,
# probes): the fixed wall to past the reflection, the shock-started wall, a piston each law.
case_ elastic_impact "$wall" $s boundaries.list=elastic_impact
case_ impact_friction "$wall" $s boundaries.list=impact $s boundary.impact.restitution=0.5 \
  $s "postprocessors.list=reflection_probe wall_pressure probes" \
  $s postprocessor.probes.points=0.5 $s postprocessor.probes.interval=0
case_ zero_normal_shock_started "$decks/shock_tube_1d_moving_wall_0p2.ini"
case_ strong_piston "$decks/piston_1d_strong.ini"
case_ free_piston "$decks/piston_1d.ini" $s wall.left.velocity=0 $s wall.right.motion=free_piston \
  $s wall.right.mass=1 $s simulation.t_end=0.3
case_ harmonic "$wall" $s wall.right.motion=harmonic $s wall.right.amplitude=-0.02 \
  $s wall.right.frequency=2 $s "postprocessors.list=wall_work wall_pressure"
case_ table "$decks/piston_1d.ini" $s wall.left.motion=table $s "wall.left.times=0 0.1 0.3" \
  $s "wall.left.velocities=0 0.5 0.2" $s wall.left.velocity= $s wall.left.start=
# 2D: the plate with impact (positions put back), a symmetry plane with the full field shown,
# the explosion's postprocessors (shock_radius, void_probe).
case_ plate_impact "$decks/explosion_2d_finite_wall.ini" $s boundaries.list=elastic_impact \
  $s simulation.t_end=0.2 $s output.times=0.1 $s "postprocessors.list=shock_radius void_probe"
case_ symmetry_mirrored "$decks/explosion_2d_finite_wall_half.ini" $s output.mirror_symmetry=true \
  $s simulation.t_end=0.1 $s output.times=0.05

# A symmetry plane and a wall started by the shock: its trigger compares a particle's pressure
# with its initial one, found by id among the kept particles'.
case_ symmetry_shock_started "$decks/explosion_2d_infinite_wall_half.ini" \
  $s wall.wall.motion=constant $s "wall.wall.velocity=0.1 0" $s wall.wall.start=shock \
  $s simulation.t_end=0.1 $s output.times=0.1

# A frame piece that cannot be written (a folder in the way of rank 1's): every rank ends with
# exit 5 naming it, in the loop (MPI_Abort) and at the closing frame (summary.json: failed).
blocked() {  # NAME DECK [--set ...]
  local name=$1 deck=$2 rc=0
  local dir=$scratch/$name
  shift 2
  mkdir -p "$dir/particles_00001_0001.vtu"
  timeout 120 "${mpi[@]}" "$cspm" run "$deck" "$@" -o "$dir" --no-progress >"$dir.log" 2>&1 || rc=$?
  if ((rc != 5)) || ! grep -q "particles_00001_0001.vtu" "$dir.log"; then
    echo "FAIL: $name: exit $rc, expected 5 naming the piece: $(tail -5 "$dir.log")"
    fail=1
    return 1
  fi
  echo "ok: $name (exit 5)"
}
blocked piece_blocked "$tube"
# (the run goes unstable before its first output time: frame 1 is the closing one)
blocked closing_piece_blocked "$decks/shock_tube_1d_no_stabilizer.ini" $s output.interval= \
  $s output.times=0.1 &&
  if ! grep -q '"status": "failed"' "$scratch/closing_piece_blocked/summary.json"; then
    echo "FAIL: closing_piece_blocked: summary.json does not say failed"
    fail=1
  fi

# The out-of-tree example (share/examples/custom_motion), built against this build installed.
prefix=$scratch/prefix example=$scratch/example
if cmake --install "$build" --prefix "$prefix" >"$scratch/example.log" 2>&1 &&
  cp -r "$prefix/share/cspm/examples/custom_motion" "$example" &&
  cmake -S "$example" -B "$example/build" -DCMAKE_PREFIX_PATH="$prefix" \
    -DCMAKE_BUILD_TYPE=Release >>"$scratch/example.log" 2>&1 &&
  cmake --build "$example/build" >>"$scratch/example.log" 2>&1; then
  cspm=$prefix/bin/cspm case_ out_of_tree_accelerated "$example/accelerated_piston.ini" \
    $s simulation.t_end=0.2
else
  echo "FAIL: the example does not build: $(tail -5 "$scratch/example.log")"
  fail=1
fi
exit $fail
