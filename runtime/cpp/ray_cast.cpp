// The first hit of every ray against segments and circles: `WorldGeometry.cast` of
// runtime/world_geometry.py, operation for operation, so that both give the same doubles.
// Built with -ffp-contract=off (no fused multiply-adds) and without -ffast-math: every
// operation rounds as numpy's does, a division by zero gives an infinity or NaN, and a
// comparison with NaN is false, as the numpy code relies on.
#include <cmath>
#include <cstdint>

namespace {

// numpy.maximum: NaN when either is NaN, else the larger (the first when equal).
inline double maximum(double a, double b) {
    if (std::isnan(a) || std::isnan(b)) return NAN;
    return a >= b ? a : b;
}

// numpy.fmin: the number when the other is NaN, else the smaller.
inline double fmin_like(double a, double b) {
    if (std::isnan(a)) return b;
    if (std::isnan(b)) return a;
    return a <= b ? a : b;
}

}  // namespace

extern "C" {

// Rays i: origin (origins[2i], origins[2i+1]), unit direction (directions[2i], ...).
// Segments j: start (start_x[j], start_y[j]), edge vector (edge_x[j], edge_y[j]), unit
// edge (unit_x[j], unit_y[j]). Circles k: centre (circle_x[k], circle_y[k]), radius
// circle_r[k], its square circle_r2[k]. Writes per ray the nearest hit `best` (inf: none)
// and the cosine of its incidence angle `incidence_cos` (1 where nothing is hit).
void ib2c_ray_cast(std::int64_t rays, const double* origins, const double* directions,
                   std::int64_t segments, const double* start_x, const double* start_y,
                   const double* edge_x, const double* edge_y, const double* unit_x,
                   const double* unit_y, std::int64_t circles, const double* circle_x,
                   const double* circle_y, const double* circle_r, const double* circle_r2,
                   double* best, double* incidence_cos) {
    for (std::int64_t i = 0; i < rays; ++i) {
        const double ox = origins[2 * i], oy = origins[2 * i + 1];
        const double dx = directions[2 * i], dy = directions[2 * i + 1];
        double nearest = INFINITY;
        double cosine = 1.0;
        if (segments > 0) {
            std::int64_t index = 0;
            for (std::int64_t j = 0; j < segments; ++j) {
                const double ax = start_x[j] - ox;
                const double ay = start_y[j] - oy;
                const double denominator = dx * edge_y[j] - dy * edge_x[j];
                const double t = (ax * edge_y[j] - ay * edge_x[j]) / denominator;
                const double u = (ax * dy - ay * dx) / denominator;
                if (!(t >= 0.0 && u >= 0.0 && u <= 1.0)) continue;
                // argmin over the valid ones, the first of equal ones (invalid ones are inf)
                if (t < nearest) {
                    nearest = t;
                    index = j;
                }
            }
            const double along = std::fabs(dx * unit_x[index] + dy * unit_y[index]);
            if (nearest < INFINITY) {
                cosine = std::sqrt(maximum(1.0 - along * along, 0.0));
            }
        }
        if (circles > 0) {
            double hit = INFINITY;
            std::int64_t index = 0;
            for (std::int64_t k = 0; k < circles; ++k) {
                const double cx = circle_x[k] - ox;
                const double cy = circle_y[k] - oy;
                const double b = cx * dx + cy * dy;
                const double c = (cx * cx + cy * cy) - circle_r2[k];
                const double disc = b * b - c;
                double t = b - std::sqrt(disc);
                if (c <= 0.0) t = 0.0;
                if (!(disc >= 0.0 && t >= 0.0)) t = INFINITY;
                if (t < hit) {
                    hit = t;
                    index = k;
                }
            }
            if (hit < nearest) {
                nearest = hit;
                const double px = (ox + hit * dx) - circle_x[index];
                const double py = (oy + hit * dy) - circle_y[index];
                cosine = fmin_like(std::fabs(px * dx + py * dy) / circle_r[index], 1.0);
            }
        }
        best[i] = nearest;
        incidence_cos[i] = cosine;
    }
}

}  // extern "C"
