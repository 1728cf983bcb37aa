/*
 * gear_candump.c - see gear_candump.h.
 */
#include "gear_candump.h"

#include <errno.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gear_scd_proto.h"

size_t gear_candump_format(char *buf, size_t cap, uint64_t sec, uint32_t usec,
                           const char *iface, const gear_can_frame *f)
{
    size_t ni = strlen(iface);
    size_t need = GEAR_CANDUMP_LINE_MAX(ni);
    char *p = buf;
    unsigned i, dlc = f->dlc <= 8u ? f->dlc : 8u;
    if (cap < need) {
        return 0u;
    }
    *p++ = '(';
    p = gear_fmt_dec(p, sec, 10u);
    *p++ = '.';
    p = gear_fmt_dec(p, usec % 1000000u, 6u);
    *p++ = ')';
    *p++ = ' ';
    memcpy(p, iface, ni);
    p += ni;
    *p++ = ' ';
    if (f->flags & (GEAR_CAN_FLAG_EFF | GEAR_CAN_FLAG_ERR)) {
        uint32_t id = f->id & 0x1FFFFFFFu;
        if (f->flags & GEAR_CAN_FLAG_ERR) {
            id |= 0x20000000u; /* CAN_ERR_FLAG, as candump prints it */
        }
        p = gear_fmt_hex(p, id, 8u);
    } else {
        p = gear_fmt_hex(p, f->id & 0x7FFu, 3u);
    }
    *p++ = '#';
    if (f->flags & GEAR_CAN_FLAG_RTR) {
        *p++ = 'R';
    } else {
        for (i = 0; i < dlc; ++i) {
            p = gear_fmt_hex(p, f->data[i], 2u);
        }
    }
    *p++ = '\n';
    *p = '\0';
    return (size_t)(p - buf);
}

static char *dup_str(const char *s)
{
    size_t n = strlen(s) + 1u;
    char *d = malloc(n);
    if (d != NULL)
        memcpy(d, s, n);
    return d;
}

int gear_candump_open(gear_candump_log *log, const char *path, char *err,
                      size_t errlen)
{
    int fd;
    size_t n = strlen(path);
    memset(log, 0, sizeof *log);
    log->path = dup_str(path);
    log->tmp_path = malloc(n + 16u);
    if (log->path == NULL || log->tmp_path == NULL) {
        snprintf(err, errlen, "--log %s: out of memory", path);
        free(log->path);
        free(log->tmp_path);
        memset(log, 0, sizeof *log);
        return -1;
    }
    memcpy(log->tmp_path, path, n);
    memcpy(log->tmp_path + n, ".tmp-XXXXXX", 12u);
    fd = mkstemp(log->tmp_path);
    if (fd < 0 || (log->fh = fdopen(fd, "w")) == NULL) {
        snprintf(err, errlen, "--log %s: cannot create %s: %s", path,
                 log->tmp_path, strerror(errno));
        if (fd >= 0) {
            close(fd);
            unlink(log->tmp_path);
        }
        free(log->path);
        free(log->tmp_path);
        memset(log, 0, sizeof *log);
        return -1;
    }
    {
        mode_t um = umask(0);
        umask(um);
        (void)fchmod(fd, (mode_t)(0666 & ~um)); /* mkstemp made it 0600 */
    }
    setvbuf(log->fh, NULL, _IOFBF, 1u << 16);
    return 0;
}

void gear_candump_write_at(gear_candump_log *log, uint64_t sec, uint32_t usec,
                           const char *iface, const gear_can_frame *f)
{
    char line[GEAR_CANDUMP_LINE_MAX(32u)];
    size_t n;
    if (log->fh == NULL || log->failed)
        return;
    n = gear_candump_format(line, sizeof line, sec, usec, iface, f);
    if (n == 0u)
        return; /* iface longer than 32: not produced by gearc */
    if (fwrite(line, 1u, n, log->fh) != n) {
        log->failed = 1;
        log->err_no = errno;
        return;
    }
    log->lines++;
}

void gear_candump_write(gear_candump_log *log, const char *iface,
                        const gear_can_frame *f)
{
    struct timespec ts;
    clock_gettime(CLOCK_REALTIME, &ts);
    gear_candump_write_at(log, (uint64_t)ts.tv_sec,
                          (uint32_t)(ts.tv_nsec / 1000), iface, f);
}

int gear_candump_close(gear_candump_log *log, char *err, size_t errlen)
{
    int rc = 0;
    if (log->fh == NULL)
        return 0;
    if (fflush(log->fh) != 0 && !log->failed) {
        log->failed = 1;
        log->err_no = errno;
    }
    if (!log->failed && fsync(fileno(log->fh)) != 0 && errno != EINVAL) {
        log->failed = 1;
        log->err_no = errno;
    }
    if (fclose(log->fh) != 0 && !log->failed) {
        log->failed = 1;
        log->err_no = errno;
    }
    log->fh = NULL;
    if (log->failed) {
        snprintf(err, errlen, "--log %s: write failed: %s (no log written)",
                 log->path, strerror(log->err_no));
        unlink(log->tmp_path);
        rc = -1;
    } else if (rename(log->tmp_path, log->path) != 0) {
        snprintf(err, errlen, "--log %s: cannot rename %s into place: %s",
                 log->path, log->tmp_path, strerror(errno));
        unlink(log->tmp_path);
        rc = -1;
    }
    free(log->path);
    free(log->tmp_path);
    log->path = log->tmp_path = NULL;
    return rc;
}
