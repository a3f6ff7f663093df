//! The campaign's steady loop allocates nothing per passage after the first on the exact path
//! (point contact and contact patch, a bilinear damper and Coulomb friction), counted by a
//! global allocator: its working buffers are sized by the first passage and reused, and the
//! state's per-pass rows (records, metrics, tracker rows, band PSDs) are reserved for every
//! remaining vehicle when the campaign starts. The general (adaptive integrator) path is
//! counted and reported; it allocates a constant number per passage (the integrator's own
//! solution and sample lists), which must not grow with the pass count.

use serde_json::Value;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::Path;
use washboard::campaign::{Campaign, PassRecord};
use washboard::plan::{Plan, StudyPlan};

struct Counting;

thread_local! {
    // Per thread: the test harness runs the tests on parallel threads.
    static ALLOCATIONS: Cell<usize> = const { Cell::new(0) };
    static BYTES: Cell<usize> = const { Cell::new(0) };
}

fn count(bytes: usize) {
    // `try_with`: an allocation during a thread's teardown is simply not counted.
    let _ = ALLOCATIONS.try_with(|a| a.set(a.get() + 1));
    let _ = BYTES.try_with(|b| b.set(b.get() + bytes));
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        count(layout.size());
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        count(new_size);
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// Allocations and bytes of each of `passes` passages, with their run-in laps.
fn counted(campaign: &mut Campaign<'_>, passes: usize) -> Vec<(usize, usize, usize)> {
    (0..passes)
        .map(|_| {
            let (a0, b0) = (ALLOCATIONS.with(Cell::get), BYTES.with(Cell::get));
            let record: PassRecord = campaign.pass().unwrap().clone();
            (
                ALLOCATIONS.with(Cell::get) - a0,
                BYTES.with(Cell::get) - b0,
                record.laps,
            )
        })
        .collect()
}

/// The plan of a shipped multipass scenario with `vehicles` vehicles and the fields `sets` set.
fn plan(name: &str, vehicles: usize, sets: &[(&str, &str, Value)]) -> Plan {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(format!("scenarios/{name}.json"));
    let mut tree: Value = serde_json::from_str(&std::fs::read_to_string(path).unwrap()).unwrap();
    tree["study"]["vehicles"] = vehicles.into();
    for (object, field, value) in sets {
        tree[*object][*field] = value.clone();
    }
    let scenario = washboard::scenario::from_value(tree, "alloc").unwrap();
    Plan::new(&scenario).unwrap()
}

/// Passes 2..=`passes` + 1 of a campaign on `plan` (after the first, which sizes the buffers).
fn after_the_first(plan: &Plan, passes: usize) -> Vec<(usize, usize, usize)> {
    let StudyPlan::Multipass(m) = &plan.study else {
        unreachable!("a multipass scenario")
    };
    let mut campaign = Campaign::new(m).unwrap();
    counted(&mut campaign, 1);
    counted(&mut campaign, passes)
}

fn assert_allocation_free(what: &str, plan: &Plan) {
    let passes = after_the_first(plan, 30);
    eprintln!("{what}: allocations, bytes and laps of passes 2..=31: {passes:?}");
    for (k, &(allocations, bytes, laps)) in passes.iter().enumerate() {
        assert_eq!(
            (allocations, bytes),
            (0, 0),
            "{what}: pass {} ({laps} laps) allocated {allocations} times, {bytes} bytes",
            k + 2
        );
    }
}

#[test]
fn the_exact_path_allocates_nothing_after_the_first_pass_with_a_contact_patch() {
    // fig7-bilinear as shipped: bilinear damper, contact patch a = 0.5 m.
    assert_allocation_free("patch, bilinear", &plan("fig7-bilinear", 40, &[]));
    // fig8-coulomb: Coulomb friction (stick–slip events), the same patch.
    assert_allocation_free("patch, coulomb", &plan("fig8-coulomb", 40, &[]));
}

#[test]
fn the_exact_path_allocates_nothing_after_the_first_pass_with_point_contact() {
    let point = [("vehicle", "contact_length", Value::from(0.0))];
    assert_allocation_free("point, bilinear", &plan("fig7-bilinear", 40, &point));
    assert_allocation_free("point, coulomb", &plan("fig8-coulomb", 40, &point));
}

#[test]
fn the_general_path_allocates_the_same_at_every_pass() {
    let dopri5 = [("solver", "method", Value::from("dopri5"))];
    let plan = plan("fig7-bilinear", 60, &dopri5);
    let StudyPlan::Multipass(m) = &plan.study else {
        unreachable!("a multipass scenario")
    };
    let mut campaign = Campaign::new(m).unwrap();
    counted(&mut campaign, 1);
    let early = counted(&mut campaign, 4);
    counted(&mut campaign, 40);
    let late = counted(&mut campaign, 4);
    eprintln!("general path: allocations, bytes and laps per pass: early {early:?}, late {late:?}");
    // Passes with the same number of run-in laps do the same work, so the same allocations
    // (give or take one regrowth of a vector whose length follows the integrator's step count,
    // which drifts as the road changes): nothing in the loop grows with the pass count.
    for &(ce, _, le) in &early {
        for &(cl, _, ll) in &late {
            if le == ll {
                assert!(
                    cl.abs_diff(ce) <= 1,
                    "pass with {le} laps: {ce} allocations early, {cl} late"
                );
            }
        }
    }
    let mean =
        |v: &[(usize, usize, usize)]| v.iter().map(|p| p.1 as f64).sum::<f64>() / v.len() as f64;
    assert!(
        mean(&late) <= 1.05 * mean(&early) + 4096.0,
        "bytes per pass grew: {} -> {}",
        mean(&early),
        mean(&late)
    );
}

#[test]
fn the_road_laws_allocate_nothing_after_the_first_pass() {
    // Relaxation (with the slope limit), transport and hardening on the total load: their
    // buffers (the FFT engine, the compression loads, the increments) are sized once.
    let laws = [
        ("deformation", "load", Value::from("total")),
        (
            "deformation",
            "relaxation",
            serde_json::json!({ "diffusivity": 1e-4, "repose_angle": 30.0 }),
        ),
        (
            "deformation",
            "transport",
            serde_json::json!({ "coefficient": 1e-7, "rolling_resistance": 0.2 }),
        ),
        (
            "deformation",
            "hardening",
            serde_json::json!({ "settlement_scale": 0.01, "exponent": 1.0 }),
        ),
    ];
    assert_allocation_free("road laws, patch", &plan("fig7-bilinear", 40, &laws));
}
