/* Douglas-Peucker simplification of one chain (docs/algorithms.md 2.7), with an
 * explicit stack (no recursion) and exact endpoints. */
#include <math.h>
#include <string.h>

#include "analysis/edges_impl.h"

/* Squared distance from point i to the segment lo-hi (to the point lo when
 * the chord is degenerate, as in a loop through one node). */
static double dist2(const int32_t *xy, uint32_t lo, uint32_t hi, uint32_t i)
{
    double ax = xy[2 * lo], ay = xy[2 * lo + 1];
    double bx = xy[2 * hi], by = xy[2 * hi + 1];
    double px = xy[2 * i], py = xy[2 * i + 1];
    double dx = bx - ax, dy = by - ay, len2 = dx * dx + dy * dy, t, ex, ey;
    if (len2 == 0.0)
        return (px - ax) * (px - ax) + (py - ay) * (py - ay);
    t = ((px - ax) * dx + (py - ay) * dy) / len2;
    t = t < 0.0 ? 0.0 : t > 1.0 ? 1.0 : t;
    ex = ax + t * dx - px;
    ey = ay + t * dy - py;
    return ex * ex + ey * ey;
}

uint32_t erdp_farthest_from_chord(const int32_t *xy, uint32_t lo, uint32_t hi)
{
    uint32_t best = lo, i;
    double bd = -1.0;
    for (i = lo + 1; i < hi; i++) {
        double d = dist2(xy, lo, hi, i);
        if (d > bd) { /* strict: ties go to the first point */
            bd = d;
            best = i;
        }
    }
    return best;
}

void erdp_douglas_peucker(const int32_t *xy, uint32_t n, double eps,
                          uint8_t *keep, uint32_t *stack)
{
    double eps2 = eps * eps;
    size_t top = 0;
    memset(keep, 0, n);
    if (n == 0)
        return;
    keep[0] = 1;
    keep[n - 1] = 1;
    if (n < 3)
        return;
    if (xy[0] == xy[2 * (n - 1)] && xy[1] == xy[2 * (n - 1) + 1]) {
        /* Closed: split at the point farthest from the first one. */
        uint32_t m = 1, i;
        double bd = -1.0;
        for (i = 1; i + 1 < n; i++) {
            double d = dist2(xy, 0, 0, i);
            if (d > bd) {
                bd = d;
                m = i;
            }
        }
        keep[m] = 1;
        stack[top++] = 0;
        stack[top++] = m;
        stack[top++] = m;
        stack[top++] = n - 1;
    } else {
        stack[top++] = 0;
        stack[top++] = n - 1;
    }
    while (top > 0) {
        uint32_t hi = stack[--top], lo = stack[--top], m;
        if (hi - lo < 2)
            continue;
        m = erdp_farthest_from_chord(xy, lo, hi);
        if (dist2(xy, lo, hi, m) <= eps2)
            continue;
        keep[m] = 1;
        /* Each pop pushes two intervals that partition it: the stack never
         * holds more than 2*n entries. */
        stack[top++] = lo;
        stack[top++] = m;
        stack[top++] = m;
        stack[top++] = hi;
    }
}
