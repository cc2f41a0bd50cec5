//! Camera moves: `[[camera.key]]` key frames (time, position, target) joined by a cubic Hermite
//! spline whose tangents are the neighbours' chords (Catmull-Rom on the keys' own times), so the
//! path and its speed are continuous; or `[camera.orbit]`, a turn around the target at the
//! camera's height and distance. Without either the camera stands still.
//!
//! ```toml
//! [[camera.key]]
//! time = 0.0
//! position = [1.6, 0.9, 1.9]
//! target = [0.55, 0.15, 0.35]
//!
//! [camera.orbit]
//! period = 8.0             # seconds per turn; negative turns the other way
//! ```

use glam::Vec3;
use serde::Deserialize;

use super::Camera;

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawKey {
    /// Seconds of simulated time, after the key before it; the first key is where the path starts.
    pub(super) time: f32,
    /// The eye at this key, m.
    pub(super) position: [f32; 3],
    /// The point looked at at this key, m.
    pub(super) target: [f32; 3],
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawOrbit {
    /// Seconds per turn around the target's vertical axis; negative turns the other way.
    pub(super) period: f32,
}

/// One key frame of a camera path.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraKey {
    pub time: f32,
    pub position: Vec3,
    pub target: Vec3,
}

/// How the camera moves over a run.
#[derive(Debug, Clone, PartialEq, Default)]
pub enum CameraMoves {
    #[default]
    Fixed,
    /// At least two keys, in time order.
    Keys(Vec<CameraKey>),
    /// One turn around the target's vertical axis every `period` seconds.
    Orbit { period: f32 },
}

/// Checks the keys or the orbit; an error is (key, problem).
pub(super) fn validate(
    keys: &[RawKey],
    orbit: Option<&RawOrbit>,
    up: Vec3,
) -> std::result::Result<CameraMoves, (String, String)> {
    match (keys.is_empty(), orbit) {
        (true, None) => Ok(CameraMoves::Fixed),
        (false, Some(_)) => Err((
            "camera.orbit".into(),
            "give key frames or an orbit, not both".into(),
        )),
        (true, Some(orbit)) => {
            if orbit.period.is_finite() && orbit.period != 0.0 {
                Ok(CameraMoves::Orbit {
                    period: orbit.period,
                })
            } else {
                Err((
                    "camera.orbit.period".into(),
                    format!(
                        "must be a non-zero number of seconds per turn (got {})",
                        orbit.period
                    ),
                ))
            }
        }
        (false, None) => {
            let mut out: Vec<CameraKey> = Vec::new();
            for (i, raw) in keys.iter().enumerate() {
                let key = format!("camera.key[{i}]");
                let finite = |v: [f32; 3]| v.iter().all(|x| x.is_finite());
                if !(raw.time.is_finite() && raw.time >= 0.0) {
                    return Err((format!("{key}.time"), "must be zero or more seconds".into()));
                }
                if let Some(last) = out.last() {
                    if raw.time <= last.time {
                        return Err((
                            format!("{key}.time"),
                            format!("must come after the key before it ({} s)", last.time),
                        ));
                    }
                }
                if !finite(raw.position) || !finite(raw.target) {
                    return Err((key, "position and target must be finite".into()));
                }
                let (position, target) = (Vec3::from(raw.position), Vec3::from(raw.target));
                let forward = target - position;
                if forward.length() < 1e-6 {
                    return Err((
                        format!("{key}.target"),
                        "must differ from its position".into(),
                    ));
                }
                if forward.normalize().cross(up).length() < 1e-4 {
                    return Err((
                        key,
                        "looks along camera.up: the view would have no up".into(),
                    ));
                }
                out.push(CameraKey {
                    time: raw.time,
                    position,
                    target,
                });
            }
            if out.len() < 2 {
                return Err((
                    "camera.key".into(),
                    "a path needs at least two key frames (or leave them out)".into(),
                ));
            }
            Ok(CameraMoves::Keys(out))
        }
    }
}

/// The cubic Hermite point between `a` and `b` at s in 0..1, with tangents (per unit s) `ta`
/// and `tb`.
fn hermite(a: Vec3, b: Vec3, ta: Vec3, tb: Vec3, s: f32) -> Vec3 {
    let (s2, s3) = (s * s, s * s * s);
    a * (2.0 * s3 - 3.0 * s2 + 1.0)
        + ta * (s3 - 2.0 * s2 + s)
        + b * (-2.0 * s3 + 3.0 * s2)
        + tb * (s3 - s2)
}

/// The spline through the keys' `value` at `time`, held at the end keys outside them.
fn spline(keys: &[CameraKey], value: impl Fn(&CameraKey) -> Vec3, time: f32) -> Vec3 {
    let last = keys.len() - 1;
    if time <= keys[0].time {
        return value(&keys[0]);
    }
    if time >= keys[last].time {
        return value(&keys[last]);
    }
    let k = keys.iter().rposition(|key| key.time <= time).unwrap_or(0);
    let (a, b) = (&keys[k], &keys[k + 1]);
    // The rate of change at a key: the chord of its neighbours over their time (one-sided at
    // the ends), in units per second, scaled to the segment's length.
    let rate = |i: usize| {
        let (lo, hi) = (i.saturating_sub(1), (i + 1).min(last));
        (value(&keys[hi]) - value(&keys[lo])) / (keys[hi].time - keys[lo].time)
    };
    let span = b.time - a.time;
    hermite(
        value(a),
        value(b),
        rate(k) * span,
        rate(k + 1) * span,
        (time - a.time) / span,
    )
}

impl Camera {
    /// The camera's pose at `time` seconds, as a camera that stands still.
    pub fn at(&self, time: f32) -> Camera {
        let mut pose = self.clone();
        pose.moves = CameraMoves::Fixed;
        match &self.moves {
            CameraMoves::Fixed => {}
            CameraMoves::Keys(keys) => {
                pose.position = spline(keys, |k| k.position, time);
                pose.target = spline(keys, |k| k.target, time);
            }
            CameraMoves::Orbit { period } => {
                let angle = std::f32::consts::TAU * time / period;
                let up = self.up.normalize();
                let offset = self.position - self.target;
                // Rodrigues' rotation of the offset about the up axis through the target.
                let (sin, cos) = angle.sin_cos();
                let rotated =
                    offset * cos + up.cross(offset) * sin + up * up.dot(offset) * (1.0 - cos);
                pose.position = self.target + rotated;
            }
        }
        pose
    }

    /// Whether the pose changes over the run.
    pub fn moves(&self) -> bool {
        self.moves != CameraMoves::Fixed
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera(moves: CameraMoves) -> Camera {
        Camera {
            position: Vec3::new(2.0, 1.0, 0.0),
            target: Vec3::ZERO,
            up: Vec3::Y,
            fov_degrees: 45.0,
            width: 64,
            height: 32,
            moves,
        }
    }

    #[test]
    fn keys_are_met_at_their_times_and_the_path_between_is_smooth() {
        let keys = vec![
            CameraKey {
                time: 0.0,
                position: Vec3::new(0.0, 1.0, 3.0),
                target: Vec3::ZERO,
            },
            CameraKey {
                time: 1.0,
                position: Vec3::new(3.0, 1.0, 0.0),
                target: Vec3::new(0.5, 0.0, 0.0),
            },
            CameraKey {
                time: 3.0,
                position: Vec3::new(0.0, 2.0, -3.0),
                target: Vec3::ZERO,
            },
        ];
        let cam = camera(CameraMoves::Keys(keys.clone()));
        for key in &keys {
            let pose = cam.at(key.time);
            assert!((pose.position - key.position).length() < 1e-5);
            assert!((pose.target - key.target).length() < 1e-5);
        }
        // Held outside the keys.
        assert_eq!(cam.at(-1.0).position, keys[0].position);
        assert_eq!(cam.at(9.0).position, keys[2].position);
        // Continuous velocity through the middle key: the speed just before and after agree.
        let dt = 1e-3;
        let before = (cam.at(1.0).position - cam.at(1.0 - dt).position) / dt;
        let after = (cam.at(1.0 + dt).position - cam.at(1.0).position) / dt;
        assert!(
            (before - after).length() < 0.01 * before.length(),
            "{before} {after}"
        );
    }

    #[test]
    fn an_orbit_keeps_height_and_distance_and_returns_after_a_period() {
        let cam = camera(CameraMoves::Orbit { period: 4.0 });
        let start = cam.at(0.0).position;
        assert!((start - cam.position).length() < 1e-6);
        let quarter = cam.at(1.0).position;
        assert!((quarter.y - cam.position.y).abs() < 1e-5);
        assert!((quarter.length() - cam.position.length()).abs() < 1e-5);
        assert!((quarter - start).length() > 1.0, "it turned");
        assert!((cam.at(4.0).position - start).length() < 1e-4);
        assert!(!camera(CameraMoves::Fixed).moves());
    }
}
