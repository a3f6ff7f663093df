//! The multipass study's roads as ASAM OpenCRG files (plain text LDFI, straight reference
//! line, one lane; the format as [`washboard_road::crg`] writes it), the interchange format
//! vehicle-simulation tools read: `road.crg` the final road, and with `study.snapshot_every`
//! one file per snapshot, `road_<vehicle, 6 digits>.crg` (`road_000500.crg` after vehicle 500).
//!
//! The lane is [`LANE_WIDTH`] wide; its two borders carry the same longitudinal profile, so a
//! reader sees the ring's profile anywhere across the lane.

use crate::output::OutputFile;
use washboard_campaign::MultipassResult;
use washboard_error::Error;
use washboard_road::Ring;
use washboard_road::crg::format_crg;

/// Name of the final road's file.
pub const FINAL: &str = "road.crg";
/// Start of a snapshot's file name.
pub const SNAPSHOT_PREFIX: &str = "road_";
/// End of a snapshot's file name.
pub const SNAPSHOT_SUFFIX: &str = ".crg";
/// Width of the one lane [m] (a typical road lane; the profile does not vary across it).
pub const LANE_WIDTH: f64 = 3.0;

/// The snapshot file name of vehicle `vehicle`.
pub fn snapshot_name(vehicle: usize) -> String {
    format!("{SNAPSHOT_PREFIX}{vehicle:06}{SNAPSHOT_SUFFIX}")
}

/// An OpenCRG title line: ASCII only (others become `?`), at most 72 characters.
fn title(name: &str, what: &str) -> String {
    let text: String = format!("washboard {name}: {what}")
        .chars()
        .map(|c| {
            if c.is_ascii() && !c.is_ascii_control() {
                c
            } else {
                '?'
            }
        })
        .collect();
    text.chars().take(72).collect()
}

fn file(name: String, ring: &Ring, run: &str, what: &str) -> Result<OutputFile, Error> {
    let text = format_crg(ring, LANE_WIDTH, &title(run, what)).map_err(|source| Error::Crg {
        file: name.clone(),
        source,
    })?;
    Ok(OutputFile::text(name, text))
}

/// `road.crg` and one file per snapshot of `r`; `run` (the run's name) titles them.
pub fn files(r: &MultipassResult, run: &str) -> Result<Vec<OutputFile>, Error> {
    let mut out = vec![file(
        FINAL.into(),
        &r.road,
        run,
        &format!("road after {} vehicles", r.vehicles),
    )?];
    let mut ring = r.initial_road.clone();
    for (k, samples) in &r.snapshots {
        ring.samples_mut().copy_from_slice(samples);
        out.push(file(
            snapshot_name(*k),
            &ring,
            run,
            &format!("road after vehicle {k}"),
        )?);
    }
    Ok(out)
}
