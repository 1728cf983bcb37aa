/* fuzz_scd.c - libFuzzer harness: the socketcand protocol parser of the
 * server side, fed the input in the chunks a TCP stream could deliver. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "gear_scd_proto.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    char buf[GEAR_SCD_MAX_MSG * 2];
    size_t have = 0, off = 0;
    while (off < size || have > 0) {
        gear_scd_msg msg;
        size_t consumed = 0, take = size - off;
        gear_scd_kind kind;
        if (take > sizeof buf - have) {
            take = sizeof buf - have;
        }
        memcpy(buf + have, data + off, take);
        have += take;
        off += take;
        kind = gear_scd_parse(buf, have, &msg, &consumed);
        if (consumed > have || (kind != GEAR_SCD_NEED_MORE && consumed == 0)) {
            __builtin_trap(); /* the parser's contract */
        }
        if (kind == GEAR_SCD_NEED_MORE && consumed == 0 &&
            (off >= size || have == sizeof buf)) {
            break; /* nothing more will complete this message */
        }
        memmove(buf, buf + consumed, have - consumed);
        have -= consumed;
    }
    return 0;
}
