//! Every composed compute shader, in every variant the scene's effects can select, parsed and
//! validated by naga without a GPU: each binding slot declared once per module, a `main` entry
//! point, and every `#[repr(C)]` mirror of a WGSL struct with the same fields at the same
//! offsets.

use std::collections::{HashMap, HashSet};

use wgsph::sim::moving::MovingSolid;
use wgsph::sim::params::{Clock, Particle, SimParams, Specialisation, WallState};
use wgsph::sim::passes::shaders::{self, every_compute_shader};
use wgsph::sim::passes::slots::{Slot, Usage};
use wgsph::sim::smoothing::SmoothingKernel;

/// One way an axis sets a specialisation.
type Setter = Box<dyn Fn(&mut Specialisation)>;

/// One axis of variation: the ways it can set a specialisation.
struct Axis {
    name: &'static str,
    values: Vec<Setter>,
}

fn axis(name: &'static str, values: Vec<Setter>) -> Axis {
    Axis { name, values }
}

/// Everything that changes a composed shader's text.
fn axes() -> Vec<Axis> {
    let mut boundary: Vec<Setter> = vec![
        Box::new(|_| {}),
        Box::new(|s| s.wall_density = true),
        Box::new(|s| s.boundary_particles = true),
    ];
    for conservative in [true, false] {
        for wall_viscosity in [None, Some(0), Some(1), Some(2), Some(3)] {
            boundary.push(Box::new(move |s| {
                s.boundary_particles = true;
                s.wall_pressure = true;
                s.conservative_walls = conservative;
                s.no_slip = wall_viscosity.is_some();
                s.viscosity = wall_viscosity.unwrap_or(0);
            }));
        }
    }
    let mut axes = vec![
        axis("boundary", boundary),
        axis(
            "surface tension",
            vec![Box::new(|_| {}), Box::new(|s| s.surface_tension = true)],
        ),
        axis(
            "gradient correction",
            vec![
                Box::new(|_| {}),
                Box::new(|s| s.gradient_correction = 1),
                Box::new(|s| s.gradient_correction = 2),
            ],
        ),
        axis(
            "adaptive",
            vec![Box::new(|_| {}), Box::new(|s| s.adaptive = true)],
        ),
        axis(
            "obstacles",
            vec![
                Box::new(|_| {}),
                Box::new(|s| s.obstacles = true),
                // Lifted obstacles come with particle walls and the adaptive clock.
                Box::new(|s| {
                    s.obstacles = true;
                    s.lifted_obstacles = true;
                    s.adaptive = true;
                    s.boundary_particles = true;
                }),
            ],
        ),
        axis(
            "moving solids",
            vec![
                Box::new(|_| {}),
                // Moving solids come with particle walls and the adaptive clock.
                Box::new(|s| {
                    s.moving_solids = true;
                    s.adaptive = true;
                    s.boundary_particles = true;
                }),
                Box::new(|s| {
                    s.moving_solids = true;
                    s.adaptive = true;
                    s.boundary_particles = true;
                    s.wall_pressure = true;
                    s.no_slip = true;
                    s.viscosity = 3;
                }),
            ],
        ),
        axis(
            "periodic",
            vec![
                Box::new(|_| {}),
                Box::new(|s| s.periodic = [false, false, true]),
                Box::new(|s| s.periodic = [true, true, true]),
            ],
        ),
        axis(
            "dfsph walls",
            vec![
                Box::new(|_| {}),
                Box::new(|s| {
                    s.boundary_particles = true;
                    s.dfsph_walls = true;
                }),
            ],
        ),
        axis(
            "kernel",
            vec![
                Box::new(|s| s.kernel = SmoothingKernel::Muller),
                Box::new(|s| s.kernel = SmoothingKernel::Wendland),
            ],
        ),
        axis(
            "domain walls",
            vec![Box::new(|_| {}), Box::new(|s| s.domain_walls = false)],
        ),
    ];
    // Each registered effect, off and on.
    axes.extend(
        wgsph::sim::registry::REGISTERED
            .iter()
            .enumerate()
            .map(|(i, effect)| {
                axis(
                    effect.name(),
                    vec![
                        Box::new(|_| {}),
                        Box::new(move |s: &mut Specialisation| s.effects = s.effects.with(i)),
                    ],
                )
            }),
    );
    axes
}

fn base() -> Specialisation {
    let scene = wgsph::Scene::default_scene();
    Specialisation::for_effects(&scene.effects)
}

fn shader_of(spec: Specialisation, pass: &str) -> String {
    every_compute_shader(spec)
        .into_iter()
        .find(|(name, _)| *name == pass)
        .map(|(_, source)| source)
        .unwrap()
}

/// Every combination of the axes that change `pass`'s text (an axis that changes nothing from
/// the base leaves it alone), each composed once.
fn variants_of(pass: &str, axes: &[Axis]) -> Vec<(String, String)> {
    let base = base();
    let plain = shader_of(base, pass);
    let relevant: Vec<&Axis> = axes
        .iter()
        .filter(|a| {
            a.values.iter().any(|set| {
                let mut s = base;
                set(&mut s);
                shader_of(s, pass) != plain
            })
        })
        .collect();
    let mut out = Vec::new();
    let mut seen = HashSet::new();
    let mut choice = vec![0usize; relevant.len()];
    loop {
        let mut spec = base;
        let mut label = Vec::new();
        for (a, &k) in relevant.iter().zip(&choice) {
            (a.values[k])(&mut spec);
            label.push(format!("{} #{k}", a.name));
        }
        let source = shader_of(spec, pass);
        if seen.insert(source.clone()) {
            out.push((label.join(", "), source));
        }
        // The next combination, the last axis fastest.
        let mut i = relevant.len();
        loop {
            if i == 0 {
                return out;
            }
            i -= 1;
            choice[i] += 1;
            if choice[i] < relevant[i].values.len() {
                break;
            }
            choice[i] = 0;
        }
    }
}

fn parse_and_validate(pass: &str, label: &str, source: &str) -> naga::Module {
    let module = naga::front::wgsl::parse_str(source).unwrap_or_else(|e| {
        panic!(
            "{pass} ({label}) does not parse:\n{}",
            e.emit_to_string(source)
        )
    });
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::default(),
    )
    .validate(&module)
    .unwrap_or_else(|e| {
        panic!(
            "{pass} ({label}) does not validate:\n{}",
            e.emit_to_string(source)
        )
    });
    module
}

#[test]
fn every_variant_of_every_pass_parses_validates_and_declares_each_slot_once() {
    let axes = axes();
    let mut modules = 0;
    for (pass, _) in every_compute_shader(base()) {
        let variants = variants_of(pass, &axes);
        for (label, source) in &variants {
            let module = parse_and_validate(pass, label, source);
            assert!(
                module
                    .entry_points
                    .iter()
                    .any(|e| e.name == "main" && e.stage == naga::ShaderStage::Compute),
                "{pass} ({label}) has no compute entry point main"
            );
            let mut slots: HashMap<(u32, u32), String> = HashMap::new();
            for (_, global) in module.global_variables.iter() {
                let Some(binding) = &global.binding else {
                    continue;
                };
                let name = global.name.clone().unwrap_or_default();
                if let Some(other) = slots.insert((binding.group, binding.binding), name.clone()) {
                    panic!(
                        "{pass} ({label}): binding {} declared twice, as {other} and as {name}",
                        binding.binding
                    );
                }
            }
            modules += 1;
        }
        println!("{pass}: {} variants", variants.len());
    }
    println!("{modules} modules validated");
    // The render shaders too.
    parse_and_validate("impostor", "render", &shaders::impostor());
    parse_and_validate("surface", "render", &shaders::surface());
}

/// A type as WGSL spells it, enough to tell two buffers apart across modules (an atomic is
/// its scalar: the pass that counts into a buffer sees atomics where readers see values).
fn type_name(module: &naga::Module, ty: naga::Handle<naga::Type>) -> String {
    let ty = &module.types[ty];
    if let Some(name) = &ty.name {
        return name.clone();
    }
    let scalar = |s: &naga::Scalar| {
        let kind = match s.kind {
            naga::ScalarKind::Float => "f",
            naga::ScalarKind::Uint => "u",
            naga::ScalarKind::Sint => "i",
            other => return format!("{other:?}"),
        };
        format!("{kind}{}", s.width * 8)
    };
    let size = |n: naga::VectorSize| n as u8;
    match &ty.inner {
        naga::TypeInner::Array { base, .. } => format!("array<{}>", type_name(module, *base)),
        naga::TypeInner::Atomic(s) | naga::TypeInner::Scalar(s) => scalar(s),
        naga::TypeInner::Vector { size: n, scalar: s } => format!("vec{}<{}>", size(*n), scalar(s)),
        naga::TypeInner::Matrix {
            columns,
            rows,
            scalar: s,
        } => format!("mat{}x{}<{}>", size(*columns), size(*rows), scalar(s)),
        // A texture one pass writes (storage) and the next reads (sampled) is one texture.
        naga::TypeInner::Image {
            dim: naga::ImageDimension::D2,
            arrayed: false,
            class:
                naga::ImageClass::Storage {
                    format: naga::StorageFormat::Rgba32Float,
                    ..
                }
                | naga::ImageClass::Sampled {
                    kind: naga::ScalarKind::Float,
                    multi: false,
                },
        } => "texture_2d of rgba32float".to_string(),
        inner => format!("{inner:?}"),
    }
}

#[test]
fn every_binding_names_a_registry_slot_of_its_stated_type_in_every_shader() {
    // In the sources: no binding number written by hand outside the renderer.
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("shaders");
    let mut files = 0;
    for folder in ["lib", "passes", "variants", "debug"] {
        for entry in std::fs::read_dir(root.join(folder)).unwrap() {
            let path = entry.unwrap().path();
            let text = std::fs::read_to_string(&path).unwrap();
            for (n, line) in text.lines().enumerate() {
                if let Some(at) = line.find("@binding(") {
                    assert!(
                        line[at + 9..].starts_with("SLOT_"),
                        "{}:{}: a binding names its slot (src/sim/passes/slots.rs): {line}",
                        path.display(),
                        n + 1
                    );
                }
            }
            files += 1;
        }
    }
    assert!(files > 30, "read {files} shader files");
    // In the composed modules: each slot is the same buffer type wherever it is bound.
    let mut types: HashMap<u32, (String, String)> = HashMap::new();
    let axes = axes();
    for (pass, _) in every_compute_shader(base()) {
        for (label, source) in variants_of(pass, &axes) {
            let module = parse_and_validate(pass, &label, &source);
            for (_, global) in module.global_variables.iter() {
                let Some(binding) = &global.binding else {
                    continue;
                };
                let slot = Slot::ALL
                    .get(binding.binding as usize)
                    .unwrap_or_else(|| panic!("{pass}: binding {} is no slot", binding.binding));
                let ty = type_name(&module, global.ty);
                let made_as = match global.space {
                    naga::AddressSpace::Uniform => Usage::Uniform,
                    naga::AddressSpace::Storage { .. } => Usage::Storage,
                    _ => Usage::Texture,
                };
                let usage = match slot.usage() {
                    Usage::StorageVertex | Usage::StorageIndirect => Usage::Storage,
                    usage => usage,
                };
                assert_eq!(
                    usage,
                    made_as,
                    "{slot:?} is bound as {:?} in {pass} ({label}) but the registry makes it {:?}",
                    global.space,
                    slot.usage()
                );
                let seen = types
                    .entry(binding.binding)
                    .or_insert_with(|| (ty.clone(), pass.to_string()));
                assert_eq!(
                    seen.0, ty,
                    "{slot:?} is {} in {} but {ty} in {pass} ({label})",
                    seen.0, seen.1
                );
            }
        }
    }
    println!("{} slots bound", types.len());
    // The registry states each slot's type: every shader that binds it declares that type.
    let wrong: Vec<String> = types
        .iter()
        .filter_map(|(&number, (ty, pass))| {
            let slot = Slot::ALL[number as usize];
            (slot.wgsl_type() != ty).then(|| format!("{slot:?}: \"{ty}\" (in {pass})"))
        })
        .collect();
    assert!(
        wrong.is_empty(),
        "the registry (src/sim/passes/slots.rs) states another type:\n{}",
        wrong.join("\n")
    );
}

/// The offset of every member of WGSL struct `name` in a module that declares it.
fn wgsl_layout(module: &naga::Module, name: &str) -> (Vec<(String, u32)>, u32) {
    let (_, ty) = module
        .types
        .iter()
        .find(|(_, t)| t.name.as_deref() == Some(name))
        .unwrap_or_else(|| panic!("no WGSL struct {name}"));
    match &ty.inner {
        naga::TypeInner::Struct { members, span } => (
            members
                .iter()
                .map(|m| (m.name.clone().unwrap_or_default(), m.offset))
                .collect(),
            *span,
        ),
        other => panic!("{name} is not a struct: {other:?}"),
    }
}

/// Rust field offsets, by name.
macro_rules! rust_layout {
    ($ty:ty; $($field:ident),* $(,)?) => {
        (
            vec![$((stringify!($field).to_string(), std::mem::offset_of!($ty, $field) as u32)),*],
            std::mem::size_of::<$ty>() as u32,
        )
    };
}

fn assert_mirror(module: &naga::Module, wgsl: &str, rust: (Vec<(String, u32)>, u32)) {
    let (members, span) = wgsl_layout(module, wgsl);
    let (fields, size) = rust;
    // Padding is named `_pad` in Rust and `pad`/`_pad...` in WGSL: compare the real fields.
    let real = |name: &str| !name.trim_start_matches('_').starts_with("pad");
    let members: Vec<_> = members.into_iter().filter(|(n, _)| real(n)).collect();
    let fields: Vec<_> = fields.into_iter().filter(|(n, _)| real(n)).collect();
    assert_eq!(
        members, fields,
        "{wgsl}: WGSL members (left) and the Rust mirror's fields (right) differ in name, order or offset"
    );
    assert_eq!(span, size, "{wgsl}: WGSL size {span}, Rust size {size}");
}

#[test]
fn every_rust_mirror_matches_its_wgsl_struct_field_by_field() {
    let mut spec = base();
    spec.adaptive = true;
    let common = parse_and_validate("dfsph_check", "layouts", &shaders::dfsph_check(spec));
    assert_mirror(
        &common,
        "Particle",
        rust_layout!(Particle; position, id, velocity, density, pressure, kappa_density, kappa_divergence, flags),
    );
    assert_mirror(
        &common,
        "SimParams",
        rust_layout!(SimParams;
            domain_min, particle_count, domain_max, cell_size, grid_dims, cell_count, gravity, dt,
            h, h2, mass, rest_density, stiffness, viscosity_strength, restitution,
            wall_density_scale, density_kernel_coef, gradient_kernel_coef, visc_laplacian_coef,
            wall_margin, clamp_negative_pressure, speed_of_sound, boundary_friction,
            eos_speed_of_sound, cfl, force_factor, viscous_dt_limit, min_dt, surface_tension,
            damping_rate, cell_reach, correction_min_determinant, period, contact_radius,
            face_contact_range, face_contact_stiffness),
    );
    assert_mirror(
        &common,
        "WallState",
        rust_layout!(WallState; velocity, pressure, density, rest_fluid_density),
    );
    assert_mirror(
        &common,
        "Clock",
        rust_layout!(Clock; time, dt, frame_end, steps, dt_min, dt_max),
    );
    let mut moving = spec;
    moving.moving_solids = true;
    moving.boundary_particles = true;
    let moving = parse_and_validate("density", "moving", &shaders::density(moving, None));
    assert_mirror(
        &moving,
        "MovingSolid",
        rust_layout!(MovingSolid; first, count, kind, key_first, key_count, smoothed, pivot, axis, wave, rest_min, rest_max),
    );
    use wgsph::sim::dfsph::{DfsphSettings, StepRecord};
    assert_mirror(
        &common,
        "DfsphSettings",
        rust_layout!(DfsphSettings;
            density_tolerance, divergence_tolerance, min_iterations, max_iterations,
            residual_scale, warm_start, dispatch_x, dispatch_y, compliance, relaxation,
            wall_dispatch_x, wall_dispatch_y),
    );
    assert_mirror(
        &common,
        "StepRecord",
        rust_layout!(StepRecord;
            divergence_iterations, divergence_residual, density_iterations, density_residual),
    );
    let watchdog = parse_and_validate("watchdog", "layouts", &shaders::watchdog());
    use wgsph::sim::watchdog::WatchdogReport;
    assert_mirror(
        &watchdog,
        "Report",
        rust_layout!(WatchdogReport;
            non_finite, outside, first_bad, max_speed_bits, max_density_bits, guard_events,
            guard_lowest_id, guard_lowest_position, guard_lowest_speed, removed),
    );
    let render = parse_and_validate("impostor", "layouts", &shaders::impostor());
    use wgsph::render::camera::RenderParams;
    assert_mirror(
        &render,
        "RenderParams",
        rust_layout!(RenderParams;
            view, proj, radius, pressure_max, speed_max, colour_by, range_low, range_high,
            surface_depth),
    );
    let probes = parse_and_validate("probes", "layouts", &shaders::probes(spec));
    use wgsph::sim::probes::{ProbeSpec, ProbeState, ProbeTable};
    assert_mirror(
        &probes,
        "ProbeSpec",
        rust_layout!(ProbeSpec; at, extent, kind_column),
    );
    assert_mirror(
        &probes,
        "ProbeTable",
        rust_layout!(ProbeTable; count, row_width, capacity, interval, height_step, probes),
    );
    assert_mirror(
        &probes,
        "ProbeState",
        rust_layout!(ProbeState; rows, steps, next_index, dropped, last_time),
    );
}
