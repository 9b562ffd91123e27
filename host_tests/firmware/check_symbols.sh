#!/usr/bin/env bash
# Symbol checks on a linked firmware image:
#   check_symbols.sh no-soft-float ELF CPU_FLAGS...   no __aeabi_f*/__aeabi_d*
#                                                     or libgcc float routine
#   check_symbols.sh no-heap ELF                      no malloc/free/sbrk/new/delete
#   check_symbols.sh slots ELF                        slots at their documented addresses
# The soft-float check first proves it can fail: a probe with a float
# division, built with the same CPU flags, must be caught.
set -euo pipefail
what="$1" elf="$2"; shift 2
soft_float='^(__aeabi_[fd][a-z0-9]*|__aeabi_[ui]?l2[fd]|__aeabi_[ui]?2[fd]|__aeabi_[fd]2.*|__(add|sub|mul|div|neg|cmp|eq|ne|lt|le|gt|ge|unord)[sd]f[23]|__(fix|fixuns|float|floatun|extend|trunc)[a-z]*[sd]f[a-z0-9]*)$'
heap='^(malloc|calloc|realloc|free|_sbrk|sbrk|_malloc_r|_free_r|_Znwj|_Znaj|_ZdlPv.*|_ZdaPv.*|_Znw.*|_Zna.*)$'
symbols() { arm-none-eabi-nm "$1" | awk 'NF >= 2 {print $NF}' | sort -u; }
case "$what" in
  no-soft-float)
    probe="$(mktemp -d)"; trap 'rm -rf "$probe"' EXIT
    printf 'float Divide(float a, float b) { return a / b; }\nint main() { return 0; }\n' >"$probe/p.cpp"
    arm-none-eabi-g++ "$@" -O2 -nostdlib -Wl,--unresolved-symbols=ignore-all -Wl,-u,_Z6Divideff \
      "$probe/p.cpp" -o "$probe/p.elf" -lgcc 2>/dev/null
    if ! symbols "$probe/p.elf" | grep -qE "$soft_float"; then
      echo "FAIL: the check did not catch a float division in a probe built with: $*"; exit 1
    fi
    bad="$(symbols "$elf" | grep -E "$soft_float" || true)"
    if [ -n "$bad" ]; then echo "FAIL: soft-float routines linked into $(basename "$elf"):"; echo "$bad"; exit 1; fi
    echo "PASS: no soft-float routine in $(basename "$elf") (a float probe with '$*' is caught)" ;;
  no-heap)
    bad="$(symbols "$elf" | grep -E "$heap" || true)"
    if [ -n "$bad" ]; then echo "FAIL: heap routines linked into $(basename "$elf"):"; echo "$bad"; exit 1; fi
    echo "PASS: no malloc, free, sbrk, operator new or delete in $(basename "$elf")" ;;
  slots)
    fail=0
    check() {  # section address
      local got; got="$(arm-none-eabi-readelf -SW "$elf" | awk -v s="$1" '$0 ~ " "s" " {for (i=1;i<=NF;i++) if ($i==s) print $(i+2)}')"
      if [ "$((16#${got:-ffffffff}))" -eq "$(($2))" ]; then echo "ok: $1 at $2"; else echo "FAIL: $1 at 0x${got:-none}, documented $2"; fail=1; fi
    }
    check .vectors 0x00000000
    check .run_script 0x001C0000
    check .table_image 0x00200000
    check .data 0x20000000
    exit "$fail" ;;
  *) echo "check_symbols.sh: unknown check '$what'" >&2; exit 2 ;;
esac
