//! The smoothing kernels in f64 (shaders/lib/kernels.wgsl holds their f32 twins): the density
//! kernel W and the magnitude of the gradient the forces use, for each `SmoothingKernel`.

use std::f64::consts::PI;

pub use crate::scene::SmoothingKernel;

/// The paper's kernel normalisations (Müller et al. 2003): poly6, the spiky gradient and the
/// viscosity Laplacian.
pub fn poly6_coef(h: f64) -> f64 {
    SmoothingKernel::Muller.density_coef(h)
}
pub fn spiky_grad_coef(h: f64) -> f64 {
    SmoothingKernel::Muller.gradient_coef(h)
}
pub fn visc_laplacian_coef(h: f64) -> f64 {
    45.0 / (PI * h.powi(6))
}

impl SmoothingKernel {
    /// `KERNEL` in kernels.wgsl.
    pub fn shader_id(self) -> u32 {
        match self {
            SmoothingKernel::Muller => 0,
            SmoothingKernel::Wendland => 1,
        }
    }

    /// The density kernel's normalisation (`density_kernel_coef`).
    pub fn density_coef(self, h: f64) -> f64 {
        match self {
            SmoothingKernel::Muller => 315.0 / (64.0 * PI * h.powi(9)),
            SmoothingKernel::Wendland => 21.0 / (2.0 * PI * h.powi(3)),
        }
    }

    /// The force gradient's normalisation (`gradient_kernel_coef`).
    pub fn gradient_coef(self, h: f64) -> f64 {
        match self {
            SmoothingKernel::Muller => 45.0 / (PI * h.powi(6)),
            SmoothingKernel::Wendland => 210.0 / (PI * h.powi(5)),
        }
    }

    /// W(r) of the density kernel, from r^2; zero from the kernel radius h on.
    pub fn w(self, r2: f64, h: f64) -> f64 {
        if r2 >= h * h {
            return 0.0;
        }
        let coef = self.density_coef(h);
        match self {
            SmoothingKernel::Muller => coef * (h * h - r2).powi(3),
            SmoothingKernel::Wendland => {
                let q = r2.sqrt() / h;
                coef * (1.0 - q).powi(4) * (1.0 + 4.0 * q)
            }
        }
    }

    /// |dW/dr| of the kernel the pressure and the other pair forces push along (Müller: the
    /// spiky kernel's; Wendland: the density kernel's own), for 0 < r < h.
    pub fn gradient(self, r: f64, h: f64) -> f64 {
        let coef = self.gradient_coef(h);
        match self {
            SmoothingKernel::Muller => coef * (h - r).powi(2),
            SmoothingKernel::Wendland => coef * r * (1.0 - r / h).powi(3),
        }
    }

    /// -grad_i W(x_i - x_j) of the density kernel is this times (x_i - x_j), for r^2 < h^2.
    pub fn density_slope(self, r2: f64, h: f64) -> f64 {
        match self {
            SmoothingKernel::Muller => 6.0 * self.density_coef(h) * (h * h - r2).powi(2),
            SmoothingKernel::Wendland => self.gradient_coef(h) * (1.0 - r2.sqrt() / h).powi(3),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each kernel integrates to one over its support (a fine lattice sum).
    #[test]
    fn kernels_are_normalised() {
        for kernel in [SmoothingKernel::Muller, SmoothingKernel::Wendland] {
            let h = 1.0;
            let n = 40;
            let dx = h / n as f64;
            let mut sum = 0.0;
            for i in -n..=n {
                for j in -n..=n {
                    for k in -n..=n {
                        let r2 = ((i * i + j * j + k * k) as f64) * dx * dx;
                        sum += kernel.w(r2, h) * dx * dx * dx;
                    }
                }
            }
            assert!((sum - 1.0).abs() < 2e-3, "{kernel:?}: {sum}");
        }
    }

    /// The Wendland force gradient is the density kernel's derivative (one kernel), by finite
    /// differences.
    #[test]
    fn wendland_gradient_is_the_density_kernels_derivative() {
        let (h, kernel) = (0.7, SmoothingKernel::Wendland);
        for r in [0.05, 0.2, 0.4, 0.6] {
            let e = 1e-6;
            let numeric =
                (kernel.w((r - e) * (r - e), h) - kernel.w((r + e) * (r + e), h)) / (2.0 * e);
            assert!(
                (numeric - kernel.gradient(r, h)).abs() < 1e-6 * kernel.gradient(r, h).max(1.0)
            );
            assert!((kernel.density_slope(r * r, h) * r - kernel.gradient(r, h)).abs() < 1e-9);
        }
    }
}
