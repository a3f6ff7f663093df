//! The text of `summary.json`: pretty JSON (two-space indent, as `serde_json::to_string_pretty`)
//! whose keys come in the documented order instead of alphabetically — `study`, `name`,
//! `description`, `status`, `results`, `warnings`, `groups`, `elapsed_s`, then the study's own
//! fields alphabetically; inside `results` the headline numbers in the order of
//! [`RESULTS_ORDER`]. Numbers are written as serde_json writes them (shortest round-trip form).

use serde_json::Value;

/// The leading keys of a summary, in this order (the other keys follow alphabetically).
pub const SUMMARY_ORDER: &[&str] = &[
    "study",
    "name",
    "description",
    "status",
    "results",
    "warnings",
    "groups",
    "elapsed_s",
];

/// The leading keys of the `results` block, in this order (the other keys follow
/// alphabetically).
pub const RESULTS_ORDER: &[&str] = &[
    "vehicles",
    "iri_m_per_km",
    "iri_first_reached",
    "rms_mm",
    "mean_settlement_mm",
    "dominant_wavelength_m",
    "most_unstable",
    "drift_m_per_pass",
    "first_lift_off_vehicle",
    "min_contact_fraction",
    "transient_passages",
    "initial",
    "final",
    "max",
    "max_at",
];

/// `summary` as pretty JSON text with its keys in the documented order.
pub fn to_text(summary: &Value) -> String {
    let mut out = String::new();
    write_value(&mut out, summary, 0, SUMMARY_ORDER);
    out
}

/// The keys of `map` with those of `lead` first (in `lead`'s order), then the numeric keys
/// by value (the IRI levels `"2"`, `"4"`, … `"20"`), then the rest alphabetically.
pub fn ordered<'a>(map: &'a serde_json::Map<String, Value>, lead: &[&str]) -> Vec<&'a String> {
    let mut keys: Vec<&String> = map.keys().collect();
    keys.sort_by(|a, b| {
        let rank = |k: &str| lead.iter().position(|l| *l == k).unwrap_or(lead.len());
        let number = |k: &str| k.parse::<f64>().ok();
        rank(a)
            .cmp(&rank(b))
            .then_with(|| match (number(a), number(b)) {
                (Some(x), Some(y)) => x.total_cmp(&y),
                (Some(_), None) => std::cmp::Ordering::Less,
                (None, Some(_)) => std::cmp::Ordering::Greater,
                (None, None) => a.cmp(b),
            })
    });
    keys
}

fn indent(out: &mut String, level: usize) {
    out.extend(std::iter::repeat_n("  ", level));
}

fn write_value(out: &mut String, value: &Value, level: usize, lead: &[&str]) {
    match value {
        Value::Object(map) if !map.is_empty() => {
            out.push_str("{\n");
            for (i, key) in ordered(map, lead).into_iter().enumerate() {
                if i > 0 {
                    out.push_str(",\n");
                }
                indent(out, level + 1);
                out.push_str(&Value::from(key.as_str()).to_string());
                out.push_str(": ");
                // The results block keeps its headline order down to its leaves.
                let inner = if key == "results" || lead == RESULTS_ORDER {
                    RESULTS_ORDER
                } else {
                    &[]
                };
                write_value(out, &map[key], level + 1, inner);
            }
            out.push('\n');
            indent(out, level);
            out.push('}');
        }
        Value::Array(items) if !items.is_empty() => {
            out.push_str("[\n");
            for (i, item) in items.iter().enumerate() {
                if i > 0 {
                    out.push_str(",\n");
                }
                indent(out, level + 1);
                write_value(out, item, level + 1, &[]);
            }
            out.push('\n');
            indent(out, level);
            out.push(']');
        }
        other => out.push_str(&other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn leading_keys_come_first_and_the_rest_alphabetically() {
        let v = json!({ "zeta": 1, "amplitudes": [1.5], "name": "n", "study": "multipass",
            "results": { "rms_mm": { "final": 2, "initial": 1 }, "vehicles": 3 }, "status": "completed" });
        let text = to_text(&v);
        let at = |k: &str| text.find(&format!("\"{k}\"")).unwrap();
        assert!(at("study") < at("name") && at("name") < at("status"));
        assert!(at("status") < at("results") && at("results") < at("amplitudes"));
        assert!(at("amplitudes") < at("zeta"));
        assert!(at("vehicles") < at("rms_mm"), "results in headline order");
        assert!(at("initial") < at("final"), "initial before final");
        let levels =
            to_text(&json!({ "results": { "l": { "12": 0, "2": 0, "stop": 0, "4": 0 } } }));
        let at = |k: &str| levels.find(&format!("\"{k}\"")).unwrap();
        assert!(
            at("2") < at("4") && at("4") < at("12") && at("12") < at("stop"),
            "{levels}"
        );
    }

    #[test]
    fn the_text_is_the_same_json_as_serde_writes() {
        let v = json!({ "a": [], "b": {}, "c": [1, { "d": null, "e": "x\"y" }], "f": 0.1,
            "g": 1e300, "h": -0.0 });
        let text = to_text(&v);
        assert_eq!(serde_json::from_str::<Value>(&text).unwrap(), v);
        // alphabetical input: the same bytes as serde_json's pretty writer
        assert_eq!(text, serde_json::to_string_pretty(&v).unwrap());
    }
}
