#!/bin/sh
# size_report.sh - build the firmware images (make firmware) and print:
#   - text/data/bss of the core objects per variant and of each image
#   - the model's RAM: sizeof(gear_model) + sizeof(gear_rk4), float/double
#     (and sizeof(gear_discrete), sizeof(gear_app))
#   - instructions per RK4 step (and per 1 ms tick of the periodic task) on
#     the emulated CPUs
# Method for instructions: the image's "bench" mode under QEMU with
# -icount shift=0, where each guest instruction advances virtual time by
# exactly 1 ns; SysTick counts the 25 MHz core clock of that virtual time.
# The image first times a calibration loop of known length (2 instructions
# per iteration, 1e6 iterations) to get instructions per SysTick count
# (measured: 40.0), then times N gear_rk4_step() calls on the Table 1 case
# (h = 1e-4/59, after 100 warm-up steps). Figures include ~4 instructions of
# loop/call overhead per step. Benchmarks, not tests: the targets are
# printed beside the figures and never fail the script.
# Also per image: one 1 ms tick of the periodic task both ways (587 RK4
# substeps, or one exact step with the torque held / changed), and the
# exact stepper's init (the matrix exponential at boot, in double).
# Environment: GEAR_FW_BUILD (default firmware_port/build), BENCH_STEPS.
set -u
FW="$(cd "$(dirname "$0")" && pwd)"
ROOT="$(cd "$FW/.." && pwd)"
B="${GEAR_FW_BUILD:-$FW/build}"
STEPS="${BENCH_STEPS:-2000}"

if ! cmake -S "$FW" -B "$B" -DCMAKE_TOOLCHAIN_FILE="$FW/cmake/arm-none-eabi.cmake" \
    -DGEAR_ROOT="$ROOT" >/dev/null || ! cmake --build "$B" -j 2 >/dev/null; then
    echo "size_report.sh: build failed (run cmake --build $B)" >&2
    exit 1
fi
opt="$(sed -n 's/^GEAR_FW_OPT:STRING=//p' "$B/CMakeCache.txt")"

echo "== core objects (arm-none-eabi-size, $opt; flash = text + data)"
for v in m4f_float m4f_double m3_double m3_float m0p_float; do
    echo "-- $v"
    arm-none-eabi-size -t "$B/libgear_core_$v.a" | awk '
        NR == 1 {printf "   %7s %7s %7s  %s\n", "text", "data", "bss", "object"; next}
        {n = $6; if ($NF == "(TOTALS)") n = "TOTAL"; else sub(/.*\//, "", n); sub(/ \(ex.*/, "", n)
         printf "   %7d %7d %7d  %s\n", $1, $2, $3, n}'
done

# The same core at -Os (size-optimised firmware builds), M4F float/double.
for real in float double; do
    def=""; [ "$real" = float ] && def="-DGEAR_USE_FLOAT"
    mkdir -p "$B/core_Os_$real"
    for src in "$ROOT"/src/core/*.c; do
        # shellcheck disable=SC2086
        arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
            -std=c99 -ffp-contract=off -ffunction-sections -fdata-sections -Os $def \
            -I"$ROOT/include" -c "$src" -o "$B/core_Os_$real/$(basename "$src" .c).o" || exit 1
    done
    printf "%s m4f_%s at -Os: %s bytes text+data\n" "--" "$real" \
        "$(arm-none-eabi-size -t "$B"/core_Os_$real/*.o | awk '$NF == "(TOTALS)" {print $1 + $2}')"
done

# The core as linked into an image (after --gc-sections), from the map file.
linked_core() { # MAPFILE: "text rodata data" bytes of libgear_core_* sections
    awk 'function hex(h,  i, c, v) { v = 0; h = tolower(substr(h, 3))
             for (i = 1; i <= length(h); i++) { c = index("0123456789abcdef", substr(h, i, 1)) - 1; v = v * 16 + c }
             return v }
         function add(sec, size, file) { if (file !~ /libgear_core/) return
             if (sec ~ /^\.rodata/) ro += hex(size); else if (sec ~ /^\.data/) da += hex(size)
             else if (sec ~ /^\.text/) tx += hex(size) }
         /^Linker script and memory map/ { on = 1 }
         !on { next }
         /^ \.[a-z]/ && NF == 1 { sec = $1; getline; if (NF == 3) add(sec, $2, $3); next }
         /^ \.[a-z]/ && NF == 4 { add($1, $3, $4) }
         END { printf "%d %d %d\n", tx, ro, da }' "$1"
}
echo "== core as linked into each image (--gc-sections keeps what the app calls)"
for v in m4f_float m4f_double m3_double m3_float m0p_float; do
    # shellcheck disable=SC2046  # three numbers on purpose
    set -- $(linked_core "$B/gear_fw_$v.map")
    printf "   %-10s text %6d  rodata %5d  data %3d  = %6d bytes flash\n" "$v" "$1" "$2" "$3" $(($1 + $2 + $3))
done

echo "== images (whole firmware: core + app + board + libm/libgcc)"
arm-none-eabi-size "$B"/gear_fw_*.elf | awk '{printf "   %7s %7s %7s  %s\n", $1, $2, $3, $NF}' |
    sed 's|/.*/||'

probe_size() { # REAL SYMBOL: size from nm -S (hex) as decimal
    hex="$(arm-none-eabi-nm -S "$B/sizeof_probe_$1.o" | awk -v s="$2" '$4 == s {print $2}')"
    echo $((0x$hex))
}

# sizeof probe: compiled for the target, sizes read back with nm -S.
probe="$B/sizeof_probe.c"
cat >"$probe" <<'PROBE'
#include "gear_app.h"
char gear_probe_model[sizeof(gear_model)];
char gear_probe_rk4[sizeof(gear_rk4)];
char gear_probe_total[sizeof(gear_model) + sizeof(gear_rk4)];
char gear_probe_discrete[sizeof(gear_discrete)];
char gear_probe_app[sizeof(gear_app)];
char gear_probe_tick[sizeof(gear_tick)];
PROBE
echo "== model RAM: sizeof(gear_model) + sizeof(gear_rk4), Cortex-M (target: float <= 256 B)"
for real in float double; do
    def=""; [ "$real" = float ] && def="-DGEAR_USE_FLOAT"
    # shellcheck disable=SC2086
    arm-none-eabi-gcc -mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 \
        -std=c99 -fno-common $def -I"$ROOT/include" -I"$FW/include" -I"$FW/app" -c "$probe" -o "$B/sizeof_probe_$real.o" || exit 1
    printf "   %-6s gear_model %4d + gear_rk4 %4d = %4d bytes\n" "$real" \
        "$(probe_size "$real" gear_probe_model)" "$(probe_size "$real" gear_probe_rk4)" \
        "$(probe_size "$real" gear_probe_total)"
    printf "   %-6s gear_discrete (exact stepper) %4d; gear_app (model + stepper union) %4d bytes\n" \
        "$real" "$(probe_size "$real" gear_probe_discrete)" "$(probe_size "$real" gear_probe_app)"
done

echo "== instructions (QEMU -icount shift=0, SysTick-timed, $STEPS steps)"
for v in m4f_float m4f_double m3_float m3_double m0p_float; do
    "$FW/run_qemu.sh" --icount "$B/gear_fw_$v.elf" bench "$STEPS" 2>/dev/null >"$B/bench_$v.txt"
    step="$(sed -n 's/^bench: instr_per_rk4_step=//p' "$B/bench_$v.txt")"
    tick="$(sed -n 's/^bench: instr_per_tick_1ms_rk4=//p' "$B/bench_$v.txt")"
    sub="$(sed -n 's/^bench: substeps_per_tick_rk4=//p' "$B/bench_$v.txt")"
    cal="$(sed -n 's/^bench: instr_per_systick_count=//p' "$B/bench_$v.txt")"
    ex="$(sed -n 's/^bench: instr_per_exact_tick=//p' "$B/bench_$v.txt")"
    exn="$(sed -n 's/^bench: instr_per_exact_tick_new_torque=//p' "$B/bench_$v.txt")"
    exi="$(sed -n 's/^bench: instr_exact_init=//p' "$B/bench_$v.txt")"
    printf "   %-10s RK4 step %9s | 1 ms tick: RK4 %11s (%s substeps), exact %7s (new torque %7s) | exact init %s | calib %s/count\n" \
        "$v" "${step:-?}" "${tick:-?}" "${sub:-?}" "${ex:-?}" "${exn:-?}" "${exi:-?}" "${cal:-?}"
done

core_text() { arm-none-eabi-size -t "$B/libgear_core_$1.a" | awk '$NF == "(TOTALS)" {print $1 + $2}'; }
verdict() { awk -v a="$1" -v b="$2" 'BEGIN {print (a + 0 <= b + 0) ? "ok" : "OVER"}'; }
ff="$(sed -n 's/^bench: instr_per_rk4_step=//p' "$B/bench_m4f_float.txt")"
fd="$(sed -n 's/^bench: instr_per_rk4_step=//p' "$B/bench_m4f_double.txt")"
fx="$(sed -n 's/^bench: instr_per_exact_tick=//p' "$B/bench_m4f_float.txt")"
ram="$(probe_size float gear_probe_total)"
fl="$(core_text m4f_float)"
# shellcheck disable=SC2046  # three numbers on purpose
set -- $(linked_core "$B/gear_fw_m4f_float.map")
fll=$(($1 + $2 + $3))
echo "== targets (benchmarks, not tests)"
echo "   M4F float  instr/step $ff <= 400:   $(verdict "$ff" 400)"
echo "   M4F double instr/step $fd <= 8000:  $(verdict "$fd" 8000)"
echo "   M4F float exact tick $fx <= 250:    $(verdict "$fx" 250)"
echo "   core flash (m4f_float, all objects) $fl B <= 4096: $(verdict "$fl" 4096)"
echo "   core flash (m4f_float, as linked) $fll B <= 4096: $(verdict "$fll" 4096)"
echo "   model RAM (float) $ram B <= 256:     $(verdict "$ram" 256)"

# --- issue 11's figures, one line each: figure: NAME = VALUE UNIT (target T) ---
for img in min_exact_m4f_float min_exact_m3_float min_exact_m0p_float \
    min_params_m4f_float min_params_m0p_float min_rk4_m4f_float min_rk4_table_m4f_float \
    min_rk4_m3_float min_rk4_table_m3_float min_rk4_m0p_float min_rk4_table_m0p_float; do
    "$FW/run_qemu.sh" --icount "$B/gear_fw_$img.elf" 2>/dev/null >"$B/bench_$img.txt"
done
get() { sed -n "s/^bench: $2=//p" "$B/bench_$1.txt"; }
# init from parameters: the table (the vibration block's exponential) at
# boot, instructions and stack (painted) from the image's bench run; the
# stack of each call of an exact-only app from min_exact (painted)
sz() { set -- $(linked_core "$B/gear_fw_$1.map"); echo $(($1 + $2 + $3)); }
figure() { printf "figure: %s = %s %s (target %s)\n" "$1" "${2:-?}" "$3" "$4"; }
echo "== figures (issue 11; benchmarks, never tests)"
figure m4f_float_exact_tick_held "$(get min_exact_m4f_float min_exact_tick_held)" instructions "<= 200"
figure m4f_float_exact_tick_new_torque "$(get min_exact_m4f_float min_exact_tick_new_torque)" instructions "<= 230"
figure m4f_float_exact_tick_worst "$(get m4f_float instr_exact_tick_far)" instructions "none (the far wrap: more than a revolution a tick)"
figure m4f_float_rk4_step "$ff" instructions "<= 380"
figure m4f_float_exact_app_core_flash "$(sz min_exact_m4f_float)" bytes "<= 1024"
figure m4f_float_rk4_linear_app_core_flash "$(sz min_rk4_m4f_float)" bytes "<= 4096"
figure m4f_float_rk4_linear_init_from_params "$(get min_rk4_m4f_float min_rk4_init)" instructions "none (gear_model_init's stability guard, soft double)"
figure m4f_float_rk4_linear_init_from_params_stack "$(get min_rk4_m4f_float stack_min_rk4_init)" bytes "none"
figure m4f_float_rk4_linear_tick_1ms "$(get min_rk4_m4f_float min_rk4_tick)" instructions "none (587 substeps)"
figure m4f_float_rk4_linear_stack_tick "$(get min_rk4_m4f_float stack_min_rk4_tick)" bytes "none"
figure m4f_float_rk4_table_app_core_flash "$(sz min_rk4_table_m4f_float)" bytes "<= 4096 (linear RK4 app from gearc_tick_rk4_table)"
figure m4f_float_rk4_table_init "$(get min_rk4_table_m4f_float min_rk4_table_init)" instructions "none (copies only)"
figure m4f_float_rk4_table_init_stack "$(get min_rk4_table_m4f_float stack_min_rk4_table_init)" bytes "none"
figure m4f_float_exact_app_static_ram "$(probe_size float gear_probe_tick)" bytes "<= 96"
figure m4f_float_exact_init_from_table "$(get min_exact_m4f_float min_exact_init)" instructions "none (pointers only)"
figure m4f_float_init_from_params "$(sed -n 's/^bench: instr_exact_init=//p' "$B/bench_m4f_float.txt")" instructions "<= 2000000"
figure m4f_float_init_from_params_stack "$(sed -n 's/^bench: stack_exact_init=//p' "$B/bench_m4f_float.txt")" bytes "<= 2048"
figure m4f_float_exact_read "$(get min_exact_m4f_float min_exact_read)" instructions "none"
for c in init_table set_inputs step read; do
    figure "m4f_float_stack_$c" "$(get min_exact_m4f_float "stack_$c")" bytes "none"
done
figure m0p_float_exact_tick_held "$(get min_exact_m0p_float min_exact_tick_held)" instructions "<= 12000"
figure m0p_float_exact_tick_new_torque "$(get min_exact_m0p_float min_exact_tick_new_torque)" instructions "none"
figure m0p_float_exact_init_from_table "$(get min_exact_m0p_float min_exact_init)" instructions "none (pointers only)"
figure m0p_float_rk4_step "$(sed -n 's/^bench: instr_per_rk4_step=//p' "$B/bench_m0p_float.txt")" instructions "none"
figure m0p_float_init_from_params "$(sed -n 's/^bench: instr_exact_init=//p' "$B/bench_m0p_float.txt")" instructions "none"
figure m0p_float_init_from_params_stack "$(sed -n 's/^bench: stack_exact_init=//p' "$B/bench_m0p_float.txt")" bytes "none"
figure m0p_float_exact_read "$(get min_exact_m0p_float min_exact_read)" instructions "none"
for c in init_table set_inputs step read; do
    figure "m0p_float_stack_$c" "$(get min_exact_m0p_float "stack_$c")" bytes "none"
done
figure m0p_float_exact_app_core_flash "$(sz min_exact_m0p_float)" bytes "none"
figure m3_float_exact_tick_held "$(get min_exact_m3_float min_exact_tick_held)" instructions "none (soft float on ARMv7-M)"
figure m4f_float_params_app_core_flash "$(sz min_params_m4f_float)" bytes "none"

# --- the README's firmware table (generated: between its markers) ---------
# bytes of the image's functions whose names match REGEX
hexsum() { # IMAGE REGEX
    arm-none-eabi-nm -S "$B/gear_fw_$1.elf" | awk -v re="$2" '$3 ~ /^[Tt]$/ && $4 ~ re {print $2}' |
    while read -r h; do echo $((0x$h)); done | awk '{s += $1} END {print s + 0}'; }
num() { awk -v v="$1" 'BEGIN {if (v == "") print "-"; else printf "%.0f", v}'; }
dif() { awk -v a="$1" -v b="$2" 'BEGIN {if (a == "" || b == "") print "-"; else printf "%.0f", a - b}'; }
col() { # TARGET (m4f_float, m3_float, m0p_float): the table's cells, a row a line
    t="$1"; e="min_exact_$t"; q="min_params_$t"
    held="$(get "$e" min_exact_tick_held)"; newt="$(get "$e" min_exact_tick_new_torque)"
    if [ -f "$B/bench_$q.txt" ]; then
        pi="$(num "$(get "$q" min_params_init)")"; ps="$(get "$q" stack_min_params_init)"
        pf="$(( $(sz "$q") - $(sz "$e") ))"
    else pi="-"; ps="-"; pf="-"; fi
    stp="$(get "$e" stack_step)"
    echo "$(num "$(get "$e" min_exact_init)")|$(get "$e" stack_init_table)|$(hexsum "$e" '^gear_tick_(init_table|fingerprint)')"
    echo "$pi|$ps|$pf"
    echo "$(num "$held")|$stp|$(hexsum "$e" '^(gear_tick_step|step_exact|gear_wrap_angle_far)')"
    echo "$(num "$(get "$t" instr_exact_tick_wrap)")|$stp|-"
    echo "$(num "$(get "$t" instr_exact_tick_far)")|-|-"
    echo "$(dif "$newt" "$held")|$(get "$e" stack_set_inputs)|$(hexsum "$e" '^(gear_tick_set_inputs|set_inputs_other)')"
    echo "$(num "$newt")|-|-"
    echo "$(num "$(get "$t" instr_exact_set_inputs_refused)")|-|-"
    echo "$(num "$(get "$e" min_exact_read)")|$(get "$e" stack_read)|$(hexsum "$e" '^gear_tick_read')"
    # RK4 (min/min_rk4.c from parameters, min/min_rk4_table.c from the table)
    r="min_rk4_$t"; rt="min_rk4_table_$t"
    echo "$(num "$(get "$rt" min_rk4_table_init)")|$(get "$rt" stack_min_rk4_table_init)|$(hexsum "$rt" '^gear_tick_init_rk4_table')"
    echo "$(num "$(get "$r" min_rk4_init)")|$(get "$r" stack_min_rk4_init)|$(( $(sz "$r") - $(sz "$rt") ))"
    echo "$(num "$(sed -n 's/^bench: instr_per_rk4_step=//p' "$B/bench_$t.txt")")|-|-"
    echo "$(num "$(get "$rt" min_rk4_table_tick)")|$(get "$rt" stack_min_rk4_table_tick)|$(hexsum "$rt" '^(gear_tick_step|step_linear(_only)?|gear_rk4_advance_linear|gear_state_finite|gear_wrap_angle_far)$')"
    echo "$(sz "$e")|$(probe_size float gear_probe_tick)|$(sz "$rt")"
}
table="$B/firmware_table.md"
{
    echo "<!-- generated by make firmware (firmware_port/size_report.sh): do not edit -->"
    echo "Measured under QEMU \`-icount\` (instructions; \`-O2\`, Table 1, 1 ms tick,"
    echo "exported table), stack painted below the stack pointer (bytes, interrupts"
    echo "masked), flash from the linked exact-only image \`min/min_exact.c\` (bytes of"
    echo "the call's functions; from parameters: \`min/min_params.c\`'s extra core);"
    echo "RK4 rows from the linear RK4 images \`min/min_rk4_table.c\` (the exported"
    echo "RK4 table) and \`min/min_rk4.c\` (from parameters: its extra core over the"
    echo "table app), the substep from the full image (\`gear_rk4_step\`, generic)."
    echo "Worst case: the slowest path measured (a tick that wraps the angle by more"
    echo "than a revolution); soft float's cost also depends on the operands."
    echo ""
    echo "| call | ISR | M4F float instr | stack | flash | M3 float instr | stack | flash | M0+ float instr | stack | flash |"
    echo "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|"
    col m4f_float >"$B/col_m4f.txt"; col m3_float >"$B/col_m3.txt"; col m0p_float >"$B/col_m0p.txt"
    i=0
    for label in "\`gear_tick_init_table\` (exported table)|no" \
        "\`gear_tick_table_compute\` + init (from parameters)|no" \
        "\`gear_tick_step\`, torque held|yes" \
        "\`gear_tick_step\`, a revolution wrapped|yes" \
        "\`gear_tick_step\`, worst: more than a revolution a tick (far wrap)|yes" \
        "\`gear_tick_set_inputs\` (new torque: its exact cost)|yes" \
        "new-torque tick (\`set_inputs\` + \`step\`)|yes" \
        "\`gear_tick_set_inputs\` refused (NaN)|yes" \
        "\`gear_tick_read\`|yes" \
        "RK4: \`gear_tick_init_rk4_table\` (exported RK4 table)|no" \
        "RK4: \`gear_model_init\` + \`gear_tick_init_rk4_linear\` (from parameters)|no" \
        "RK4: one substep (\`gear_rk4_step\`, Table 1 h = 0.1 ms / 59)|yes" \
        "RK4: \`gear_tick_step\`, 1 ms tick (587 linear substeps)|yes"; do
        i=$((i + 1))
        a="$(sed -n "${i}p" "$B/col_m4f.txt")"; b="$(sed -n "${i}p" "$B/col_m3.txt")"; c="$(sed -n "${i}p" "$B/col_m0p.txt")"
        echo "| ${label%|*} | ${label##*|} | $(echo "$a|$b|$c" | sed 's/|/ | /g') |"
    done
    a="$(sed -n 14p "$B/col_m4f.txt")"; b="$(sed -n 14p "$B/col_m3.txt")"; c="$(sed -n 14p "$B/col_m0p.txt")"
    echo ""
    echo "Core flash of the exact-only app: ${a%%|*} B (M4F), ${b%%|*} B (M3), ${c%%|*} B"
    echo "(M0+); with the table from parameters: $(sz min_params_m4f_float) B (M4F; plus"
    echo "libgcc's soft double and libm's ldexp). RAM: \`gear_tick\` $(echo "$a" | cut -d'|' -f2) B (the"
    echo "table is const, in flash). Core flash of a linear RK4 app from the exported"
    echo "RK4 table (\`gearc_tick_rk4_table\`: coefficients and substep checked on the"
    echo "host; \`min/min_rk4_table.c\`): ${a##*|} B (M4F), ${b##*|} B (M3), ${c##*|} B (M0+); from"
    echo "parameters (\`min/min_rk4.c\`: \`gear_model_init\`'s stability guard in software"
    echo "double): $(sz min_rk4_m4f_float) B (M4F). Both start the same ticks (the same state hash)."
    echo "ISR: \`set_inputs\`, \`step\` and \`read\` are bounded (no data-dependent loop)"
    echo "and may run in an interrupt handler; the init calls may not (the table"
    echo "from parameters takes $(num "$(get min_params_m4f_float min_params_init)") instructions on the M4F)."
    echo "Concurrency: calls on one \`gear_tick\` (and its RK4 work area and model)"
    echo "must not run concurrently or interrupt each other: call them from one"
    echo "context, or mask the tick's interrupt around the others; distinct objects"
    echo "are independent (no global state)."
} >"$table"
readme="$ROOT/README.md"
if grep -q '^<!-- firmware-table:begin -->$' "$readme"; then
    awk -v f="$table" '/^<!-- firmware-table:begin -->$/ {print; while ((getline l < f) > 0) print l; skip = 1; next}
        /^<!-- firmware-table:end -->$/ {skip = 0} !skip {print}' "$readme" >"$readme.tmp" &&
        mv "$readme.tmp" "$readme"
    echo "== README.md firmware table regenerated ($table)"
fi
