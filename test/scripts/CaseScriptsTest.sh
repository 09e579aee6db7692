#!/bin/bash
# Tests of bin/tools/RunFunctions, bin/tools/CleanFunctions and bin/listTimes on scratch cases.
# Usage: CaseScriptsTest.sh PROJECT_DIR SCRATCH_DIR
top=${1:?project directory}
scratch=${2:?scratch directory}
rm -rf "$scratch" && mkdir -p "$scratch/bin" || exit 1

failures=0
check()   # check "what" command...: the command must succeed
{
    local what=$1
    shift
    if "$@"; then echo "ok   - $what"; else echo "FAIL - $what"; failures=$((failures + 1)); fi
}
same()    # same "what" actual expected
{
    if [ "$2" = "$3" ]; then
        echo "ok   - $1"
    else
        printf 'FAIL - %s\n       got:      %s\n       expected: %s\n' "$1" "$2" "$3"
        failures=$((failures + 1))
    fi
}

# A fake application: records its arguments and each run, exits with $FAKE_STATUS.
cat > "$scratch/bin/fakeApp" <<'APP'
#!/bin/bash
echo "fakeApp run with: $*"
echo "to stderr" >&2
echo run >> runs.txt
exit "${FAKE_STATUS:-0}"
APP
chmod +x "$scratch/bin/fakeApp"
# PATH without sphDictionary, so getApplication's sed fallback is what is tested.
export PATH="$scratch/bin:/usr/bin:/bin"
. "$top/bin/tools/RunFunctions" || exit 1
. "$top/bin/tools/CleanFunctions" || exit 1

# ---- runApplication -------------------------------------------------------------------
mkdir -p "$scratch/run/system" && cd "$scratch/run" || exit 1
out=$(runApplication fakeApp -flag value)
same "runApplication prints 'Running APP on CASE'" "$out" "Running fakeApp on $scratch/run"
same "log.fakeApp holds stdout and stderr" "$(cat log.fakeApp)" "fakeApp run with: -flag value
to stderr"
out=$(runApplication fakeApp 2>&1); status=$?
same "an existing log: not run again" "$(wc -l < runs.txt)" "1"
same "an existing log of a good run returns 0" "$status" "0"
check "the refusal says why" grep -q "already run on $scratch/run: remove log file 'log.fakeApp'" <<< "$out"
runApplication -overwrite fakeApp second > /dev/null
same "-overwrite runs again and rewrites the log" "$(head -n 1 log.fakeApp)" "fakeApp run with: second"
runApplication -append fakeApp third > /dev/null
same "-append adds to the log" "$(grep -c 'fakeApp run with' log.fakeApp)" "2"
runApplication -s two fakeApp > /dev/null
check "-s SUFFIX writes log.APP.SUFFIX" test -f log.fakeApp.two
same "every run counted" "$(wc -l < runs.txt)" "4"

FAKE_STATUS=3 runApplication -overwrite fakeApp 2> err.txt > /dev/null; status=$?
same "the application's exit status is returned" "$status" "3"
check "a failure is reported with the end of the log" grep -q "fakeApp failed with status 3" err.txt
check "a failure is marked in the log" grep -q "^--> runApplication: fakeApp exited with status 3$" log.fakeApp
runApplication fakeApp 2> err.txt > /dev/null; status=$?
same "a log of a failed run: not run again, the failure returned" "$status" "3"
check "the refusal of a failed log says so" grep -q "failed before" err.txt
same "still five runs" "$(wc -l < runs.txt)" "5"

mkdir -p other
(cd "$scratch" && runApplication fakeApp -case run/other > /dev/null)
check "-case DIR puts the log into DIR" test -f "$scratch/run/other/log.fakeApp"
runApplication 2> /dev/null
check "no application is an error" test $? -ne 0
runApplication "" 2> /dev/null
check "an empty application (getApplication failed) is an error" test $? -ne 0
runApplication -bogus fakeApp 2> /dev/null
check "an unknown runApplication option is an error" test $? -ne 0

# ---- getApplication --------------------------------------------------------------------
cat > system/controlDict <<'DICT'
FoamFile { format ascii; class dictionary; object controlDict; }
// application wrongOne;
application     pcisphFoam;   // the solver
startFrom       latestTime;
DICT
same "getApplication reads application (sed fallback)" "$(getApplication)" "pcisphFoam"
# With sphDictionary on PATH, getApplication asks it (a stand-in records the question).
mkdir -p "$scratch/sphbin"
cat > "$scratch/sphbin/sphDictionary" <<'SPH'
#!/bin/bash
echo "$*" > sphDictionary.args
[ -n "$SPH_FAIL" ] && exit 1
echo fromSphDictionary
SPH
chmod +x "$scratch/sphbin/sphDictionary"
same "getApplication asks sphDictionary when on PATH" "$(PATH="$scratch/sphbin:$PATH" getApplication)" "fromSphDictionary"
same "... as foamDictionary is asked" "$(cat sphDictionary.args)" "-entry application -value system/controlDict"
same "getApplication falls back to sed when sphDictionary fails" "$(SPH_FAIL=1 PATH="$scratch/sphbin:$PATH" getApplication)" "pcisphFoam"
rm -f sphDictionary.args
(cd "$scratch" && getApplication > /dev/null 2>&1)
check "getApplication without a controlDict fails" test $? -ne 0
printf 'FoamFile { class dictionary; object controlDict; }\nstartFrom latestTime;\n' > system/controlDict
getApplication > /dev/null 2>&1
check "getApplication without an application entry fails" test $? -ne 0

# ---- cleanCase ---------------------------------------------------------------------------
c="$scratch/clean"
mkdir -p "$c"/{0,0.1,1e-05,12,constant,system,postProcessing/probes/0,notATime}
touch "$c/0/particles.vtu" "$c/0/.particles.vtu.tmp123" "$c/0/U.orig" "$c/0.1/particles.vtu" "$c/log.pcisphFoam" \
      "$c/log.blockParticles" "$c/particles.vtu.series" "$c/.particles.vtu.series.tmp99" "$c/constant/g" \
      "$c/system/controlDict" "$c/Allrun"
(cd "$c" && cleanCase)
same "cleanCase leaves 0, constant, system and non-time folders" "$(cd "$c" && ls -A | tr '\n' ' ')" "0 Allrun constant notATime system "
same "cleanCase empties 0/ of generated particles only" "$(ls -A "$c/0" | tr '\n' ' ')" "U.orig "
check "cleanCase keeps constant/ and system/ files" test -f "$c/constant/g" -a -f "$c/system/controlDict"
cleanCase "$scratch/noSuchCase" 2> /dev/null
check "cleanCase of a missing case fails" test $? -ne 0

# ---- listTimes ---------------------------------------------------------------------------
l="$scratch/list"
mkdir -p "$l"/{0,0.05,0.1,0.25,1,10,2,constant,system}
for t in 0 0.05 0.1 0.25 1 2 10; do touch "$l/$t/particles.vtu"; done
touch "$l/5"   # a file, not a directory
printf '{\n  "file-series-version" : "1.0",\n  "files" : [\n' > "$l/particles.vtu.series"
for t in 0 0.05 0.1 0.25 1 2; do printf '    { "name" : "%s/particles.vtu", "time" : %s },\n' $t $t; done >> "$l/particles.vtu.series"
printf '    { "name" : "10/particles.vtu", "time" : 10 }\n  ]\n}\n' >> "$l/particles.vtu.series"
lt="$top/bin/listTimes"
same "listTimes: numeric order, no 0" "$("$lt" -case "$l" | tr '\n' ' ')" "0.05 0.1 0.25 1 2 10 "
same "listTimes -withZero" "$("$lt" -case "$l" -withZero | tr '\n' ' ')" "0 0.05 0.1 0.25 1 2 10 "
same "listTimes -latestTime" "$("$lt" -case "$l" -latestTime)" "10"
same "listTimes -time ranges and a value" "$("$lt" -case "$l" -time '0.1:0.25, 2' | tr '\n' ' ')" "0.1 0.25 2 "
same "listTimes -time open ranges" "$("$lt" -case "$l" -withZero -time ':0.05,9:' | tr '\n' ' ')" "0 0.05 10 "
same "listTimes -time: a single value selects the closest" "$("$lt" -case "$l" -time 0.3)" "0.25"
err=$("$lt" -case "$l" -time 0.1:x 2>&1); status=$?
check "listTimes -time with a bad range fails" test $status -ne 0
same "listTimes -time names the bad range" "$err" "listTimes: option -time: '0.1:x' is not a time or a range (expected e.g. '0.1:0.5,0.7', ':0.5', '0.5:')"
same "listTimes in the case folder" "$(cd "$l" && "$lt" | head -n 1)" "0.05"
"$lt" -case "$l" -latestTime -rm > /dev/null
check "listTimes -latestTime -rm removes the latest only" test ! -e "$l/10" -a -d "$l/2"
check "the series drops the removed time" bash -c "! grep -q '10/particles.vtu' '$l/particles.vtu.series' && grep -q '\"2/particles.vtu\"' '$l/particles.vtu.series'"
"$lt" -case "$l" -rm > /dev/null
same "listTimes -rm removes every time but 0" "$(cd "$l" && ls -A | tr '\n' ' ')" "0 5 constant particles.vtu.series system "
same "the series then lists 0 only" "$(cat "$l/particles.vtu.series")" '{
  "file-series-version" : "1.0",
  "files" : [
    { "name" : "0/particles.vtu", "time" : 0 }
  ]
}'
check "/usr/bin/python3 reads the rewritten series as JSON" /usr/bin/python3 -c "import json,sys; d=json.load(open(sys.argv[1])); assert d['files']==[{'name':'0/particles.vtu','time':0}]" "$l/particles.vtu.series"
# ParaView's compact one-line form is understood too.
mkdir -p "$l/0.5" && touch "$l/0.5/particles.vtu"
printf '{"file-series-version":"1.0","files":[{"name":"0/particles.vtu","time":0},{"name":"0.5/particles.vtu","time":0.5},{"name":"0.7/particles.vtu","time":0.7}]}' > "$l/particles.vtu.series"
"$lt" -case "$l" -latestTime > /dev/null
"$lt" -case "$l" -rm -latestTime > /dev/null
check "compact series: removed entry and the stale one dropped" bash -c "! grep -q '0.5/' '$l/particles.vtu.series' && ! grep -q '0.7/' '$l/particles.vtu.series' && grep -q '\"0/particles.vtu\"' '$l/particles.vtu.series'"
check "no temporary left" test -z "$(ls -A "$l" | grep tmp)"
err=$("$lt" -bogus 2>&1); status=$?
check "listTimes: a bad option exits non-zero" test $status -ne 0
same "listTimes: a bad option is named with the help hint" "$err" "listTimes: unknown option '-bogus'; run 'listTimes -help' for the usage"
err=$("$lt" -case "$scratch/none" 2>&1); status=$?
check "listTimes: a missing case exits non-zero" test $status -ne 0
check "listTimes: a missing case is named" grep -q "case directory '$scratch/none' does not exist" <<< "$err"
check "listTimes -help prints the usage" bash -c "'$lt' -help | grep -q '^Usage: listTimes'"

echo
if [ "$failures" -ne 0 ]; then
    echo "$failures check(s) failed"
    exit 1
fi
echo "all checks passed"
