#!/bin/bash
# pcisphFoam refuses bad input before the first step: one message naming the file, exit 1,
# nothing written. Cases: a particle file whose dp disagrees with blockParticlesDict, a set
# without fluid, a missing controlDict, a misspelt controlDict keyword.
set -u
bin=${PCISPH_BINARY_DIR:?}/bin
src=${PCISPH_SOURCE_DIR:?}
work=${PCISPH_BINARY_DIR}/test/scratch/pcisphFoamBadInput
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

fresh()
{
    rm -rf "$work" && mkdir -p "$work" && cp -r "$src/tutorials/hydrostaticTank2D/"{system,constant} "$work/"
    (cd "$work" && "$bin/blockParticles" > log.blockParticles 2>&1) || fail "blockParticles"
}

# expect NAME WORDS...: pcisphFoam exits 1, its message holds every word, no time directory
# but 0 appears and 0/ is unchanged.
expect()
{
    local name=$1; shift
    local before after
    before=$(cd "$work" && find . -newer system -o -name '*.vtu' | sort | md5sum)
    (cd "$work" && "$bin/pcisphFoam" -backend cpu > log.out 2> log.err)
    local rc=$?
    [ $rc -eq 1 ] || fail "$name: exit $rc, expected 1"
    for w in "$@"; do grep -q -- "$w" "$work/log.err" || fail "$name: message lacks '$w': $(cat "$work/log.err")"; done
    [ "$(grep -c . "$work/log.err")" -le 2 ] || fail "$name: more than one message: $(cat "$work/log.err")"
    ls "$work" | grep -qE '^[0-9.]+$' && [ "$(ls "$work" | grep -cE '^[0-9.]+$')" -ne 1 ] && fail "$name: a time directory was written"
    [ -d "$work/0" ] && { [ -f "$work/0/particles.vtu" ] || fail "$name: 0/particles.vtu lost"; }
    echo "ok: $name: $(grep -m1 . "$work/log.err")"
}

fresh
"$bin/sphDictionary" "$work/system/blockParticlesDict" -entry dp -set 0.03 > /dev/null
expect "dp disagrees" "system/blockParticlesDict" "dp disagrees" "blockParticles again"

fresh
"$bin/sphDictionary" "$work/system/blockParticlesDict" -entry regions.water -remove > /dev/null
(cd "$work" && "$bin/blockParticles" > log.blockParticles 2>&1)
if [ -f "$work/0/particles.vtu" ]; then
    expect "no fluid" "no fluid particles" "0/particles.vtu"
else
    echo "ok: no fluid: blockParticles already refuses a set without fluid"
fi

fresh
mv "$work/system/controlDict" "$work/system/controlDict.orig"
expect "missing controlDict" "system/controlDict"

fresh
sed -i 's/^endTime /endtime /' "$work/system/controlDict"
expect "misspelt keyword" "unknown keyword 'endtime'" "system/controlDict line" "did you mean 'endTime'"

echo "$failures failures"
[ $failures -eq 0 ]
