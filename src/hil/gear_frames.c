/*
 * gear_frames.c - see gear_frames.h. C99 + <math.h>, no stdio, no malloc.
 */
#include "gear_frames.h"

#include <math.h>
#include <string.h>

/* ---------------------------------------------------------- byte access */

static uint32_t get_u32(const uint8_t *p)
{
    return (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16) |
           ((uint32_t)p[3] << 24);
}

static void put_u32(uint8_t *p, uint32_t v)
{
    p[0] = (uint8_t)(v & 0xFFu);
    p[1] = (uint8_t)((v >> 8) & 0xFFu);
    p[2] = (uint8_t)((v >> 16) & 0xFFu);
    p[3] = (uint8_t)((v >> 24) & 0xFFu);
}

static int32_t get_s24(const uint8_t *p)
{
    uint32_t u =
        (uint32_t)p[0] | ((uint32_t)p[1] << 8) | ((uint32_t)p[2] << 16);
    /* sign-extend without relying on implementation-defined shifts */
    if ((u & 0x800000u) != 0u) {
        return (int32_t)((int32_t)(u & 0x7FFFFFu) - (int32_t)0x800000);
    }
    return (int32_t)u;
}

static void put_s24(uint8_t *p, int32_t v)
{
    uint32_t u = (uint32_t)v & 0xFFFFFFu; /* two's complement, mod 2^24 */
    p[0] = (uint8_t)(u & 0xFFu);
    p[1] = (uint8_t)((u >> 8) & 0xFFu);
    p[2] = (uint8_t)((u >> 16) & 0xFFu);
}

static int32_t u32_to_s32(uint32_t u)
{
    if (u <= 0x7FFFFFFFu) {
        return (int32_t)u;
    }
    return (int32_t)(u - 0x80000000u) - (int32_t)0x7FFFFFFF - 1;
}

/* --------------------------------------------------------------- CRC-8 */

uint8_t gear_crc8_j1850_update(uint8_t reg, const uint8_t *data, size_t len)
{
    size_t i;
    unsigned crc = reg;
    for (i = 0; i < len; ++i) {
        int b;
        crc ^= data[i];
        for (b = 0; b < 8; ++b) {
            crc = (crc & 0x80u) ? ((crc << 1) ^ 0x1Du) : (crc << 1);
            crc &= 0xFFu;
        }
    }
    return (uint8_t)crc;
}

uint8_t gear_crc8_j1850(const uint8_t *data, size_t len)
{
    return (uint8_t)(gear_crc8_j1850_update(0xFFu, data, len) ^ 0xFFu);
}

uint8_t gear_cmd_crc(const uint8_t data[8])
{
    static const uint8_t data_id[2] = {
        (uint8_t)(GEAR_CMD_DATA_ID & 0xFFu),
        (uint8_t)((GEAR_CMD_DATA_ID >> 8) & 0xFFu)};
    uint8_t reg = gear_crc8_j1850_update(0xFFu, data_id, 2u);
    reg = gear_crc8_j1850_update(reg, data + 1, 7u);
    return (uint8_t)(reg ^ 0xFFu);
}

/* ------------------------------------------------------------- GearCmd */

int32_t gear_torque_to_raw(double torque_Nm)
{
    double r;
    if (isnan(torque_Nm)) {
        return (int32_t)GEAR_TORQUE_RAW_NAN;
    }
    if (isinf(torque_Nm)) {
        return torque_Nm > 0.0 ? (int32_t)GEAR_TORQUE_RAW_POSINF
                               : (int32_t)GEAR_TORQUE_RAW_NEGINF;
    }
    r = rint(torque_Nm / GEAR_TORQUE_SCALE);
    if (r > (double)GEAR_TORQUE_RAW_SAT) {
        return (int32_t)GEAR_TORQUE_RAW_SAT;
    }
    if (r < -(double)GEAR_TORQUE_RAW_SAT) {
        return -(int32_t)GEAR_TORQUE_RAW_SAT;
    }
    return (int32_t)r;
}

double gear_torque_from_raw(int32_t raw)
{
    if (raw == (int32_t)GEAR_TORQUE_RAW_NAN) {
        return (double)NAN;
    }
    if (raw == (int32_t)GEAR_TORQUE_RAW_POSINF) {
        return (double)INFINITY;
    }
    if (raw == (int32_t)GEAR_TORQUE_RAW_NEGINF) {
        return -(double)INFINITY;
    }
    return (double)raw * GEAR_TORQUE_SCALE;
}

void gear_cmd_pack(const gear_cmd *cmd, uint8_t data[8])
{
    data[1] = (uint8_t)((cmd->counter & 0x0Fu) |
                        (unsigned)((cmd->reserved & 0x0Fu) << 4));
    put_s24(data + 2, gear_torque_to_raw(cmd->tin_Nm));
    put_s24(data + 5, gear_torque_to_raw(cmd->tout_Nm));
    data[0] = gear_cmd_crc(data);
}

void gear_cmd_unpack(const uint8_t data[8], gear_cmd *cmd, uint8_t *crc)
{
    cmd->counter = (uint8_t)(data[1] & 0x0Fu);
    cmd->reserved = (uint8_t)((data[1] >> 4) & 0x0Fu);
    cmd->tin_Nm = gear_torque_from_raw(get_s24(data + 2));
    cmd->tout_Nm = gear_torque_from_raw(get_s24(data + 5));
    if (crc != NULL) {
        *crc = data[0];
    }
}

const char *gear_rx_status_name(int status)
{
    switch (status) {
    case GEAR_RX_OK: return "ok";
    case GEAR_RX_UNKNOWN_ID: return "unknown_id";
    case GEAR_RX_BAD_DLC: return "bad_dlc";
    case GEAR_RX_BAD_CRC: return "bad_crc";
    case GEAR_RX_REPEATED: return "repeated_counter";
    case GEAR_RX_SKIPPED: return "skipped_counter";
    case GEAR_RX_NONFINITE: return "nonfinite";
    case GEAR_RX_RANGE: return "out_of_range";
    default: return "unknown_status";
    }
}

void gear_cmd_rx_init(gear_cmd_rx *self, uint32_t base_id)
{
    self->base_id = base_id;
    self->last_counter = 0u;
    self->synced = 0u;
}

void gear_cmd_rx_resync(gear_cmd_rx *self)
{
    self->synced = 0u;
}

uint8_t gear_counter_delta(uint8_t from, uint8_t to)
{
    return (uint8_t)(((unsigned)to - (unsigned)from) & 0x0Fu);
}

gear_rx_status gear_counter_check(gear_cmd_rx *self, uint8_t counter)
{
    uint8_t c = (uint8_t)(counter & 0x0Fu);
    uint8_t delta;
    if (!self->synced) {
        self->synced = 1u;
        self->last_counter = c;
        return GEAR_RX_OK;
    }
    delta = gear_counter_delta(self->last_counter, c);
    if (delta == 0u) {
        return GEAR_RX_REPEATED;
    }
    self->last_counter = c;
    return delta == 1u ? GEAR_RX_OK : GEAR_RX_SKIPPED;
}

static int raw_is_sentinel(int32_t raw)
{
    return raw == (int32_t)GEAR_TORQUE_RAW_NAN ||
           raw == (int32_t)GEAR_TORQUE_RAW_POSINF ||
           raw == (int32_t)GEAR_TORQUE_RAW_NEGINF;
}

static int raw_in_range(int32_t raw)
{
    return raw >= -(int32_t)GEAR_TORQUE_RAW_MAX &&
           raw <= (int32_t)GEAR_TORQUE_RAW_MAX;
}

gear_rx_status gear_cmd_decode(gear_cmd_rx *self, const gear_can_frame *f,
                               gear_cmd *out)
{
    gear_rx_status st;
    int32_t tin, tout;
    if ((f->flags &
         (GEAR_CAN_FLAG_EFF | GEAR_CAN_FLAG_RTR | GEAR_CAN_FLAG_ERR)) != 0u ||
        f->id != self->base_id + (uint32_t)GEAR_OFS_CMD) {
        return GEAR_RX_UNKNOWN_ID;
    }
    if (f->dlc != GEAR_CAN_DLC) {
        return GEAR_RX_BAD_DLC;
    }
    if (gear_cmd_crc(f->data) != f->data[0]) {
        return GEAR_RX_BAD_CRC;
    }
    st = gear_counter_check(self, (uint8_t)(f->data[1] & 0x0Fu));
    if (st != GEAR_RX_OK) {
        return st;
    }
    tin = get_s24(f->data + 2);
    tout = get_s24(f->data + 5);
    if (raw_is_sentinel(tin) || raw_is_sentinel(tout)) {
        return GEAR_RX_NONFINITE;
    }
    if (!raw_in_range(tin) || !raw_in_range(tout)) {
        return GEAR_RX_RANGE;
    }
    if (out != NULL) {
        gear_cmd_unpack(f->data, out, NULL);
    }
    return GEAR_RX_OK;
}

/* ---------------------------------------------------------- GearStatus */

void gear_status_pack(const gear_status_msg *m, uint8_t data[8])
{
    put_u32(data, m->tick);
    data[4] = (uint8_t)((m->echo_counter & 0x0Fu) |
                        (unsigned)((m->cmd_seen ? 1u : 0u) << 4));
    data[5] = (uint8_t)(m->flags & GEAR_STATUS_FLAGS_MASK);
    data[6] = m->bad_frames;
    data[7] = m->overruns;
}

void gear_status_unpack(const uint8_t data[8], gear_status_msg *m)
{
    m->tick = get_u32(data);
    m->echo_counter = (uint8_t)(data[4] & 0x0Fu);
    m->cmd_seen = (uint8_t)((data[4] >> 4) & 0x01u);
    m->flags = (uint8_t)(data[5] & GEAR_STATUS_FLAGS_MASK);
    m->bad_frames = data[6];
    m->overruns = data[7];
}

/* ----------------------------------------------------------- GearAngle */

static int32_t rev_add(int32_t rev, double k)
{
    double r = (double)rev + k;
    if (r > 2147483647.0) {
        return (int32_t)2147483647;
    }
    if (r < -2147483648.0) {
        return (int32_t)(-2147483647 - 1);
    }
    return (int32_t)r;
}

void gear_angle_split_rev(int32_t rev, double frac_rad, gear_angle_msg *out)
{
    double k, a, r;
    if (!isfinite(frac_rad)) {
        out->rev = 0;
        out->angle_raw = 0u;
        return;
    }
    k = floor(frac_rad / GEAR_TWO_PI);
    a = frac_rad - k * GEAR_TWO_PI;
    if (a < 0.0) { /* rounding at a revolution boundary */
        a += GEAR_TWO_PI;
        k -= 1.0;
    }
    r = rint(a / GEAR_ANGLE_SCALE);
    if (r >= 4294967296.0) {
        r -= 4294967296.0;
        k += 1.0;
    }
    if (r < 0.0) {
        r = 0.0;
    }
    out->rev = rev_add(rev, k);
    out->angle_raw = (uint32_t)r;
}

void gear_angle_split(double theta_rad, gear_angle_msg *out)
{
    gear_angle_split_rev(0, theta_rad, out);
}

void gear_angle_from_signals(double angle_rad, int32_t rev, gear_angle_msg *out)
{
    double r = rint(angle_rad / GEAR_ANGLE_SCALE);
    if (!(r >= 0.0)) { /* also NaN */
        r = 0.0;
    }
    if (r > 4294967295.0) {
        r = 4294967295.0;
    }
    out->angle_raw = (uint32_t)r;
    out->rev = rev;
}

double gear_angle_within(const gear_angle_msg *m)
{
    return (double)m->angle_raw * GEAR_ANGLE_SCALE;
}

double gear_angle_join(const gear_angle_msg *m)
{
    return (double)m->rev * GEAR_TWO_PI +
           (double)m->angle_raw * GEAR_ANGLE_SCALE;
}

void gear_angle_pack(const gear_angle_msg *m, uint8_t data[8])
{
    put_u32(data, m->angle_raw);
    put_u32(data + 4, (uint32_t)m->rev);
}

void gear_angle_unpack(const uint8_t data[8], gear_angle_msg *m)
{
    m->angle_raw = get_u32(data);
    m->rev = u32_to_s32(get_u32(data + 4));
}

/* --------------------------------------------- GearRate*, GearMesh */

static uint32_t f32_bits(double x)
{
    float f = (float)x;
    uint32_t u;
    memcpy(&u, &f, sizeof u);
    return u;
}

static float bits_f32(uint32_t u)
{
    float f;
    memcpy(&f, &u, sizeof f);
    return f;
}

void gear_f32x2_pack(double a, double b, uint8_t data[8])
{
    put_u32(data, f32_bits(a));
    put_u32(data + 4, f32_bits(b));
}

void gear_f32x2_unpack(const uint8_t data[8], float *a, float *b)
{
    *a = bits_f32(get_u32(data));
    *b = bits_f32(get_u32(data + 4));
}

/* ------------------------------------------------ one tick's state */

static void frame_init(gear_can_frame *f, uint32_t id)
{
    f->id = id;
    f->flags = 0u;
    f->dlc = (uint8_t)GEAR_CAN_DLC;
}

void gear_state_frames_pack(const gear_state_msg *m, uint32_t base_id,
                            gear_can_frame out[GEAR_STATE_FRAME_COUNT])
{
    int k;
    frame_init(&out[0], base_id + (uint32_t)GEAR_OFS_STATUS);
    gear_status_pack(&m->status, out[0].data);
    for (k = 0; k < 4; ++k) {
        frame_init(&out[1 + k],
                   base_id + (uint32_t)GEAR_OFS_ANGLE1 + (uint32_t)k);
        gear_angle_pack(&m->angle[k], out[1 + k].data);
    }
    frame_init(&out[5], base_id + (uint32_t)GEAR_OFS_RATE12);
    gear_f32x2_pack(m->omega_rad_s[0], m->omega_rad_s[1], out[5].data);
    frame_init(&out[6], base_id + (uint32_t)GEAR_OFS_RATE34);
    gear_f32x2_pack(m->omega_rad_s[2], m->omega_rad_s[3], out[6].data);
    frame_init(&out[7], base_id + (uint32_t)GEAR_OFS_MESH);
    gear_f32x2_pack(m->deflection_m, m->force_N, out[7].data);
}

int gear_state_frame_unpack(const gear_can_frame *f, uint32_t base_id,
                            gear_state_msg *m)
{
    uint32_t ofs;
    float a, b;
    if ((f->flags &
         (GEAR_CAN_FLAG_EFF | GEAR_CAN_FLAG_RTR | GEAR_CAN_FLAG_ERR)) != 0u ||
        f->dlc != GEAR_CAN_DLC || f->id < base_id) {
        return -1;
    }
    ofs = f->id - base_id;
    switch (ofs) {
    case GEAR_OFS_STATUS: gear_status_unpack(f->data, &m->status); break;
    case GEAR_OFS_ANGLE1:
    case GEAR_OFS_ANGLE2:
    case GEAR_OFS_ANGLE3:
    case GEAR_OFS_ANGLE4:
        gear_angle_unpack(f->data, &m->angle[ofs - (uint32_t)GEAR_OFS_ANGLE1]);
        break;
    case GEAR_OFS_RATE12:
        gear_f32x2_unpack(f->data, &a, &b);
        m->omega_rad_s[0] = (double)a;
        m->omega_rad_s[1] = (double)b;
        break;
    case GEAR_OFS_RATE34:
        gear_f32x2_unpack(f->data, &a, &b);
        m->omega_rad_s[2] = (double)a;
        m->omega_rad_s[3] = (double)b;
        break;
    case GEAR_OFS_MESH:
        gear_f32x2_unpack(f->data, &a, &b);
        m->deflection_m = (double)a;
        m->force_N = (double)b;
        break;
    default: return -1;
    }
    return (int)ofs;
}
