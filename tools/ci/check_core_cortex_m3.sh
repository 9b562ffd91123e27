#!/usr/bin/env bash
# Builds core/ for a Cortex-M3 (no FPU) as a static library with
# arm-none-eabi-g++, then proves with nm that it references no soft-float
# routine and no heap: the fixed-point core must need neither.
set -euo pipefail
root="$1"; out="$2"
cxx=arm-none-eabi-g++
command -v "$cxx" >/dev/null || { echo "FAIL: $cxx not found (tools/dev installs gcc-arm-none-eabi)"; exit 1; }
rm -rf "$out"; mkdir -p "$out"
flags=(-mcpu=cortex-m3 -mthumb -mfloat-abi=soft -std=c++20 -O2 -ffreestanding
       -fno-exceptions -fno-rtti -fno-threadsafe-statics
       -Wall -Wextra -Wconversion -Wshadow -Werror -I "$root")
objs=()
while IFS= read -r src; do
  obj="$out/$(echo "${src#"$root"/}" | tr '/' '_').o"
  "$cxx" "${flags[@]}" -c "$src" -o "$obj"
  objs+=("$obj")
done < <(find "$root/core" -name '*.cpp' | sort)
arm-none-eabi-ar rcs "$out/libstickslip_core_m3.a" "${objs[@]}"
forbidden='^(__aeabi_[fd]|__aeabi_[ui]?l2[fd]|__aeabi_[ui]?2[fd]|__(add|sub|mul|div)[sd]f3|malloc$|calloc$|realloc$|free$|_Znw|_Zna|_Zdl|_Zda|__cxa_throw|__cxa_allocate_exception|_sbrk)'
# Symbols the archive needs from outside itself.
external() {
  comm -23 <(arm-none-eabi-nm -u "$1" | awk 'NF && !/:$/ {print $NF}' | sort -u) \
           <(arm-none-eabi-nm --defined-only "$1" | awk 'NF == 3 {print $3}' | sort -u)
}
undefined="$(external "$out/libstickslip_core_m3.a")"
echo "core objects: ${#objs[@]}; external symbols:"
echo "$undefined" | sed 's/^/  needs: /'
bad="$(echo "$undefined" | grep -E "$forbidden" || true)"
if [ -n "$bad" ]; then
  echo "FAIL: core references soft-float or heap symbols:"; echo "$bad"; exit 1
fi
# The check itself must be able to fail: a probe with float and new is caught.
printf 'float Probe(float a, float b) { return a / b; }\nint* Make() { return new int(3); }\n' > "$out/probe.cpp"
"$cxx" -mcpu=cortex-m3 -mthumb -mfloat-abi=soft -O2 -c "$out/probe.cpp" -o "$out/probe.o"
arm-none-eabi-ar rcs "$out/probe.a" "$out/probe.o"
if [ "$(external "$out/probe.a" | grep -cE "$forbidden")" -lt 2 ]; then
  echo "FAIL: the checker did not catch __aeabi_fdiv and operator new in a probe"; exit 1
fi
echo "PASS: no __aeabi_f*/__aeabi_d*, malloc or operator new referenced (probe caught as expected)"
