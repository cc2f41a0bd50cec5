#import symmetric_correction
// Composed into forces and the DFSPH passes with [gradient_correction]: the correction
// matrices of the sorted particles (gradient_correction.wgsl) applied to a pressure gradient.
// SYMMETRIC_CORRECTION is set in front of this file (src/sim/passes/mod.rs `correction_wgsl`).

@group(0) @binding(SLOT_GRADIENT_CORRECTION) var<storage, read> correction: array<mat3x3<f32>>;

// The gradient particle i's pressure sum uses for the pair (i, j). `symmetric`:
// (L_i + L_j) / 2 grad W_ij, antisymmetric in (i, j) as grad W_ij is, so a pair's pressure
// forces stay equal and opposite. `particle`: L_i grad W_ij (Bonet & Lok), exact for a linear
// pressure field at i whatever the neighbours' matrices, not momentum-conserving.
fn corrected_pair(i: u32, j: u32, g: vec3<f32>) -> vec3<f32> {
    if (SYMMETRIC_CORRECTION) {
        return 0.5 * ((correction[i] + correction[j]) * g);
    }
    return correction[i] * g;
}

// A gradient against static boundary samples, L_i grad W_ib (the samples have no matrix).
fn corrected_own(i: u32, g: vec3<f32>) -> vec3<f32> {
    return correction[i] * g;
}
