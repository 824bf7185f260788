#!/usr/bin/env bash
# Checkpoints and resume (issue 18), one case per ctest entry:
#   restart_test.sh CASE NP MPSPH MPSPH_IC MPI_TOOL WORKDIR
# A run interrupted after K steps and resumed with `mpsph run --restart`
# must write snapshots and energy.txt bit-identical to the uninterrupted run.
set -euo pipefail
case_name=$1 np=$2 mpsph=$3 mpsph_ic=$4 tool=$5 work=$6
rm -rf "$work" && mkdir -p "$work" && cd "$work"

mpsph() {  # mpsph ARGS...: on np ranks
  if [ "$np" -eq 1 ]; then "$mpsph" "$@"; else mpirun --oversubscribe -np "$np" "$mpsph" "$@"; fi
}
run() {  # run LOG ARGS...: must succeed
  local log=$1
  shift
  mpsph "$@" > "$log" 2>&1 || { cat "$log"; echo "failed: mpsph $*"; return 1; }
}
fails() {  # fails LOG PATTERN ARGS...: must fail with PATTERN in its output
  local log=$1 pattern=$2
  shift 2
  if mpsph "$@" > "$log" 2>&1; then cat "$log"; echo "should have failed: mpsph $*"; return 1; fi
  grep -q -- "$pattern" "$log" || { cat "$log"; echo "expected '$pattern'"; return 1; }
  echo "rejected as expected: $(grep -m1 -- "$pattern" "$log")"
}

# param FILE OUTDIR EXTRA-LINES...
param() {
  local file=$1 out=$2
  shift 2
  { echo "InitCondFile ic.hdf5"; echo "OutputDir $out"; printf '%s\n' "$@"; } > "$file"
}

common=("MaxSizeTimestep 0.01" "SofteningComovingClass0 0.75" "SofteningComovingClass1 1.5"
        "SofteningComovingClass4 1.13" "DesNumNgb 32" "MaxNumNgbDeviation 2" "HubbleParam 0.7"
        "CpuTimeBetRestartFile 0")
scene_lines() {
  case $1 in
    # ~200 steps, three bins by the end
    adiabatic) printf '%s\n' "TimeMax 0.4" "TimeBetSnapshot 0.1" "TimeBetStatistics 0.02" ;;
    # the inner gas has collapsed, cooled and decoupled by t = 0.3
    multiphase) printf '%s\n' "TimeMax 0.3" "TimeBetSnapshot 0.1" "TimeBetStatistics 0.02" "CoolingOn 1" \
                  "DecouplingOn 1" ;;
    # stars, SNII/SNIa, reservoirs and promotions from t ~ 0.25
    feedback) printf '%s\n' "TimeMax 0.33" "TimeBetSnapshot 0.03" "TimeOfFirstSnapshot 0.24" \
                "TimeBetStatistics 0.01" "CoolingOn 1" "DecouplingOn 1" "StarFormationOn 1" "ChemistryOn 1" \
                "FeedbackOn 1" ;;
  esac
}

# same OUT_A OUT_B: every snapshot and energy.txt bit for bit
same() {
  local n=0
  for f in "$1"/snapshot_*.hdf5; do
    "$tool" compare "$f" "$2/$(basename "$f")" 0 > /dev/null || { "$tool" compare "$f" "$2/$(basename "$f")" 0; return 1; }
    n=$((n + 1))
  done
  [ "$n" -gt 0 ] && [ "$n" -eq "$(ls "$2"/snapshot_*.hdf5 | wc -l)" ] || { echo "snapshot counts differ"; return 1; }
  cmp "$1/energy.txt" "$2/energy.txt"
  echo "$n snapshots and energy.txt ($(grep -vc '^#' "$1/energy.txt") lines) bit-identical"
}

# interrupted SCENE K1 K2: the run stopped by MaxSteps after K1 and K2 steps
# (two checkpoints, two resumes) against the uninterrupted run
interrupted() {
  local scene=$1 k1=$2 k2=$3
  mapfile -t extra < <(scene_lines "$scene")
  param full.param full "${common[@]}" "${extra[@]}"
  run full.log run full.param
  param part.param part "${common[@]}" "${extra[@]}" "MaxSteps $k1"
  run part1.log run part.param
  grep -q "checkpoint .*MaxSteps" part1.log
  param part.param part "${common[@]}" "${extra[@]}" "MaxSteps $k2"
  run part2.log run --restart part.param
  grep -q "resumed from .* at step $k1" part2.log
  param part.param part "${common[@]}" "${extra[@]}" "MaxSteps 0"
  run part3.log run --restart part.param
  grep -q "resumed from .* at step $k2" part3.log
  echo "$scene on $np rank(s): $(grep -c '^step' full.log) progress lines; interrupted at steps $k1 and $k2"
  same full part
  # Nothing of the interrupted segments is duplicated in the logs.
  [ "$(grep -vc '^#' full/timings.txt)" -eq "$(grep -vc '^#' part/timings.txt)" ]
  run_costs_cover_resumes part part3.log
}

# run_costs_cover_resumes OUT LOG: after resumes, timings.txt's totals line is
# the sum of all its step lines (not of the last process's alone), and the
# finished line's wall time, the whole run's, is at least those areas' sum.
run_costs_cover_resumes() {
  local wall
  wall=$(sed -n 's/.*finished at t = .* steps, \([0-9.]*\) s wall (\([0-9.]*\) s since the resume).*/\1 \2/p' "$2")
  [ -n "$wall" ] || { grep finished "$2"; echo "no finished line with the time since the resume"; return 1; }
  awk -v wall="${wall% *}" -v since="${wall#* }" '
    !/^#/ { for (k = 3; k <= NF; k++) lines += $k; next }
    /^# cumulative:/ { for (k = 3; k <= NF; k++) { split($k, kv, "="); if (kv[1] !~ /^(steps|updates|gas_updates)$/) total += kv[2] } }
    END {
      printf "areas: step lines %.4f s, totals %.4f s; wall %.4f s, %.4f s since the last resume\n", lines, total, wall, since
      if (!(total > 0) || (lines - total)^2 > (0.01 * total + 0.005)^2) { print "totals are not the step lines sum"; exit 1 }
      if (!(wall + 0.005 >= total && wall > since)) { print "the wall time does not cover the whole run"; exit 1 }
    }' "$1/timings.txt"
}

case $case_name in
  adiabatic) "$mpsph_ic" collapse --ngas 1000 --output ic.hdf5 > /dev/null; interrupted adiabatic 37 101 ;;
  multiphase) "$mpsph_ic" collapse --ngas 1000 --output ic.hdf5 > /dev/null; interrupted multiphase 61 250 ;;
  feedback)
    "$mpsph_ic" collapse --ngas 1000 --output ic.hdf5 > /dev/null
    interrupted feedback 250 500
    awk 'NR > 2 && !/^#/ { p = $16 } END { if (!(p > 0)) { print "no promotions: the scene does not test them"; exit 1 } }' full/feedback.txt
    cmp full/feedback.txt part/feedback.txt
    cmp full/sfr.txt part/sfr.txt
    ;;

  # Checkpoints on a timer every step, a stop file, the job's time limit, and
  # the run still equals the one that never wrote a checkpoint.
  timer_and_stop_file)
    "$mpsph_ic" collapse --ngas 1000 --output ic.hdf5 > /dev/null
    mapfile -t extra < <(scene_lines adiabatic)
    param full.param full "${common[@]}" "${extra[@]}"
    run full.log run full.param
    param every.param every "${common[@]/CpuTimeBetRestartFile 0/CpuTimeBetRestartFile 1e-9}" "${extra[@]}"
    run every.log run every.param
    [ "$(grep -c 'checkpoint .*CpuTimeBetRestartFile' every.log)" -gt 50 ]
    same full every
    ls every/restart
    [ "$(ls every/restart | wc -l)" -eq $((np + 1)) ] || { echo "old generations were not removed"; exit 1; }
    param stop.param stop "${common[@]}" "${extra[@]}"
    mkdir -p stop && touch stop/stop
    run stop1.log run stop.param
    grep -q "stop file found: stopped after step 1" stop1.log
    [ ! -e stop/stop ]
    run stop2.log run --restart stop.param
    same full stop
    # The job's time limit (0.01 s: reached after the first step on any
    # machine): a checkpoint and a clean stop before it, then the
    # resubmit command; the resumed run (limit lifted) is bit-identical.
    printf '#!/bin/sh\ntouch resubmitted\n' > resubmit.sh && chmod +x resubmit.sh
    param lim.param lim "${common[@]}" "${extra[@]}" "TimeLimitCPU 0.01" "ResubmitOn 1" "ResubmitCommand ./resubmit.sh"
    run lim1.log run lim.param
    grep -q "TimeLimitCPU: stopped after step" lim1.log
    [ -e resubmitted ] || { echo "ResubmitCommand did not run"; exit 1; }
    grep "TimeLimitCPU: stopped" lim1.log
    param lim.param lim "${common[@]}" "${extra[@]}" "TimeLimitCPU 0" "ResubmitOn 1" "ResubmitCommand ./resubmit.sh"
    run lim2.log run --restart lim.param
    same full lim
    ;;

  # A kill between writing and renaming keeps the previous checkpoint;
  # damaged, foreign and mismatched checkpoints are refused with the reason.
  faults)
    "$mpsph_ic" collapse --ngas 1000 --output ic.hdf5 > /dev/null
    mapfile -t extra < <(scene_lines adiabatic)
    param full.param full "${common[@]}" "${extra[@]}"
    run full.log run full.param
    param p.param part "${common[@]}" "${extra[@]}" "MaxSteps 40"
    fails none.log "no checkpoint in" run --restart p.param
    run p1.log run p.param
    param p.param part "${common[@]}" "${extra[@]}" "MaxSteps 90"
    if MPSPH_TEST_KILL_BEFORE_RENAME=1 mpsph run --restart p.param > kill.log 2>&1; then
      echo "the forced kill did not happen"; exit 1
    fi
    ls part/restart
    ls part/restart | grep -q '\.tmp$'
    param p.param part "${common[@]}" "${extra[@]}" "MaxSteps 0"
    cp -r part pristine
    # truncated, corrupted, another format version
    ck=$(ls part/restart | grep -v latest | grep -v tmp | head -1)
    truncate -s -100 "part/restart/$ck"
    fails trunc.log "truncated" run --restart p.param
    rm -rf part && cp -r pristine part
    printf '\x55' | dd of="part/restart/$ck" bs=1 seek=5000 count=1 conv=notrunc status=none
    fails corrupt.log "checksum mismatch" run --restart p.param
    rm -rf part && cp -r pristine part
    printf '\x07' | dd of="part/restart/$ck" bs=1 seek=8 count=1 conv=notrunc status=none
    fails version.log "format version 7" run --restart p.param
    rm -rf part && cp -r pristine part
    # a parameter that may not change, and one that may
    param q.param part "${common[@]}" "${extra[@]}" "MaxSteps 0" "ArtBulkViscConst 1.0"
    fails param.log "ArtBulkViscConst: checkpoint" run --restart q.param
    # resumed from the checkpoint before the killed write: as if never stopped
    run p2.log run --restart p.param
    grep -q "resumed from .* at step 40" p2.log
    same full part
    ;;

  # A checkpoint holds each rank's own particles: another rank count is refused.
  rank_count)
    "$mpsph_ic" collapse --ngas 1000 --output ic.hdf5 > /dev/null
    mapfile -t extra < <(scene_lines adiabatic)
    param p.param part "${common[@]}" "${extra[@]}" "MaxSteps 20"
    run p1.log run p.param
    param p.param part "${common[@]}" "${extra[@]}" "MaxSteps 0"
    np=1 fails ranks.log "written by 2 ranks; resume it with mpirun -np 2" run --restart p.param
    ;;

  *) echo "unknown case $case_name"; exit 2 ;;
esac
echo "ok: $case_name ($np rank(s))"
