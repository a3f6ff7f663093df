//! Resuming from a checkpoint: every field checked against the plan (its shape, naming it),
//! then its numbers by the digests (see the parent module).

use super::{CHECKPOINT, CHECKPOINT_ROWS, FORMAT, PREVIOUS_FORMAT, StateFile, UNDIGESTED_FORMAT};
use std::path::Path;
use washboard_campaign::CampaignState;
use washboard_error::{Error, ScenarioError};
use washboard_plan::MultipassPlan;

mod rows;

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
    let mut state = read_state(dir, &path, plan)?;
    check_road(&path, plan, &state.road)?;
    check_warm_starts(&path, plan, &state)?;
    // Each field's shape checked first (a message naming it), then its numbers by the digest.
    check_seal(&path, &mut state)?;
    let rows = rows::read(&dir.join(CHECKPOINT_ROWS), plan, &state)?;
    let settled = settled_state(&path, plan, state.settled)?;
    let mut ring = plan.ring.clone();
    ring.samples_mut().copy_from_slice(&state.road);
    Ok(CampaignState {
        settled,
        ring,
        tracker: rows.tracker,
        warm: state.warm,
        passes: rows.passes,
        metrics: rows.metrics,
        snapshots: rows.snapshots,
    })
}

/// Reads `checkpoint.json` and checks what decides whether it can resume this run at all:
/// its format, its run identity and a pass count within `study.vehicles`.
fn read_state(dir: &Path, path: &Path, plan: &MultipassPlan) -> Result<StateFile, Error> {
    if !path.exists() {
        return Err(refuse(
            path,
            "",
            format!(
                "no checkpoint in {}: nothing to resume (run without --resume to start afresh)",
                dir.display()
            ),
        ));
    }
    let text = std::fs::read_to_string(path).map_err(|e| Error::io(path, e))?;
    let state: StateFile = serde_json::from_str(&text)
        .map_err(|e| refuse(path, "", format!("not a checkpoint: {e}")))?;
    check_format(path, plan, &state)?;
    if state.identity != plan.resume_identity {
        return Err(refuse(
            path,
            "identity",
            "the checkpoint belongs to another scenario (only study.vehicles may change on --resume)".into(),
        ));
    }
    if state.passes > plan.vehicles {
        return Err(refuse(
            path,
            "passes",
            format!(
                "the checkpoint holds {} passages, more than study.vehicles = {}",
                state.passes, plan.vehicles
            ),
        ));
    }
    Ok(state)
}

/// The checkpoint's road: one finite sample per ring sample.
fn check_road(path: &Path, plan: &MultipassPlan, road: &[f64]) -> Result<(), Error> {
    let n = plan.ring.len();
    if road.len() != n {
        return Err(refuse(
            path,
            "road",
            format!("holds {} samples, the ring has {n}", road.len()),
        ));
    }
    if let Some(i) = road.iter().position(|u| !u.is_finite()) {
        return Err(refuse(path, "road", format!("sample {i} is not finite")));
    }
    Ok(())
}

/// One warm start per traffic class: present exactly when a passage of its class is done, and
/// of the shape its passage accepts.
fn check_warm_starts(path: &Path, plan: &MultipassPlan, state: &StateFile) -> Result<(), Error> {
    if state.warm.len() != plan.classes() {
        return Err(refuse(
            path,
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
                    path,
                    &field,
                    "missing after a finished passage of its class".into(),
                ));
            }
            (Some(_), false) => {
                return Err(refuse(
                    path,
                    &field,
                    "present before any passage of its class".into(),
                ));
            }
            (Some(w), true) => plan
                .class_passage(class)
                .accepts(w)
                .map_err(|m| refuse(path, &field, m.to_string()))?,
        }
    }
    Ok(())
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
