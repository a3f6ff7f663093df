//! Reading back `checkpoint_rows.jsonl`: one line per vehicle after the initial road, each
//! checked against the plan (harmonics, snapshot, metrics, pass record, identity), then the
//! lines together against the state's `rows_digest`.

use super::super::{CHECKPOINT, FORMAT, RowLine, RowsDigest, StateFile, from_row};
use super::refuse;
use std::path::Path;
use washboard_campaign::PassRecord;
use washboard_campaign::metrics::PassMetrics;
use washboard_error::Error;
use washboard_plan::MultipassPlan;
use washboard_spectrum::Tracker;

/// What the rows file holds of the campaign state.
pub(super) struct Rows {
    /// The harmonics after each vehicle (and initially).
    pub tracker: Tracker,
    /// One record per passage.
    pub passes: Vec<PassRecord>,
    /// The metrics after each passage.
    pub metrics: Vec<PassMetrics>,
    /// The road snapshots: (vehicle, samples [m]).
    pub snapshots: Vec<(usize, Vec<f64>)>,
}

/// Reads the first `state.passes + 1` lines of the rows file at `rows_path` and checks each and
/// their digest.
pub(super) fn read(
    rows_path: &Path,
    plan: &MultipassPlan,
    state: &StateFile,
) -> Result<Rows, Error> {
    let rows_text = std::fs::read_to_string(rows_path)
        .map_err(|e| refuse(rows_path, "", format!("cannot read: {e}")))?;
    let mut rows = Rows {
        tracker: Tracker::new(plan.harmonics),
        passes: Vec::with_capacity(state.passes),
        metrics: Vec::with_capacity(state.passes),
        snapshots: Vec::new(),
    };
    let mut lines = rows_text.lines();
    let mut rows_digest = RowsDigest::default();
    for k in 0..=state.passes {
        let text = lines.next().ok_or_else(|| {
            refuse(
                rows_path,
                &format!("line {}", k + 1),
                format!(
                    "missing: the state counts {} passages, so {} lines are needed",
                    state.passes,
                    state.passes + 1
                ),
            )
        })?;
        rows_digest.push(text);
        rows_digest.push("\n");
        let line = Line {
            path: rows_path,
            k,
            field: format!("line {}", k + 1),
        };
        line.read(text, plan, state.format, &mut rows)?;
    }
    if let Some(digest) = &state.rows_digest
        && *digest != rows_digest.hex()
    {
        return Err(refuse(
            rows_path,
            "",
            format!(
                "its first {} lines are not those {CHECKPOINT} counts (rows_digest): edited, or of another run",
                state.passes + 1
            ),
        ));
    }
    Ok(rows)
}

/// Line `k` (0: the initial road) of the rows file, for its checks and their messages.
struct Line<'a> {
    path: &'a Path,
    k: usize,
    /// `line {k + 1}`, the field its messages name.
    field: String,
}

impl Line<'_> {
    /// A refusal naming `{field}{suffix}` of this line.
    fn refuse(&self, suffix: &str, message: String) -> Error {
        refuse(self.path, &format!("{}{suffix}", self.field), message)
    }

    /// Parses the line, checks each of its parts and adds them to `rows`.
    fn read(
        &self,
        text: &str,
        plan: &MultipassPlan,
        format: u32,
        rows: &mut Rows,
    ) -> Result<(), Error> {
        let parsed: RowLine = serde_json::from_str(text)
            .map_err(|e| self.refuse("", format!("not a checkpoint row: {e}")))?;
        if format == FORMAT {
            self.check_identity(parsed.identity.as_deref(), plan)?;
        }
        self.check_harmonics(&parsed.row, plan)?;
        if let Some(road) = self.snapshot(parsed.road, plan)? {
            rows.snapshots.push((self.k, road));
        }
        if let Some(m) = self.metrics(parsed.metrics)? {
            rows.metrics.push(m);
        }
        if let Some(p) = self.pass(parsed.pass, &parsed.row, plan)? {
            rows.passes.push(p);
        }
        rows.tracker.push(from_row(&parsed.row))?;
        Ok(())
    }

    /// The harmonics row: `study.harmonics` entries, all finite.
    fn check_harmonics(&self, row: &[[f64; 4]], plan: &MultipassPlan) -> Result<(), Error> {
        if row.len() != plan.harmonics {
            return Err(self.refuse(
                ".row",
                format!(
                    "holds {} harmonics, study.harmonics = {}",
                    row.len(),
                    plan.harmonics
                ),
            ));
        }
        if row.iter().flatten().any(|v| !v.is_finite()) {
            return Err(self.refuse(".row", "a value is not finite".into()));
        }
        Ok(())
    }

    /// The road snapshot: present exactly after every `study.snapshot_every`-th vehicle, with
    /// one finite value per ring sample.
    fn snapshot(
        &self,
        road: Option<Vec<f64>>,
        plan: &MultipassPlan,
    ) -> Result<Option<Vec<f64>>, Error> {
        let n = plan.ring.len();
        let due = self.k > 0 && plan.snapshot_every.is_some_and(|every| self.k % every == 0);
        match (due, road) {
            (false, None) => Ok(None),
            (true, Some(road)) if road.len() == n && road.iter().all(|u| u.is_finite()) => {
                Ok(Some(road))
            }
            (true, _) => Err(self.refuse(
                ".road",
                format!(
                    "a snapshot of {n} finite samples is due after vehicle {}",
                    self.k
                ),
            )),
            (false, Some(_)) => Err(self.refuse(".road", "no snapshot is due here".into())),
        }
    }

    /// The pass metrics: on every line but the initial one.
    fn metrics(&self, metrics: Option<PassMetrics>) -> Result<Option<PassMetrics>, Error> {
        match (self.k, metrics) {
            (0, None) => Ok(None),
            (0, Some(_)) => Err(self.refuse(".metrics", "the initial row has no passage".into())),
            (_, None) => Err(self.refuse(".metrics", "missing".into())),
            (_, Some(m)) => Ok(Some(m)),
        }
    }

    /// The pass record: on every line but the initial one (whose harmonics must be the
    /// scenario's initial road's), numbered by its vehicle.
    fn pass(
        &self,
        pass: Option<PassRecord>,
        row: &[[f64; 4]],
        plan: &MultipassPlan,
    ) -> Result<Option<PassRecord>, Error> {
        match (self.k, pass) {
            (0, None) if from_row(row) != plan.initial => Err(self.refuse(
                ".row",
                "is not the harmonics of this scenario's initial road".into(),
            )),
            (0, None) => Ok(None),
            (0, Some(_)) => Err(self.refuse(".pass", "the initial row has no passage".into())),
            (_, None) => Err(self.refuse(".pass", "missing".into())),
            (k, Some(p)) if p.vehicle != k => {
                Err(self.refuse(".pass.vehicle", format!("is {}, expected {k}", p.vehicle)))
            }
            (_, Some(p)) => Ok(Some(p)),
        }
    }

    /// Line 1 of a format-6 rows file carries the run identity, and only line 1.
    fn check_identity(&self, identity: Option<&str>, plan: &MultipassPlan) -> Result<(), Error> {
        match (self.k, identity) {
            (0, Some(id)) if id == plan.resume_identity => Ok(()),
            (0, Some(_)) => {
                Err(self.refuse(".identity", "the rows belong to another scenario".into()))
            }
            (0, None) => Err(self.refuse(".identity", "missing".into())),
            (_, None) => Ok(()),
            (_, Some(_)) => Err(self.refuse(".identity", "only line 1 holds it".into())),
        }
    }
}
