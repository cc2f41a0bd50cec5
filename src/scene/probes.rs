//! `[probes]`: points, gauges and obstacle forces sampled on the GPU at their own rate, written
//! as one CSV row a sample (`probes.csv`), apart from the output frames.
//!
//! ```toml
//! [probes]
//! interval = 0.001          # seconds between samples; left out: every step
//!
//! [[probes.probe]]
//! name = "P1"
//! kind = "pressure"         # or "density", "velocity": at `position`
//! position = [2.3955, 0.021, 0.5]
//!
//! [[probes.probe]]
//! name = "H1"
//! kind = "height"           # the free surface over the vertical line at x, z
//! position = [0.496, 0.5]
//!
//! [[probes.probe]]
//! name = "F"
//! kind = "force"            # the fluid's force on an obstacle
//! obstacle = 0
//! ```

use glam::Vec3;
use serde::Deserialize;

use crate::scene::Aabb;

/// Probes a scene may hold (the GPU pass's table is this long).
pub const MAX_PROBES: usize = 64;

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProbes {
    /// Seconds between samples; left out, every step.
    #[schemars(extend("exclusiveMinimum" = 0))]
    pub(super) interval: Option<f32>,
    #[serde(rename = "probe", default)]
    pub(super) probes: Vec<RawProbe>,
}

#[derive(Debug, Clone, Deserialize, schemars::JsonSchema)]
#[serde(deny_unknown_fields)]
pub(super) struct RawProbe {
    /// The probe's column in probes.csv.
    pub(super) name: String,
    /// `"pressure"`, `"density"` or `"velocity"` at `position` (x, y, z); `"height"`, the free
    /// surface over the vertical line at `position` (x, z); `"force"`, the fluid's force on
    /// obstacle number `obstacle`.
    pub(super) kind: String,
    /// Where a point probe samples (x, y, z), or where a height gauge stands (x, z), m.
    pub(super) position: Option<Vec<f32>>,
    /// A force probe's obstacle: its index among the `[[obstacle]]` tables, from 0.
    pub(super) obstacle: Option<i64>,
}

/// The scene's probes and how often they are sampled.
#[derive(Debug, Clone, PartialEq)]
pub struct Probes {
    /// Seconds between samples; None: every step.
    pub interval: Option<f32>,
    pub probes: Vec<Probe>,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Probe {
    pub name: String,
    pub kind: ProbeKind,
}

/// What a probe measures, and where.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum ProbeKind {
    /// The fluid pressure at a point, Shepard-interpolated over the fluid around it (so a point
    /// on a wall sees only the fluid side); NaN where no fluid is within reach.
    Pressure(Vec3),
    /// The fluid density at a point, interpolated as the pressure.
    Density(Vec3),
    /// The fluid velocity at a point, interpolated as the pressure.
    Velocity(Vec3),
    /// The free surface over the vertical line at (x, z): the highest point where the fluid
    /// fraction sum_j (m / rho_j) W reaches 0.5, as a height above the domain's floor.
    Height { x: f32, z: f32 },
    /// The fluid's force on obstacle `index` (its wall particles' pair forces, summed).
    Force { index: usize, obstacle: Aabb },
}

impl ProbeKind {
    pub fn name(&self) -> &'static str {
        match self {
            ProbeKind::Pressure(_) => "pressure",
            ProbeKind::Density(_) => "density",
            ProbeKind::Velocity(_) => "velocity",
            ProbeKind::Height { .. } => "height",
            ProbeKind::Force { .. } => "force",
        }
    }

    pub fn unit(&self) -> &'static str {
        match self {
            ProbeKind::Pressure(_) => "Pa",
            ProbeKind::Density(_) => "kg/m^3",
            ProbeKind::Velocity(_) => "m/s",
            ProbeKind::Height { .. } => "m",
            ProbeKind::Force { .. } => "N",
        }
    }

    /// The CSV columns it fills: one value, or x, y, z components.
    pub fn columns(&self) -> usize {
        match self {
            ProbeKind::Velocity(_) | ProbeKind::Force { .. } => 3,
            _ => 1,
        }
    }

    /// Where it is, in words for the CSV header and the summary.
    pub fn place(&self) -> String {
        let point = |p: Vec3| format!("({}, {}, {}) m", p.x, p.y, p.z);
        match self {
            ProbeKind::Pressure(p) | ProbeKind::Density(p) | ProbeKind::Velocity(p) => point(*p),
            ProbeKind::Height { x, z } => format!("the vertical line x = {x} m, z = {z} m"),
            ProbeKind::Force { index, obstacle } => format!(
                "obstacle[{index}], {} to {}",
                point(obstacle.min),
                point(obstacle.max)
            ),
        }
    }
}

impl Probe {
    /// The CSV column names: the probe's name, with `_x`, `_y`, `_z` for vectors.
    pub fn column_names(&self) -> Vec<String> {
        match self.kind.columns() {
            1 => vec![self.name.clone()],
            _ => ["x", "y", "z"]
                .iter()
                .map(|axis| format!("{}_{axis}", self.name))
                .collect(),
        }
    }
}

impl Probes {
    /// Values a sample row holds after its time.
    pub fn row_width(&self) -> usize {
        self.probes.iter().map(|p| p.kind.columns()).sum()
    }

    /// The kinds the scene's probes use, in the order of their first probe.
    pub fn kinds(&self) -> Vec<&'static str> {
        let mut kinds = Vec::new();
        for probe in &self.probes {
            if !kinds.contains(&probe.kind.name()) {
                kinds.push(probe.kind.name());
            }
        }
        kinds
    }
}

/// What validating one probe needs to know of the scene.
pub(super) struct ProbeContext<'a> {
    pub(super) domain: Aabb,
    pub(super) obstacles: &'a [Aabb],
    pub(super) boundary_particles: bool,
    /// `probes.interval`'s bound in the scene schema.
    pub(super) interval_bound: Option<super::schema::Bound>,
}

/// Checks `[probes]`; an error is (key, problem).
pub(super) fn validate(
    raw: &RawProbes,
    scene: &ProbeContext,
) -> std::result::Result<Probes, (String, String)> {
    let interval = match raw.interval {
        Some(t) => match scene.interval_bound {
            Some(bound) if bound.contains(t.into()) => Some(t),
            bound => {
                let rule = bound.map_or_else(|| "has no bound".into(), |b| b.requirement());
                return Err((
                    "probes.interval".into(),
                    format!("{rule} of seconds, got {t}; leave it out to sample every step"),
                ));
            }
        },
        None => None,
    };
    if raw.probes.is_empty() {
        return Err((
            "probes.probe".into(),
            "names no probe: add [[probes.probe]] entries, or leave [probes] out".into(),
        ));
    }
    if raw.probes.len() > MAX_PROBES {
        return Err((
            "probes.probe".into(),
            format!("at most {MAX_PROBES} probes (got {})", raw.probes.len()),
        ));
    }
    let mut probes: Vec<Probe> = Vec::new();
    for (i, raw) in raw.probes.iter().enumerate() {
        let key = format!("probes.probe[{i}]");
        let probe = validate_probe(raw, scene).map_err(|(field, problem)| {
            (
                format!("{key}.{field}"),
                format!("({:?}) {problem}", raw.name),
            )
        })?;
        if probes.iter().any(|p| p.name == probe.name) {
            return Err((
                format!("{key}.name"),
                format!("{:?} is already the name of another probe", probe.name),
            ));
        }
        probes.push(probe);
    }
    Ok(Probes { interval, probes })
}

fn validate_probe(
    raw: &RawProbe,
    scene: &ProbeContext,
) -> std::result::Result<Probe, (&'static str, String)> {
    let name_ok = !raw.name.is_empty()
        && raw
            .name
            .chars()
            .all(|c| c.is_ascii_alphanumeric() || c == '_' || c == '-');
    if !name_ok {
        return Err((
            "name",
            "must be letters, digits, '_' or '-' (it heads a CSV column)".into(),
        ));
    }
    let domain = scene.domain;
    let kind = match raw.kind.as_str() {
        "pressure" | "density" | "velocity" => {
            let p = position(raw, 3)?;
            let p = Vec3::new(p[0], p[1], p[2]);
            if !domain.contains(p) {
                return Err(("position", "lies outside the domain".into()));
            }
            // On a face is where a wall probe belongs; strictly inside is the obstacle itself.
            if scene
                .obstacles
                .iter()
                .any(|b| p.cmpgt(b.min).all() && p.cmplt(b.max).all())
            {
                return Err(("position", "lies inside an obstacle".into()));
            }
            no_obstacle(raw)?;
            match raw.kind.as_str() {
                "pressure" => ProbeKind::Pressure(p),
                "density" => ProbeKind::Density(p),
                _ => ProbeKind::Velocity(p),
            }
        }
        "height" => {
            let p = position(raw, 2)?;
            let (x, z) = (p[0], p[1]);
            if !(x >= domain.min.x && x <= domain.max.x && z >= domain.min.z && z <= domain.max.z) {
                return Err(("position", "lies outside the domain's floor".into()));
            }
            no_obstacle(raw)?;
            ProbeKind::Height { x, z }
        }
        "force" => {
            if raw.position.is_some() {
                return Err((
                    "position",
                    "a force probe names its obstacle, not a position".into(),
                ));
            }
            let Some(index) = raw.obstacle else {
                return Err((
                    "obstacle",
                    "a force probe needs the index of an [[obstacle]] (0 is the first)".into(),
                ));
            };
            let Some(obstacle) = usize::try_from(index)
                .ok()
                .and_then(|i| scene.obstacles.get(i))
            else {
                return Err((
                    "obstacle",
                    format!(
                        "is {index}, but the scene has {} obstacle(s): give 0 to {}",
                        scene.obstacles.len(),
                        scene.obstacles.len() as i64 - 1
                    ),
                ));
            };
            if !scene.boundary_particles {
                return Err((
                    "kind",
                    "a force probe sums the obstacle's wall particles: set [boundary] method = \"dummy_particles\" or \"particles\"".into(),
                ));
            }
            ProbeKind::Force {
                index: index as usize,
                obstacle: *obstacle,
            }
        }
        other => {
            return Err((
                "kind",
                format!("unknown kind {other:?}: use \"pressure\", \"density\", \"velocity\", \"height\" or \"force\""),
            ))
        }
    };
    Ok(Probe {
        name: raw.name.clone(),
        kind,
    })
}

fn position(raw: &RawProbe, len: usize) -> std::result::Result<Vec<f32>, (&'static str, String)> {
    let what = if len == 3 { "[x, y, z]" } else { "[x, z]" };
    match &raw.position {
        Some(p) if p.len() == len && p.iter().all(|v| v.is_finite()) => Ok(p.clone()),
        Some(p) => Err((
            "position",
            format!("must be {what} in metres (got {} numbers)", p.len()),
        )),
        None => Err((
            "position",
            format!("a {} probe needs position = {what} in metres", raw.kind),
        )),
    }
}

fn no_obstacle(raw: &RawProbe) -> std::result::Result<(), (&'static str, String)> {
    match raw.obstacle {
        Some(_) => Err((
            "obstacle",
            format!(
                "only a force probe names an obstacle, not a {} probe",
                raw.kind
            ),
        )),
        None => Ok(()),
    }
}
