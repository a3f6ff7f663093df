//! Resuming from a checkpoint: every field checked against the plan (its shape, naming it),
//! then its numbers by the digests (see the parent module).

use super::{
    CHECKPOINT, CHECKPOINT_ROWS, FORMAT, PREVIOUS_FORMAT, RowLine, RowsDigest, StateFile,
    UNDIGESTED_FORMAT, from_row,
};
use std::path::Path;
use washboard_campaign::CampaignState;
use washboard_error::{Error, ScenarioError};
use washboard_plan::MultipassPlan;
use washboard_spectrum::Tracker;

/// A checkpoint refused: bad input naming the file and the field.
fn refuse(file: &Path, field: &str, message: String) -> Error {
    Error::Scenario {
        file: file.to_path_buf(),
        source: ScenarioError::new(format!("--resume: {field}").trim_end_matches(": "), message),
    }
}

/// Loads and checks the checkpoint in `dir` against `plan`. Everything that does not fit —
/// no checkpoint, one that does not parse, another scenario, a field of the wrong size or a
/// non-finite value — is bad input (exit 2) naming the checkpoint file and the field.
pub fn load(dir: &Path, plan: &MultipassPlan) -> Result<CampaignState, Error> {
    let path = dir.join(CHECKPOINT);
    if !path.exists() {
        return Err(refuse(
            &path,
            "",
            format!(
                "no checkpoint in {}: nothing to resume (run without --resume to start afresh)",
                dir.display()
            ),
        ));
    }
    let text = std::fs::read_to_string(&path).map_err(|e| Error::io(&path, e))?;
    let mut state: StateFile = serde_json::from_str(&text)
        .map_err(|e| refuse(&path, "", format!("not a checkpoint: {e}")))?;
    check_format(&path, plan, &state)?;
    if state.identity != plan.resume_identity {
        return Err(refuse(
            &path,
            "identity",
            "the checkpoint belongs to another scenario (only study.vehicles may change on --resume)".into(),
        ));
    }
    if state.passes > plan.vehicles {
        return Err(refuse(
            &path,
            "passes",
            format!(
                "the checkpoint holds {} passages, more than study.vehicles = {}",
                state.passes, plan.vehicles
            ),
        ));
    }
    let n = plan.ring.len();
    if state.road.len() != n {
        return Err(refuse(
            &path,
            "road",
            format!("holds {} samples, the ring has {n}", state.road.len()),
        ));
    }
    if let Some(i) = state.road.iter().position(|u| !u.is_finite()) {
        return Err(refuse(&path, "road", format!("sample {i} is not finite")));
    }
    if state.warm.len() != plan.classes() {
        return Err(refuse(
            &path,
            "warm",
            format!(
                "holds {} warm starts, this run has {} (one per traffic class)",
                state.warm.len(),
                plan.classes()
            ),
        ));
    }
    for (class, warm) in state.warm.iter().enumerate() {
        let field = format!("warm[{class}]");
        let driven = match &plan.fleet {
            Some(fleet) => fleet.sequence[..state.passes]
                .iter()
                .any(|d| d.class == class),
            None => state.passes > 0,
        };
        match (warm, driven) {
            (None, false) => {}
            (None, true) => {
                return Err(refuse(
                    &path,
                    &field,
                    "missing after a finished passage of its class".into(),
                ));
            }
            (Some(_), false) => {
                return Err(refuse(
                    &path,
                    &field,
                    "present before any passage of its class".into(),
                ));
            }
            (Some(w), true) => plan
                .class_passage(class)
                .accepts(w)
                .map_err(|m| refuse(&path, &field, m))?,
        }
    }
    // Each field's shape checked first (a message naming it), then its numbers by the digest.
    check_seal(&path, &mut state)?;
    let rows_path = dir.join(CHECKPOINT_ROWS);
    let rows_text = std::fs::read_to_string(&rows_path)
        .map_err(|e| refuse(&rows_path, "", format!("cannot read: {e}")))?;
    let mut tracker = Tracker::new(plan.harmonics);
    let mut passes = Vec::with_capacity(state.passes);
    let mut metrics = Vec::with_capacity(state.passes);
    let mut snapshots = Vec::new();
    let mut lines = rows_text.lines();
    let mut rows_digest = RowsDigest::default();
    for k in 0..=state.passes {
        let field = format!("line {}", k + 1);
        let text = lines.next().ok_or_else(|| {
            refuse(
                &rows_path,
                &field,
                format!(
                    "missing: the state counts {} passages, so {} lines are needed",
                    state.passes,
                    state.passes + 1
                ),
            )
        })?;
        rows_digest.push(text);
        rows_digest.push("\n");
        let parsed: RowLine = serde_json::from_str(text)
            .map_err(|e| refuse(&rows_path, &field, format!("not a checkpoint row: {e}")))?;
        if state.format == FORMAT {
            check_row_identity(&rows_path, k, parsed.identity.as_deref(), plan)?;
        }
        if parsed.row.len() != plan.harmonics {
            return Err(refuse(
                &rows_path,
                &format!("{field}.row"),
                format!(
                    "holds {} harmonics, study.harmonics = {}",
                    parsed.row.len(),
                    plan.harmonics
                ),
            ));
        }
        if parsed.row.iter().flatten().any(|v| !v.is_finite()) {
            return Err(refuse(
                &rows_path,
                &format!("{field}.row"),
                "a value is not finite".into(),
            ));
        }
        let snapshot_due = k > 0 && plan.snapshot_every.is_some_and(|every| k % every == 0);
        match (snapshot_due, parsed.road) {
            (false, None) => {}
            (true, Some(road)) if road.len() == n && road.iter().all(|u| u.is_finite()) => {
                snapshots.push((k, road));
            }
            (true, _) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.road"),
                    format!("a snapshot of {n} finite samples is due after vehicle {k}"),
                ));
            }
            (false, Some(_)) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.road"),
                    "no snapshot is due here".into(),
                ));
            }
        }
        match (k, parsed.metrics) {
            (0, None) => {}
            (0, Some(_)) => {
                return Err(refuse(
                    &rows_path,
                    "line 1.metrics",
                    "the initial row has no passage".into(),
                ));
            }
            (_, None) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.metrics"),
                    "missing".into(),
                ));
            }
            (_, Some(m)) => metrics.push(m),
        }
        match (k, parsed.pass) {
            (0, None) => {
                if from_row(&parsed.row) != plan.initial {
                    return Err(refuse(
                        &rows_path,
                        "line 1.row",
                        "is not the harmonics of this scenario's initial road".into(),
                    ));
                }
            }
            (0, Some(_)) => {
                return Err(refuse(
                    &rows_path,
                    "line 1.pass",
                    "the initial row has no passage".into(),
                ));
            }
            (_, None) => {
                return Err(refuse(
                    &rows_path,
                    &format!("{field}.pass"),
                    "missing".into(),
                ));
            }
            (_, Some(p)) => {
                if p.vehicle != k {
                    return Err(refuse(
                        &rows_path,
                        &format!("{field}.pass.vehicle"),
                        format!("is {}, expected {k}", p.vehicle),
                    ));
                }
                passes.push(p);
            }
        }
        tracker.push(from_row(&parsed.row))?;
    }
    if let Some(digest) = &state.rows_digest
        && *digest != rows_digest.hex()
    {
        return Err(refuse(
            &rows_path,
            "",
            format!(
                "its first {} lines are not those {CHECKPOINT} counts (rows_digest): edited, or of another run",
                state.passes + 1
            ),
        ));
    }
    let settled = settled_state(&path, plan, state.settled)?;
    let mut ring = plan.ring.clone();
    ring.samples_mut().copy_from_slice(&state.road);
    Ok(CampaignState {
        settled,
        ring,
        tracker,
        warm: state.warm,
        passes,
        metrics,
        snapshots,
    })
}

/// The hardening's settlement of a checkpoint: present exactly when the plan hardens, one
/// finite non-negative value per sample.
fn settled_state(
    path: &Path,
    plan: &MultipassPlan,
    settled: Option<Vec<f64>>,
) -> Result<Option<washboard_road::HardeningState>, Error> {
    match (settled, plan.laws.hardening.is_some()) {
        (None, false) => Ok(None),
        (None, true) => Err(refuse(
            path,
            "settled",
            "missing: deformation.hardening needs the accumulated settlement".into(),
        )),
        (Some(_), false) => Err(refuse(
            path,
            "settled",
            "present, but this run has no deformation.hardening".into(),
        )),
        (Some(values), true) => {
            let n = plan.ring.len();
            if values.len() != n {
                return Err(refuse(
                    path,
                    "settled",
                    format!("holds {} samples, the ring has {n}", values.len()),
                ));
            }
            washboard_road::HardeningState::from_settled(values)
                .map(Some)
                .map_err(|e| refuse(path, "settled", e.to_string()))
        }
    }
}

/// The state's format: this release's, or an earlier one that means the same (and holds no
/// digests).
fn check_format(path: &Path, plan: &MultipassPlan, state: &StateFile) -> Result<(), Error> {
    let older = state.format == UNDIGESTED_FORMAT
        || (state.format == PREVIOUS_FORMAT && plan.laws.hardening.is_none());
    if older {
        if state.rows_digest.is_some() || state.digest.is_some() {
            return Err(refuse(
                path,
                "format",
                format!(
                    "format {} has no digests, but this file holds them",
                    state.format
                ),
            ));
        }
        return Ok(());
    }
    if state.format != FORMAT {
        return Err(refuse(
            path,
            "format",
            format!("format {} is not this release's {FORMAT}", state.format),
        ));
    }
    Ok(())
}

/// A state of this release's format holds its digests, and `digest` matches the rest: a state
/// edited by hand (a road sample, a warm start, the pass count) is refused naming the file.
fn check_seal(path: &Path, state: &mut StateFile) -> Result<(), Error> {
    if state.format != FORMAT {
        return Ok(());
    }
    if state.rows_digest.is_none() {
        return Err(refuse(path, "rows_digest", "missing".into()));
    }
    if !state.seal_holds()? {
        return Err(refuse(
            path,
            "digest",
            "does not match the file's content: the state (road, warm starts, passes) was edited or damaged".into(),
        ));
    }
    Ok(())
}

/// Line `k` of a format-6 rows file carries the run identity exactly when it is line 0.
fn check_row_identity(
    rows_path: &Path,
    k: usize,
    identity: Option<&str>,
    plan: &MultipassPlan,
) -> Result<(), Error> {
    let field = format!("line {}.identity", k + 1);
    match (k, identity) {
        (0, Some(id)) if id == plan.resume_identity => Ok(()),
        (0, Some(_)) => Err(refuse(
            rows_path,
            &field,
            "the rows belong to another scenario".into(),
        )),
        (0, None) => Err(refuse(rows_path, &field, "missing".into())),
        (_, None) => Ok(()),
        (_, Some(_)) => Err(refuse(rows_path, &field, "only line 1 holds it".into())),
    }
}
