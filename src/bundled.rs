//! Files built into the binary, so that each command's default input works from any folder:
//! the default dam break, the default study with every scene and data file it names, and the
//! Martin & Moyce validation scene and measurements. Paths are the repository's.

use std::path::{Component, Path, PathBuf};

use crate::error::{Error, Result};

pub const DEFAULT_SCENE: &str = "scenes/dam_break.toml";
pub const DEFAULT_STUDY: &str = "scenes/studies/default.toml";
pub const VALIDATION_SCENE: &str = "scenes/martin_moyce.toml";
pub const VALIDATION_DATA: &str = "validation/martin_moyce_1952_front_n2_2.csv";

const FILES: &[(&str, &str)] = &[
    (DEFAULT_SCENE, include_str!("../scenes/dam_break.toml")),
    (
        DEFAULT_STUDY,
        include_str!("../scenes/studies/default.toml"),
    ),
    (
        "scenes/studies/closed_box.toml",
        include_str!("../scenes/studies/closed_box.toml"),
    ),
    (
        "scenes/hydrostatic_tank.toml",
        include_str!("../scenes/hydrostatic_tank.toml"),
    ),
    (
        VALIDATION_SCENE,
        include_str!("../scenes/martin_moyce.toml"),
    ),
    (
        "tests/scenes/tiny.toml",
        include_str!("../tests/scenes/tiny.toml"),
    ),
    (
        VALIDATION_DATA,
        include_str!("../validation/martin_moyce_1952_front_n2_2.csv"),
    ),
];

/// `path` with `.` and `..` resolved lexically.
fn normalised(path: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for part in path.components() {
        match part {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            other => out.push(other),
        }
    }
    out
}

/// The bundled text of a repository path, if it is bundled.
pub fn file(path: &Path) -> Option<&'static str> {
    let wanted = normalised(path);
    FILES
        .iter()
        .find(|(name, _)| Path::new(name) == wanted)
        .map(|(_, text)| *text)
}

/// Where a command reads its inputs from: the file system, or the bundled copies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Source {
    Files,
    Bundled,
}

impl Source {
    /// The text of `path` (a scene, a study or a data file).
    pub fn read(self, path: &Path) -> Result<String> {
        match self {
            Source::Files => std::fs::read_to_string(path).map_err(|reason| Error::SceneRead {
                path: path.to_path_buf(),
                reason,
            }),
            Source::Bundled => file(path)
                .map(str::to_string)
                .ok_or_else(|| Error::Internal(format!("{} is not bundled", path.display()))),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn relative_names_resolve_to_bundled_files() {
        let study = Path::new(DEFAULT_STUDY).parent().unwrap();
        assert!(file(&study.join("../hydrostatic_tank.toml")).is_some());
        assert!(file(&study.join("../../validation/martin_moyce_1952_front_n2_2.csv")).is_some());
        assert!(file(Path::new("scenes/nothing.toml")).is_none());
    }
}
