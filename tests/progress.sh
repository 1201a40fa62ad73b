# Helpers of the shell tests (sourced from the repository root by test_cli.sh and
# test_scale.sh). Signals are sent on progress, not after a fixed sleep, so that they
# fall mid-way on a machine of any speed and load:
#   wait_until COND   polls COND (eval'd) every 0.05 s, at most 60 s (status 1 then)
#   cpu_ticks PID     CPU time the process has used (all threads, 1/100 s)
#   signal_when SIG PID COND   sends SIG to PID once COND holds (or PID has ended) and
#                     waits for it: its exit status in $rc
#   reached FILE P    the couette-sim progress lines in FILE ("couette-sim:  24%  t = ...",
#                     printed every few tenths of a second) have reached P %
wait_until() { n=0; while ! eval "$1"; do sleep 0.05; n=$((n + 1)); [ "$n" -lt 1200 ] || return 1; done; }
cpu_ticks() { awk '{ print $14 + $15 }' "/proc/$1/stat" 2>/dev/null || echo 0; }
reached() { [ -f "$1" ] && awk -v P="$2" '{ for (i = 1; i <= NF; ++i) if ($i ~ /^[0-9]+%$/) p = $i + 0 } END { exit !(p >= P) }' "$1"; }
signal_when() { wait_until "$3 || ! kill -0 $2 2>/dev/null"; kill -"$1" "$2" 2>/dev/null; wait "$2"; rc=$?; }
