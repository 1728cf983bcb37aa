/*
 * semihost.c - ARM semihosting by hand: operation in r0, argument (block
 * pointer) in r1, "bkpt 0xAB" on M-profile, result in r0. Works under QEMU
 * (-semihosting-config enable=on,target=native) and a debugger; on a board
 * without one, bkpt faults.
 */
#include "mps2.h"

#define SYS_WRITEC 0x03u
#define SYS_WRITE0 0x04u
#define SYS_GET_CMDLINE 0x15u
#define SYS_EXIT 0x18u
#define SYS_EXIT_EXTENDED 0x20u
#define ADP_STOPPED_APPLICATION_EXIT 0x20026u

static uint32_t mps2_sh_call(uint32_t op, const void *arg)
{
    register uint32_t r0 __asm__("r0") = op;
    register const void *r1 __asm__("r1") = arg;
    __asm__ volatile("bkpt 0xAB" : "+r"(r0) : "r"(r1) : "memory");
    return r0;
}

void mps2_sh_write0(const char *s)
{
    (void)mps2_sh_call(SYS_WRITE0, s);
}

void mps2_sh_writec(char c)
{
    (void)mps2_sh_call(SYS_WRITEC, &c);
}

int mps2_sh_cmdline(char *buf, uint32_t len)
{
    uint32_t block[2];
    block[0] = (uint32_t)(uintptr_t)buf;
    block[1] = len;
    if (len == 0u) {
        return -1;
    }
    buf[0] = '\0';
    return mps2_sh_call(SYS_GET_CMDLINE, block) == 0u ? 0 : -1;
}

void mps2_sh_exit(int code)
{
    uint32_t block[2];
    block[0] = ADP_STOPPED_APPLICATION_EXIT;
    block[1] = (uint32_t)code;
    (void)mps2_sh_call(SYS_EXIT_EXTENDED, block);
    /* A debugger without SYS_EXIT_EXTENDED: plain SYS_EXIT (0 or 1). */
    (void)mps2_sh_call(SYS_EXIT,
                       code == 0 ? (const void *)ADP_STOPPED_APPLICATION_EXIT
                                 : (const void *)0x20023u);
    for (;;) {
        __asm__ volatile("wfi");
    }
}
