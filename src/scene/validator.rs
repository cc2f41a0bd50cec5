//! The validator every check runs on: the file it reads (for messages naming it and its lines),
//! and the scene schema each number is held to. The checks themselves are in `validate.rs` and
//! beside each effect's parameter block (`effects.rs`).

use std::path::Path;

use glam::Vec3;

use crate::error::{Error, Result};

pub(crate) struct Validator<'a> {
    pub(super) path: &'a Path,
    pub(super) text: &'a str,
    /// The scene schema the numbers are held to (`reference::schema`).
    pub(super) schema: &'a serde_json::Value,
}

impl Validator<'_> {
    pub(crate) fn invalid(&self, key: &str, problem: impl Into<String>) -> Error {
        Error::SceneInvalid {
            path: self.path.to_path_buf(),
            key: key.to_string(),
            problem: problem.into(),
        }
    }

    /// `value` held to the bound the scene schema gives `key` (`reference.rs`): the one
    /// definition behind both this check and docs/scene-reference.md.
    pub(crate) fn bounded<T: Copy + Into<f64> + std::fmt::Display>(
        &self,
        key: &str,
        value: T,
    ) -> Result<T> {
        let Some(bound) = super::schema::bound_in(self.schema, key) else {
            return Err(self.invalid(
                key,
                "has no bound in the scene schema (a wgsph bug: please report it)",
            ));
        };
        if bound.contains(value.into()) {
            Ok(value)
        } else {
            Err(self.invalid(key, format!("{}, got {value}", bound.requirement())))
        }
    }

    pub(crate) fn finite3(&self, key: &str, v: [f32; 3]) -> Result<Vec3> {
        if v.iter().all(|c| c.is_finite()) {
            Ok(Vec3::from(v))
        } else {
            Err(self.invalid(key, format!("must hold three finite numbers, got {v:?}")))
        }
    }
}
