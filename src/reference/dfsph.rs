//! The f64 twin of the DFSPH passes (shaders/passes/dfsph_*.wgsl), stage by stage under the same
//! names, naive over the static boundary. Same formulas as dfsph_common.wgsl: gD = -grad
//! W_poly6, gF = -grad W_spiky, alpha_i = rho_i / (GF.GD + sum m^2 gF.gD), and a correction
//! dv_i = dt sum_j m (kappa_i / rho_i + kappa_j / rho_j) gF_ij + dt kappa_i / rho_i sum_b psi_b gF_ib.
//! With a compliance 1/c^2 the constant-density solve is `compliant_increment`'s two-sided one.
//! The residual is the exact average (the GPU's is a fixed-point sum), so iteration counts may
//! differ at the tolerance; tests compare fixed iteration counts.

use glam::DVec3;

use super::{coincident_direction, ReferenceSolver};
use crate::scene::SmoothingKernel;
use crate::sim::dfsph::{Solve, StepRecord};

/// A DFSPH wall particle with its own pressure (dfsph_walls.wgsl): sigma_w = rho0 / its rest
/// fluid density (0: it never pushes), density, factor, this iteration's stiffness and the
/// density solve's summed stiffness.
#[derive(Debug, Clone, Copy, Default)]
pub struct RefWall {
    pub sigma: f64,
    pub density: f64,
    pub alpha: f64,
    pub kappa: f64,
    pub kappa_density: f64,
}

/// One thread's residual as the GPU's sum counts it (dfsph_residual.wgsl): a runaway one as
/// 100%, none above it.
fn counted_residual(residual: f64) -> f64 {
    if residual.is_nan() {
        1.0
    } else {
        residual.min(1.0)
    }
}

/// Twin of `WALL_RELAXATION` in dfsph_walls.wgsl.
const WALL_RELAXATION: f64 = 0.5;

/// The static boundary's gradient sums at a point.
struct StaticGradients {
    force: DVec3,
    density: DVec3,
}

impl ReferenceSolver {
    fn grad_density(&self, r: DVec3, r2: f64) -> DVec3 {
        self.spec.kernel.density_slope(r2, self.h()) * r
    }

    fn grad_force(&self, r: DVec3, dist: f64, id_i: u32, id_j: u32) -> DVec3 {
        let h = self.h();
        let dir = if dist > 1e-6 * h {
            r / dist
        } else {
            coincident_direction(id_i, id_j)
        };
        self.kernel_gradient(dist) * dir
    }

    /// Boundary particles and, with the impulse boundary, the pseudo wall particles.
    fn static_gradients(&self, x: DVec3) -> StaticGradients {
        let h = self.h();
        let mut g = StaticGradients {
            force: DVec3::ZERO,
            density: DVec3::ZERO,
        };
        for &(b, psi) in &self.boundary {
            let r = x - b;
            let r2 = r.length_squared();
            if r2 >= h * h || r2 < 1e-12 * h * h {
                continue;
            }
            let dist = r2.sqrt();
            g.force += psi * self.kernel_gradient(dist) * r / dist;
            g.density += psi * self.grad_density(r, r2);
        }
        if self.spec.wall_density {
            let psi = self.params.wall_density_scale as f64 * self.params.mass as f64;
            let min = glam::Vec3::from(self.params.domain_min).as_dvec3();
            let max = glam::Vec3::from(self.params.domain_max).as_dvec3();
            for axis in 0..3 {
                let mut e = DVec3::ZERO;
                e[axis] = 1.0;
                let spiky = |d: f64| self.kernel_gradient(d);
                let to_min = x[axis] - min[axis];
                if to_min > 0.0 && to_min * to_min < h * h {
                    g.force += psi * spiky(to_min) * e;
                    g.density += psi * self.grad_density(to_min * e, to_min * to_min);
                }
                let to_max = max[axis] - x[axis];
                if to_max > 0.0 && to_max * to_max < h * h {
                    g.force -= psi * spiky(to_max) * e;
                    g.density += psi * self.grad_density(-to_max * e, to_max * to_max);
                }
            }
        }
        g
    }

    /// Twin of `admissible_velocity` in dfsph_common.wgsl: no velocity into a wall for a
    /// particle on the guard plane.
    pub fn admissible_velocity(&self, x: DVec3, mut v: DVec3) -> DVec3 {
        // Which plane a particle is on is decided in f32 as the shader does (the guard clamp
        // puts particles exactly on it in f32): bookkeeping, not physics.
        let p = &self.params;
        let x = x.as_vec3();
        for a in 0..3 {
            let lo = p.domain_min[a] + p.wall_margin;
            let hi = p.domain_max[a] - p.wall_margin;
            if (x[a] <= lo && v[a] < 0.0) || (x[a] >= hi && v[a] > 0.0) {
                v[a] = 0.0;
            }
        }
        v
    }

    /// Neighbours j != i of sorted particle i within h, with r = x_i - x_j and r^2.
    fn pairs(&self, i: usize) -> Vec<(usize, DVec3, f64)> {
        let h2 = self.h() * self.h();
        let xi = self.sorted[i].position;
        self.candidates(xi)
            .into_iter()
            .filter_map(|j| {
                let r = xi - self.sorted[j].position;
                let r2 = r.length_squared();
                (j != i && r2 < h2).then_some((j, r, r2))
            })
            .collect()
    }

    /// Twin of `factor_cut` in dfsph_common.wgsl: a factor's denominator below this is treated
    /// as no neighbours.
    fn factor_cut(&self) -> f64 {
        let h = self.h();
        if self.spec.kernel == SmoothingKernel::Wendland {
            let peak = 27.0 * h / 256.0;
            return 1e-6
                * self.params.mass as f64
                * self.params.gradient_kernel_coef as f64
                * peak
                * 20.0
                * self.params.density_kernel_coef as f64
                / (h * h)
                * peak;
        }
        1e-6 * self.params.mass as f64
            * self.params.gradient_kernel_coef as f64
            * h
            * h
            * 6.0
            * self.params.density_kernel_coef as f64
            * h.powi(5)
    }

    /// Twin of dfsph_factor.wgsl.
    pub fn dfsph_factor(&mut self) {
        let m = self.params.mass as f64;
        self.factor = (0..self.sorted.len())
            .map(|i| {
                let pi = &self.sorted[i];
                let (mut gf_sum, mut gd_sum, mut pairs) = (DVec3::ZERO, DVec3::ZERO, 0.0);
                for (j, r, r2) in self.pairs(i) {
                    let g = self.grad_force(r, r2.sqrt(), pi.id, self.sorted[j].id);
                    let gd = m * self.grad_density(r, r2);
                    gf_sum += m * self.corrected_pair(i, j, g);
                    gd_sum += gd;
                    // kappa_i moves j along the gradient j's sum gives the pair.
                    pairs += (m * self.corrected_pair(j, i, g)).dot(gd);
                }
                let walls = self.static_gradients(pi.position);
                let denominator = (gf_sum + self.corrected_own(i, walls.force))
                    .dot(gd_sum + walls.density)
                    + pairs;
                if denominator > self.factor_cut() {
                    pi.density / denominator
                } else {
                    0.0
                }
            })
            .collect();
        // The GPU's dfsph_factor pass records the walls' stage after its own.
        self.dfsph_walls_factor();
    }

    /// Twin of dfsph_walls.wgsl's first stage: each wall particle's density and factor.
    fn dfsph_walls_factor(&mut self) {
        if !self.spec.dfsph_walls {
            self.dfsph_walls.clear();
            return;
        }
        let m = self.params.mass as f64;
        let rho0 = self.params.rest_density as f64;
        self.dfsph_walls = (0..self.boundary.len())
            .map(|b| {
                let (xb, psi) = self.boundary[b];
                let rest = self.wall_rest_fluid_density[b];
                if rest <= 0.0 {
                    return RefWall::default();
                }
                let sigma = rho0 / rest;
                let (mut weight, mut pairs) = (0.0, 0.0);
                for (_, r, r2) in self.wall_pairs(xb) {
                    let dist = r2.sqrt();
                    weight += self.kernel_w(r2);
                    pairs += (self.kernel_gradient(dist) * r / dist).dot(self.grad_density(r, r2));
                }
                let density = rho0 + (sigma * m * weight - rho0) / sigma;
                let denominator = psi * m * pairs;
                RefWall {
                    sigma,
                    density: density.max(1e-6 * rho0),
                    alpha: if denominator > self.factor_cut() {
                        density / denominator
                    } else {
                        0.0
                    },
                    ..Default::default()
                }
            })
            .collect();
    }

    /// Fluid particles within h of wall particle x_b, with r = x_b - x_f and r^2.
    fn wall_pairs(&self, xb: DVec3) -> Vec<(usize, DVec3, f64)> {
        let h2 = self.h() * self.h();
        self.candidates(xb)
            .into_iter()
            .filter_map(|j| {
                let r = xb - self.sorted[j].position;
                let r2 = r.length_squared();
                (r2 < h2 && r2 >= 1e-12 * h2).then_some((j, r, r2))
            })
            .collect()
    }

    /// Twin of dfsph_walls.wgsl's second stage: each wall particle's stiffness for this
    /// iteration; returns the walls' residuals summed as the fluid's are.
    fn dfsph_walls_source(&mut self, solve: Solve) -> f64 {
        let m = self.params.mass as f64;
        let rho0 = self.params.rest_density as f64;
        let dt = self.solve_dt();
        let settings = self.dfsph.expect("dfsph settings");
        let compliance = settings.compliance as f64;
        let mut residual_sum = 0.0;
        for b in 0..self.dfsph_walls.len() {
            let wall = self.dfsph_walls[b];
            if wall.sigma <= 0.0 {
                continue;
            }
            let rate = m * self
                .wall_pairs(self.boundary[b].0)
                .into_iter()
                .map(|(j, r, r2)| self.sorted[j].velocity.dot(self.grad_density(r, r2)))
                .sum::<f64>();
            let w = &mut self.dfsph_walls[b];
            let residual = match solve {
                Solve::Divergence => {
                    let c = rate.max(0.0);
                    w.kappa = WALL_RELAXATION * c * w.alpha / dt;
                    c * dt / rho0
                }
                Solve::Density if compliance > 0.0 => {
                    let sum = w.kappa_density;
                    let error = w.density + dt * rate - rho0 - compliance * w.density * sum;
                    let step = WALL_RELAXATION * settings.relaxation as f64 * error * w.alpha
                        / (dt * dt + compliance * w.density * w.alpha);
                    w.kappa = step.max(-sum);
                    w.kappa_density = sum + w.kappa;
                    if w.kappa_density > 0.0 || error > 0.0 {
                        error.abs() / rho0
                    } else {
                        0.0
                    }
                }
                Solve::Density => {
                    let c = (w.density + dt * rate - rho0).max(0.0);
                    w.kappa = WALL_RELAXATION * c * w.alpha / (dt * dt);
                    w.kappa_density += w.kappa;
                    c / rho0
                }
            };
            residual_sum += counted_residual(residual);
        }
        residual_sum
    }

    /// Twin of `dfsph_walls_push` (dfsph_walls_push.wgsl): sum_w psi_w kappa_w / rho_w gF_iw.
    fn dfsph_walls_push(&self, x: DVec3) -> DVec3 {
        let h2 = self.h() * self.h();
        let mut push = DVec3::ZERO;
        for (wall, &(xb, psi)) in self.dfsph_walls.iter().zip(&self.boundary) {
            let r = x - xb;
            let r2 = r.length_squared();
            if wall.kappa == 0.0 || r2 >= h2 || r2 < 1e-12 * h2 {
                continue;
            }
            let dist = r2.sqrt();
            push += psi * wall.kappa / wall.density * self.kernel_gradient(dist) * r / dist;
        }
        push
    }

    /// Both solves' step (`solve_dt` in dfsph_common.wgsl): the reference has no adaptive
    /// clock, so it is the fixed step.
    fn solve_dt(&self) -> f64 {
        self.params.dt as f64
    }

    /// Twin of dfsph_warm_start.wgsl, with the walls' restart (dfsph_walls.wgsl, WALL_STAGE 2).
    pub fn dfsph_warm_start(&mut self, solve: Solve) {
        let warm = self.dfsph.expect("dfsph settings").warm_start as f64;
        self.kappa = self
            .sorted
            .iter_mut()
            .map(|p| {
                let sum = match solve {
                    Solve::Divergence => std::mem::take(&mut p.kappa_divergence),
                    Solve::Density => std::mem::take(&mut p.kappa_density),
                };
                warm * sum
            })
            .collect();
        for wall in &mut self.dfsph_walls {
            wall.kappa = 0.0;
            wall.kappa_density = 0.0;
        }
    }

    /// As dfsph_rate.wgsl: the divergence solve's D rho_i / Dt, the constant-density solve's
    /// rho_i + dt D rho_i / Dt - rho0.
    fn predicted_compression(&self, i: usize, solve: Solve) -> f64 {
        let rate = self.density_rate(i);
        match solve {
            Solve::Divergence => rate,
            Solve::Density => {
                self.sorted[i].density + self.solve_dt() * rate - self.params.rest_density as f64
            }
        }
    }

    /// Twin of dfsph_source.wgsl: sets kappa and returns the average residual.
    pub fn dfsph_source(&mut self, solve: Solve) -> f64 {
        let rho0 = self.params.rest_density as f64;
        let dt = self.solve_dt();
        let mut residual_sum = 0.0;
        let mut kappa = Vec::with_capacity(self.sorted.len());
        let settings = self.dfsph.expect("dfsph settings");
        let compliance = settings.compliance as f64;
        for i in 0..self.sorted.len() {
            let (k, residual) = if solve == Solve::Density && compliance > 0.0 {
                self.compliant_increment(i, dt, compliance, settings.relaxation as f64)
            } else {
                // Only compression is corrected: pressure never pulls.
                let c = self.predicted_compression(i, solve).max(0.0);
                match solve {
                    Solve::Divergence => (c * self.factor[i] / dt, c * dt / rho0),
                    Solve::Density => (c * self.factor[i] / (dt * dt), c / rho0),
                }
            };
            kappa.push(k);
            residual_sum += counted_residual(residual);
        }
        self.kappa = kappa;
        residual_sum += self.dfsph_walls_source(solve);
        residual_sum / self.sorted.len().max(1) as f64
    }

    /// Twin of `compliant_increment` in dfsph_source.wgsl: (kappa_i, residual_i) of the
    /// compliant constraint rho* - rho0 = rho_i K_i / c^2, relaxed, the sum K_i kept >= 0.
    fn compliant_increment(
        &self,
        i: usize,
        dt: f64,
        compliance: f64,
        relaxation: f64,
    ) -> (f64, f64) {
        let p = &self.sorted[i];
        let alpha = self.factor[i];
        let error = self.predicted_compression(i, Solve::Density)
            - compliance * p.density * p.kappa_density;
        let step = relaxation * error * alpha / (dt * dt + compliance * p.density * alpha);
        let k = step.max(-p.kappa_density);
        let active = p.kappa_density + k > 0.0 || error > 0.0;
        let residual = if active { error.abs() } else { 0.0 };
        (k, residual / self.params.rest_density as f64)
    }

    /// D rho_i / Dt of sorted particle i (as dfsph_source.wgsl).
    fn density_rate(&self, i: usize) -> f64 {
        let m = self.params.mass as f64;
        let pi = &self.sorted[i];
        let vi = pi.velocity;
        let mut rate = 0.0;
        for (j, r, r2) in self.pairs(i) {
            let pj = &self.sorted[j];
            rate += m * (pj.velocity - vi).dot(self.grad_density(r, r2));
        }
        rate - vi.dot(self.static_gradients(pi.position).density)
    }

    /// rho_i + dt D rho_i / Dt of each sorted particle from the current velocities: the
    /// density the constant-density solve predicts for the end of the step.
    pub fn dfsph_predicted_density(&self) -> Vec<f64> {
        let dt = self.solve_dt();
        (0..self.sorted.len())
            .map(|i| self.sorted[i].density + dt * self.density_rate(i))
            .collect()
    }

    /// Twin of dfsph_correct.wgsl.
    pub fn dfsph_correct(&mut self, solve: Solve) {
        let m = self.params.mass as f64;
        let dt = self.solve_dt();
        let pushes: Vec<DVec3> = (0..self.sorted.len())
            .map(|i| {
                let pi = &self.sorted[i];
                let ki = self.kappa[i] / pi.density;
                let mut push = DVec3::ZERO;
                for (j, r, r2) in self.pairs(i) {
                    let pj = &self.sorted[j];
                    let kj = self.kappa[j] / pj.density;
                    push += m
                        * (ki + kj)
                        * self.corrected_pair(i, j, self.grad_force(r, r2.sqrt(), pi.id, pj.id));
                }
                if ki != 0.0 {
                    push += ki * self.corrected_own(i, self.static_gradients(pi.position).force);
                }
                push + self.corrected_own(i, self.dfsph_walls_push(pi.position))
            })
            .collect();
        for (i, push) in pushes.into_iter().enumerate() {
            let k = self.kappa[i];
            let projected = self
                .admissible_velocity(self.sorted[i].position, self.sorted[i].velocity + dt * push);
            let p = &mut self.sorted[i];
            p.velocity = projected;
            match solve {
                Solve::Divergence => p.kappa_divergence += k,
                Solve::Density => {
                    p.kappa_density += k;
                    p.pressure = p.density * p.kappa_density;
                }
            }
        }
    }

    /// One solve as the GPU runs it (dfsph_check's rule): warm start, then iterations until
    /// the residual is at most the tolerance after at least min_iterations, or max_iterations.
    /// Returns (iterations, final residual).
    pub fn dfsph_solve(&mut self, solve: Solve) -> (u32, f64) {
        let settings = self.dfsph.expect("dfsph settings");
        let tolerance = match solve {
            Solve::Divergence => settings.divergence_tolerance,
            Solve::Density => settings.density_tolerance,
        } as f64;
        self.dfsph_warm_start(solve);
        if settings.warm_start > 0.0 {
            self.dfsph_correct(solve);
        }
        let mut residual = self.dfsph_source(solve);
        let mut iterations = 0;
        while !(residual <= tolerance && iterations >= settings.min_iterations)
            && iterations < settings.max_iterations
        {
            self.dfsph_correct(solve);
            residual = self.dfsph_source(solve);
            iterations += 1;
        }
        match solve {
            Solve::Divergence => {
                self.last_step.divergence_iterations = iterations;
                self.last_step.divergence_residual = residual as f32;
            }
            Solve::Density => {
                self.last_step.density_iterations = iterations;
                self.last_step.density_residual = residual as f32;
            }
        }
        (iterations, residual)
    }

    pub fn divergence_solve(&mut self) -> (u32, f64) {
        self.dfsph_solve(Solve::Divergence)
    }

    pub fn density_solve(&mut self) -> (u32, f64) {
        self.dfsph_solve(Solve::Density)
    }

    /// Twin of dfsph_predict.wgsl: v* = v + dt (a + g), damped in the settling phase.
    pub fn dfsph_predict(&mut self) {
        let p = &self.params;
        let dt = p.dt as f64;
        let g = if self.spec.gravity {
            glam::Vec3::from(p.gravity).as_dvec3()
        } else {
            DVec3::ZERO
        };
        let decay = if self.spec.damping {
            (-(p.damping_rate as f64) * dt).exp()
        } else {
            1.0
        };
        for i in 0..self.sorted.len() {
            let q = self.sorted[i];
            let v = (q.velocity + dt * (self.acceleration[i] + g)) * decay;
            self.sorted[i].velocity = self.admissible_velocity(q.position, v);
        }
    }

    /// One DFSPH step, the GPU plan's order.
    pub fn dfsph_step(&mut self) -> StepRecord {
        self.sort();
        self.density();
        self.gradient_correction();
        self.dfsph_factor();
        self.last_step = StepRecord::default();
        if self.spec.divergence_solve {
            self.divergence_solve();
        }
        if self.spec.surface_tension {
            self.surface_normals();
        }
        self.forces();
        self.dfsph_predict();
        self.density_solve();
        self.integrate();
        self.last_step
    }
}
