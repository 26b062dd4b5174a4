#!/usr/bin/env bash
# The browser test: headless Chromium opens the pages of a short compare and a small sweep
# (made here with the built binary) and fails on a console error, a picture of zero size,
# an animation that does not advance or a link that does not resolve (check_pages.py).
# Then it breaks copies of the pages, one way each, and fails unless every break is caught.
#
#   XCHECK=target/debug/xcheck bash tests/browser/run.sh
#
# Installs Debian's chromium when it is missing and this runs as root; exits 0 with the
# reason printed only when no chromium can be had. Exit 1: a page fails a check.
set -euo pipefail
here="$(cd "$(dirname "$0")" && pwd)"
xcheck="$(realpath "${XCHECK:-target/debug/xcheck}")"
[ -x "$xcheck" ] || { echo "browser test: no xcheck binary at $xcheck (build it first)" >&2; exit 2; }

chromium="${CHROMIUM:-$(command -v chromium || true)}"
if [ -z "$chromium" ] && [ "$(id -u)" = 0 ] && command -v apt-get >/dev/null; then
    echo "browser test: installing Debian's chromium"
    if apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq chromium >/dev/null; then
        chromium="$(command -v chromium || true)"
    fi
fi
if [ -z "$chromium" ]; then
    echo "browser test: SKIPPED: chromium is not installed and could not be installed here (apt-get install chromium needs root and Debian's archive)"
    exit 0
fi
"$chromium" --version 2>/dev/null || true

work="$(mktemp -d)"
trap 'rm -rf "$work"' EXIT
cd "$work"

# A short scenario: the paper's stage I, 2 s.
"$xcheck" scenario | python3 -c '
import re, sys
s = sys.stdin.read()
s = re.sub(r"(?m)^duration = .*$", "duration = 2.0", s)
s = s[: s.index("[[stages]]\nname = \"II\"")]
sys.stdout.write(s)' > short.toml
"$xcheck" --quiet compare --scenario short.toml --stage I --models rigid,rapier --out cmp
cat > sweep.toml <<'EOF'
name = "browser test"
base = "short.toml"
stages = ["I"]
models = ["rigid", "rapier"]
[[vary]]
key = "obstacles.hexagon.center[0]"
grid = { from = 0.85, to = 0.95, steps = 3 }
[[vary]]
key = "obstacles.hexagon.center[1]"
grid = { from = 0.67, to = 0.77, steps = 2 }
EOF
rc=0
"$xcheck" --quiet sweep sweep.toml --out sw --threads 2 || rc=$?
[ "$rc" -le 1 ] || { echo "browser test: the sweep failed (exit $rc)" >&2; exit 2; }
# One case's report, which sweep.html must then link.
case_id="$(basename "$(ls sw/cases/*.json | head -n 1)" .json)"
"$xcheck" --quiet sweep report sw "$case_id" || [ $? -le 1 ]
grep -q "href=\"reports/$case_id/report.html\"" sw/sweep.html || { echo "FAIL: sweep.html does not link the report of $case_id"; exit 1; }

pages=(cmp/report.html sw/sweep.html "sw/reports/$case_id/report.html")
python3 "$here/check_pages.py" --chromium "$chromium" ${SCREENSHOTS:+--screenshots "$SCREENSHOTS"} "${pages[@]}"

# The checks must catch a broken page: each copy below (beside its original, so that its
# links mean the same) breaks one thing, and the check must fail on it for that reason.
breaks=0
caught=0
break_page() { # NAME SOURCE PYTHON-EXPRESSION-ON-s EXPECTED-FAILURE-TEXT
    local copy st=0
    copy="$(dirname "$2")/broken-$1.html"
    python3 - "$2" "$copy" "$3" <<'EOF'
import sys
src, copy, expr = sys.argv[1:]
s = open(src, encoding="utf-8").read()
t = eval(expr)
assert t != s, f"{copy}: the break changed nothing"
open(copy, "w", encoding="utf-8").write(t)
EOF
    breaks=$((breaks + 1))
    python3 "$here/check_pages.py" --chromium "$chromium" "$copy" > "$copy.log" 2>&1 || st=$?
    if [ "$st" = 1 ] && grep -q -- "$4" "$copy.log"; then
        echo "caught $1: $(grep -m1 -- "$4" "$copy.log")"
        caught=$((caught + 1))
    else
        echo "FAIL: the browser check did not catch $1 (exit $st, expected a failure naming \"$4\"):"
        cat "$copy.log"
    fi
}
break_page console-error cmp/report.html 's.replace("</body>", "<script>console.error(\"broken on purpose\")</script></body>")' "console.error: broken on purpose"
break_page zero-size-svg cmp/report.html 's.replace("<svg ", "<svg style=\"width:0\" ", 1)' "rendered 0 ×"
break_page frozen-animation cmp/report.html 's.replace("repeatCount=\"indefinite\"", "begin=\"indefinite\" repeatCount=\"indefinite\"")' "animated values changed"
break_page dead-link sw/sweep.html 's.replace("href=\"reports/", "href=\"no-reports/")' "does not exist"
break_page missing-image cmp/report.html 's.replace("</body>", "<img src=\"nowhere.png\" alt=\"\"></body>")' "did not load"
echo "browser test: ${#pages[@]} pages pass; $caught of $breaks broken copies caught"
echo "browser: $((${#pages[@]} + caught)) passed, $((breaks - caught)) failed"
[ "$caught" = "$breaks" ]
