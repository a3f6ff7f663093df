//! The summary fields of a mixed-traffic campaign: `traffic` (seed, order, each class's share
//! and passes driven); each pass's `class` and `speed` [m/s] are columns of `passes.csv`.

use serde_json::{Map, Value, json};
use washboard_campaign::fleet::TrafficResult;

/// Adds the traffic fields to a multipass summary.
pub fn insert(summary: &mut Map<String, Value>, t: &TrafficResult) {
    if !t.one_vehicle {
        if let Some(Value::Object(short_wave)) = summary.get_mut("short_wave") {
            short_wave.insert(
                "traffic".into(),
                json!("the share-weighted geometric mean of the classes' growth factors, each class at its reference speed (fixed speed, uniform midpoint or normal mean)"),
            );
        }
    }
    let classes: Vec<Value> = t
        .classes
        .iter()
        .map(|c| json!({ "name": c.name, "share": c.share, "passes": c.passes }))
        .collect();
    summary.insert(
        "traffic".into(),
        json!({
            "seed": t.seed,
            "order": t.order,
            "classes": classes,
            "draws": "pass k draws from ChaCha8Rng::seed_from_u64(seed) on stream k: its class (order random) and then its speed; cyclic order takes the class with the largest deficit k*share - passes so far",
        }),
    );
}
