//! Scene files that must be refused: each case edits the tiny test scene and names what the
//! error must say (the file, the key, what would be valid). The CLI's exit code and the absence
//! of output for a refused scene are tested once, in tests/cli.rs.

use std::path::Path;

use super::Scene;

const TINY: &str = include_str!("../../tests/scenes/tiny.toml");

enum Edit {
    Replace(&'static str, &'static str),
    Append(&'static str),
    /// The tiny scene on dummy-particle walls, with a table appended (a `[[solid]]`'s mesh
    /// path is relative to `scenes/bad.toml`).
    OnDummyWalls(&'static str),
    /// Several replacements, in order.
    Replaces(&'static [(&'static str, &'static str)]),
}

const IMPULSE: &str = "method = \"impulse\"\nrestitution = 0.3";

struct Case {
    name: &'static str,
    edit: Edit,
    needles: &'static [&'static str],
}

const CASES: &[Case] = &[
    Case {
        name: "malformed TOML, with its position",
        edit: Edit::Replace("spacing = 0.02", "spacing = = 0.02"),
        needles: &["line"],
    },
    Case {
        name: "an unknown key, by name",
        edit: Edit::Replace(
            "rest_density = 1000.0",
            "rest_density = 1000.0\nrest_densty = 0.2",
        ),
        needles: &["rest_densty", "line"],
    },
    Case {
        name: "a negative spacing",
        edit: Edit::Replace("spacing = 0.02", "spacing = -0.02"),
        needles: &["particles.spacing", "positive"],
    },
    Case {
        name: "a negative damping rate",
        edit: Edit::Append("[damping]\nrate = -1.0\nuntil = 0.5\n"),
        needles: &["damping.rate", "zero or positive"],
    },
    Case {
        name: "damping without its end",
        edit: Edit::Append("[damping]\nrate = 10.0\n"),
        needles: &["damping", "until"],
    },
    Case {
        name: "a fluid block outside the domain",
        edit: Edit::Replace("max = [0.1, 0.16, 0.1]", "max = [0.1, 0.16, 0.5]"),
        needles: &["fluid[0]", "outside the domain"],
    },
    Case {
        name: "an unknown parameter of a method, naming the method",
        edit: Edit::Replace("mu = 0.5", "mux = 0.5"),
        needles: &["viscosity", "\"muller\"", "mux", "line"],
    },
    Case {
        name: "an unknown method, with the valid ones",
        edit: Edit::Replace("method = \"muller\"", "method = \"mueller\""),
        needles: &["viscosity", "mueller", "xsph", "artificial"],
    },
    Case {
        name: "no pressure model",
        edit: Edit::Replace("[pressure]\nmethod = \"yan\"\nstiffness = 20000.0\n", ""),
        needles: &["pressure", "yan"],
    },
    Case {
        name: "an obstacle without boundary particles",
        edit: Edit::Append("[[obstacle]]\nmin = [0.15, 0.0, 0.0]\nmax = [0.2, 0.05, 0.1]\n"),
        needles: &["obstacle[0]", "particles"],
    },
    Case {
        name: "an obstacle lifted backwards",
        edit: Edit::Append(
            "[[obstacle]]\nmin = [0.15, 0.0, 0.0]\nmax = [0.2, 0.05, 0.1]\nlift_speed = -1.0\n",
        ),
        needles: &["obstacle[0].lift_speed", "-1"],
    },
    Case {
        name: "a lifted obstacle in a fixed-step run",
        edit: Edit::Append(
            "[[obstacle]]\nmin = [0.15, 0.0, 0.0]\nmax = [0.2, 0.05, 0.1]\nlift_speed = 1.0\n",
        ),
        needles: &["obstacle[0].lift_speed", "[time.adaptive]"],
    },
    Case {
        name: "a lifted obstacle with DFSPH, which does not lift",
        edit: Edit::Replace(
            "[pressure]\nmethod = \"yan\"\nstiffness = 20000.0\n",
            "[pressure]\nmethod = \"dfsph\"\n\n[time.adaptive]\ncfl = 0.4\n\n[[obstacle]]\nmin = [0.15, 0.0, 0.0]\nmax = [0.2, 0.05, 0.1]\nlift_speed = 1.0\n",
        ),
        needles: &["obstacle[0].lift_speed", "dfsph", "static obstacle"],
    },
    Case {
        name: "a periodic axis that is not an axis",
        edit: Edit::Replace(
            "max = [0.3, 0.2, 0.1]\n",
            "max = [0.3, 0.2, 0.1]\nperiodic = [\"w\"]\n",
        ),
        needles: &["domain.periodic", "\"x\""],
    },
    Case {
        name: "an unknown kernel",
        edit: Edit::Replace("spacing = 0.02\n", "spacing = 0.02\nkernel = \"gauss\"\n"),
        needles: &["kernel", "gauss", "wendland"],
    },
    Case {
        name: "an unknown gradient normalisation",
        edit: Edit::Replace("spacing = 0.02\n", "spacing = 0.02\ngradient = \"exact\"\n"),
        needles: &["gradient", "exact", "lattice"],
    },
    Case {
        name: "a probe outside the domain",
        edit: Edit::Append(
            "[[probes.probe]]\nname = \"P1\"\nkind = \"pressure\"\nposition = [0.5, 0.1, 0.05]\n",
        ),
        needles: &["probes.probe[0].position", "\"P1\"", "outside the domain"],
    },
    Case {
        name: "a probe inside an obstacle",
        edit: Edit::Replace(
            "method = \"impulse\"\nrestitution = 0.3\n",
            "method = \"dummy_particles\"\n\n[[obstacle]]\nmin = [0.15, 0.0, 0.0]\nmax = [0.2, 0.05, 0.1]\n\n[[probes.probe]]\nname = \"P1\"\nkind = \"density\"\nposition = [0.17, 0.02, 0.05]\n",
        ),
        needles: &["probes.probe[0].position", "\"P1\"", "inside an obstacle"],
    },
    Case {
        name: "a face contact speed past the speed of sound",
        edit: Edit::Replace(
            "method = \"impulse\"\nrestitution = 0.3\n",
            "method = \"dummy_particles\"\nface_contact_speed = 1.5\n",
        ),
        needles: &["boundary.face_contact_speed", "(0, 1]", "1.5"],
    },
    Case {
        name: "samples with their own pressure outside DFSPH",
        edit: Edit::Replace(
            "method = \"impulse\"\nrestitution = 0.3\n",
            "method = \"particles\"\nsampling = \"lattice\"\npressure = \"solved\"\n",
        ),
        needles: &["boundary.pressure", "dfsph", "\"mirrored\""],
    },
    Case {
        name: "a probe of an unknown kind, with the valid ones",
        edit: Edit::Append(
            "[[probes.probe]]\nname = \"P1\"\nkind = \"temperature\"\nposition = [0.1, 0.1, 0.05]\n",
        ),
        needles: &["probes.probe[0].kind", "temperature", "\"height\"", "\"force\""],
    },
    Case {
        name: "a height gauge given a point",
        edit: Edit::Append(
            "[[probes.probe]]\nname = \"H1\"\nkind = \"height\"\nposition = [0.1, 0.1, 0.05]\n",
        ),
        needles: &["probes.probe[0].position", "[x, z]"],
    },
    Case {
        name: "a force probe on an obstacle the scene lacks",
        edit: Edit::Append("[[probes.probe]]\nname = \"F\"\nkind = \"force\"\nobstacle = 2\n"),
        needles: &["probes.probe[0].obstacle", "0 obstacle"],
    },
    Case {
        name: "two probes of one name",
        edit: Edit::Append(
            "[[probes.probe]]\nname = \"P\"\nkind = \"pressure\"\nposition = [0.1, 0.1, 0.05]\n[[probes.probe]]\nname = \"P\"\nkind = \"density\"\nposition = [0.1, 0.1, 0.05]\n",
        ),
        needles: &["probes.probe[1].name", "already"],
    },
    Case {
        name: "a probe interval that is not positive",
        edit: Edit::Append(
            "[probes]\ninterval = 0.0\n[[probes.probe]]\nname = \"P\"\nkind = \"pressure\"\nposition = [0.1, 0.1, 0.05]\n",
        ),
        needles: &["probes.interval", "positive", "every step"],
    },
    Case {
        name: "camera keys out of time order",
        edit: Edit::Append(
            "[[camera.key]]\ntime = 1.0\nposition = [0.15, 0.15, 0.6]\ntarget = [0.15, 0.07, 0.05]\n[[camera.key]]\ntime = 0.5\nposition = [0.3, 0.15, 0.6]\ntarget = [0.15, 0.07, 0.05]\n",
        ),
        needles: &["camera.key[1].time", "after"],
    },
    Case {
        name: "a camera path of one key",
        edit: Edit::Append(
            "[[camera.key]]\ntime = 0.0\nposition = [0.15, 0.15, 0.6]\ntarget = [0.15, 0.07, 0.05]\n",
        ),
        needles: &["camera.key", "two key frames"],
    },
    Case {
        name: "an orbit that never turns",
        edit: Edit::Append("[camera.orbit]\nperiod = 0.0\n"),
        needles: &["camera.orbit.period", "non-zero"],
    },
    Case {
        name: "an unknown colour field, with the valid ones",
        edit: Edit::Append("[render]\ncolour_by = \"vorticity\"\n"),
        needles: &["render.colour_by", "vorticity", "\"density\""],
    },
    Case {
        name: "a colour bar for the paper's two-field colours",
        edit: Edit::Append("[render]\ncolour_bar = true\n"),
        needles: &["render.colour_bar", "colour_by"],
    },
    Case {
        name: "a tint for the particle style",
        edit: Edit::Append("[render]\ntint = true\n"),
        needles: &["render.tint", "style = \"surface\""],
    },
    Case {
        name: "a colour range the wrong way round",
        edit: Edit::Append("[render]\ncolour_by = \"speed\"\nrange = [2.0, 1.0]\n"),
        needles: &["render.range", "low below high"],
    },
    Case {
        name: "a [surface] block without the surface output",
        edit: Edit::Append("[surface]\niso_level = 0.5\n"),
        needles: &["surface", "[output] surface = true"],
    },
    Case {
        name: "an iso level outside 0..1",
        edit: Edit::Append("[output]\nsurface = true\n\n[surface]\niso_level = 1.5\n"),
        needles: &["surface.iso_level", "(0, 1)"],
    },
    Case {
        name: "an unknown render style",
        edit: Edit::Append("[render]\nstyle = \"voxels\"\n"),
        needles: &["render.style", "voxels", "\"surface\""],
    },
    Case {
        name: "a missing mesh file",
        edit: Edit::OnDummyWalls("[[solid]]\nmesh = \"../tests/meshes/nothing.obj\"\n"),
        needles: &["solid[0].mesh", "nothing.obj", "cannot read"],
    },
    Case {
        name: "an unreadable mesh",
        edit: Edit::OnDummyWalls("[[solid]]\nmesh = \"../tests/meshes/garbage.stl\"\n"),
        needles: &["solid[0].mesh", "garbage.stl", "as STL"],
    },
    Case {
        name: "an empty mesh",
        edit: Edit::OnDummyWalls("[[solid]]\nmesh = \"../tests/meshes/empty.obj\"\n"),
        needles: &["solid[0].mesh", "empty.obj", "no triangle"],
    },
    Case {
        name: "a mesh of another format",
        edit: Edit::OnDummyWalls("[[solid]]\nmesh = \"../tests/scenes/tiny.toml\"\n"),
        needles: &["solid[0].mesh", "neither an OBJ"],
    },
    Case {
        name: "an open mesh, with its open edges",
        edit: Edit::OnDummyWalls(
            "[[solid]]\nmesh = \"../tests/meshes/open_box.obj\"\nscale = 0.05\n",
        ),
        needles: &["solid[0].mesh", "open_box.obj", "not closed", "4 of its edges"],
    },
    Case {
        name: "a solid outside the domain",
        edit: Edit::OnDummyWalls("[[solid]]\nmesh = \"../assets/meshes/box.obj\"\n"),
        needles: &["solid[0]", "outside the domain"],
    },
    Case {
        name: "a zero scale",
        edit: Edit::OnDummyWalls(
            "[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = [0.05, 0.0, 0.05]\n",
        ),
        needles: &["solid[0].scale", "above 0"],
    },
    Case {
        name: "a rotation about no axis",
        edit: Edit::OnDummyWalls(
            "[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\nrotate = { axis = [0.0, 0.0, 0.0], degrees = 30.0 }\n",
        ),
        needles: &["solid[0].rotate", "non-zero axis"],
    },
    Case {
        name: "a solid on the impulse boundary",
        edit: Edit::Append("[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\n"),
        needles: &["solid[0]", "dummy_particles"],
    },
    Case {
        name: "a domain without walls on the impulse boundary",
        edit: Edit::Replace("max = [0.3, 0.2, 0.1]", "max = [0.3, 0.2, 0.1]\nwalls = false"),
        needles: &["domain.walls", "particles"],
    },
    Case {
        name: "a domain without walls and nothing else to hold the fluid",
        edit: Edit::Replaces(&[
            (IMPULSE, "method = \"dummy_particles\""),
            ("max = [0.3, 0.2, 0.1]", "max = [0.3, 0.2, 0.1]\nwalls = false"),
        ]),
        needles: &["domain.walls", "no wall"],
    },
    Case {
        name: "a fluid mesh that is open",
        edit: Edit::Append(
            "[[fluid]]\nmesh = \"../tests/meshes/open_box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n",
        ),
        needles: &["fluid[1].mesh", "open_box.obj", "not closed", "a fluid mesh"],
    },
    Case {
        name: "a fluid mesh that is missing",
        edit: Edit::Append("[[fluid]]\nmesh = \"../tests/meshes/nothing.obj\"\n"),
        needles: &["fluid[1].mesh", "nothing.obj", "cannot read"],
    },
    Case {
        name: "a fluid block with a mesh and a box",
        edit: Edit::Append(
            "[[fluid]]\nmesh = \"../assets/meshes/box.obj\"\nmin = [0.2, 0.0, 0.0]\nmax = [0.25, 0.05, 0.05]\n",
        ),
        needles: &["fluid[1]", "either mesh"],
    },
    Case {
        name: "a fluid block with neither a mesh nor a box",
        edit: Edit::Append("[[fluid]]\nvelocity = [1.0, 0.0, 0.0]\n"),
        needles: &["fluid[1]", "min and max", "mesh"],
    },
    Case {
        name: "a box fluid block placed as a mesh",
        edit: Edit::Append(
            "[[fluid]]\nmin = [0.2, 0.0, 0.0]\nmax = [0.25, 0.05, 0.05]\nscale = 2.0\n",
        ),
        needles: &["fluid[1]", "places a box"],
    },
    Case {
        name: "a damping zone without a length",
        edit: Edit::Append("[[damping_zone]]\nstart = [0.2, 0.0, 0.0]\nend = [0.2, 0.0, 0.0]\n"),
        needles: &["damping_zone[0]", "end apart from start"],
    },
    Case {
        name: "a damping zone outside the domain",
        edit: Edit::Append("[[damping_zone]]\nstart = [0.2, 0.0, 0.0]\nend = [0.4, 0.0, 0.0]\n"),
        needles: &["damping_zone[0].end", "outside the domain"],
    },
    Case {
        name: "a damping zone of no strength",
        edit: Edit::Append(
            "[[damping_zone]]\nstart = [0.2, 0.0, 0.0]\nend = [0.3, 0.0, 0.0]\nstrength = 0.0\n",
        ),
        needles: &["damping_zone[0].strength", "positive"],
    },
    Case {
        name: "a moving solid without the adaptive clock",
        edit: Edit::OnDummyWalls(
            "[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"rotation\"\ncentre = [0.225, 0.0, 0.045]\naxis = [0.0, 1.0, 0.0]\nrpm = 30.0\n",
        ),
        needles: &["solid[0].motion", "[time.adaptive]"],
    },
    Case {
        name: "keyframe times out of order",
        edit: Edit::OnDummyWalls(
            "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"keyframes\"\ntimes = [0.0, 0.5, 0.4]\noffsets = [[0.0, 0.0, 0.0], [0.01, 0.0, 0.0], [0.02, 0.0, 0.0]]\n",
        ),
        needles: &["solid[0].motion.times[2]", "must increase"],
    },
    Case {
        name: "keyframes with fewer offsets than times",
        edit: Edit::OnDummyWalls(
            "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"keyframes\"\ntimes = [0.0, 0.5]\noffsets = [[0.0, 0.0, 0.0]]\n",
        ),
        needles: &["solid[0].motion.offsets", "1 entries for 2 times"],
    },
    Case {
        name: "a piston of no period",
        edit: Edit::OnDummyWalls(
            "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"piston\"\naxis = [1.0, 0.0, 0.0]\nstroke = 0.02\nperiod = 0.0\n",
        ),
        needles: &["solid[0].motion.period", "above 0"],
    },
    Case {
        name: "a flap about no axis",
        edit: Edit::OnDummyWalls(
            "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"flap\"\nhinge = [0.2, 0.0, 0.0]\naxis = [0.0, 0.0, 0.0]\namplitude = 10.0\nperiod = 1.0\n",
        ),
        needles: &["solid[0].motion.axis", "zero vector"],
    },
    Case {
        name: "a solid's opacity above 1",
        edit: Edit::OnDummyWalls(
            "[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\nopacity = 1.5\n",
        ),
        needles: &["solid[0].opacity", "from 0 (clear) to 1 (opaque)"],
    },
    Case {
        name: "a moving solid carried out of the domain",
        edit: Edit::OnDummyWalls(
            "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"piston\"\naxis = [1.0, 0.0, 0.0]\nstroke = 0.2\nperiod = 0.2\n",
        ),
        needles: &["solid[0].motion", "out of the domain", "t = 0.0"],
    },
    Case {
        name: "a moving solid passing through another",
        edit: Edit::OnDummyWalls(
            "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = [0.05, 0.1, 0.09]\ntranslate = [0.1, 0.0, 0.005]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"piston\"\naxis = [-1.0, 0.0, 0.0]\nstroke = 0.16\nperiod = 0.2\n",
        ),
        needles: &["solid[1].motion", "passes through solid[0]", "t = 0.0"],
    },
    Case {
        name: "a moving solid moved along a periodic axis",
        edit: Edit::Replaces(&[
            ("max = [0.3, 0.2, 0.1]", "max = [0.3, 0.2, 0.1]\nperiodic = [\"x\"]"),
            (IMPULSE, "method = \"dummy_particles\""),
            (
                "[material]",
                "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"piston\"\naxis = [1.0, 0.0, 0.0]\nstroke = 0.02\nperiod = 0.2\n\n[material]",
            ),
        ]),
        needles: &["solid[0].motion", "periodic axis x", "keeps every vertex's x"],
    },
    Case {
        name: "a motion of an unknown kind",
        edit: Edit::OnDummyWalls(
            "[time.adaptive]\n\n[[solid]]\nmesh = \"../assets/meshes/box.obj\"\nscale = 0.05\ntranslate = [0.2, 0.0, 0.02]\n\n[solid.motion]\nkind = \"wobble\"\n",
        ),
        needles: &["wobble", "piston"],
    },
];

#[test]
fn bad_scenes_are_refused_naming_the_file_the_key_and_what_is_valid() {
    let path = Path::new("scenes/bad.toml");
    // The unedited scene loads, so each refusal is the edit's.
    Scene::from_toml(TINY, path).unwrap();
    for case in CASES {
        let text = match case.edit {
            Edit::Replace(from, to) => {
                assert!(
                    TINY.contains(from),
                    "{}: the tiny scene lacks {from:?}",
                    case.name
                );
                TINY.replace(from, to)
            }
            Edit::Append(tail) => format!("{TINY}\n{tail}"),
            Edit::Replaces(edits) => edits.iter().fold(TINY.to_string(), |text, (from, to)| {
                assert!(text.contains(from), "{}: no {from:?}", case.name);
                text.replace(from, to)
            }),
            Edit::OnDummyWalls(tail) => format!(
                "{}\n{tail}",
                TINY.replace(IMPULSE, "method = \"dummy_particles\"")
            ),
        };
        let message = match Scene::from_toml(&text, path) {
            Ok(_) => panic!("{}: accepted", case.name),
            Err(e) => e.to_string(),
        };
        assert!(message.contains("bad.toml"), "{}: {message}", case.name);
        for needle in case.needles {
            assert!(
                message.contains(needle),
                "{}: the message lacks {needle:?}: {message}",
                case.name
            );
        }
    }
}
