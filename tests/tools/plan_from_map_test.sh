#!/usr/bin/env bash
# lookout plan and lookout octomap from what a robot has: a ROS map_server map (map.yaml and a
# PGM: occupied_thresh, free_thresh, negate, origin), an objects file and an OctoMap file; the
# world gives only the navigation graph and the camera. A bad map file is an error naming the
# file, line and key; an object that is not in the objects file names that file.
#   plan_from_map_test.sh TOOLS_DIR WORK_DIR WORLDS_DIR PYTHON
set -euo pipefail
tools=$1
work=$2
worlds=$3
python=$4
rm -rf "$work" && mkdir -p "$work"
world="$worlds/occluded_room.yaml"

fail() {
  echo "$*" >&2
  exit 1
}

# The occluded room's four walls (7 x 5 m) as a robot's saved map: 0.05 m cells, origin at
# (-0.5, -0.5), occupied ring on the walls, free inside, unknown outside. map_server's image
# convention: top row is the map's last; 0 black = occupied, 254 = free, 205 = unknown.
"$python" - "$work/room.pgm" <<'PY'
import sys
res, ox, oy, w, h = 0.05, -0.5, -0.5, 160, 120
rows = []
for r in range(h):
    j = h - 1 - r
    y = oy + (j + 0.5) * res
    row = bytearray()
    for i in range(w):
        x = ox + (i + 0.5) * res
        inside = -0.05 < x < 7.05 and -0.05 < y < 5.05
        wall = inside and (x < 0.05 or x > 6.95 or y < 0.05 or y > 4.95)
        row.append(0 if wall else 254 if inside else 205)
    rows.append(bytes(row))
with open(sys.argv[1], "wb") as f:
    f.write(b"P5\n%d %d\n255\n" % (w, h) + b"".join(rows))
PY
cat > "$work/map.yaml" <<YAML
image: room.pgm
resolution: 0.05
origin: [-0.5, -0.5, 0.0]
negate: 0
occupied_thresh: 0.65
free_thresh: 0.196
YAML

# The objects a robot knows: an objects file with two of the world's six objects.
cat > "$work/two.yaml" <<YAML
photo_dir: /usr/share/doc/opencv-doc/examples/data
objects:
  - {name: rice, width: 0.19, height: 0.13, depth: 0.07, photos: [box.png]}
  - {name: book, width: 0.25, height: 0.20, depth: 0.04, photos: [starry_night.jpg]}
YAML

# Grid plan from the map and the objects file.
"$tools/lookout" plan --world "$world" --map "$work/map.yaml" --objects-file "$work/two.yaml" \
  --json "$work/plan.json" --png "$work/plan.png" > "$work/out.txt" ||
  fail "lookout plan --map failed: $(cat "$work/out.txt")"
grep -Eq "occluded_room \(greedy\): [1-9][0-9]* views at [1-9][0-9]* nodes" "$work/out.txt" ||
  fail "lookout plan --map: $(cat "$work/out.txt")"
"$python" - "$work/plan.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["planner"] == "grid", d["planner"]
assert sorted(d["objects"]) == ["book", "rice"], d["objects"]
assert d["stats"]["views"] > 0, d["stats"]
# The map's free floor is the room's 7 x 5 m: the rooms' areas come from the map's cells.
area = sum(r["area_m2"] for r in d["rooms"])
assert 30 < area < 40, area
PY
test -s "$work/plan.png" || fail "no plan.png"

# --objects picks from the objects file, and names it when a name is not there.
rc=0
"$tools/lookout" plan --world "$world" --map "$work/map.yaml" --objects-file "$work/two.yaml" \
  --objects cup > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc -eq 1 ]] || fail "--objects cup exited $rc"
grep -q -- "--objects: no object named 'cup' in $work/two.yaml" "$work/err.txt" ||
  fail "--objects cup: $(cat "$work/err.txt")"

# A map file whose image is missing: the file, its line and the key.
sed 's/room.pgm/missing.pgm/' "$work/map.yaml" > "$work/bad.yaml"
rc=0
"$tools/lookout" plan --world "$world" --map "$work/bad.yaml" > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc -eq 1 ]] || fail "bad map exited $rc"
grep -q "bad.yaml:1: image: .*missing.pgm' is not a readable image" "$work/err.txt" ||
  fail "bad map: $(cat "$work/err.txt")"

# The OctoMap planner from an OctoMap file, the map and the objects file.
"$tools/lookout" octomap --world "$world" --out "$work/room.bt" --resolution 0.1 --step 2 \
  > /dev/null
"$tools/lookout" plan --world "$world" --planner octomap --octomap "$work/room.bt" \
  --map "$work/map.yaml" --objects-file "$work/two.yaml" --json "$work/octo.json" \
  > "$work/out.txt" || fail "lookout plan --planner octomap --map failed"
"$python" - "$work/octo.json" <<'PY'
import json, sys
d = json.load(open(sys.argv[1]))
assert d["planner"] == "octomap" and d["stats"]["views"] > 0, d["stats"]
assert sorted(d["objects"]) == ["book", "rice"], d["objects"]
PY

# lookout octomap --evaluate plans from the OctoMap, the map and the objects file; the old
# spelling --map FILE.bt still names the OctoMap. Building a map needs the world alone.
"$tools/lookout" octomap --world "$world" --evaluate --octomap "$work/room.bt" \
  --map "$work/map.yaml" --objects-file "$work/two.yaml" > "$work/eval.txt" ||
  fail "lookout octomap --evaluate failed: $(cat "$work/eval.txt")"
grep -q "octomap .* leaf voxels at 0.100 m ($work/room.bt" "$work/eval.txt" ||
  fail "evaluate: $(cat "$work/eval.txt")"
for planner in grid grid+free_cells octomap; do
  awk -v p="$planner" '$1 == p && $2 > 0 { found = 1 } END { exit !found }' "$work/eval.txt" ||
    fail "evaluate: no $planner row with views"
done
rc=0
"$tools/lookout" octomap --world "$world" --out "$work/x.bt" --map "$work/map.yaml" \
  > /dev/null 2> "$work/err.txt" || rc=$?
[[ $rc -eq 2 ]] || fail "octomap --out --map exited $rc"
grep -q "are for --evaluate" "$work/err.txt" || fail "octomap --out --map: $(cat "$work/err.txt")"
echo "plan and octomap from a map file, an objects file and an OctoMap file: ok"
