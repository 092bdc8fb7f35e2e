//! `--set FIELD=VALUE`: overrides applied to the TOML table before it is read, so they are
//! validated exactly like the file.

use super::{err, ScenarioError};
use toml::{Table, Value};

/// Applies `FIELD=VALUE` overrides in order. FIELD is a dotted path (`rope.friction`,
/// `box.2.mass`: arrays of tables are numbered from 1); VALUE is a TOML value (`8`, `0.3`,
/// `[0.2, 0.0]`, `true`, `"free"`), or else taken as a string. An override holding a line
/// break is refused (a TOML value is one line; the rest would be silently dropped).
pub fn apply_overrides(table: &mut Table, overrides: &[String]) -> Result<(), ScenarioError> {
    for o in overrides {
        if o.contains(['\n', '\r']) {
            return Err(err(
                "--set",
                format!("{o:?} holds a line break; give one FIELD=VALUE per --set"),
            ));
        }
        let (path, value) = o
            .split_once('=')
            .ok_or_else(|| err("--set", format!("`{o}` is not FIELD=VALUE")))?;
        let path = path.trim();
        let value = parse_value(value.trim());
        let keys: Vec<&str> = path.split('.').collect();
        if keys.iter().any(|k| k.is_empty()) {
            return Err(err("--set", format!("`{path}` is not a dotted field path")));
        }
        set(table, &keys, value, path)?;
    }
    Ok(())
}

/// The TOML value `text` spells, or else `text` as a string; only a text that is exactly
/// one value counts as one (`1 w = 2` is a string, not the value 1).
fn parse_value(text: &str) -> Value {
    toml::from_str::<Table>(&format!("v = {text}"))
        .ok()
        .filter(|t| t.len() == 1)
        .and_then(|mut t| t.remove("v"))
        .unwrap_or_else(|| Value::String(text.to_string()))
}

fn set(table: &mut Table, keys: &[&str], value: Value, path: &str) -> Result<(), ScenarioError> {
    let (first, rest) = keys.split_first().expect("non-empty path");
    if rest.is_empty() {
        table.insert(first.to_string(), value);
        return Ok(());
    }
    let entry = table
        .entry(first.to_string())
        .or_insert_with(|| Value::Table(Table::new()));
    match entry {
        Value::Table(t) => set(t, rest, value, path),
        Value::Array(items) => {
            let (index, rest) = rest.split_first().expect("checked non-empty");
            let i: usize = index.parse().map_err(|_| {
                err(
                    path,
                    format!(
                        "`{first}` is a list: expected a number (from 1) after it, got `{index}`"
                    ),
                )
            })?;
            let n = items.len();
            if i == 0 || i > n {
                return Err(err(
                    path,
                    format!("there is no {first} {i} (the scenario has {n})"),
                ));
            }
            match (&mut items[i - 1], rest.is_empty()) {
                (slot, true) => {
                    *slot = value;
                    Ok(())
                }
                (Value::Table(t), false) => set(t, rest, value, path),
                _ => Err(err(path, format!("{first} {i} has no fields"))),
            }
        }
        _ => Err(err(path, format!("`{first}` is a value, not a section"))),
    }
}
