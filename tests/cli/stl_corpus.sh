#!/usr/bin/env bash
# CAD import through the CLI: every file of the broken STL corpus
# (tests/data/stl/) is refused by `mpsoil check` with exit code 2 and a
# message that says what is wrong, within a time limit (no hang); unusual but
# valid files are read; the shipped mesh example checks.
set -uo pipefail
bin=$1; src=$2
tmp=$(mktemp -d); trap 'rm -rf "$tmp"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }

# check_mesh FILE CODE PATTERN [extra body keys]: a one-body scenario next to a copy of FILE.
check_mesh() {
  local file=$1 code=$2 pattern=$3 extra=${4:-}
  cp "$src/tests/data/stl/$file" "$tmp/$file"
  cat > "$tmp/scenario.toml" <<T
[simulation]
dimension = 3
particle_spacing = "1 mm"
end_time = "1 s"
gravity = [0, 0, 0]

[materials.soil]
density = 1600.0

[[bodies]]
name = "part"
role = "fluid"
material = "soil"
shape = "mesh"
file = "$file"
unit = "mm"
$extra
T
  local out; out=$(timeout 20 "$bin" check "$tmp/scenario.toml" 2>&1); local rc=$?
  [[ $rc == "$code" ]] || fail "$file: exit $rc (expected $code): $out"
  grep -qzE -- "$pattern" <<<"$out" || fail "$file: output lacks /$pattern/: $out"
  if [[ $code == 2 ]]; then
    grep -q "scenario.toml:[0-9]*:[0-9]*: body 'part': mesh file '$file'" <<<"$out" ||
      fail "$file: the message does not name the scenario line, body and file: $out"
  fi
}

check_mesh empty.stl 2 "the file is empty"
check_mesh truncated_binary.stl 2 "declares 12 triangles.*truncated"
check_mesh count_lies.stl 2 "declares 10 triangles.*684 bytes.*count is too small"
check_mesh huge_count.stl 2 "declares 4294967295 triangles"
check_mesh nan_binary.stl 2 "1 x triangles with a coordinate that is not a finite number.*first: triangle 4"
check_mesh nan_ascii.stl 2 "not a finite number.*first: triangle 3 \(line 16\)"
check_mesh not_stl.txt 2 "a text file that is not an ASCII STL: an ASCII STL starts with the keyword 'solid', this one does not"
check_mesh two_vertices.stl 2 "two_vertices.stl:[0-9]+: ASCII STL: expected 'vertex'.*exactly three vertices"
check_mesh not_a_number.stl 2 "'1O' is not a number"
check_mesh open_cube.stl 2 "3 x edges used by only one triangle.*allow_open_mesh = true"
check_mesh misoriented_cube.stl 2 "edges whose two triangles list it in the same direction"
check_mesh flat.stl 2 "encloses no volume"

# Valid, if unusual.
check_mesh open_cube.stl 0 "open \(allow_open_mesh\)" "allow_open_mesh = true"
check_mesh inside_out_cube.stl 0 "reversed to face outward"
check_mesh solid_header_binary.stl 0 "binary STL, 12 triangles"
check_mesh solid_header_binary.stl 0 "part +fluid +mesh +1000 "
check_mesh solid_header_binary.stl 0 "bounding box \[0, 0.01\] x \[0, 0.01\] x \[0, 0.01\] m"

# The shipped example: meshes read, bounding boxes in metres, every body counted.
out=$("$bin" check "$src/examples/uct_from_stl/uct_from_stl.toml" 2>&1) || fail "uct_from_stl: $out"
grep -q "bounding box \[-0.025, 0.025\] x \[-0.025, 0.025\] x \[0, 0.1\] m" <<<"$out" || fail "specimen bounds: $out"
for body in specimen bottom_plate top_plate; do
  grep -qE "^  $body +[a-z_]+ +mesh +[0-9]+ +[0-9]+ +[0-9]+" <<<"$out" || fail "no particle counts of $body: $out"
done
echo "STL corpus refused as documented"
