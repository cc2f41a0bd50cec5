#import lib/common
#import kernel
// The smoothing kernels of the neighbour passes (src/sim/smoothing.rs holds their f64 twins),
// chosen by KERNEL (composed in front): 0, Müller et al. 2003, the paper's: W_poly6 (eq. 9) for
// the density and the spiky kernel's gradient (eq. 10, with Müller's 1/h^6 normalisation) for
// the pressure and the other pair forces; 1, Wendland C2 for the density and every gradient.
// Coefficients in params: density_kernel_coef, gradient_kernel_coef (the force gradient's, with
// `[particles] gradient = "lattice"` times the lattice factor, src/sim/calibration.rs).

// W of the density kernel, from a squared distance.
fn kernel_w(r2: f32) -> f32 {
    if (r2 >= params.h2) {
        return 0.0;
    }
    if (KERNEL == 1u) {
        let q = sqrt(r2) / params.h;
        let d = 1.0 - q;
        return params.density_kernel_coef * d * d * d * d * (1.0 + 4.0 * q);
    }
    let d = params.h2 - r2;
    return params.density_kernel_coef * d * d * d;
}

// |grad W| of the force kernel at 0 < r < h, along the unit vector from j to i: the pressure
// pushes i away from j.
fn kernel_gradient(r: f32) -> f32 {
    if (KERNEL == 1u) {
        let d = 1.0 - r / params.h;
        return params.gradient_kernel_coef * r * d * d * d;
    }
    let d = params.h - r;
    return params.gradient_kernel_coef * d * d;
}

// -grad_i W(x_i - x_j) of the density kernel is this times (x_i - x_j), for r^2 < h^2.
fn density_kernel_slope(r2: f32) -> f32 {
    return scaled_density_kernel_slope(1.0, r2);
}

// scale times density_kernel_slope, multiplied in the order the paper's kernel always was
// (scale first), so its sums round as they did.
fn scaled_density_kernel_slope(scale: f32, r2: f32) -> f32 {
    if (KERNEL == 1u) {
        // The density kernel's own derivative (20 C / h^2 (1 - q)^3), not the force gradient,
        // which `[particles] gradient = "lattice"` rescales.
        let d = 1.0 - sqrt(r2) / params.h;
        return scale * 20.0 * params.density_kernel_coef / params.h2 * d * d * d;
    }
    let d = params.h2 - r2;
    return scale * 6.0 * params.density_kernel_coef * d * d;
}

// One neighbour's share of the gradient correction matrix (gradient_correction.wgsl),
// V grad_i W (x) (x_j - x_i) = V |W'(r)| / r  r r^T, for r = x_i - x_j inside the support.
fn correction_term(r: vec3<f32>, dist: f32, volume: f32) -> mat3x3<f32> {
    let w = volume * kernel_gradient(dist) / dist;
    return mat3x3<f32>(w * r.x * r, w * r.y * r, w * r.z * r);
}
