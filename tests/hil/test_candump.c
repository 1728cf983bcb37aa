/*
 * test_candump.c - the candump -L formatter and the log file writer.
 *
 * Expected lines follow can-utils' candump: "(%010llu.%06llu) IFACE ID#DATA",
 * standard IDs %03X, extended %08X, data %02X run together, remote ID#R.
 * The writer writes to a temporary name and renames on close; a failed
 * write (/dev/full) leaves nothing under the final name.
 */
#include <check.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "gear_candump.h"

static gear_can_frame mk(uint32_t id, uint8_t flags, uint8_t dlc)
{
    gear_can_frame f;
    uint8_t i;
    memset(&f, 0, sizeof f);
    f.id = id;
    f.flags = flags;
    f.dlc = dlc;
    for (i = 0; i < 8; ++i)
        f.data[i] = (uint8_t)(0x11u * i);
    return f;
}

START_TEST(test_format_lines)
{
    char buf[128];
    gear_can_frame f = mk(0x110, 0, 8);
    size_t n =
        gear_candump_format(buf, sizeof buf, 1700000000u, 42u, "vcan0", &f);
    ck_assert_str_eq(buf, "(1700000000.000042) vcan0 110#0011223344556677\n");
    ck_assert_uint_eq(n, strlen(buf));
    f = mk(0x5, 0, 0);
    gear_candump_format(buf, sizeof buf, 7u, 999999u, "can1", &f);
    ck_assert_str_eq(buf, "(0000000007.999999) can1 005#\n");
    f = mk(0x12345, GEAR_CAN_FLAG_EFF, 2);
    gear_candump_format(buf, sizeof buf, 1u, 0u, "vcan0", &f);
    ck_assert_str_eq(buf, "(0000000001.000000) vcan0 00012345#0011\n");
    f = mk(0x123, GEAR_CAN_FLAG_RTR, 0);
    gear_candump_format(buf, sizeof buf, 1u, 0u, "vcan0", &f);
    ck_assert_str_eq(buf, "(0000000001.000000) vcan0 123#R\n");
    f = mk(0x4, GEAR_CAN_FLAG_ERR, 8);
    gear_candump_format(buf, sizeof buf, 1u, 0u, "vcan0", &f);
    ck_assert_str_eq(buf,
                     "(0000000001.000000) vcan0 20000004#0011223344556677\n");
    ck_assert_uint_eq(gear_candump_format(buf, 20, 1u, 0u, "vcan0", &f), 0);
}
END_TEST

START_TEST(test_log_file_rename)
{
    char path[] = "/tmp/gear_candump_testXXXXXX";
    char final[64], err[256];
    gear_candump_log log;
    gear_can_frame f = mk(0x100, 0, 8);
    FILE *fh;
    char line[128];
    int fd = mkstemp(path);
    struct stat st;
    ck_assert_int_ge(fd, 0);
    close(fd);
    unlink(path);
    snprintf(final, sizeof final, "%s.log", path);
    ck_assert_int_eq(gear_candump_open(&log, final, err, sizeof err), 0);
    gear_candump_write_at(&log, 100u, 5u, "vcan0", &f);
    gear_candump_write(&log, "vcan0", &f);
    ck_assert_int_ne(access(final, F_OK), 0); /* not there before close */
    ck_assert_int_eq(gear_candump_close(&log, err, sizeof err), 0);
    ck_assert_uint_eq(log.lines, 2);
    ck_assert_int_eq(stat(final, &st), 0);
    ck_assert_int_ne(st.st_mode & 0044, 0); /* not mkstemp's 0600 (umask 022) */
    fh = fopen(final, "r");
    ck_assert_ptr_nonnull(fh);
    ck_assert_ptr_nonnull(fgets(line, sizeof line, fh));
    ck_assert_str_eq(line, "(0000000100.000005) vcan0 100#0011223344556677\n");
    ck_assert_ptr_nonnull(fgets(line, sizeof line, fh));
    ck_assert_int_eq(line[0], '(');
    ck_assert_int_eq(line[11], '.');
    fclose(fh);
    unlink(final);
}
END_TEST

START_TEST(test_log_open_errors)
{
    char err[256];
    gear_candump_log log;
    ck_assert_int_eq(
        gear_candump_open(&log, "/nonexistent-dir/x.log", err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "/nonexistent-dir/x.log"));
}
END_TEST

START_TEST(test_log_write_failure)
{
    /* a full disk: swap the stream for /dev/full; close must fail, remove
     * the temporary file and leave no final file */
    char path[] = "/tmp/gear_candump_fullXXXXXX";
    char final[64], err[256], tmp[128];
    gear_candump_log log;
    gear_can_frame f = mk(0x100, 0, 8);
    int fd = mkstemp(path), i;
    FILE *full = fopen("/dev/full", "w");
    if (full == NULL)
        return; /* no /dev/full here */
    close(fd);
    unlink(path);
    snprintf(final, sizeof final, "%s.log", path);
    ck_assert_int_eq(gear_candump_open(&log, final, err, sizeof err), 0);
    snprintf(tmp, sizeof tmp, "%s", log.tmp_path);
    fclose(log.fh);
    log.fh = full;
    for (i = 0; i < 5000; ++i)
        gear_candump_write(&log, "vcan0", &f);
    ck_assert_int_eq(gear_candump_close(&log, err, sizeof err), -1);
    ck_assert_ptr_nonnull(strstr(err, "write failed"));
    ck_assert_int_ne(access(final, F_OK), 0);
    ck_assert_int_ne(access(tmp, F_OK), 0);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("hil_candump");
    TCase *tc = tcase_create("candump");
    SRunner *sr;
    int failed;
    tcase_add_test(tc, test_format_lines);
    tcase_add_test(tc, test_log_file_rename);
    tcase_add_test(tc, test_log_open_errors);
    tcase_add_test(tc, test_log_write_failure);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
