#!/usr/bin/env bash
# lookout world map, lookout graph --map and lookout plan without a world (issue 24): the map a
# robot saves in three_rooms, the navigation graph built from it (three rooms, two doors), and a
# plan from the map, that graph file and an objects file alone; the same from a graph built on
# the fly; bad options, maps and graph files are errors that say what is wrong.
#   graph_from_map_test.sh TOOLS_DIR WORK_DIR WORLDS_DIR PYTHON
set -euo pipefail
tools=$1
work=$2
worlds=$3
python=$4
rm -rf "$work" && mkdir -p "$work"

fail() {
  echo "$*" >&2
  exit 1
}

"$tools/lookout" world map --world "$worlds/three_rooms.yaml" --out "$work/map.yaml" \
  > "$work/out.txt" || fail "lookout world map: $(cat "$work/out.txt")"
test -s "$work/map.pgm" || fail "no map.pgm"
grep -q "^image: map.pgm$" "$work/map.yaml" || fail "map.yaml: $(cat "$work/map.yaml")"

"$tools/lookout" graph --map "$work/map.yaml" --out "$work/graph.yaml" --image "$work/graph.png" \
  > "$work/out.txt" || fail "lookout graph: $(cat "$work/out.txt")"
grep -Eq "[0-9]+ nodes \(2 doors\), [0-9]+ edges, 3 rooms, 1 regions" "$work/out.txt" ||
  fail "lookout graph: $(cat "$work/out.txt")"
test -s "$work/graph.png" || fail "no graph.png"
# Deterministic: the same map writes the same bytes.
"$tools/lookout" graph --map "$work/map.yaml" --out "$work/again.yaml" > /dev/null
cmp -s "$work/graph.yaml" "$work/again.yaml" || fail "two runs wrote different graphs"

"$tools/lookout" objects --world "$worlds/three_rooms.yaml" --out "$work/objects.yaml" > /dev/null

# A plan from what a robot has: no --world.
"$tools/lookout" plan --map "$work/map.yaml" --graph "$work/graph.yaml" \
  --objects-file "$work/objects.yaml" --json "$work/plan.json" > "$work/out.txt" ||
  fail "lookout plan --graph: $(cat "$work/out.txt")"
grep -Eq "\(greedy\): [1-9][0-9]* views at [1-9][0-9]* nodes" "$work/out.txt" ||
  fail "lookout plan --graph: $(cat "$work/out.txt")"
"$python" - "$work/plan.json" "$work/graph.yaml" <<'PY'
import json, re, sys
d = json.load(open(sys.argv[1]))
assert d["planner"] == "grid" and d["stats"]["views"] > 0, d["stats"]
assert len(d["rooms"]) == 3, d["rooms"]
ids = {int(m) for m in re.findall(r"id: (\d+)", open(sys.argv[2]).read())}
assert set(d["node_order"]) <= ids, "plan nodes are not the graph file's"
PY
# Without --graph the graph is built from the map, the same one.
"$tools/lookout" plan --map "$work/map.yaml" --objects-file "$work/objects.yaml" \
  --json "$work/built.json" > /dev/null || fail "lookout plan without --graph failed"
"$python" -c 'import json,sys; a,b=(json.load(open(f)) for f in sys.argv[1:]); assert a["views"]==b["views"]' \
  "$work/plan.json" "$work/built.json" || fail "a built graph plans otherwise than its file"

# Bad options: usage errors (exit 2) naming the option.
rc=0
"$tools/lookout" graph --map "$work/map.yaml" --out "$work/x.yaml" --spacing 0 \
  > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc -eq 2 ]] || fail "--spacing 0 exited $rc"
grep -q "spacing 0.000000 m must be > 0" "$work/err.txt" || fail "--spacing 0: $(cat "$work/err.txt")"
rc=0
"$tools/lookout" graph --map "$work/map.yaml" > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q -- "--out is required" "$work/err.txt" || fail "no --out: $rc"
rc=0
"$tools/lookout" plan --map "$work/map.yaml" > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc -eq 2 ]] && grep -q -- "--world is required, or --map and --objects-file" "$work/err.txt" ||
  fail "plan without world and objects file: $rc $(cat "$work/err.txt")"

# A map without free space: an error that says so (exit 1).
printf 'P5\n4 4\n255\n' > "$work/black.pgm"
head -c 16 /dev/zero >> "$work/black.pgm"
sed 's/map.pgm/black.pgm/' "$work/map.yaml" > "$work/black.yaml"
rc=0
"$tools/lookout" graph --map "$work/black.yaml" --out "$work/x.yaml" > /dev/null \
  2> "$work/err.txt" || rc=$?
[[ $rc -eq 1 ]] || fail "black map exited $rc"
grep -q "graph from map: the map has no free cells" "$work/err.txt" ||
  fail "black map: $(cat "$work/err.txt")"

# A bad graph file: the file, its line and the key.
sed 's/^  - \[\([0-9]*\), [0-9]*\]$/  - [\1, 99999]/' "$work/graph.yaml" > "$work/bad.yaml"
rc=0
"$tools/lookout" plan --map "$work/map.yaml" --graph "$work/bad.yaml" \
  --objects-file "$work/objects.yaml" > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc -eq 1 ]] || fail "bad graph exited $rc"
grep -Eq "bad.yaml:[0-9]+: edges\[0\]: node 99999 does not exist" "$work/err.txt" ||
  fail "bad graph: $(cat "$work/err.txt")"
# lookout octomap --evaluate on a built graph: the true coverage is measured from its nodes.
"$tools/lookout" world map --world "$worlds/occluded_room.yaml" --out "$work/occ.yaml" > /dev/null
"$tools/lookout" graph --map "$work/occ.yaml" --out "$work/occ_graph.yaml" > /dev/null
"$tools/lookout" octomap --world "$worlds/occluded_room.yaml" --evaluate --map "$work/occ.yaml" \
  --graph "$work/occ_graph.yaml" --resolution 0.1 --step 2 > "$work/eval.txt" ||
  fail "lookout octomap --evaluate --graph: $(cat "$work/eval.txt")"
awk '$1 == "octomap" && $2 > 0 { found = 1 } END { exit !found }' "$work/eval.txt" ||
  fail "octomap --evaluate --graph: no octomap row with views: $(cat "$work/eval.txt")"
echo "lookout world map, lookout graph --map and lookout plan --graph: ok"
