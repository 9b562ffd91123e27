#!/usr/bin/env bash
# stickslip-tables from the outside: exit codes, messages that name the
# file and key, outputs that appear whole or not at all, images the core's
# parser accepts, and embedding that assembles.
#   cli_test.sh CASE TABLES_BINARY SOURCE_DIR WORK_DIR [SIM_BINARY]
set -uo pipefail
case_name="$1"; tables="$2"; src="$3"; work="$4/$1"; sim="${5:-}"
data="$src/host_tests/tools/tables_cli/data"
rm -rf "$work"; mkdir -p "$work"; cd "$work" || exit 1

fail() { echo "FAIL [$case_name]: $*"; exit 1; }
# run EXPECTED_EXIT cmd... : runs, keeps stdout+stderr in $out, checks the exit code.
run() {
  local want="$1"; shift
  out="$("$@" 2>&1)"; local got=$?
  [ "$got" -eq "$want" ] || fail "exit $got (wanted $want) from: $*"$'\n'"$out"
}
has() { grep -qF -- "$1" <<<"$out" || fail "output lacks \"$1\":"$'\n'"$out"; }
lacks() { ! grep -qF -- "$1" <<<"$out" || fail "output has \"$1\":"$'\n'"$out"; }
no_temp_files() { ! ls "$1" 2>/dev/null | grep -q '\.tmp\.' || fail "temporary file left in $1: $(ls "$1")"; }

build_tiny() {  # OUT
  run 0 "$tables" build --site "$data/tiny-site.json" --machine "$data/tiny-machine.json" -o "$1" --quiet
}

case "$case_name" in
  help)
    run 0 "$tables" --help; has "commands:"; has "bench-site"
    for c in build inspect embed bench-site; do
      run 0 "$tables" "$c" --help; has "usage: stickslip-tables $c"
    done
    ;;
  usage_errors)
    run 2 "$tables"; has "usage:"
    run 2 "$tables" frobnicate; has "unknown command \"frobnicate\""
    run 1 "$tables" build --machine m.json -o x.img; has "--site: required option missing"
    run 1 "$tables" build --site s.json --colour red; has "--colour: unknown option"
    run 1 "$tables" inspect; has "expected exactly one image file"
    run 1 "$tables" inspect a.img --axis w; has "--axis: expected x, y or z"
    run 1 "$tables" bench-site --site "$data/tiny-site.json" --voxel fine; has "--voxel: expected a number"
    run 1 "$tables" inspect missing.img; has "missing.img: cannot open"
    ;;
  build_and_inspect)
    build_tiny out.img
    has "30 x 30 x 20 = 18000 voxels"; has "worst"; has "spheres"; has "beta"; has "wrote"
    [ -s out.img ] || fail "no image written"
    no_temp_files .
    run 0 "$tables" inspect out.img
    has "CRC-32"; has "ok"; has "tiny-test-excavator"; has "histogram"; has "5 links"
    grep -Eq '^work budget   largest step [0-9]+ units; the default budget 155000 units admits it$' <<<"$out" ||
      fail "no work budget line: $out"
    has "base (0.100, -0.200, 0.000) m, heading 90.00 deg"; has "suggested k 0.200 m"
    id="$(sed -n 's/^machine .*id \(0x[0-9a-f]*\)$/\1/p' <<<"$out")"
    [ -n "$id" ] || fail "no machine id in inspect output"
    run 0 "$tables" inspect out.img --machine-id "$id"
    run 1 "$tables" inspect out.img --machine-id 0x12345678; has "machine identity mismatch"
    run 0 "$tables" inspect out.img --slices pics --axis y --at 0.25,0.75
    [ -s pics/slice_y_007.pgm ] && [ -s pics/slice_y_022.svg ] || fail "slices missing: $(ls pics)"
    [ "$(head -c 2 pics/slice_y_007.pgm)" = "P5" ] || fail "not a binary PGM"
    grep -q '<svg' pics/slice_y_022.svg || fail "not an SVG"
    # 30 x 20 pixels after the header lines.
    grep -qa '^30 20$' pics/slice_y_007.pgm || fail "PGM size is not 30 x 20"
    run 0 "$tables" inspect out.img --slices pics --at-m 0.55 --format pgm
    [ -s pics/slice_z_010.pgm ] || fail "slice at z = 0.55 m missing: $(ls pics)"
    ;;
  mesh_files)
    # A shed exported as OBJ with its floor missing: repaired, and the repair reported.
    printf 'v -2.5 1.5 0\nv -1.5 1.5 0\nv -1.5 2.5 0\nv -2.5 2.5 0\nv -2.5 1.5 1\nv -1.5 1.5 1\nv -1.5 2.5 1\nv -2.5 2.5 1\n' > shed.obj
    printf 'f 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\nf 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n' >> shed.obj
    sed 's/{"type": "box", "name": "shed", "position": \[-2, 2, 0.5\], "size": \[1, 1, 1\]}/{"type": "mesh", "name": "shed", "file": "shed.obj"}/' \
      "$data/tiny-site.json" > mesh-site.json
    grep -q shed.obj mesh-site.json || fail "the site was not rewritten"
    run 0 "$tables" build --site mesh-site.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has 'obstacle  mesh "shed" (solid) from'; has "1 holes (4 edges) capped"; has "wrote"
    # Broken files of several formats: named, and no image.
    rm -f out.img
    for bad in "cut.ply:ply
format binary_little_endian 1.0
element vertex 3
property float x
property float y
property float z
element face 1
property list uchar int vertex_indices
end_header
abc" "nan.obj:v 0 0 0
v 1 0 nan
v 0 1 0
f 1 2 3" "cut.gltf:{\"asset\": {\"version\": \"2.0\"}, \"meshes\": [" "bad.glb:glTF...."; do
      name="${bad%%:*}"; printf '%s' "${bad#*:}" > "$name"
      sed "s/shed.obj/$name/" mesh-site.json > bad-site.json
      run 1 "$tables" build --site bad-site.json --machine "$data/tiny-machine.json" -o out.img --quiet
      has "$name"; lacks "internal error"
      [ ! -e out.img ] || fail "a broken $name left out.img"
    done
    no_temp_files .
    ;;
  failed_build_leaves_nothing)
    sed 's/"name": "shed"/"name": "shed", "colour": "red"/' "$data/tiny-site.json" > bad-site.json
    run 1 "$tables" build --site bad-site.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "bad-site.json: obstacles[1].colour: unknown key"
    [ ! -e out.img ] || fail "failed build left out.img"
    no_temp_files .
    # A failure never replaces an existing image either.
    build_tiny keep.img
    cp keep.img before.img
    run 1 "$tables" build --site "$data/tiny-site.json" --machine "$data/tiny-machine.json" -o keep.img \
      --memory-budget 0.00001 --quiet
    has "grid.voxel"; has "needs"; has "would fit"
    cmp -s keep.img before.img || fail "failed build changed the existing image"
    no_temp_files .
    run 1 "$tables" build --site "$data/tiny-site.json" --machine missing-machine.json -o new.img --quiet
    has "missing-machine.json"
    [ ! -e new.img ] || fail "failed build left new.img"
    run 1 "$tables" build --site "$data/tiny-site.json" --machine "$data/tiny-machine.json" -o no/such/dir/x.img --quiet
    has "no/such/dir/x.img"
    ;;
  inspect_rejects_corruption)
    build_tiny good.img
    size=$(stat -c %s good.img)
    cp good.img flipped.img
    # Flip one bit in the middle of the voxel codes.
    byte=$(od -An -tu1 -j 5000 -N1 flipped.img | tr -d ' ')
    printf "$(printf '\\%03o' $(( byte ^ 16 )))" | dd of=flipped.img bs=1 seek=5000 conv=notrunc status=none
    cmp -s good.img flipped.img && fail "the bit flip did not change the file"
    run 1 "$tables" inspect flipped.img; has "CRC-32 mismatch"
    head -c $((size - 7)) good.img > short.img
    run 1 "$tables" inspect short.img; has "truncated"
    printf 'not a table image at all, but long enough to hold a header of one hundred and sixty bytes, the size of the format version 2 header....................................' > text.img
    run 1 "$tables" inspect text.img; has "bad magic"
    run 1 "$tables" embed flipped.img -o flipped.S; has "refusing to embed an invalid image"
    [ ! -e flipped.S ] || fail "embed of a corrupt image wrote flipped.S"
    ;;
  embed)
    build_tiny tables.img
    run 0 "$tables" embed tables.img -o tables.S; has "wrote tables.S"
    run 0 "$tables" embed tables.img -o bytes.S --bytes --symbol site_tables
    run 0 "$tables" embed tables.img -o tables.cpp
    run 1 "$tables" embed tables.img -o tables.txt; has "expected .S, .s, .cpp or .cc"
    run 1 "$tables" embed tables.img -o x.S --symbol 9lives; has "--symbol: expected a C identifier"
    for cc in cc arm-none-eabi-gcc; do
      command -v "$cc" >/dev/null || { [ "$cc" = cc ] && fail "no host C compiler"; continue; }
      for f in tables.S bytes.S; do
        "$cc" -c "$f" -o "$f.$cc.o" || fail "$cc cannot assemble $f"
      done
      prefix=""; [ "$cc" = arm-none-eabi-gcc ] && prefix="arm-none-eabi-"
      "${prefix}nm" "tables.S.$cc.o" | grep -q ' stickslip_table_image$' || fail "no symbol in tables.S.$cc.o"
      "${prefix}nm" "bytes.S.$cc.o" | grep -q ' site_tables_size$' || fail "no size symbol in bytes.S.$cc.o"
      for o in "tables.S.$cc.o" "bytes.S.$cc.o"; do
        "${prefix}objcopy" -O binary -j .table_image "$o" "$o.bin" || fail "objcopy $o"
        cmp -s "$o.bin" tables.img || fail "$o does not hold the image bytes"
      done
    done
    c++ -std=c++20 -c tables.cpp -o tables.cpp.o || fail "tables.cpp does not compile"
    objcopy -O binary -j .table_image tables.cpp.o tables.cpp.bin && cmp -s tables.cpp.bin tables.img \
      || fail "tables.cpp.o does not hold the image bytes"
    nm tables.cpp.o | grep -q ' R stickslip_table_image_size$' || fail "no size symbol in tables.cpp.o"
    ;;
  cmake_embed)
    # The CMake function the firmware build uses: no host tool involved.
    build_tiny tables.img
    mkdir -p proj
    cat > proj/CMakeLists.txt <<EOF
cmake_minimum_required(VERSION 3.25)
project(embed_check C ASM)
include("$src/tools/tables_cli/embed_tables_image.cmake")
add_library(check STATIC check.c)
stickslip_embed_tables_image(check IMAGE "$work/tables.img" SYMBOL board_tables)
EOF
    echo 'extern const unsigned char board_tables[]; const unsigned char* first(void) { return board_tables; }' > proj/check.c
    cmake -S proj -B proj/build >/dev/null || fail "configure"
    cmake --build proj/build >/dev/null || fail "build"
    obj="$(find proj/build -name '*board_tables.S.o' | head -1)"
    [ -n "$obj" ] || fail "no object for the embedded image"
    objcopy -O binary -j .table_image "$obj" embedded.bin && cmp -s embedded.bin tables.img \
      || fail "the object does not hold the image bytes"
    nm "$obj" | grep -q ' board_tables_size$' || fail "no size symbol"
    ;;
  bench_site)
    run 0 "$tables" bench-site --site "$src/tools/reference/sites/paper-corner.json" --json --quiet
    for k in '"site":"paper-corner"' '"voxels":1687864' '"edt_s":' '"total_s":' '"peak_rss_bytes":' '"worst_slack_m":'; do
      has "$k"
    done
    run 0 "$tables" bench-site --site "$data/tiny-site.json" --voxel 0.1 --quiet
    has "60 x 60 x 40 = 144000 voxels"; has "EDT"; has "peak RSS"
    ;;
  survey_bad_files_leave_nothing)
    # Survey data files that are cut, malformed or in another CRS: the
    # message names the file and the place, and no image appears.
    survey_site() {  # OBSTACLE_JSON
      printf '%s\n' '{"format": "stickslip-site/1", "site_frame": {"origin": [500000, 5400000, 300], "crs": "EPSG:32633"},' \
        '"grid": {"origin": [-3, -3, -1.5], "extent": [6, 6, 4], "voxel": 0.2}, "machine": {"position": [0, 0, 0]},' \
        "\"obstacles\": [$1]}" > survey.json
    }
    printf 'LASF\001\002' > cut.las
    survey_site '{"type": "point_cloud", "file": "cut.las"}'
    run 1 "$tables" build --site survey.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "cut.las: header: truncated: 6 bytes"
    printf 'not a raster\n' > dem.tif
    survey_site '{"type": "heightfield", "file": "dem.tif"}'
    run 1 "$tables" build --site survey.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "dem.tif: GDAL cannot read it as a raster"
    printf '<LandXML>\n<CoordinateSystem epsgCode="32632"/>\n<Surfaces><Surface name="d"><Definition surfType="TIN">\n<Pnts><P id="1">5400000 500000 300</P><P id="2">5400000 500001 300</P><P id="3">5400001 500000 300</P></Pnts>\n<Faces><F>1 2 3</F></Faces></Definition></Surface></Surfaces></LandXML>\n' > zone32.xml
    survey_site '{"type": "design_surface", "file": "zone32.xml"}'
    run 1 "$tables" build --site survey.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "zone32.xml: CoordinateSystem: its coordinate reference system is WGS 84 / UTM zone 32N"
    head -c 200 zone32.xml > cut.xml
    survey_site '{"type": "design_surface", "file": "cut.xml"}'
    run 1 "$tables" build --site survey.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "cut.xml: line "; has "not well-formed XML"
    printf 'a,0,0,nan\na,1,1,1\n' > pipes.csv
    survey_site '{"type": "pipe", "file": "pipes.csv", "radius": 0.1, "frame": "local"}'
    run 1 "$tables" build --site survey.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "pipes.csv: line 1: expected"
    [ ! -e out.img ] || fail "a refused survey file left out.img"
    no_temp_files .
    # And a good survey site builds, saying what its files had.
    survey_site '{"type": "design_surface", "file": "good.xml"}'
    sed 's/32632/32633/' zone32.xml > good.xml
    run 0 "$tables" build --site survey.json --machine "$data/tiny-machine.json" -o out.img
    has "data      "; has "good.xml: CRS WGS 84 / UTM zone 33N (EPSG:32633)"
    [ -s out.img ] || fail "the good survey site wrote no image"
    ;;
  hostile_json)
    # Every JSON input goes through the one reader: located messages, never
    # a crash or an "internal error".
    # In "name", which is read after the identity hash that overflowed the stack.
    { sed -n '1,2p' "$data/tiny-machine.json"; printf '  "name": '
      printf '%*s' 100000 '' | tr ' ' '['; printf '%*s' 100000 '' | tr ' ' ']'; printf ',\n'
      sed -n '4,$p' "$data/tiny-machine.json"; } > deep-machine.json
    run 1 "$tables" build --site "$data/tiny-site.json" --machine deep-machine.json -o out.img --quiet
    has "deep-machine.json: line 3, column"; has "nested more than 64 deep"; lacks "internal error"
    sed 's/"voxel": 0.2/"voxel": 1e400/' "$data/tiny-site.json" > huge-site.json
    run 1 "$tables" build --site huge-site.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "huge-site.json: line 5, column"; has "number out of range: 1e400"; lacks "internal error"; lacks "json.exception"
    run 1 "$tables" bench-site --site huge-site.json --quiet
    has "number out of range: 1e400"; lacks "internal error"
    sed 's/"boom_length_m": 2.0,/"boom_length_m": 2.0, "boom_length_m": 20.0,/' "$data/tiny-machine.json" > dup-machine.json
    run 1 "$tables" build --site "$data/tiny-site.json" --machine dup-machine.json -o out.img --quiet
    has "dup-machine.json: line 11, column"; has "duplicate key \"boom_length_m\" in kinematics"
    sed 's/"name": "shed",/"name": "shed", "name": "barn",/' "$data/tiny-site.json" > dup-site.json
    run 1 "$tables" build --site dup-site.json --machine "$data/tiny-machine.json" -o out.img --quiet
    has "duplicate key \"name\" in obstacles[1]"
    [ ! -e out.img ] || fail "a refused input left out.img"
    no_temp_files .
    if [ -n "$sim" ]; then
      # The simulator hashes the machine file for its identity: the same reader.
      run 2 "$sim" compile --scenario "$src/tools/reference/scenarios/paper-corner.json" --machine deep-machine.json \
        -o run.bin
      has "deep-machine.json: line 3, column"; has "nested more than 64 deep"
      run 2 "$sim" compile --scenario "$src/tools/reference/scenarios/paper-corner.json" --machine dup-machine.json \
        -o run.bin
      has "duplicate key"
    fi
    ;;
  directory_for_a_file)
    mkdir -p adir
    run 1 "$tables" build --site adir --machine "$data/tiny-machine.json" -o out.img --quiet
    has "adir: is a directory; expected a file"; lacks "internal error"
    run 1 "$tables" build --site "$data/tiny-site.json" --machine adir -o out.img --quiet
    has "adir: is a directory; expected a file"; lacks "internal error"
    run 1 "$tables" inspect adir; has "adir: is a directory; expected a file"; lacks "internal error"
    run 1 "$tables" embed adir -o x.S; has "adir: is a directory; expected a file"
    run 1 "$tables" inspect /dev/zero; has "/dev/zero: is not a regular file"
    run 1 "$tables" build --site "$data/tiny-site.json" --machine "$data/tiny-machine.json" -o adir --quiet
    has "adir: is a directory; expected the name of the file to write"
    [ -z "$(ls adir)" ] || fail "something was written into adir: $(ls adir)"
    no_temp_files .
    ;;
  empty_link)
    # A link without spheres would run with no collision avoidance at all.
    sed 's/^\( *"stick": {"mode": "sticky", "geometry": \).*$/\1[]},/' "$data/tiny-machine.json" > empty-stick.json
    grep -q '"geometry": \[\]' empty-stick.json || fail "the edit did not empty the stick"
    run 1 "$tables" build --site "$data/tiny-site.json" --machine empty-stick.json -o out.img --quiet
    has "empty-stick.json: links.stick.geometry: is empty"
    [ ! -e out.img ] || fail "a machine with an empty link left out.img"
    no_temp_files .
    ;;
  file_size_limit)
    # Past `ulimit -f` a write raises SIGXFSZ, which used to kill the tool and
    # leave OUT.tmp.<pid> behind. Now: a message, exit 1, nothing left.
    out="$( (ulimit -f 4; "$tables" build --site "$data/tiny-site.json" --machine "$data/tiny-machine.json" \
      -o limited.img --quiet) 2>&1)"; got=$?
    [ "$got" -eq 1 ] || fail "exit $got (wanted 1) under ulimit -f 4:"$'\n'"$out"
    has "limited.img: write failed: file too large"
    [ ! -e limited.img ] || fail "a write over the size limit left limited.img"
    no_temp_files .
    build_tiny tables.img
    out="$( (ulimit -f 4; "$tables" embed tables.img -o limited.cpp) 2>&1)"; got=$?
    [ "$got" -eq 1 ] || fail "embed exit $got (wanted 1) under ulimit -f 4:"$'\n'"$out"
    has "limited.cpp: write failed: file too large"
    [ ! -e limited.cpp ] || fail "embed over the size limit left limited.cpp"
    no_temp_files .
    ;;
  symlink_output)
    # -o through a symbolic link writes the link's target, as cp does; the
    # link itself stays.
    mkdir -p images
    echo old > images/target.img
    ln -s images/target.img link.img
    build_tiny link.img
    [ -L link.img ] || fail "the link was replaced by a file"
    run 0 "$tables" inspect images/target.img; has "tiny-test-excavator"
    ln -s images/new.img dangling.img
    build_tiny dangling.img
    [ -L dangling.img ] && [ -s images/new.img ] || fail "a dangling link's target was not created"
    no_temp_files .; no_temp_files images
    ;;
  *) fail "unknown case" ;;
esac
echo "PASS [$case_name]"
