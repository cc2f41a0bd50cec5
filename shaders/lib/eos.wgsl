#import lib/common
// The equation of state, composed into density.wgsl and wall_pressure.wgsl.

// 0: Yan et al. 2009 (eq. 6), 1: ideal gas (eq. 5), 2: Tait, p = B((rho/rho0)^7 - 1);
// 3: DFSPH, no equation of state (its solves set the pressure).
override EOS: u32 = 0u;

fn pressure_of(density: f32) -> f32 {
    var p: f32;
    if (EOS == 1u) {
        p = params.stiffness * (density - params.rest_density);
    } else if (EOS == 2u) {
        let ratio = density / params.rest_density;
        let r2 = ratio * ratio;
        p = params.stiffness * (r2 * r2 * r2 * ratio - 1.0);
    } else {
        let ratio = density / params.rest_density;
        p = params.stiffness * (ratio * ratio * ratio - 1.0);
    }
    if (params.clamp_negative_pressure != 0u) {
        p = max(p, 0.0);
    }
    return p;
}

// The density at which the equation of state gives pressure p (pressure_of inverted); a
// tension beyond what the model can give is held at a tenth of its reach.
fn density_of(p: f32) -> f32 {
    let rho0 = params.rest_density;
    if (EOS == 1u) {
        return max(rho0 + p / params.stiffness, 0.1 * rho0);
    }
    let relative = max(1.0 + p / params.stiffness, 0.1);
    if (EOS == 2u) {
        return rho0 * pow(relative, 1.0 / 7.0);
    }
    return rho0 * pow(relative, 1.0 / 3.0);
}
