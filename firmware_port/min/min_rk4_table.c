/*
 * min_rk4_table.c - min_rk4.c started from the exported RK4 table
 * (MIN_RK4_TABLE): the smallest linear RK4 tick application, no math at
 * boot. See min_rk4.c.
 */
#define MIN_RK4_TABLE 1
#include "min_rk4.c"
