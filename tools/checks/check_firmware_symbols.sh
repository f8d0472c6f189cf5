#!/usr/bin/env bash
# Fails if a LINKED firmware image (the Cortex-M7 example, tools/firmware)
# contains or references the heap, C++ exception support, RTTI or stdio.
# The library check (check_core_symbols.sh) sees only what core and node
# reference themselves; this one sees what the linker actually pulled in for
# the whole program: the hal port's vtables (a virtual destructor there brings
# the deleting destructor, hence operator delete, free and malloc), static
# destructors (__cxa_atexit), function-local statics (__cxa_guard_*), pure
# virtual stubs (__cxa_pure_virtual -> std::terminate -> the demangler ->
# malloc) and everything newlib adds. Usage:
#   tools/checks/check_firmware_symbols.sh build-m7/tools/firmware/auvplan-firmware-example.elf
# NM selects the nm (default arm-none-eabi-nm, else nm). Exit 0 clean,
# 1 forbidden symbols (listed, demangled), 2 usage or unreadable file.
set -euo pipefail

elf=${1:?usage: $0 FIRMWARE.elf}
nm_tool=${NM:-}
if [ -z "$nm_tool" ]; then
  if command -v arm-none-eabi-nm >/dev/null 2>&1; then nm_tool=arm-none-eabi-nm; else nm_tool=nm; fi
fi
[ -f "$elf" ] || { echo "$0: no such file: $elf" >&2; exit 2; }

# Every symbol of the image, defined or not (nm prints "ADDR TYPE NAME" or
# "TYPE NAME" for undefined ones); mangled names, as the linker sees them.
syms=$("$nm_tool" "$elf" 2>/dev/null) || { echo "$0: $nm_tool cannot read $elf" >&2; exit 2; }
[ -n "$syms" ] || { echo "$0: $elf has no symbol table (stripped?)" >&2; exit 2; }

heap='_?(malloc|calloc|realloc|free|cfree|memalign|aligned_alloc|posix_memalign|valloc|pvalloc|reallocarray|mallinfo|malloc_trim|malloc_usable_size|sbrk)(_r)?'
heap+='|_sbrk|_sbrk_r|__malloc_(lock|unlock|av_|sbrk_base|top_pad|trim_threshold|max_)[A-Za-z_]*'
heap+='|strdup|strndup|_strdup_r|_strndup_r'
cxx='_Zn[wa][jmy].*|_Zd[la]Pv.*'                                  # operator new/new[]/delete/delete[]
cxx+='|__cxa_[A-Za-z_]+'                                          # C++ ABI runtime: throw, guards, atexit, pure virtual
cxx+='|_Unwind_[A-Za-z_]+|__gxx_personality_[A-Za-z0-9_]+|__aeabi_unwind_cpp_pr[0-9]'
cxx+='|_ZSt9terminatev|_ZSt13set_terminate.*|_ZN10__cxxabiv1.*|_ZN9__gnu_cxx27__verbose_terminate_handlerEv'
cxx+='|_ZSt[0-9]+__throw_.*|_ZTISt9exception|_ZTVN10__cxxabiv1.*|__dynamic_cast'
stdio='(v|f|s|sn|vf|vs|vsn|d|vd|as|vas|i|fi|si|sni)printf(_r)?|_(v|f|s|sn|vf|vs|vsn)printf_r|(f|s|vf|vs|v)?scanf(_r)?'
stdio+='|puts|fputs|putchar|fputc|putc|fwrite|fread|fgets|getc|fgetc|getchar|perror|_puts_r|_fwrite_r'
stdio+='|fopen|fdopen|freopen|fclose|fflush|_fflush_r|__sfp|__sinit|_stdout_r|_stderr_r'
forbidden="^(${heap}|${cxx}|${stdio})$"

hits=$(awk -v re="$forbidden" 'NF >= 2 { sym = $NF; if (sym ~ re) print $(NF-1), sym }' <<<"$syms" |
  sort -u -k2)
if [ -n "$hits" ]; then
  echo "FAIL: $elf contains heap, exception, RTTI or stdio symbols"
  echo "(a virtual destructor in a hal port, a static with a destructor, a function-local"
  echo " static, new/delete or printf; see docs/reliability.md):"
  while read -r type sym; do
    printf '  %s %-44s %s\n' "$type" "$sym" "$(c++filt "$sym" 2>/dev/null || echo "$sym")"
  done <<<"$hits"
  exit 1
fi
count=$(grep -c . <<<"$syms" || true)
undef=$(awk 'NF == 2 && $1 ~ /^[Uw]$/ { print $2 }' <<<"$syms" | tr '\n' ' ')
echo "OK: $elf: $count symbols, none for the heap, exceptions, RTTI or stdio"
echo "   undefined or weak-undefined: ${undef:-none}"
