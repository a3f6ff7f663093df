//! The memory the documented limits stand for, measured: a global allocator tracks the bytes
//! live at once, and a multipass run (plan, campaign and every output file, in memory as
//! `washboard::run` and `StudyResult::outputs` make them) at two ring sizes gives the peak
//! bytes per ring sample; with `study.snapshot_every` = 1 at two vehicle counts, the peak
//! bytes per snapshot sample. Each must stay within the per-sample figure that
//! `washboard::plan::cost` documents and its limits are sized by.

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::Path;
use std::sync::atomic::{AtomicUsize, Ordering};
use washboard::plan::cost;

struct Peak;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);

fn grow(bytes: usize) {
    let live = LIVE.fetch_add(bytes, Ordering::Relaxed) + bytes;
    PEAK.fetch_max(live, Ordering::Relaxed);
}

unsafe impl GlobalAlloc for Peak {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        grow(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE.fetch_sub(layout.size(), Ordering::Relaxed);
        grow(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Peak = Peak;

/// Peak bytes live above the start while fig7 with `sets` is planned, run and written in memory.
fn peak_of(sets: &[&str]) -> usize {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios/fig7-bilinear.json");
    let sets: Vec<String> = sets.iter().map(|s| s.to_string()).collect();
    let scenario = washboard::runner::load(&path, &sets).unwrap();
    let base = LIVE.load(Ordering::Relaxed);
    PEAK.store(base, Ordering::Relaxed);
    let result = washboard::run(&scenario).unwrap();
    let output = result.outputs(&scenario).unwrap();
    let peak = PEAK.load(Ordering::Relaxed) - base;
    drop((output, result));
    peak
}

/// Bytes per ring sample and per snapshot sample, each the slope between two sizes (so the
/// fixed cost of a run does not count), within the documented figures.
#[test]
fn the_documented_bytes_per_sample_hold() {
    // On the road as shipped (the wheel stays on it: the glued exact path) and on one 15 times
    // as high, where it flies from the first vehicle on (the exact flight mode holds its lap
    // beside the glued path's workspace): the figure must hold for both.
    let ring = |samples_per_wavelength: usize, amplitude: &str| {
        let n = 8 * samples_per_wavelength;
        let spw = format!("road.samples_per_wavelength={samples_per_wavelength}");
        (n, peak_of(&[&spw, "study.vehicles=2", amplitude]))
    };
    let mut per_sample = 0.0_f64;
    for amplitude in ["road.profile.amplitude=1", "road.profile.amplitude=15"] {
        let (n1, p1) = ring(1 << 11, amplitude);
        let (n2, p2) = ring(1 << 13, amplitude);
        let slope = (p2 - p1) as f64 / (n2 - n1) as f64;
        eprintln!(
            "ring, {amplitude}: {p1} B at {n1} samples, {p2} B at {n2}: {slope:.0} B a sample"
        );
        per_sample = per_sample.max(slope);
    }
    let snapshots = |vehicles: usize| {
        let v = format!("study.vehicles={vehicles}");
        peak_of(&[
            "road.samples_per_wavelength=1024",
            &v,
            "study.snapshot_every=1",
        ])
    };
    let (s1, s2) = (snapshots(10), snapshots(40));
    let per_snapshot_sample = (s2 - s1) as f64 / (30.0 * 8192.0);
    eprintln!(
        "snapshots: {s1} B at 10, {s2} B at 40 vehicles: {per_snapshot_sample:.0} B a sample"
    );
    assert!(
        per_sample <= cost::RING_BYTES_PER_SAMPLE as f64,
        "{per_sample:.0} B a ring sample, documented {}",
        cost::RING_BYTES_PER_SAMPLE
    );
    assert!(
        per_snapshot_sample <= cost::SNAPSHOT_BYTES_PER_SAMPLE as f64,
        "{per_snapshot_sample:.0} B a snapshot sample, documented {}",
        cost::SNAPSHOT_BYTES_PER_SAMPLE
    );
}
