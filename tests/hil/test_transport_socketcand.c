/*
 * test_transport_socketcand.c - the socketcand server on loopback, driven
 * by a raw TCP client that speaks as python-can's does.
 *
 * Checks: the exact handshake replies; frames both ways in socketcand's
 * formats; a 10,000-frame burst arrives complete and in order (TCP flow
 * control, bounded queues); a second client is refused with an error; the
 * port in use is a clear open error; garbage, a stall mid-message and a
 * reader that never reads never block a call (each call bounded in time);
 * disconnect and reconnect start a new session.
 */
#include <arpa/inet.h>
#include <check.h>
#include <errno.h>
#include <netinet/in.h>
#include <poll.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/socket.h>
#include <time.h>
#include <unistd.h>

#include "gear_transport.h"

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

static unsigned port_of(const gear_transport *t)
{
    const char *c = strrchr(t->describe, ':');
    ck_assert_ptr_nonnull(c);
    return (unsigned)atoi(c + 1);
}

static int connect_to(unsigned port)
{
    struct sockaddr_in a;
    int fd = socket(AF_INET, SOCK_STREAM, 0);
    ck_assert_int_ge(fd, 0);
    memset(&a, 0, sizeof a);
    a.sin_family = AF_INET;
    a.sin_port = htons((uint16_t)port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    ck_assert_int_eq(connect(fd, (struct sockaddr *)&a, sizeof a), 0);
    return fd;
}

/* Drive the server for ms milliseconds; frames go to out (up to max). */
static int pump(gear_transport *t, int ms, gear_can_frame *out, int max,
                double *worst)
{
    double end = now_s() + 1e-3 * ms;
    int n = 0;
    gear_can_frame f;
    while (now_s() < end) {
        double t0 = now_s(), dt;
        int r = gear_transport_recv(t, &f);
        dt = now_s() - t0;
        if (worst != NULL && dt > *worst)
            *worst = dt;
        ck_assert_int_ge(r, 0);
        if (r == 1) {
            if (out != NULL && n < max)
                out[n] = f;
            ++n;
        } else {
            struct pollfd p[4];
            int np = gear_transport_pollfds(t, p, 4);
            (void)poll(p, (nfds_t)np, 1);
        }
    }
    return n;
}

/* Read what the server sent within ms (NUL-terminated, up to cap-1). */
static size_t client_read(int fd, char *buf, size_t cap, gear_transport *t,
                          int ms)
{
    size_t len = 0;
    double end = now_s() + 1e-3 * ms;
    while (now_s() < end && len + 1 < cap) {
        struct pollfd p = {fd, POLLIN, 0};
        (void)gear_transport_recv(t, &(gear_can_frame){0});
        if (poll(&p, 1, 1) == 1) {
            ssize_t n = recv(fd, buf + len, cap - 1 - len, 0);
            if (n <= 0)
                break;
            len += (size_t)n;
            if (buf[len - 1] == '>')
                break; /* a complete reply */
        }
    }
    buf[len] = '\0';
    return len;
}

static void client_send(int fd, const char *s)
{
    size_t n = strlen(s), off = 0;
    while (off < n) {
        ssize_t w = send(fd, s + off, n - off, 0);
        ck_assert_int_gt(w, 0);
        off += (size_t)w;
    }
}

static gear_transport *open_server(void)
{
    gear_transport *t = NULL;
    char err[256];
    ck_assert_msg(
        gear_transport_open(&t, "socketcand:127.0.0.1:0", err, sizeof err) == 0,
        "%s", err);
    ck_assert_str_eq(t->kind, "socketcand");
    ck_assert_ptr_nonnull(strstr(t->describe, "127.0.0.1:"));
    return t;
}

static int handshake(gear_transport *t)
{
    char buf[256];
    int fd = connect_to(port_of(t));
    client_read(fd, buf, sizeof buf, t, 100);
    ck_assert_str_eq(buf, "< hi >");
    client_send(fd, "< open vcan0 >");
    client_read(fd, buf, sizeof buf, t, 100);
    ck_assert_str_eq(buf, "< ok >");
    client_send(fd, "< rawmode >");
    client_read(fd, buf, sizeof buf, t, 100);
    ck_assert_str_eq(buf, "< ok >");
    ck_assert_str_eq(t->iface, "vcan0");
    ck_assert_int_eq(t->connected, 1);
    return fd;
}

START_TEST(test_handshake_and_frames)
{
    gear_transport *t = open_server();
    gear_can_frame got[4], f;
    char buf[512];
    int fd, n;
    uint32_t s0 = t->session;
    fd = handshake(t);
    ck_assert_uint_eq(t->session, s0 + 1);
    /* a frame right after < ok > is held (python-can reads < ok > alone) */
    memset(&f, 0, sizeof f);
    f.id = 0x110;
    f.dlc = 8;
    f.data[0] = 0xAB;
    ck_assert_int_eq(gear_transport_send(t, &f), 1);
    client_send(fd, "< send 100 8 4f 0 0 0 0 0 0 1 >< send 100 2 a b >");
    n = pump(t, 50, got, 4, NULL);
    ck_assert_int_eq(n, 2);
    ck_assert_uint_eq(got[0].id, 0x100);
    ck_assert_uint_eq(got[0].dlc, 8);
    ck_assert_uint_eq(got[0].data[0], 0x4F);
    ck_assert_uint_eq(got[0].data[7], 0x01);
    ck_assert_uint_eq(got[1].dlc, 2);
    ck_assert_uint_eq(got[1].data[1], 0x0B);
    /* now frames flow to the client */
    ck_assert_int_eq(gear_transport_send(t, &f), 0);
    ck_assert_int_eq(gear_transport_flush(t), 0);
    client_read(fd, buf, sizeof buf, t, 50);
    ck_assert_msg(strncmp(buf, "< frame 110 ", 12) == 0, "got %s", buf);
    ck_assert_ptr_nonnull(strstr(buf, " AB00000000000000 >"));
    ck_assert_uint_eq(t->stats.rx_frames, 2);
    ck_assert_uint_eq(t->stats.tx_frames, 1);
    close(fd);
    gear_transport_close(t);
}
END_TEST

START_TEST(test_grace_period_releases)
{
    gear_transport *t = open_server();
    gear_can_frame f;
    char buf[256];
    int fd = handshake(t);
    memset(&f, 0, sizeof f);
    f.id = 0x111;
    f.dlc = 8;
    pump(t, GEAR_SCD_TX_GRACE_MS + 20, NULL, 0, NULL);
    ck_assert_int_eq(gear_transport_send(t, &f),
                     0); /* free-running: after the grace */
    gear_transport_flush(t);
    client_read(fd, buf, sizeof buf, t, 50);
    ck_assert(strncmp(buf, "< frame 111 ", 12) == 0);
    close(fd);
    gear_transport_close(t);
}
END_TEST

START_TEST(test_burst_10000)
{
    gear_transport *t = open_server();
    static char big[10000 * 40];
    size_t len = 0, off = 0;
    int fd = handshake(t), i, got = 0, next = 0;
    double end;
    for (i = 0; i < 10000; ++i) {
        len += (size_t)sprintf(big + len, "< send 100 8 %x %x 0 0 0 0 0 0 >",
                               i & 0xFF, (i >> 8) & 0xFF);
    }
    /* write and read at once: the server must push back, not drop */
    {
        int fl = 1;
        (void)fl;
    }
    end = now_s() + 10.0;
    while ((off < len || got < 10000) && now_s() < end) {
        gear_can_frame f;
        if (off < len) {
            ssize_t w = send(fd, big + off, len - off, MSG_DONTWAIT);
            if (w > 0)
                off += (size_t)w;
        }
        while (gear_transport_recv(t, &f) == 1) {
            int v = f.data[0] | (f.data[1] << 8);
            ck_assert_int_eq(v, next);
            ++next;
            ++got;
        }
    }
    ck_assert_int_eq(got, 10000);
    ck_assert_uint_eq(t->stats.proto_errors, 0);
    close(fd);
    gear_transport_close(t);
}
END_TEST

START_TEST(test_second_client_refused)
{
    gear_transport *t = open_server();
    char buf[256];
    int fd = handshake(t);
    int fd2 = connect_to(port_of(t));
    size_t n = client_read(fd2, buf, sizeof buf, t, 100);
    ck_assert_msg(n > 0 && strncmp(buf, "< error ", 8) == 0, "got '%s'", buf);
    ck_assert_ptr_nonnull(strstr(buf, "one client"));
    ck_assert_uint_eq(t->stats.clients_refused, 1);
    /* and it is closed */
    ck_assert_int_eq(recv(fd2, buf, sizeof buf, 0), 0);
    close(fd2);
    /* the first client still works */
    client_send(fd, "< send 100 0 >");
    ck_assert_int_eq(pump(t, 30, NULL, 0, NULL), 1);
    close(fd);
    gear_transport_close(t);
}
END_TEST

START_TEST(test_port_in_use)
{
    gear_transport *t = open_server(), *t2 = NULL;
    char spec[64], err[256];
    snprintf(spec, sizeof spec, "socketcand:127.0.0.1:%u", port_of(t));
    ck_assert_int_eq(gear_transport_open(&t2, spec, err, sizeof err), -1);
    ck_assert_ptr_null(t2);
    ck_assert_msg(strstr(err, "already in use") != NULL, "%s", err);
    gear_transport_close(t);
    ck_assert_int_eq(
        gear_transport_open(&t2, "socketcand:127.0.0.1:x", err, sizeof err),
        -2);
    ck_assert_ptr_nonnull(strstr(err, "PORT"));
    ck_assert_int_eq(gear_transport_open(&t2, "bogus:1", err, sizeof err), -2);
    ck_assert_ptr_nonnull(strstr(err, "unknown transport"));
    ck_assert_int_eq(gear_transport_open(&t2,
                                         "socketcand:no.such.host.invalid:5",
                                         err, sizeof err),
                     -1);
}
END_TEST

START_TEST(test_garbage_stall_slow_reader)
{
    gear_transport *t = open_server();
    static char junk[20000];
    gear_can_frame f, got[2];
    double worst = 0.0, t0;
    int fd = handshake(t), i, dropped = 0;
    memset(junk, 'x', sizeof junk - 1);
    junk[sizeof junk - 1] = '\0';
    for (i = 0; i < 3; ++i)
        client_send(fd, junk);
    client_send(fd, "<<<<<<<<< send 100 0 >");
    /* stall in the middle of a message */
    client_send(fd, "< send 100 8 1 2 3");
    ck_assert_int_eq(pump(t, 200, got, 2, &worst), 1);
    ck_assert_uint_ge(t->stats.garbage_bytes, 59997);
    ck_assert_uint_ge(t->stats.proto_errors, 8);
    /* never blocking: a blocked call would hang here; allow for preemption */
    ck_assert_msg(worst < 0.05, "a recv call took %.3f ms", worst * 1e3);
    client_send(fd, " 4 5 6 7 8 >");
    ck_assert_int_eq(pump(t, 30, got, 2, NULL), 1);
    ck_assert_uint_eq(got[0].data[7], 8);
    /* a client that never reads: sends stay non-blocking, excess dropped */
    memset(&f, 0, sizeof f);
    f.id = 0x110;
    f.dlc = 8;
    t0 = now_s();
    for (i = 0; i < 200000; ++i) {
        double a = now_s();
        dropped += gear_transport_send(t, &f);
        if ((i & 7) == 7)
            gear_transport_flush(t);
        if (now_s() - a > worst)
            worst = now_s() - a;
    }
    ck_assert_msg(now_s() - t0 < 5.0, "200000 sends took %.2f s", now_s() - t0);
    ck_assert_int_gt(dropped, 0);
    ck_assert_uint_eq(t->stats.tx_dropped, (uint64_t)dropped);
    ck_assert_msg(worst < 0.05, "a call took %.3f ms", worst * 1e3);
    close(fd);
    gear_transport_close(t);
}
END_TEST

START_TEST(test_reconnect_new_session)
{
    gear_transport *t = open_server();
    gear_can_frame f;
    int fd = handshake(t);
    uint32_t s1 = t->session;
    close(fd);
    pump(t, 30, NULL, 0, NULL);
    ck_assert_uint_eq(t->stats.disconnects, 1);
    ck_assert_int_eq(t->connected, 0);
    memset(&f, 0, sizeof f);
    f.id = 0x110;
    ck_assert_int_eq(gear_transport_send(t, &f), 1); /* nobody there: dropped */
    fd = handshake(t);
    ck_assert_uint_eq(t->session, s1 + 1);
    ck_assert_uint_eq(t->stats.clients_accepted, 2);
    close(fd);
    gear_transport_close(t);
}
END_TEST

START_TEST(test_commands_before_raw)
{
    gear_transport *t = open_server();
    char buf[256];
    int fd = connect_to(port_of(t));
    client_read(fd, buf, sizeof buf, t, 100);
    ck_assert_str_eq(buf, "< hi >");
    client_send(fd, "< send 100 0 >");
    client_read(fd, buf, sizeof buf, t, 50);
    ck_assert_str_eq(buf, "< error not in raw mode >");
    client_send(fd, "< rawmode >");
    client_read(fd, buf, sizeof buf, t, 50);
    ck_assert_str_eq(buf, "< error open a bus first >");
    client_send(fd, "< echo >");
    client_read(fd, buf, sizeof buf, t, 50);
    ck_assert_str_eq(buf, "< echo >");
    ck_assert_int_eq(pump(t, 10, NULL, 0, NULL), 0);
    close(fd);
    gear_transport_close(t);
}
END_TEST

int main(void)
{
    Suite *s = suite_create("hil_socketcand_server");
    TCase *tc = tcase_create("server");
    SRunner *sr;
    int failed;
    tcase_set_timeout(tc, 30);
    tcase_add_test(tc, test_handshake_and_frames);
    tcase_add_test(tc, test_grace_period_releases);
    tcase_add_test(tc, test_burst_10000);
    tcase_add_test(tc, test_second_client_refused);
    tcase_add_test(tc, test_port_in_use);
    tcase_add_test(tc, test_garbage_stall_slow_reader);
    tcase_add_test(tc, test_reconnect_new_session);
    tcase_add_test(tc, test_commands_before_raw);
    suite_add_tcase(s, tc);
    sr = srunner_create(s);
    srunner_run_all(sr, CK_NORMAL);
    failed = srunner_ntests_failed(sr);
    srunner_free(sr);
    return failed == 0 ? EXIT_SUCCESS : EXIT_FAILURE;
}
