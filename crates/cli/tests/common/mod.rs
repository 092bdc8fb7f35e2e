//! Helpers shared by the CLI tests.

/// Removes the wall-clock fields (`wall_seconds`, `real_time_factor`) everywhere in `v`, so
/// that two runs' JSON can be compared for determinism.
pub fn without_wall_clock(v: &mut serde_json::Value) {
    match v {
        serde_json::Value::Object(m) => {
            m.remove("wall_seconds");
            m.remove("real_time_factor");
            m.values_mut().for_each(without_wall_clock);
        }
        serde_json::Value::Array(a) => a.iter_mut().for_each(without_wall_clock),
        _ => {}
    }
}
