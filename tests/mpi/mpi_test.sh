#!/usr/bin/env bash
# Multi-rank acceptance tests (issue 6), one case per ctest entry:
#   mpi_test.sh CASE MPSPH MPSPH_IC MPI_TOOL WORKDIR
# Every case runs the real binary under `mpirun --oversubscribe -np N`.
set -euo pipefail
case_name=$1 mpsph=$2 mpsph_ic=$3 tool=$4 work=$5
rm -rf "$work" && mkdir -p "$work" && cd "$work"

run() {  # run NP PARAMFILE
  mpirun --oversubscribe -np "$1" "$mpsph" run "$2" > "$2.log" 2>&1 || { cat "$2.log"; return 1; }
}

# param NAME IC OUTDIR EXTRA-LINES...
param() {
  local name=$1 ic=$2 out=$3
  shift 3
  {
    echo "InitCondFile $ic"
    echo "OutputDir $out"
    echo "TimeBetSnapshot 0"
    printf '%s\n' "$@"
  } > "$name"
}

sedov_lines=("TimeMax 0.026" "GravityOn 0" "BoxSize 1" "SofteningComovingClass0 0.01" "DesNumNgb 32"
             "MaxNumNgbDeviation 2" "MaxSizeTimestep 0.01" "TimestepLimiter 1" "HubbleParam 1")
plummer_lines=("TimeMax 0.026" "SofteningComovingClass1 0.001" "MaxSizeTimestep 0.005" "ErrTolIntAccuracy 0.002"
               "UnitMass_in_g 4.62481714628297e38" "HubbleParam 1")
collapse_lines=("TimeMax 0.026" "MaxSizeTimestep 0.01" "ErrTolIntAccuracy 0.0005" "SofteningComovingClass0 0.75"
                "SofteningComovingClass1 1.5" "DesNumNgb 32" "MaxNumNgbDeviation 2" "HubbleParam 0.7")

make_ic() {  # make_ic SCENE FILE
  case $1 in
    sedov) "$mpsph_ic" sedov --n-per-side 12 --lattice jittered --output "$2" > /dev/null ;;
    plummer) "$mpsph_ic" plummer --n 2000 --unit-mass 4.62481714628297e38 --output "$2" > /dev/null ;;
    collapse) "$mpsph_ic" collapse --ngas 1000 --output "$2" > /dev/null ;;
    multiphase | feedback) "$mpsph_ic" collapse --ngas 1000 --output "$2" > /dev/null ;;
    # 10^3 gas at 10 rho* (h = 0.7) and 10^4 K: stars form from the first steps
    starbox) "$mpsph_ic" lattice --n-per-side 10 --box 10 --density 2.1101775e-3 --pressure 0.29613 --hubble 0.7 \
               --output "$2" > /dev/null ;;
  esac
}

lines_of() {
  case $1 in
    sedov) printf '%s\n' "${sedov_lines[@]}" ;;
    plummer) printf '%s\n' "${plummer_lines[@]}" ;;
    collapse) printf '%s\n' "${collapse_lines[@]}" ;;
    # past the first free fall (issue 20): the outer shell reaches the centre at t ~ 0.56 h^-1 Gyr,
    # the inner gas has collapsed, cooled and decoupled by t = 0.3
    multiphase) printf '%s\n' "TimeMax 0.3" "MaxSizeTimestep 0.01" "SofteningComovingClass0 0.75" \
                  "SofteningComovingClass1 1.5" "DesNumNgb 32" "MaxNumNgbDeviation 2" "HubbleParam 0.7" \
                  "DecouplingOn 1" "CoolingOn 1" ;;
    # the multiphase collapse with stars, enrichment and energy feedback: by t = 0.35 it has
    # SNII and SNIa, reservoirs, promotions, noise resets and reservoirs passed on at star formation
    feedback) printf '%s\n' "TimeMax 0.35" "MaxSizeTimestep 0.01" "SofteningComovingClass0 0.75" \
                "SofteningComovingClass1 1.5" "SofteningComovingClass4 1.13" "DesNumNgb 32" "MaxNumNgbDeviation 2" \
                "HubbleParam 0.7" "DecouplingOn 1" "CoolingOn 1" "StarFormationOn 1" "ChemistryOn 1" "FeedbackOn 1" ;;
    starbox) printf '%s\n' "TimeMax 0.08" "GravityOn 0" "BoxSize 10" "HubbleParam 0.7" "SofteningComovingClass0 0.01" \
               "MaxSizeTimestep 0.002" "StarFormationOn 1" "StarFormationConvergentFlow 0" "ChemistryOn 1" \
               "ChemistrySNIaDelayMin 0.05" "ChemistrySNIaDelayMax 0.06" ;;
  esac
}

# The same IC on 1, 2 and 4 ranks: every field to 1e-6 relative, energy and
# momentum to 1e-10; the 2- and 4-rank snapshots are read here on one process.
ranks_agree() {
  local scene=$1
  make_ic "$scene" ic.hdf5
  mapfile -t extra < <(lines_of "$scene")
  for np in 1 2 4; do
    param "p$np" ic.hdf5 "out$np" "${extra[@]}"
    run "$np" "p$np"
  done
  local steps
  steps=$(grep -c '^step' p1.log || true)
  echo "$scene: $steps progress lines on 1 rank"
  for np in 2 4; do
    "$tool" compare out1/snapshot_001.hdf5 "out$np/snapshot_001.hdf5" 1e-6
    "$tool" momentum out1/snapshot_001.hdf5 "out$np/snapshot_001.hdf5" 1e-10
    "$tool" energy out1/energy.txt "out$np/energy.txt" 1e-10
    grep -q "bins" "p$np.log"
  done
}

case $case_name in
  sedov_ranks_agree) ranks_agree sedov ;;
  plummer_ranks_agree) ranks_agree plummer ;;
  collapse_ranks_agree) ranks_agree collapse ;;
  multiphase_cooling_ranks_agree) ranks_agree multiphase ;;
  # star formation and enrichment: spawning, IDs and the scatter of ejecta onto
  # gas of other ranks (masses and IDs compared exactly)
  starform_enrichment_ranks_agree) ranks_agree starbox ;;
  # energy feedback: phase searches, deposits and promotions of gas on other ranks
  feedback_ranks_agree)
    ranks_agree feedback
    for np in 2 4; do
      # the ledger's last line: counts exactly, energies to 1e-9 relative
      paste -d' ' <(tail -n 1 out1/feedback.txt) <(tail -n 1 "out$np/feedback.txt") | awk -v np="$np" '{
        n = NF / 2
        for (k = 1; k <= n; ++k) {
          a = $k; b = $(k + n); d = a - b; if (d < 0) d = -d; s = (a < 0 ? -a : a) + 1e-300
          if (d > 1e-9 * s) { printf "feedback.txt column %d: %s on 1 rank, %s on %s\n", k, a, b, np; bad = 1 }
        }
        exit bad }'
    done
    awk 'NR > 1 && !/^#/ { p = $16 } END { if (!(p > 0)) { print "no promotions: the scene does not test them"; exit 1 } }' out1/feedback.txt
    ;;

  # threads within a rank (issue 19): the whole physics on 1 rank x 1, 2 and 4
  # threads and 2 ranks x 1 and 2 threads, bit-identical at the same rank count
  threads_agree)
    make_ic feedback ic.hdf5
    mapfile -t extra < <(lines_of feedback)
    for c in 1x1 1x2 1x4 2x1 2x2; do
      param "p$c" ic.hdf5 "out$c" "${extra[@]}"
      OMP_NUM_THREADS=${c#*x} run "${c%x*}" "p$c"
    done
    for c in 1x2 1x4; do
      "$tool" compare out1x1/snapshot_001.hdf5 "out$c/snapshot_001.hdf5" 0
      cmp out1x1/energy.txt "out$c/energy.txt"
      cmp out1x1/feedback.txt "out$c/feedback.txt"
    done
    "$tool" compare out2x1/snapshot_001.hdf5 out2x2/snapshot_001.hdf5 0
    cmp out2x1/energy.txt out2x2/energy.txt
    grep -q "threads 4" p1x4.log || { echo "the 4-thread run does not say it ran 4 threads"; exit 1; }
    ;;

  same_ranks_bit_identical)
    make_ic collapse ic.hdf5
    mapfile -t extra < <(lines_of collapse)
    # Same output folder both times: the snapshot records the parameters.
    param p ic.hdf5 out "${extra[@]}"
    run 4 p
    mv out outa
    run 4 p
    # Every field bit for bit (the HDF5 files themselves differ in the object
    # modification times the library stamps into them).
    "$tool" compare outa/snapshot_001.hdf5 out/snapshot_001.hdf5 0
    cmp outa/energy.txt out/energy.txt
    ;;

  snapshot_across_rank_counts)
    # Written on 4 ranks, read on 1; written on 1, read on 4.
    make_ic collapse ic.hdf5
    mapfile -t extra < <(lines_of collapse | grep -v '^TimeMax')
    param p4 ic.hdf5 out4 "${extra[@]}" "TimeMax 0.004"
    run 4 p4
    param p1 out4/snapshot_001.hdf5 out1 "${extra[@]}" "TimeBegin 0.004" "TimeMax 0.005"
    run 1 p1
    "$tool" core out4/snapshot_001.hdf5 out1/snapshot_000.hdf5
    param q1 ic.hdf5 outq1 "${extra[@]}" "TimeMax 0.004"
    run 1 q1
    param q4 outq1/snapshot_001.hdf5 outq4 "${extra[@]}" "TimeBegin 0.004" "TimeMax 0.005"
    run 4 q4
    "$tool" core outq1/snapshot_001.hdf5 outq4/snapshot_000.hdf5
    ;;

  multi_file_snapshots)
    # NumFilesPerSnapshot k > 1 (issue 17 item 3): snapdir_NNN/<base>_NNN.<i>.hdf5, each file the
    # particles of whole ranks, never all of them; the pieces read back (C++ reader, yt, pynbody,
    # no helper) as the single-file snapshot of the same run; k above the rank count is refused.
    make_ic collapse ic.hdf5
    mapfile -t extra < <(lines_of collapse)
    param p1f ic.hdf5 out1f "${extra[@]}"
    run 4 p1f
    for k in 4 3; do
      param "p${k}f" ic.hdf5 "out${k}f" "${extra[@]}" "NumFilesPerSnapshot $k"
      run 4 "p${k}f"
      grep -q "snapdir_001/snapshot_001.\*.hdf5 ($k files)" "p${k}f.log"
      test ! -e "out${k}f/snapshot_001.hdf5"
      for i in $(seq 0 $((k - 1))); do test -s "out${k}f/snapdir_001/snapshot_001.$i.hdf5"; done
      test ! -e "out${k}f/snapdir_001/snapshot_001.$k.hdf5"
      "$tool" compare out1f/snapshot_001.hdf5 "out${k}f/snapdir_001/snapshot_001.0.hdf5" 0
      python3 - "out${k}f/snapdir_001" "$k" out1f/snapshot_001.hdf5 <<'PY'
import sys, h5py, numpy as np, yt, pynbody
d, k, single = sys.argv[1], int(sys.argv[2]), sys.argv[3]
with h5py.File(single) as f:
    total = [int(x) for x in f["Header"].attrs["NumPart_ThisFile"]]
    ids = np.sort(np.concatenate([f[f"PartType{t}/ParticleIDs"][:] for t in range(6) if total[t]]))
this = np.zeros(6, dtype=np.int64)
for i in range(k):
    with h5py.File(f"{d}/snapshot_001.{i}.hdf5") as f:
        h = f["Header"].attrs
        assert int(h["NumFilesPerSnapshot"]) == k
        assert [int(x) for x in h["NumPart_Total"]] == total, (i, list(h["NumPart_Total"]))
        n = np.array([int(x) for x in h["NumPart_ThisFile"]])
        assert 0 < n.sum() < sum(total), f"piece {i} holds {n.sum()} of {sum(total)} particles"
        this += n
assert list(this) == total, (list(this), total)
ds = yt.load(f"{d}/snapshot_001.0.hdf5")
ad = ds.all_data()
assert int(ad["all", "particle_ones"].sum()) == sum(total)
assert np.array_equal(np.sort(ad["all", "particle_index"].d.astype(np.int64)), ids.astype(np.int64))
s = pynbody.load(f"{d}/snapshot_001")
assert len(s) == sum(total) and np.array_equal(np.sort(np.asarray(s["iord"], dtype=np.int64)), ids.astype(np.int64))
print(f"{k} files: yt and pynbody read {sum(total)} particles")
PY
    done
    # a resumed-from-pieces run: the pieces are valid ICs
    param pr out4f/snapdir_001/snapshot_001.0.hdf5 outr "${extra[@]/#TimeMax*/TimeMax 0.03}" "TimeBegin 0.026"
    run 2 pr
    # more files than ranks is refused before anything is written
    param pbad ic.hdf5 outbad "${extra[@]}" "NumFilesPerSnapshot 4"
    if mpirun --oversubscribe -np 2 "$mpsph" run pbad > pbad.log 2>&1; then echo "k = 4 on 2 ranks ran"; exit 1; fi
    grep -q "NumFilesPerSnapshot: 4 files need at least 4 ranks, and this run has 2" pbad.log
    test ! -e outbad/snapdir_000
    ;;

  all_gas_in_one_octant)
    # Load imbalance (issue 17 item 6): the collapse's dark halo fills the volume, its gas is
    # compressed 2x into the +x+y+z octant of the particles' bounding cube, where the SPH cost
    # is. The cost-weighted decomposition must split that octant among the ranks, and 1, 2 and
    # 4 ranks must agree.
    make_ic collapse ic0.hdf5
    python3 - ic0.hdf5 ic.hdf5 <<'PY'
import sys, shutil, h5py, numpy as np
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    dm, gas = f["PartType1/Coordinates"], f["PartType0/Coordinates"]
    r = np.abs(dm[:]).max()
    g = 0.5 * gas[:] + 1.5 * r          # inside [r, 2r]^3
    gas[...] = g
    lo = np.minimum(dm[:].min(axis=0), g.min(axis=0)); hi = np.maximum(dm[:].max(axis=0), g.max(axis=0))
    mid = lo + 0.5 * (hi - lo).max()
    assert (g > mid).all(), "the gas must lie in one octant of the bounding cube"
PY
    mapfile -t extra < <(lines_of collapse)
    for np in 1 2 4; do
      param "p$np" ic.hdf5 "out$np" "${extra[@]}"
      run "$np" "p$np"
    done
    for np in 2 4; do
      "$tool" compare out1/snapshot_001.hdf5 "out$np/snapshot_001.hdf5" 1e-6
      "$tool" energy out1/energy.txt "out$np/energy.txt" 1e-10
      # the first lines start from rank 0 with no measured costs; from the fifth on, the
      # measured cost imbalance (max / mean, before any redecomposition) must stay within
      # 1 + DomainImbalanceTolerance (0.1): a split by particle count would leave the gas
      # ranks several times the mean
      awk -v np="$np" '!/^#/ { n++; if (n > 4 && $4 > 1.1) { print "line " n " on " np " ranks: cost imbalance " $4; bad = 1 } }
        END { if (n < 20) { print "too few steps: " n; exit 1 } exit bad }' "out$np/domain.txt"
    done
    ;;

  empty_rank)
    # 3 particles on 4 ranks: at least one rank holds nothing.
    "$mpsph_ic" plummer --n 3 --unit-mass 4.62481714628297e38 --output ic.hdf5 > /dev/null
    mapfile -t extra < <(lines_of plummer)
    for np in 1 4; do
      param "p$np" ic.hdf5 "out$np" "${extra[@]}"
      run "$np" "p$np"
    done
    awk '!/^#/ && $1 > 0' out4/domain.txt | head -1
    "$tool" compare out1/snapshot_001.hdf5 out4/snapshot_001.hdf5 1e-6
    "$tool" energy out1/energy.txt out4/energy.txt 1e-10
    ;;

  border_crossing)
    # A Plummer sphere in equilibrium with steps of ~1% of the crossing
    # time and no re-decomposition: particles leave their rank's domain
    # every step, and the result still matches one rank.
    make_ic plummer ic.hdf5
    extra=("TimeMax 0.1" "SofteningComovingClass1 0.01" "MaxSizeTimestep 0.005" "UnitMass_in_g 4.62481714628297e38"
           "HubbleParam 1" "DomainImbalanceTolerance 100")
    for np in 1 4; do
      param "p$np" ic.hdf5 "out$np" "${extra[@]}"
      run "$np" "p$np"
    done
    "$tool" moved out4/domain.txt
    "$tool" compare out1/snapshot_001.hdf5 out4/snapshot_001.hdf5 1e-6
    "$tool" energy out1/energy.txt out4/energy.txt 1e-10
    ;;

  parallel_ic_read)
    # Each rank reads its share of the ICs (issue 17 item 3): no rank holds them all at start-up;
    # shares that cut across the pieces of a multi-file snapshot give the same run on 1, 2 and 3
    # ranks; a duplicate ID split between two ranks' shares is still found.
    make_ic plummer ic.hdf5
    mapfile -t extra < <(lines_of plummer)
    param p4 ic.hdf5 out4 "${extra[@]}"
    run 4 p4
    grep -q "initial conditions: 4 ranks read a share each, the largest 500 of 2000 particles" p4.log
    awk '!/^#/ && $1 == 0 { if ($3 < 1000) { print "only " $3 " particles moved at the first decomposition"; exit 1 } else print "moved at start: " $3 }' out4/domain.txt
    param pp ic.hdf5 outp "${extra[@]/#TimeMax*/TimeMax 0.01}" "NumFilesPerSnapshot 3"
    run 3 pp
    for np in 1 2 3; do
      param "q$np" outp/snapdir_001/snapshot_001.0.hdf5 "outq$np" "${extra[@]/#TimeMax*/TimeMax 0.02}" "TimeBegin 0.01"
      run "$np" "q$np"
    done
    for np in 2 3; do
      "$tool" compare outq1/snapshot_001.hdf5 "outq$np/snapshot_001.hdf5" 1e-6
      "$tool" energy outq1/energy.txt "outq$np/energy.txt" 1e-10
    done
    python3 - ic.hdf5 dup.hdf5 <<'PY'
import sys, shutil, h5py
shutil.copy(sys.argv[1], sys.argv[2])
with h5py.File(sys.argv[2], "r+") as f:
    ids = f["PartType1/ParticleIDs"]
    ids[len(ids) - 1] = ids[0]          # first and last particle: different ranks' shares
PY
    param pd dup.hdf5 outd "${extra[@]}"
    if mpirun --oversubscribe -np 2 "$mpsph" run pd > pd.log 2>&1; then echo "duplicate IDs were not found"; exit 1; fi
    grep -q "dup.hdf5: ParticleIDs: the ID .* is given to more than one particle" pd.log
    # a GADGET-2 binary IC (format 1, read whole and cut to each rank's share) gives the same run
    python3 - ic.hdf5 ic.gadget <<'PY'
import sys, struct, h5py, numpy as np
with h5py.File(sys.argv[1]) as f:
    pos = f["PartType1/Coordinates"][:].astype("<f4"); vel = f["PartType1/Velocities"][:].astype("<f4")
    ids = f["PartType1/ParticleIDs"][:].astype("<u4"); mass = f["PartType1/Masses"][:].astype("<f4")
n = [0, len(ids), 0, 0, 0, 0]
head = struct.pack("<6i6dddii6iiiddddii6ii", *n, *[0.0] * 6, 0.0, 0.0, 0, 0, *n, 0, 1, 0.0, 0.0, 0.0, 1.0,
                   0, 0, *[0] * 6, 0)
head += b"\0" * (256 - len(head))
with open(sys.argv[2], "wb") as out:
    for block in (head, pos.tobytes(), vel.tobytes(), ids.tobytes(), mass.tobytes()):
        out.write(struct.pack("<i", len(block)) + block + struct.pack("<i", len(block)))
PY
    for np in 1 2; do
      param "g$np" ic.gadget "outg$np" "${extra[@]}"
      run "$np" "g$np"
    done
    grep -q "initial conditions: 2 ranks read a share each, the largest 1000 of 2000 particles" g2.log
    "$tool" compare outg1/snapshot_001.hdf5 outg2/snapshot_001.hdf5 1e-6
    "$tool" energy outg1/energy.txt outg2/energy.txt 1e-10
    ;;

  error_on_rank_2)
    # The clump of a heavy particle needs steps below MinSizeTimestep, the
    # others do not; the decomposition puts it on rank 2 of 4. The run must
    # end quickly with rank 2's message.
    "$tool" clusters ic.hdf5 64
    param p ic.hdf5 out "TimeMax 0.01" "SofteningComovingClass0 0.01" "SofteningComovingClass1 0.01" "HubbleParam 1" \
      "MinSizeTimestep 4e-6"
    start=$(date +%s)
    if timeout 60 mpirun --oversubscribe -np 4 "$mpsph" run p > p.log 2>&1; then
      echo "the run should have failed"; cat p.log; exit 1
    fi
    elapsed=$(( $(date +%s) - start ))
    cat p.log | head -20
    grep -q "error on rank 2: particle ID .* below MinSizeTimestep" p.log
    if grep -q "error on rank [013]" p.log; then echo "another rank reported an error"; exit 1; fi
    [ "$elapsed" -lt 20 ] || { echo "took $elapsed s"; exit 1; }
    ;;

  *) echo "unknown case $case_name"; exit 2 ;;
esac
echo "ok: $case_name"
