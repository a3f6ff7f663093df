//! Every integration test of this crate in one binary (one link instead of one per file).
//! Each file below is a module of its own; `every_test_file_is_a_module_of_its_suite` keeps
//! every crate's list complete.

mod bounds;
mod campaign;
mod cli;
mod cli_bad_input;
mod cli_output_folder;
mod csv_table;
mod deposition;
mod deposition_io;
mod hardening_theory;
mod headline;
mod layers;
mod multipass;
mod outside_paths;
mod paper_section2;
mod paper_section3;
mod pass_metrics;
mod pass_theory;
mod paths;
mod plots;
mod quickstart;
mod report_browser;
mod resume_digests;
mod rigid_wheel;
mod road_laws;
mod road_profiles;
mod road_samples;
mod road_scenarios;
mod stability;
mod stop_conditions;
mod sweep;
mod sweep_columns;
mod sweep_guards;
mod sweep_merge;
mod track;
mod traffic;
mod traffic_files;
mod traffic_road_laws;
mod transient_passages;

/// A test file not listed in its crate's `tests/suite.rs` would silently never run (every crate
/// sets `autotests = false`): every `tests/*.rs` file of the workspace is a module of its suite,
/// or one of the root's binaries of their own (`campaign_alloc.rs`, `fuzz_scenarios.rs`,
/// `memory_limits.rs`).
#[test]
fn every_test_file_is_a_module_of_its_suite() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    let own = ["campaign_alloc.rs", "fuzz_scenarios.rs", "memory_limits.rs"];
    let mut dirs = vec![root.join("tests")];
    for entry in std::fs::read_dir(root.join("crates")).unwrap() {
        // Crates without a suite (one test file) keep cargo's automatic test targets.
        let tests = entry.unwrap().path().join("tests");
        if tests.join("suite.rs").is_file() {
            dirs.push(tests);
        }
    }
    for dir in dirs {
        let listed = std::fs::read_to_string(dir.join("suite.rs")).unwrap();
        for entry in std::fs::read_dir(&dir).unwrap() {
            let file = entry.unwrap().file_name().into_string().unwrap();
            let Some(stem) = file.strip_suffix(".rs") else {
                continue;
            };
            if stem == "suite" || (dir == root.join("tests") && own.contains(&file.as_str())) {
                continue;
            }
            assert!(
                listed.contains(&format!("mod {stem};")),
                "{}/{file} is not a module of its suite.rs",
                dir.display()
            );
        }
    }
}
