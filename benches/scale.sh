#!/bin/sh
# Scaling study (issue: cost per simulated second against the number of links).
#
# For n = 6, 12, 24, 48, 96 links (`xcheck scenario --links N`: the paper's 3 m, 6 kg arm
# cut into n equal links, same obstacles, path and stages) and every model, times the whole
# `xcheck simulate` process on stage III (60 s simulated, every output row written) and
# measures its integration error: the largest tip distance from a run of the same model at
# rtol 1e-12, atol 1e-14 (Rapier: from the rigid model's tight run, so model difference
# and time discretisation together). Prints a markdown table and the exponent p of a
# least-squares fit CPU ∝ n^p per model; writes scale.csv.
#
#   cargo build --release && sh benches/scale.sh                  # defaults
#   XCHECK=target/debug/xcheck NS="6 24 48" MODELS=bondgraph sh benches/scale.sh out/scale
#
# Environment: XCHECK (binary; default target/release/xcheck), NS, MODELS (default
# "bondgraph rigid rapier"), RTOL, ATOL (the timed ODE runs; default 1e-6, 1e-8: the
# loosest that keeps the paper's error under 1e-6 m), REPEATS (default 3; the least time
# is kept), GEN (the binary that writes the scenarios; default XCHECK, set it to time an
# older build). Needs /usr/bin/time (GNU time) and awk.
set -eu
OUT=${1:-out/scale}
XCHECK=${XCHECK:-target/release/xcheck}
NS=${NS:-6 12 24 48 96}
MODELS=${MODELS:-bondgraph rigid rapier}
RTOL=${RTOL:-1e-6}
ATOL=${ATOL:-1e-8}
REPEATS=${REPEATS:-3}
GEN=${GEN:-$XCHECK}
mkdir -p "$OUT"
[ -x "$XCHECK" ] || { echo "error: XCHECK=$XCHECK is not an executable (cargo build --release)" >&2; exit 2; }

# Largest tip distance between two trajectory CSVs of n links (same sample times).
tipdiff() {
    paste -d, "$1" "$2" | awk -F, -v n="$3" -v w="$(head -1 "$1" | awk -F, '{print NF}')" '
        NR > 1 { dx = $(5 + n) - $(w + 5 + n); dy = $(6 + n) - $(w + 6 + n); d = sqrt(dx * dx + dy * dy); if (d > m) m = d }
        END { printf "%.2e", m }'
}

# Least wall and CPU (user + sys) seconds of REPEATS runs of "$@".
timed() {
    best_wall=; best_cpu=
    i=0
    while [ "$i" -lt "$REPEATS" ]; do
        /usr/bin/time -f '%e %U %S' -o "$OUT/time.txt" "$@" > /dev/null
        read -r w u s < "$OUT/time.txt"
        c=$(awk -v u="$u" -v s="$s" 'BEGIN { print u + s }')
        if [ -z "$best_cpu" ] || awk -v a="$c" -v b="$best_cpu" 'BEGIN { exit !(a < b) }'; then best_cpu=$c; fi
        if [ -z "$best_wall" ] || awk -v a="$w" -v b="$best_wall" 'BEGIN { exit !(a < b) }'; then best_wall=$w; fi
        i=$((i + 1))
    done
}

echo "n,model,wall_s,cpu_s,cpu_per_simulated_s,error_m,error_against" > "$OUT/scale.csv"
for n in $NS; do
    sc="$OUT/links-$n.toml"
    "$GEN" scenario --links "$n" > "$sc"
    for m in rigid bondgraph; do
        case " $MODELS " in *" $m "*|*" rapier "*) ;; *) continue ;; esac
        "$XCHECK" simulate --model "$m" --scenario "$sc" --stage III --rtol 1e-12 --atol 1e-14 --out "$OUT/tight-$m-$n.csv" > /dev/null
    done
    for m in $MODELS; do
        run="$OUT/run-$m-$n.csv"
        case $m in
            rapier) set -- simulate --model rapier --scenario "$sc" --stage III --out "$run"; against=rigid ;;
            *) set -- simulate --model "$m" --scenario "$sc" --stage III --rtol "$RTOL" --atol "$ATOL" --out "$run"; against=$m ;;
        esac
        timed "$XCHECK" "$@"
        err=$(tipdiff "$run" "$OUT/tight-$against-$n.csv" "$n")
        echo "$n,$m,$best_wall,$best_cpu,$(awk -v c="$best_cpu" 'BEGIN { printf "%.4g", c / 60 }'),$err,$against tight" >> "$OUT/scale.csv"
        echo "n=$n $m: wall $best_wall s, cpu $best_cpu s, error $err m" >&2
    done
done
rm -f "$OUT/time.txt"

echo "| n | model | wall (s) | CPU (s) | CPU per simulated s (ms) | tip error (m) | against |"
echo "| ---: | --- | ---: | ---: | ---: | ---: | --- |"
awk -F, 'NR > 1 { printf "| %s | %s | %s | %s | %.2f | %s | %s |\n", $1, $2, $3, $4, $5 * 1000, $6, $7 }' "$OUT/scale.csv"
echo
for m in $MODELS; do
    awk -F, -v m="$m" 'NR > 1 && $2 == m && $4 > 0 { x = log($1); y = log($4); k++; sx += x; sy += y; sxx += x * x; sxy += x * y }
        END { if (k > 1) printf "%s: CPU ∝ n^%.2f over %d sizes\n", m, (k * sxy - sx * sy) / (k * sxx - sx * sx), k }' "$OUT/scale.csv"
done
