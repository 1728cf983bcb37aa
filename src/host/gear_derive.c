/* gear_derive.c - the seed paper's equations (5)-(10), see gear_derive.h. */
#include "gear_derive.h"

#include <math.h>

#define GEAR_PI 3.14159265358979323846

double gear_derive_inertia(double rho, double l, double r)
{
    return GEAR_PI * l * rho * pow(r, 4.0) / 2.0;
}

double gear_derive_shear_modulus(double E, double nu)
{
    return E / (2.0 * (1.0 + nu));
}

double gear_derive_shaft_stiffness(double G, double r, double L)
{
    return GEAR_PI * G * pow(r, 4.0) / (2.0 * L);
}

double gear_derive_hertz_stiffness(double E, double nu, double l)
{
    return GEAR_PI * E * l / (4.0 * (1.0 - nu));
}

double gear_derive_series(const double *k, size_t n)
{
    double compliance = 0.0;
    size_t i;
    for (i = 0; i < n; ++i) {
        compliance += 1.0 / k[i];
    }
    return 1.0 / compliance;
}

double gear_derive_mesh_damping(double c, double kmb, double rp, double rg,
                                double Ip, double Ig)
{
    return c * sqrt(kmb / (rp * rp / Ip + rg * rg / Ig));
}
