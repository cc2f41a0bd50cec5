//! Walking a JSON schema (as schemars writes one): a node with its references, `allOf` parts and
//! optionality folded in, a key's bound, and the parts the scene reference prints. It knows no
//! scene type, so the validator can hold numbers to the schema without depending on what the
//! schema describes.

use serde_json::{Map, Value};

/// The range a number must lie in, as its field's schema states it.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bound {
    /// The least value and whether it is allowed.
    pub min: Option<(f64, bool)>,
    /// The largest value and whether it is allowed.
    pub max: Option<(f64, bool)>,
}

impl Bound {
    fn of(node: &Value) -> Option<Self> {
        let number = |key: &str| node.get(key).and_then(Value::as_f64);
        let min = number("exclusiveMinimum")
            .map(|m| (m, false))
            .or(number("minimum").map(|m| (m, true)));
        let max = number("exclusiveMaximum")
            .map(|m| (m, false))
            .or(number("maximum").map(|m| (m, true)));
        (min.is_some() || max.is_some()).then_some(Self { min, max })
    }

    pub fn contains(&self, value: f64) -> bool {
        let above = match self.min {
            Some((m, true)) => value >= m,
            Some((m, false)) => value > m,
            None => true,
        };
        let below = match self.max {
            Some((m, true)) => value <= m,
            Some((m, false)) => value < m,
            None => true,
        };
        value.is_finite() && above && below
    }

    /// What a value outside it is told: "must be a positive number", "must be in (0, 1]".
    pub fn requirement(&self) -> String {
        match (self.min, self.max) {
            (Some((0.0, false)), None) => "must be a positive number".into(),
            (Some((0.0, true)), None) => "must be zero or positive".into(),
            (Some((a, true)), Some((b, true))) => format!("must be between {a} and {b}"),
            _ => format!("must be in {}", self.interval()),
        }
    }

    /// The range as the reference prints it: "> 0", "≥ 0", "(0, 1]", "1 to 65535".
    pub fn describe(&self) -> String {
        match (self.min, self.max) {
            (Some((m, false)), None) => format!("> {m}"),
            (Some((m, true)), None) => format!("≥ {m}"),
            (None, Some((m, false))) => format!("< {m}"),
            (None, Some((m, true))) => format!("≤ {m}"),
            (Some((a, true)), Some((b, true))) => format!("{a} to {b}"),
            _ => self.interval(),
        }
    }

    fn interval(&self) -> String {
        let (low, open_low) = match self.min {
            Some((m, inclusive)) => (m.to_string(), if inclusive { "[" } else { "(" }),
            None => ("-inf".into(), "("),
        };
        let (high, close_high) = match self.max {
            Some((m, inclusive)) => (m.to_string(), if inclusive { "]" } else { ")" }),
            None => ("inf".into(), ")"),
        };
        format!("{open_low}{low}, {high}{close_high}")
    }
}

/// The bound of the number at `key` ("time.dt", "pressure.stiffness",
/// "obstacle[2].lift_speed") in the schema `root`; None where it sets none or has no such key.
pub fn bound_in(root: &Value, key: &str) -> Option<Bound> {
    let mut node = root;
    for segment in key.split('.') {
        let name = segment.split('[').next().unwrap_or(segment);
        node = find_property(root, node, name)?;
        if let Some(items) = flatten(root, node).items {
            // An array of tables ([[fluid]]): the key goes on into its items.
            if segment.contains('[') {
                node = items;
            }
        }
    }
    let leaf = flatten(root, node);
    leaf.bound
        .or_else(|| leaf.items.and_then(|i| flatten(root, i).bound))
}

/// `name` among the properties of `node`, or of the first of its variants that has it.
pub(super) fn find_property<'a>(root: &'a Value, node: &'a Value, name: &str) -> Option<&'a Value> {
    let flat = flatten(root, node);
    if let Some((_, schema)) = flat.properties.iter().find(|(key, _)| key == name) {
        return Some(schema);
    }
    flat.variants
        .iter()
        .find_map(|variant| find_property(root, variant, name))
}

/// One schema node with its references, `allOf` parts and optionality folded in.
#[derive(Default)]
pub(super) struct Flat<'a> {
    pub(super) description: Option<String>,
    pub(super) types: Vec<String>,
    pub(super) properties: Vec<(String, &'a Value)>,
    pub(super) required: Vec<String>,
    pub(super) variants: Vec<&'a Value>,
    pub(super) items: Option<&'a Value>,
    pub(super) item_count: Option<u64>,
    pub(super) constant: Option<&'a Value>,
    pub(super) choices: Vec<(String, Option<String>)>,
    pub(super) default: Option<&'a Value>,
    pub(super) bound: Option<Bound>,
    pub(super) optional: bool,
}

pub(super) fn flatten<'a>(root: &'a Value, node: &'a Value) -> Flat<'a> {
    let mut flat = Flat::default();
    fold(root, node, &mut flat);
    flat
}

fn fold<'a>(root: &'a Value, node: &'a Value, flat: &mut Flat<'a>) {
    let Some(object) = node.as_object() else {
        return;
    };
    if flat.description.is_none() {
        flat.description = string(object, "description");
    }
    if flat.default.is_none() {
        flat.default = object.get("default");
    }
    if flat.bound.is_none() {
        flat.bound = Bound::of(node);
    }
    if let Some(constant) = object.get("const") {
        flat.constant = Some(constant);
    }
    match object.get("type") {
        Some(Value::String(t)) => flat.types.push(t.clone()),
        Some(Value::Array(ts)) => {
            for t in ts.iter().filter_map(Value::as_str) {
                if t == "null" {
                    flat.optional = true;
                } else {
                    flat.types.push(t.to_string());
                }
            }
        }
        _ => {}
    }
    if let Some(Value::Object(properties)) = object.get("properties") {
        for (key, schema) in properties {
            flat.properties.push((key.clone(), schema));
        }
    }
    if let Some(Value::Array(required)) = object.get("required") {
        flat.required
            .extend(required.iter().filter_map(Value::as_str).map(String::from));
    }
    if let Some(items) = object.get("items") {
        flat.items = Some(items);
        flat.item_count = object
            .get("maxItems")
            .and_then(Value::as_u64)
            .filter(|&n| Some(n) == object.get("minItems").and_then(Value::as_u64));
    }
    if let Some(Value::Array(values)) = object.get("enum") {
        for value in values {
            if let Some(v) = value.as_str() {
                flat.choices.push((v.to_string(), None));
            }
        }
    }
    if let Some(Value::String(reference)) = object.get("$ref") {
        if let Some(target) = resolve(root, reference) {
            fold(root, target, flat);
        }
    }
    if let Some(Value::Array(parts)) = object.get("allOf") {
        for part in parts {
            fold(root, part, flat);
        }
    }
    for alternatives in ["anyOf", "oneOf"] {
        let Some(Value::Array(options)) = object.get(alternatives) else {
            continue;
        };
        let (nulls, others): (Vec<&Value>, Vec<&Value>) = options
            .iter()
            .partition(|o| o.get("type").and_then(Value::as_str) == Some("null"));
        flat.optional |= !nulls.is_empty();
        let constants: Vec<_> = others.iter().filter_map(|o| choice(root, o)).collect();
        if constants.len() == others.len() && !others.is_empty() {
            // A unit enum whose variants carry their own descriptions.
            flat.choices.extend(constants);
            flat.types.push("string".into());
        } else if others.len() == 1 && alternatives == "anyOf" {
            // An `Option` of one type.
            fold(root, others[0], flat);
        } else {
            flat.variants.extend(others);
        }
    }
}

/// A string constant with its description (a documented variant of a unit enum).
pub(super) fn choice(root: &Value, node: &Value) -> Option<(String, Option<String>)> {
    let flat = flatten(root, node);
    if !flat.properties.is_empty() {
        return None;
    }
    let value = flat.constant?.as_str()?.to_string();
    Some((value, flat.description))
}

pub(super) fn resolve<'a>(root: &'a Value, reference: &str) -> Option<&'a Value> {
    let path = reference.strip_prefix("#/")?;
    path.split('/').try_fold(root, |node, part| node.get(part))
}

pub(super) fn string(object: &Map<String, Value>, key: &str) -> Option<String> {
    object.get(key).and_then(Value::as_str).map(String::from)
}
