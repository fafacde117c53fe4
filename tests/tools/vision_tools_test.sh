#!/usr/bin/env bash
# lookout detect / recognize on a real photograph: train the carton from box.png, then find it
# in box_in_scene.png (hypotheses, distances, windows; recognized with an outline), and fail
# cleanly on an image that does not exist.
#   vision_tools_test.sh TOOLS_DIR WORK_DIR
set -euo pipefail
tools=$1
work=$2
data=/usr/share/doc/opencv-doc/examples/data
rm -rf "$work" && mkdir -p "$work"
"$tools/lookout-train" --name carton --image "$data/box.png" --width 0.19 --height 0.13 --db "$work/db"
"$tools/lookout-detect" --db "$work/db" --image "$data/box_in_scene.png" --json "$work/detect.json" --png "$work/detect.png"
"$tools/lookout-recognize" --db "$work/db" --image "$data/box_in_scene.png" --json "$work/recognize.json" --png "$work/recognize.png"
python3 - "$work" <<'PY'
import json, sys
work = sys.argv[1]
d = json.load(open(f"{work}/detect.json"))
o = d["objects"][0]
assert o["name"] == "carton", o
assert len(o["hypotheses"]) > 0, "no hypothesis"
assert o["distance_vote_matrix_m"] and o["distance_vote_matrix_m"] > 0, o
assert o["decision"] != "no_hypothesis", o
assert d["width_px"] == 320 and d["height_px"] == 240, d
r = json.load(open(f"{work}/recognize.json"))["objects"][0]
assert r["found"], r
assert r["fraction"] >= 0.05, r
assert len(r["outline_px"]) == 4, r
# The outline lies on the carton, in the lower left of the scene (320x240 pixels).
xs = [p[0] for p in r["outline_px"]]; ys = [p[1] for p in r["outline_px"]]
assert 40 < sum(xs) / 4 < 200 and 90 < sum(ys) / 4 < 230, r["outline_px"]
print("detect and recognize: ok")
PY
test -s "$work/detect.png" && test -s "$work/recognize.png"
if "$tools/lookout-recognize" --db "$work/db" --image "$work/missing.png" 2> "$work/err.txt"; then
  echo "a missing image was accepted" >&2
  exit 1
fi
grep -q "missing.png" "$work/err.txt"
