//! `[solid.motion]`: a solid moved on a prescribed path. A piston (a sinusoidal translation),
//! a flap (a sinusoidal rotation about a hinge), a constant rotation (a stirrer), or
//! keyframes (offsets and Euler angles at times, linear or smooth). The pose at time t takes
//! a point x of the solid at rest to pivot + offset(t) + R(t) (x - pivot); the GPU evaluates
//! the same pose from its clock (`shaders/variants/boundary_motion.wgsl`).

use glam::{DQuat, DVec3};
use serde::Deserialize;

use super::validator::Validator;
use crate::error::Result;

/// A `[solid.motion]` table as written.
#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum RawMotion {
    /// A piston: offset = axis * stroke / 2 * sin(2 pi t / period + phase).
    Piston {
        /// The stroke's direction (any length but zero).
        axis: [f32; 3],
        /// The full excursion, m (from one end of the stroke to the other).
        stroke: f32,
        /// s.
        period: f32,
        /// Degrees.
        #[serde(default)]
        phase: f32,
        /// s: the excursion grows smoothly from zero over this long (0: at once).
        #[serde(default)]
        ramp: f32,
    },
    /// A flap: turned by amplitude * sin(2 pi t / period + phase) about the hinge line.
    Flap {
        /// A point on the hinge line, m.
        hinge: [f32; 3],
        /// The hinge line's direction (any length but zero).
        axis: [f32; 3],
        /// Degrees.
        amplitude: f32,
        /// s.
        period: f32,
        /// Degrees.
        #[serde(default)]
        phase: f32,
        /// s: the swing grows smoothly from zero over this long (0: at once).
        #[serde(default)]
        ramp: f32,
    },
    /// A constant rotation about an axis through `centre` (a stirrer).
    Rotation {
        /// A point on the axis, m.
        centre: [f32; 3],
        /// The axis (any length but zero); the turn is right-handed about it.
        axis: [f32; 3],
        /// Turns per minute.
        rpm: f32,
    },
    /// Offsets (m) and Euler angles (degrees, about x, then y, then z, about `pivot`) at
    /// increasing times (s); held at the first before it and at the last after it.
    Keyframes {
        /// s, increasing, from 0.
        times: Vec<f32>,
        /// `[x, y, z]` m at each time: where the solid stands from where it was given.
        offsets: Vec<[f32; 3]>,
        /// `[x, y, z]` Euler angles in degrees at each time (default none: it does not turn).
        #[serde(default)]
        rotations: Option<Vec<[f32; 3]>>,
        /// The point the rotations turn about, m (default the origin).
        #[serde(default)]
        pivot: [f32; 3],
        /// "linear", or "smooth" (a cubic through the keys, at rest at the first and last and
        /// wherever a value turns or is held).
        #[serde(default)]
        interpolation: Interpolation,
    },
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, schemars::JsonSchema)]
#[serde(rename_all = "snake_case")]
pub enum Interpolation {
    #[default]
    Linear,
    Smooth,
}

/// One key of a keyframed path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Key {
    pub time: f64,
    pub offset: DVec3,
    /// Euler angles, radians, about x, then y, then z.
    pub angles: DVec3,
}

/// A validated motion.
#[derive(Debug, Clone, PartialEq)]
pub enum Motion {
    /// A sinusoidal translation (`amplitude` m) or rotation (`amplitude` rad) along or about
    /// the unit `axis`, at `omega` rad/s, ramped in over `ramp` s.
    Oscillation {
        rotates: bool,
        pivot: DVec3,
        axis: DVec3,
        amplitude: f64,
        omega: f64,
        phase: f64,
        ramp: f64,
    },
    Rotation {
        pivot: DVec3,
        axis: DVec3,
        /// rad/s.
        rate: f64,
    },
    Keyframes {
        pivot: DVec3,
        keys: Vec<Key>,
        smooth: bool,
    },
}

/// Where a moving solid stands at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    pub pivot: DVec3,
    pub offset: DVec3,
    pub rotation: DQuat,
}

impl Pose {
    /// Where the point `rest` of the solid at rest stands.
    pub fn apply(&self, rest: DVec3) -> DVec3 {
        self.pivot + self.offset + self.rotation * (rest - self.pivot)
    }
}

/// The ramp's share at `t`: rises as (1 - cos(pi t / ramp)) / 2 to 1 at `ramp`.
pub fn ramp_share(t: f64, ramp: f64) -> f64 {
    if ramp <= 0.0 || t >= ramp {
        1.0
    } else {
        0.5 * (1.0 - (std::f64::consts::PI * t.max(0.0) / ramp).cos())
    }
}

/// Rotation from Euler angles about x, then y, then z (as `[[solid]] rotate`).
pub fn euler(angles: DVec3) -> DQuat {
    DQuat::from_rotation_z(angles.z)
        * DQuat::from_rotation_y(angles.y)
        * DQuat::from_rotation_x(angles.x)
}

impl Motion {
    pub fn pose(&self, t: f64) -> Pose {
        match self {
            Motion::Oscillation {
                rotates,
                pivot,
                axis,
                amplitude,
                omega,
                phase,
                ramp,
            } => {
                let s = amplitude * (omega * t + phase).sin() * ramp_share(t, *ramp);
                if *rotates {
                    Pose {
                        pivot: *pivot,
                        offset: DVec3::ZERO,
                        rotation: DQuat::from_axis_angle(*axis, s),
                    }
                } else {
                    Pose {
                        pivot: *pivot,
                        offset: *axis * s,
                        rotation: DQuat::IDENTITY,
                    }
                }
            }
            Motion::Rotation { pivot, axis, rate } => Pose {
                pivot: *pivot,
                offset: DVec3::ZERO,
                rotation: DQuat::from_axis_angle(*axis, rate * t),
            },
            Motion::Keyframes {
                pivot,
                keys,
                smooth,
            } => {
                let (offset, angles) = keyframe_at(keys, *smooth, t);
                Pose {
                    pivot: *pivot,
                    offset,
                    rotation: euler(angles),
                }
            }
        }
    }
}

/// The offset and angles of `keys` at `t`: held before the first and after the last; between
/// two keys linear, or a cubic Hermite with Catmull-Rom slopes (zero at the first and last).
pub fn keyframe_at(keys: &[Key], smooth: bool, t: f64) -> (DVec3, DVec3) {
    let last = keys.len() - 1;
    if t <= keys[0].time || last == 0 {
        return (keys[0].offset, keys[0].angles);
    }
    if t >= keys[last].time {
        return (keys[last].offset, keys[last].angles);
    }
    let i = keys
        .iter()
        .rposition(|k| k.time <= t)
        .unwrap()
        .min(last - 1);
    let (a, b) = (keys[i], keys[i + 1]);
    let span = b.time - a.time;
    let u = (t - a.time) / span;
    if !smooth {
        return (a.offset.lerp(b.offset, u), a.angles.lerp(b.angles, u));
    }
    // Slopes per unit u: Catmull-Rom's, but zero in a component that does not rise or fall
    // on both sides of the key (so a held value is held, without overshoot).
    let slope = |k: usize, value: fn(&Key) -> DVec3| -> DVec3 {
        if k == 0 || k == last {
            return DVec3::ZERO;
        }
        let (before, at, after) = (value(&keys[k - 1]), value(&keys[k]), value(&keys[k + 1]));
        let rising = (at - before) * (after - at);
        let slope = (after - before) / (keys[k + 1].time - keys[k - 1].time) * span;
        DVec3::select(rising.cmpgt(DVec3::ZERO), slope, DVec3::ZERO)
    };
    let hermite = |value: fn(&Key) -> DVec3| -> DVec3 {
        let (p0, p1) = (value(&a), value(&b));
        let (m0, m1) = (slope(i, value), slope(i + 1, value));
        let (u2, u3) = (u * u, u * u * u);
        p0 * (2.0 * u3 - 3.0 * u2 + 1.0)
            + m0 * (u3 - 2.0 * u2 + u)
            + p1 * (-2.0 * u3 + 3.0 * u2)
            + m1 * (u3 - u2)
    };
    (hermite(|k| k.offset), hermite(|k| k.angles))
}

/// A non-zero finite axis at `key`, made unit.
fn unit_axis(v: &Validator, key: &str, axis: [f32; 3]) -> Result<DVec3> {
    let a = v.finite3(key, axis)?.as_dvec3();
    if a.length() == 0.0 {
        return Err(v.invalid(key, "must not be the zero vector"));
    }
    Ok(a.normalize())
}

/// A finite number above zero at `key`.
fn positive(v: &Validator, key: &str, value: f32, unit: &str) -> Result<f64> {
    if value.is_finite() && value > 0.0 {
        Ok(value as f64)
    } else {
        Err(v.invalid(key, format!("must be above 0 {unit}, got {value}")))
    }
}

/// A finite number at `key`.
fn finite(v: &Validator, key: &str, value: f32) -> Result<f64> {
    if value.is_finite() {
        Ok(value as f64)
    } else {
        Err(v.invalid(key, format!("must be a finite number, got {value}")))
    }
}

/// A finite number at `key`, zero or above.
fn not_negative(v: &Validator, key: &str, value: f32) -> Result<f64> {
    if value.is_finite() && value >= 0.0 {
        Ok(value as f64)
    } else {
        Err(v.invalid(key, format!("must be 0 or above, got {value}")))
    }
}

/// The motion at `key` (`solid[i].motion`), checked.
pub(super) fn validate(v: &Validator, key: &str, raw: &RawMotion) -> Result<Motion> {
    let k = |name: &str| format!("{key}.{name}");
    Ok(match raw {
        RawMotion::Piston {
            axis,
            stroke,
            period,
            phase,
            ramp,
        } => Motion::Oscillation {
            rotates: false,
            pivot: DVec3::ZERO,
            axis: unit_axis(v, &k("axis"), *axis)?,
            amplitude: 0.5 * positive(v, &k("stroke"), *stroke, "m")?,
            omega: std::f64::consts::TAU / positive(v, &k("period"), *period, "s")?,
            phase: finite(v, &k("phase"), *phase)?.to_radians(),
            ramp: not_negative(v, &k("ramp"), *ramp)?,
        },
        RawMotion::Flap {
            hinge,
            axis,
            amplitude,
            period,
            phase,
            ramp,
        } => Motion::Oscillation {
            rotates: true,
            pivot: v.finite3(&k("hinge"), *hinge)?.as_dvec3(),
            axis: unit_axis(v, &k("axis"), *axis)?,
            amplitude: (positive(v, &k("amplitude"), *amplitude, "degrees")?).to_radians(),
            omega: std::f64::consts::TAU / positive(v, &k("period"), *period, "s")?,
            phase: finite(v, &k("phase"), *phase)?.to_radians(),
            ramp: not_negative(v, &k("ramp"), *ramp)?,
        },
        RawMotion::Rotation { centre, axis, rpm } => Motion::Rotation {
            pivot: v.finite3(&k("centre"), *centre)?.as_dvec3(),
            axis: unit_axis(v, &k("axis"), *axis)?,
            rate: finite(v, &k("rpm"), *rpm)? * std::f64::consts::TAU / 60.0,
        },
        RawMotion::Keyframes {
            times,
            offsets,
            rotations,
            pivot,
            interpolation,
        } => keyframes(
            v,
            key,
            times,
            offsets,
            rotations.as_deref(),
            *pivot,
            *interpolation,
        )?,
    })
}

fn keyframes(
    v: &Validator,
    key: &str,
    times: &[f32],
    offsets: &[[f32; 3]],
    rotations: Option<&[[f32; 3]]>,
    pivot: [f32; 3],
    interpolation: Interpolation,
) -> Result<Motion> {
    if times.is_empty() {
        return Err(v.invalid(&format!("{key}.times"), "needs at least one time"));
    }
    for (name, len) in [
        ("offsets", Some(offsets.len())),
        ("rotations", rotations.map(<[_]>::len)),
    ] {
        if let Some(len) = len.filter(|&len| len != times.len()) {
            return Err(v.invalid(
                &format!("{key}.{name}"),
                format!(
                    "holds {len} entries for {} times; give one a time",
                    times.len()
                ),
            ));
        }
    }
    let mut keys = Vec::with_capacity(times.len());
    for (i, &time) in times.iter().enumerate() {
        let time_key = format!("{key}.times[{i}]");
        let time = not_negative(v, &time_key, time)?;
        if let Some(before) = keys.last().map(|k: &Key| k.time) {
            if time <= before {
                return Err(v.invalid(
                    &time_key,
                    format!("is {time} s, not after the time before it ({before} s): times must increase"),
                ));
            }
        }
        let offset = v
            .finite3(&format!("{key}.offsets[{i}]"), offsets[i])?
            .as_dvec3();
        let angles = match rotations {
            Some(r) => v
                .finite3(&format!("{key}.rotations[{i}]"), r[i])?
                .as_dvec3(),
            None => DVec3::ZERO,
        };
        keys.push(Key {
            time,
            offset,
            angles: angles * (std::f64::consts::PI / 180.0),
        });
    }
    Ok(Motion::Keyframes {
        pivot: v.finite3(&format!("{key}.pivot"), pivot)?.as_dvec3(),
        keys,
        smooth: interpolation == Interpolation::Smooth,
    })
}

/// The motion of `solid[..]` at `key`, checked, with what moving walls need of the scene.
pub(super) fn validate_for_scene(
    v: &Validator,
    key: &str,
    raw: &RawMotion,
    effects: &super::Effects,
    adaptive: bool,
) -> Result<Motion> {
    let key = format!("{key}.motion");
    if !adaptive {
        return Err(v.invalid(
            &key,
            "needs an adaptive step: add [time.adaptive] (a moving solid follows the simulated time the adaptive clock keeps)",
        ));
    }
    if effects.pressure.dfsph().is_some() {
        return Err(v.invalid(
            &key,
            "moves walls DFSPH does not yet see move: use an equation of state (tait, yan, ideal_gas)",
        ));
    }
    if !matches!(effects.boundary, super::BoundaryMethod::DummyParticles(_)) {
        return Err(v.invalid(
            &key,
            "moves walls that only dummy particles follow: set [boundary] method = \"dummy_particles\"",
        ));
    }
    validate(v, &key, raw)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_piston_stands_at_half_its_stroke_a_quarter_period_in() {
        let piston = Motion::Oscillation {
            rotates: false,
            pivot: DVec3::ZERO,
            axis: DVec3::X,
            amplitude: 0.05,
            omega: std::f64::consts::TAU / 2.0,
            phase: 0.0,
            ramp: 0.0,
        };
        let p = piston.pose(0.5).apply(DVec3::new(0.1, 0.2, 0.3));
        assert!((p - DVec3::new(0.15, 0.2, 0.3)).length() < 1e-12, "{p:?}");
    }

    #[test]
    fn keyframes_pass_through_their_keys_and_hold_past_the_ends() {
        let key = |time: f64, x: f64| Key {
            time,
            offset: DVec3::new(x, 0.0, 0.0),
            angles: DVec3::ZERO,
        };
        let keys = vec![key(0.0, 0.0), key(1.0, 1.0), key(2.0, 4.0), key(3.0, 4.0)];
        for smooth in [false, true] {
            for k in &keys {
                assert!((keyframe_at(&keys, smooth, k.time).0 - k.offset).length() < 1e-12);
            }
            assert_eq!(keyframe_at(&keys, smooth, 5.0).0.x, 4.0);
            assert_eq!(keyframe_at(&keys, smooth, -1.0).0.x, 0.0);
        }
        assert!((keyframe_at(&keys, false, 1.5).0.x - 2.5).abs() < 1e-12);
        // Smooth: a held value is held, without overshoot.
        assert!((keyframe_at(&keys, true, 2.5).0.x - 4.0).abs() < 1e-12);
        // Smooth: at rest at the first key (the slope there is zero).
        let early = keyframe_at(&keys, true, 1e-4).0.x;
        assert!(early < 1e-6, "{early}");
    }
}
