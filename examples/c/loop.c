/* Drives the heavecomp control loop from C through the generated header, on the MPC's own model
 * (the exact ZOH of thesis eq. 4.14 at 50 ms), tracking a 0.1 Hz, 2 rev sine with exact preview;
 * prints one line per step: k, model volts, valve volts, status. Built and run by `make test`,
 * which compares its output with the same loop in Rust (tests/test_ffi.py). */
#define _USE_MATH_DEFINES
#include <math.h>
#ifndef M_PI
#define M_PI 3.14159265358979323846
#endif
#include <stdio.h>
#include "heavecomp.h"

int main(void) {
    /* the library and this header must agree before any call */
    if (hc_abi_version() != HC_ABI_VERSION || hc_output_size() != sizeof(HcOutput)) {
        fprintf(stderr, "heavecomp ABI %u (HcOutput %zu bytes), header %d (%zu bytes)\n", hc_abi_version(),
                (size_t)hc_output_size(), HC_ABI_VERSION, sizeof(HcOutput));
        return 5;
    }
    char err[256];
    HcLoop *lp = hc_loop_new("{\"controller\": {\"kind\": \"mpc\"}}", err, sizeof err);
    if (!lp) {
        fprintf(stderr, "hc_loop_new: %s\n", err);
        return 1;
    }
    /* a bad configuration is refused with the field named */
    if (hc_loop_new("{\"controller\": {\"kind\": \"mpc\", \"nc\": 9}}", err, sizeof err) != NULL) return 2;
    fprintf(stderr, "refused as expected: %s\n", err);

    const double ts = 0.05, a = 23.78, k = 26.6167 / 23.78;
    const double e = exp(-a * ts), q = (1.0 - e) / a;
    double theta = 0.0, omega = 0.0, preview[64];
    size_t n = hc_loop_preview_len(lp);
    for (int step = 0; step < 200; step++) {
        for (size_t i = 0; i < n; i++) preview[i] = 2.0 * sin(2.0 * M_PI * 0.1 * (step + (double)i) * ts);
        HcOutput out;
        int status = hc_loop_step(lp, theta, preview, n, &out);
        printf("%d %.12e %.12e %d\n", step, out.model_v, out.valve_v, status);
        double u = out.model_v; /* the model plant, driven in model volts */
        double theta1 = theta + q * omega + k * (ts - q) * u;
        omega = e * omega + k * (1.0 - e) * u;
        theta = theta1;
    }
    HcOutput out;
    if (hc_loop_step(NULL, 0.0, preview, n, &out) != HC_STATUS_NULL) return 3;
    if (hc_loop_step(lp, NAN, preview, n, &out) != 2 || out.valve_v != 6.0) return 4;
    /* an implausible position is refused before it moves the valve */
    if (hc_loop_step(lp, 1e300, preview, n, &out) != HC_STATUS_INVALID_INPUT || out.valve_v != 6.0) return 6;
    hc_loop_free(lp);
    return 0;
}
