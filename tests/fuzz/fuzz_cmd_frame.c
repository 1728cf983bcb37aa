/* fuzz_cmd_frame.c - libFuzzer harness: the command-frame decoder (ID, DLC,
 * CRC-8, alive counter, torque range) on arbitrary frame sequences. Input:
 * records of 1 byte flags/DLC, 2 bytes ID, 8 data bytes. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "gear_frames.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    gear_cmd_rx rx;
    gear_can_frame f;
    gear_cmd cmd;
    size_t off;
    gear_cmd_rx_init(&rx, 0x100u);
    for (off = 0; off + 11 <= size; off += 11) {
        memset(&f, 0, sizeof f);
        f.id = (uint32_t)(data[off + 1] | (data[off + 2] << 8)) & 0x7FFu;
        f.dlc = (uint8_t)(data[off] & 0x0Fu);
        memcpy(f.data, data + off + 3, 8);
        if (gear_cmd_decode(&rx, &f, &cmd) == GEAR_RX_OK) {
            if (!(cmd.tin_Nm == cmd.tin_Nm) || !(cmd.tout_Nm == cmd.tout_Nm)) {
                __builtin_trap(); /* an accepted torque is never NaN */
            }
        }
    }
    return 0;
}
