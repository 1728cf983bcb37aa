/* fuzz_params.c - libFuzzer harness: the parameter-file reader and run
 * preparation on arbitrary bytes. Every input must either load or give a
 * FILE:LINE message; never crash, leak or hang. */
#include <stddef.h>
#include <stdint.h>
#include <string.h>

#include "gear_case.h"
#include "gear_run.h"

int LLVMFuzzerTestOneInput(const uint8_t *data, size_t size)
{
    gear_case c;
    gear_run r;
    char msg[GEAR_CASE_MSG];
    static const char *const set[] = {"t_end=0.001"};
    if (gear_case_load_buffer(&c, "fuzz.params", (const char *)data, size, set,
                              1, msg) == 0) {
        (void)gear_run_prepare(&r, &c, msg);
    } else if (strstr(msg, "fuzz.params:") == NULL &&
               strstr(msg, "--set:") == NULL) {
        __builtin_trap(); /* every error names FILE:LINE */
    }
    gear_case_free(&c);
    return 0;
}
