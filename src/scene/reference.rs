//! The scene file's schema, derived from the types that parse it (schemars over `RawScene` and
//! every effect's parameter block): the bounds validation holds each number to, and the key
//! reference written to docs/scene-reference.md. One definition serves both, so the reference
//! cannot drift from what a scene may hold.

use std::fmt::Write;
use std::sync::OnceLock;

use serde_json::{Map, Value};

/// The JSON schema of a scene file.
pub fn schema() -> &'static Value {
    static SCHEMA: OnceLock<Value> = OnceLock::new();
    SCHEMA.get_or_init(|| schemars::schema_for!(super::raw::RawScene).to_value())
}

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
/// "obstacle[2].lift_speed"); None where the schema sets none or has no such key.
pub fn bound(key: &str) -> Option<Bound> {
    let root = schema();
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
fn find_property<'a>(root: &'a Value, node: &'a Value, name: &str) -> Option<&'a Value> {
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
struct Flat<'a> {
    description: Option<String>,
    types: Vec<String>,
    properties: Vec<(String, &'a Value)>,
    required: Vec<String>,
    variants: Vec<&'a Value>,
    items: Option<&'a Value>,
    item_count: Option<u64>,
    constant: Option<&'a Value>,
    choices: Vec<(String, Option<String>)>,
    default: Option<&'a Value>,
    bound: Option<Bound>,
    optional: bool,
}

fn flatten<'a>(root: &'a Value, node: &'a Value) -> Flat<'a> {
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
fn choice(root: &Value, node: &Value) -> Option<(String, Option<String>)> {
    let flat = flatten(root, node);
    if !flat.properties.is_empty() {
        return None;
    }
    let value = flat.constant?.as_str()?.to_string();
    Some((value, flat.description))
}

fn resolve<'a>(root: &'a Value, reference: &str) -> Option<&'a Value> {
    let path = reference.strip_prefix("#/")?;
    path.split('/').try_fold(root, |node, part| node.get(part))
}

fn string(object: &Map<String, Value>, key: &str) -> Option<String> {
    object.get(key).and_then(Value::as_str).map(String::from)
}

/// docs/scene-reference.md: every table and key of a scene file with its type, default, valid
/// range and meaning; each effect table's methods with their own keys.
pub fn markdown() -> String {
    markdown_with(&|_, _| None)
}

/// A note for a table, or one method of it: what naming it adds to a step.
pub type Notes<'a> = &'a dyn Fn(&str, Option<&str>) -> Option<String>;

/// As `markdown`, with each table's (and method's) note from `notes` under its heading.
pub fn markdown_with(notes: Notes) -> String {
    let root = schema();
    let mut out = String::from(
        "# Scene file reference\n\n\
         Every table and key a scene file may hold, generated from the types that parse and \
         validate it: `WGSPH_UPDATE_REFERENCES=1 cargo test --test references` rewrites it, and \
         that test fails when it is stale. A number outside its valid \
         range is refused with the file, the key and the range; keys not listed here are \
         refused. docs/scenes.md explains the effects and shows whole scenes.\n",
    );
    let top = flatten(root, root);
    let mut plain = Vec::new();
    for (name, schema) in &top.properties {
        let flat = flatten(root, schema);
        if flat.types.iter().any(|t| t == "object") || !flat.variants.is_empty() {
            continue;
        }
        if flat
            .items
            .is_some_and(|i| flatten(root, i).types.iter().any(|t| t == "object"))
        {
            continue;
        }
        plain.push((name.clone(), *schema));
    }
    section(&mut out, root, "## Top level", None, &plain, &top.required);
    for (name, schema) in &top.properties {
        table(
            &mut out,
            root,
            notes,
            name,
            schema,
            top.required.contains(name),
        );
    }
    out
}

/// A table's section (and its sub-tables'), or an array of tables' `[[name]]`.
fn table(out: &mut String, root: &Value, notes: Notes, path: &str, schema: &Value, required: bool) {
    let flat = flatten(root, schema);
    if let Some(items) = flat.items {
        let item = flatten(root, items);
        if item.types.iter().any(|t| t == "object") {
            let heading = format!("## [[{path}]]");
            let keys = item.properties.clone();
            section(
                out,
                root,
                &heading,
                describe_table(&flat, required),
                &keys,
                &item.required,
            );
            nested(out, root, notes, path, &item);
        }
        return;
    }
    if !flat.variants.is_empty() {
        let _ = write!(out, "\n## [{path}]\n\n");
        if let Some(text) = describe_table(&flat, required) {
            let _ = writeln!(out, "{text}\n");
        }
        for variant in &flat.variants {
            let v = flatten(root, variant);
            let method = v
                .properties
                .iter()
                .find(|(k, _)| k == "method")
                .and_then(|(_, m)| {
                    flatten(root, m)
                        .constant
                        .and_then(Value::as_str)
                        .map(String::from)
                })
                .unwrap_or_default();
            let keys: Vec<_> = v
                .properties
                .iter()
                .filter(|(k, _)| k != "method")
                .cloned()
                .collect();
            let heading = format!("### [{path}] method = \"{method}\"");
            let description = [v.description.clone(), notes(path, Some(&method))]
                .into_iter()
                .flatten()
                .map(|text| one_line(&text))
                .collect::<Vec<_>>();
            let description = (!description.is_empty()).then(|| description.join("\n\n"));
            section(out, root, &heading, description, &keys, &v.required);
        }
        return;
    }
    if !flat.types.iter().any(|t| t == "object") {
        return;
    }
    let keys: Vec<_> = flat
        .properties
        .iter()
        .filter(|(_, s)| !is_table(root, s))
        .cloned()
        .collect();
    let description = describe_table(&flat, required).map(|text| match notes(path, None) {
        Some(note) => format!("{text}\n\n{note}"),
        None => text,
    });
    section(
        out,
        root,
        &format!("## [{path}]"),
        description,
        &keys,
        &flat.required,
    );
    nested(out, root, notes, path, &flat);
}

fn nested(out: &mut String, root: &Value, notes: Notes, path: &str, flat: &Flat) {
    for (name, schema) in &flat.properties {
        if is_table(root, schema) {
            let key = format!("{path}.{name}");
            table(out, root, notes, &key, schema, flat.required.contains(name));
        }
    }
}

fn is_table(root: &Value, schema: &Value) -> bool {
    let flat = flatten(root, schema);
    flat.types.iter().any(|t| t == "object")
        || !flat.variants.is_empty()
        || flat
            .items
            .is_some_and(|i| flatten(root, i).types.iter().any(|t| t == "object"))
}

fn describe_table(flat: &Flat, required: bool) -> Option<String> {
    let need = if required { "Required." } else { "Optional." };
    Some(match &flat.description {
        Some(text) => format!("{need} {}", without_heading(&one_line(text))),
        None => need.to_string(),
    })
}

/// A type's doc comment without the "`[table]` (optional):" it opens with in the code.
fn without_heading(text: &str) -> &str {
    match text.strip_prefix('`') {
        Some(rest) if rest.starts_with('[') => rest
            .split_once(':')
            .map_or(text, |(_, after)| after.trim_start()),
        _ => text,
    }
}

/// A heading (`## [table]`, or `### [table] method = "..."` for one method of it), its
/// description and its keys' table; a method with no key of its own says so.
fn section(
    out: &mut String,
    root: &Value,
    heading: &str,
    description: Option<String>,
    keys: &[(String, &Value)],
    required: &[String],
) {
    let method = heading.starts_with("### ");
    if !method {
        out.push('\n');
    }
    let _ = write!(out, "{heading}\n\n");
    if let Some(text) = description {
        let _ = writeln!(out, "{text}\n");
    }
    if method && keys.is_empty() {
        let _ = writeln!(out, "No other key.\n");
        return;
    }
    rows(out, root, keys, required);
}

fn rows(out: &mut String, root: &Value, keys: &[(String, &Value)], required: &[String]) {
    if keys.is_empty() {
        return;
    }
    out.push_str("| key | type | default | valid | meaning |\n|---|---|---|---|---|\n");
    for (name, schema) in keys {
        let flat = flatten(root, schema);
        let default = match flat.default {
            Some(value) => format!("`{}`", toml_text(value)),
            None if required.contains(name) => "required".into(),
            None => "none".into(),
        };
        let valid = match (&flat.bound, &flat.choices) {
            (Some(b), _) => b.describe(),
            (None, choices) if !choices.is_empty() => choices
                .iter()
                .map(|(c, _)| format!("`\"{c}\"`"))
                .collect::<Vec<_>>()
                .join(", "),
            _ => flat
                .items
                .and_then(|i| flatten(root, i).bound)
                .map(|b| format!("each {}", b.describe()))
                .unwrap_or_default(),
        };
        let mut meaning = flat
            .description
            .as_deref()
            .map(one_line)
            .unwrap_or_default();
        for (choice, text) in &flat.choices {
            if let Some(text) = text {
                let _ = write!(meaning, " `\"{choice}\"`: {}", one_line(text));
            }
        }
        let _ = writeln!(
            out,
            "| `{name}` | {} | {default} | {valid} | {} |",
            type_text(root, &flat),
            meaning.trim().replace('|', "\\|")
        );
    }
    out.push('\n');
}

fn type_text(root: &Value, flat: &Flat) -> String {
    if let Some(items) = flat.items {
        let item = flatten(root, items);
        let inner = item
            .types
            .first()
            .cloned()
            .unwrap_or_else(|| "value".into());
        return match flat.item_count {
            Some(n) => format!("{n} {inner}s"),
            None => format!("list of {inner}s"),
        };
    }
    if !flat.choices.is_empty() {
        return "string".into();
    }
    flat.types
        .first()
        .cloned()
        .unwrap_or_else(|| "value".into())
}

fn toml_text(value: &Value) -> String {
    match value {
        Value::String(s) => format!("\"{s}\""),
        Value::Array(items) => format!(
            "[{}]",
            items.iter().map(toml_text).collect::<Vec<_>>().join(", ")
        ),
        Value::Null => "none".into(),
        // Scene numbers are f32: print the value the file would hold, not its f64 widening.
        Value::Number(n) if n.is_f64() => format!("{:?}", n.as_f64().unwrap_or_default() as f32),
        other => other.to_string(),
    }
}

/// A doc comment's paragraphs on one line (a table cell).
fn one_line(text: &str) -> String {
    text.split_whitespace().collect::<Vec<_>>().join(" ")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_resolve_to_the_bounds_their_fields_declare() {
        let positive = Bound {
            min: Some((0.0, false)),
            max: None,
        };
        assert_eq!(bound("particles.spacing"), Some(positive));
        assert_eq!(bound("pressure.stiffness"), Some(positive));
        assert_eq!(
            bound("obstacle[3].lift_speed")
                .map(|b| b.describe())
                .as_deref(),
            Some("≥ 0")
        );
        assert_eq!(
            bound("time.adaptive.cfl").map(|b| b.describe()).as_deref(),
            Some("(0, 1]")
        );
        assert_eq!(
            bound("camera.width").map(|b| b.describe()).as_deref(),
            Some("1 to 65535")
        );
        assert_eq!(bound("domain.min"), None);
        assert_eq!(bound("no.such.key"), None);
    }

    #[test]
    fn methods_sharing_a_key_share_its_bound() {
        // `bound` takes the first method that has the key, so every method must agree.
        let root = schema();
        for table in ["pressure", "viscosity", "boundary", "gradient_correction"] {
            let node = find_property(root, root, table).unwrap();
            let variants = flatten(root, node).variants;
            let mut seen: Vec<(String, Option<Bound>)> = Vec::new();
            for variant in variants {
                for (key, schema) in flatten(root, variant).properties {
                    let b = flatten(root, schema).bound;
                    match seen.iter().find(|(k, _)| *k == key) {
                        Some((_, earlier)) => assert_eq!(*earlier, b, "{table}.{key}"),
                        None => seen.push((key, b)),
                    }
                }
            }
        }
    }

    #[test]
    fn a_bound_tells_what_it_requires() {
        let unit = bound("time.adaptive.cfl").unwrap();
        assert!(unit.contains(1.0) && !unit.contains(0.0) && !unit.contains(f64::NAN));
        assert_eq!(unit.requirement(), "must be in (0, 1]");
        assert_eq!(
            bound("time.duration").unwrap().requirement(),
            "must be zero or positive"
        );
    }
}
