#!/usr/bin/env bash
# A/B timing of two voxprm builds on the same problems, in the same window: the builds alternate
# (old, new, old, new, ...) so that the machine's drift hits both alike, and the medians are
# taken over all runs of each. Timings belong here, never in tests.
#   scripts/ab_bench.sh OLD_VOXPRM NEW_VOXPRM REPS CFG... [-- BENCH_ARGS...]
# e.g. build the old commit in a worktree:
#   git worktree add /tmp/old HEAD~1 && cmake -S /tmp/old -B /tmp/old/build -G Ninja \
#     -DCMAKE_BUILD_TYPE=Release && cmake --build /tmp/old/build --target voxprm
#   scripts/ab_bench.sh /tmp/old/build/apps/voxprm/voxprm build/apps/voxprm/voxprm 3 \
#     data/omplapp/{Easy,cubicles,Twistycool}.cfg
# Each rep runs `voxprm bench CFG... --runs 10 --time-limit 10 --no-ompl --ours voxel` (the
# BENCH_ARGS after -- replace those options). Output: per problem and column, old and new
# medians and their ratio. Runs go to ${AB_OUT:-ab-out}/{old,new}REP.
set -euo pipefail
if [ $# -lt 4 ]; then
  sed -n 2,13p "$0" | sed 's/^# \{0,1\}//' >&2
  exit 2
fi
old=$1 new=$2 reps=$3
shift 3
cfgs=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do cfgs+=("$1"); shift; done
[ $# -gt 0 ] && shift
args=("$@")
[ ${#args[@]} -eq 0 ] && args=(--runs 10 --time-limit 10 --no-ompl --ours voxel)
for b in "$old" "$new"; do
  [ -x "$b" ] || { echo "ab_bench.sh: not an executable: $b" >&2; exit 2; }
done
out=${AB_OUT:-ab-out}
rm -rf "$out"
mkdir -p "$out"
for r in $(seq 1 "$reps"); do
  "$old" bench "${cfgs[@]}" "${args[@]}" --out-dir "$out/old$r" -q > /dev/null
  "$new" bench "${cfgs[@]}" "${args[@]}" --out-dir "$out/new$r" -q > /dev/null
done
python3 - "$out" <<'PY'
import collections, csv, glob, statistics, sys
out = sys.argv[1]
cols = ["time_s", "preprocess_s", "collision_checks", "fcl_calls", "triangle_checks",
        "skipped_states", "roadmap_vertices", "solved"]
d = collections.defaultdict(lambda: collections.defaultdict(list))
for side in ("old", "new"):
    for f in glob.glob(f"{out}/{side}*/runs.csv"):
        for row in csv.DictReader(open(f)):
            for c in cols:
                if row.get(c, "") != "":
                    d[(row["problem"], row["sampler"], c)][side].append(float(row[c]))
print("| problem | sampler | column | old median | new median | new / old |")
print("|---|---|---|---|---|---|")
for (p, s, c), v in sorted(d.items()):
    if not v["old"] or not v["new"]:
        continue
    o, n = statistics.median(v["old"]), statistics.median(v["new"])
    print(f"| {p} | {s} | {c} | {o:.4g} | {n:.4g} | {n / o if o else float('nan'):.3f} |")
PY
