#!/usr/bin/env bash
# lookout world generate: bad arguments are refused with exit code 2 and a message naming the
# problem; good ones write the world and its objects file beside it (named on stdout), the world
# names that file and loads (lookout objects --named); the same seed writes the same bytes, another
# seed other ones.
#   world_generate_test.sh TOOLS_DIR WORK_DIR
set -euo pipefail
tools=$1
work=$2
rm -rf "$work" && mkdir -p "$work"

refused() {  # refused MESSAGE ARGS...: exit code 2 and MESSAGE on stderr
  local message=$1
  shift
  local rc=0
  "$tools/lookout" world "$@" > "$work/out.txt" 2> "$work/err.txt" || rc=$?
  if [[ $rc -ne 2 ]]; then
    echo "lookout world $* exited $rc, not 2" >&2
    cat "$work/err.txt" >&2
    exit 1
  fi
  if ! grep -q -- "$message" "$work/err.txt"; then
    echo "lookout world $*: stderr lacks '$message':" >&2
    cat "$work/err.txt" >&2
    exit 1
  fi
}
refused "a command is required"
refused "unknown command 'make'" make --seed 1 --out "$work/w.yaml"
refused "--seed is required" generate --out "$work/w.yaml"
refused "--out is required" generate --seed 1
refused "--seed: 'abc' is not a number" generate --seed abc --out "$work/w.yaml"
refused "--seed: '-1' is not a whole number" generate --seed -1 --out "$work/w.yaml"
refused "--rooms: '0' is not a whole number" generate --seed 1 --rooms 0 --out "$work/w.yaml"
refused "--rooms: '2001' is not a whole number" generate --seed 1 --rooms 2001 --out "$work/w.yaml"
refused "--objects: '0' is not a whole number" generate --seed 1 --objects 0 --out "$work/w.yaml"
refused "--objects: '2.5' is not a whole number" generate --seed 1 --objects 2.5 --out "$work/w.yaml"
refused "unknown option --colour" generate --seed 1 --colour red --out "$work/w.yaml"
refused "--out needs a value" generate --seed 1 --out
refused "does not exist" generate --seed 1 --out "$work/no/such/folder/w.yaml"
test ! -e "$work/w.yaml"

"$tools/lookout" world generate --seed 1000 --rooms 2 --objects 5 --out "$work/a.yaml" > "$work/a.txt"
grep -q "objects file: $work/a.objects.yaml" "$work/a.txt"
grep -q "^absent: [a-z]" "$work/a.txt"
test -s "$work/a.yaml" && test -s "$work/a.objects.yaml"
grep -q "^objects_file: a.objects.yaml" "$work/a.yaml"
# The world loads and names its objects file, whose objects are the five placed ones and the
# absent ones.
test "$("$tools/lookout" objects --world "$work/a.yaml" --named)" = "$work/a.objects.yaml"
"$tools/lookout" objects --world "$work/a.yaml" > "$work/a.placed.yaml"
test "$(grep -c '^  - name:' "$work/a.placed.yaml")" = 5
known=$(grep -c '^  - name:' "$work/a.objects.yaml")
[[ $known -ge 6 && $known -le 7 ]]

mkdir -p "$work/again"
"$tools/lookout" world generate --seed 1000 --rooms 2 --objects 5 --out "$work/again/a.yaml" > /dev/null
cmp "$work/a.yaml" "$work/again/a.yaml"
cmp "$work/a.objects.yaml" "$work/again/a.objects.yaml"
"$tools/lookout" world generate --seed 1001 --rooms 2 --objects 5 --out "$work/b.yaml" > /dev/null
if cmp -s <(grep -v -e '^#' -e '^name:' -e '^objects_file:' "$work/a.yaml") \
          <(grep -v -e '^#' -e '^name:' -e '^objects_file:' "$work/b.yaml"); then
  echo "seeds 1000 and 1001 made the same world" >&2
  exit 1
fi
# The defaults: two rooms, three objects per room.
"$tools/lookout" world generate --seed 3 --out "$work/d.yaml" > "$work/d.txt"
grep -q "^rooms: 2" "$work/d.txt"
test "$(grep '^placed:' "$work/d.txt" | wc -w)" = 7
echo "lookout world generate: ok"
