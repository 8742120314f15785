#!/usr/bin/env bash
# The golden test: the SHA-256 of every file that `berrysynth render` writes for each example spec
# of scenes/ (a few frames each; ideal depth, and the D435 stereo model in realsense.yaml),
# compared with tests/golden/datasets.sha256. Any change of output bytes fails it; a change made on purpose
# regenerates the file in its own commit that says why:
#   tests/golden/golden_test.sh build/bin/berrysynth --update
# The bytes depend on Mesa's llvmpipe (version and the CPU features it compiles for) as well as on
# berrysynth; the file's header records the Mesa package the hashes were made with.
set -euo pipefail
binary=$(realpath "$1")
update=${2:-}
cd "$(dirname "$0")/../.."
golden=tests/golden/datasets.sha256

# spec (relative to the repo) and frame count; every spec in scenes/ except invalid/ and sweeps
# (the training recipes and held-out test specs of the shipped models included).
cases=(
    scenes/demo.yaml:2
    scenes/realsense.yaml:2
    scenes/single_berry.yaml:2
    scenes/cluttered.yaml:2
    scenes/foliage.yaml:2
    scenes/foliage_cards.yaml:2
    scenes/greenhouse_bench.yaml:2
    scenes/randomised.yaml:2
    scenes/paper/train.yaml:2
    scenes/paper/test.yaml:2
    scenes/paper/train_foliage.yaml:2
    scenes/paper/test_foliage.yaml:2
    scenes/pictures/berry_closeup.yaml:1
    scenes/bench/single.yaml:2
    scenes/bench/foliage.yaml:2
    scenes/bench/foliage_720p.yaml:1
    scenes/bench/foliage_quality.yaml:1
    scenes/bench/foliage_d435.yaml:1
    scenes/bench/foliage_d435_active.yaml:1
    scenes/train/broad.yaml:1
    scenes/train/occluded.yaml:1
    scenes/test/ovoid.yaml:1
    scenes/test/d435_analytic.yaml:1
    scenes/test/d435_active.yaml:1
    scenes/test/bare.yaml:1
    scenes/test/elsewhere_calyx.yaml:1
    scenes/test/elsewhere_bare.yaml:1
)

tmp=$(mktemp -d /tmp/berrysynth-golden.XXXXXX)
trap 'rm -rf "$tmp"' EXIT
actual=$tmp/actual.sha256
mesa=$(dpkg-query -W -f='${Version}' libgl1-mesa-dri 2>/dev/null || echo unknown)
echo "# mesa (libgl1-mesa-dri) $mesa" > "$actual"
for c in "${cases[@]}"; do
    spec=${c%%:*} frames=${c##*:}
    out=$tmp/${spec//\//_}
    SOURCE_DATE_EPOCH=0 "$binary" render "$spec" -o "$out" -n "$frames" --threads 2 -q
    (cd "$out" && find . -type f | LC_ALL=C sort | sed 's|^\./||' | xargs sha256sum) |
        sed "s|  |  $spec/|" >> "$actual"
done

if [ "$update" = "--update" ]; then
    cp "$actual" "$golden"
    echo "golden_test: wrote $golden ($(grep -vc '^#' "$golden") files)"
    exit 0
fi
if ! diff <(grep -v '^#' "$golden") <(grep -v '^#' "$actual") > "$tmp/diff"; then
    echo "golden_test: output differs from $golden (made with $(head -1 "$golden"), now $mesa):"
    cat "$tmp/diff"
    exit 1
fi
echo "golden_test: $(grep -vc '^#' "$actual") files identical"
