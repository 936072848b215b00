//! Bad mooring-line input: each error names the key and the case file (issue 12). Schema and
//! value errors come from loading the case; geometric ones (an anchor off the seabed, a line too
//! short for its ends, no seabed for an anchored line) from building it. No numerical tolerance:
//! the checks are on the message text.

mod common;

use hydrofmu_host::case;
use hydrofmu_host::run::build;
use std::path::{Path, PathBuf};

fn dir(test: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("line_errors")
        .join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A buoy (no hydrodynamics, held by a stiff spring) and one 120 m line to an anchor 100 m
/// away on a 50 m deep seabed; `edit` changes the text.
fn text(edit: impl Fn(String) -> String) -> String {
    edit(common::BUOY_WITH_LINE.to_string())
}

/// The error of loading (or, when it loads, of building) the edited case, checked to name the
/// file and every needle.
fn check(test: &str, edit: impl Fn(String) -> String, needles: &[&str]) {
    let d = dir(test);
    let path = d.join("case.toml");
    std::fs::write(&path, text(edit)).unwrap();
    let msg = match case::load(&path) {
        Err(e) => e.to_string(),
        Ok(c) => build(&c, &d).err().expect("the case should be rejected"),
    };
    assert!(
        msg.starts_with(&format!("{}: ", path.display())),
        "the message does not name the file: {msg}"
    );
    for n in needles {
        assert!(msg.contains(n), "missing {n:?} in: {msg}");
    }
}

#[test]
fn test_line_errors_valid_case_builds_and_settles() {
    let d = dir("valid");
    let path = d.join("case.toml");
    std::fs::write(&path, text(|t| t)).unwrap();
    let c = case::load(&path).unwrap();
    let built = build(&c, &d).unwrap();
    assert!(built.columns.iter().any(|c| c == "moor.tension_b"));
}

#[test]
fn test_line_errors_too_short() {
    check(
        "short",
        |t| t.replace("length = 120.0", "length = 90.0"),
        &[
            "[[lines]] #1 (moor) length = 90",
            "shorter than",
            "between its ends",
        ],
    );
}

#[test]
fn test_line_errors_missing_body() {
    check(
        "missing",
        |t| t.replace("body = \"buoy\"", "body = \"float\""),
        &["[[lines]] #1 (moor) end_b.body = \"float\"", "not a body"],
    );
}

#[test]
fn test_line_errors_ea_not_positive() {
    check(
        "ea0",
        |t| t.replace("EA = 2e8", "EA = 0.0"),
        &["[[line_types]] #1 (chain) EA = 0", "> 0"],
    );
    check(
        "ea-",
        |t| t.replace("EA = 2e8", "EA = -5e7"),
        &["[[line_types]] #1 (chain) EA = -50000000", "> 0"],
    );
}

#[test]
fn test_line_errors_zero_elements() {
    check(
        "n0",
        |t| t.replace("n_elements = 10", "n_elements = 0"),
        &["[[lines]] #1 (moor) n_elements = 0", "≥ 1"],
    );
}

#[test]
fn test_line_errors_anchor_off_the_seabed() {
    check(
        "above",
        |t| {
            t.replace(
                "point = [-100.0, 0.0, -50.0]",
                "point = [-100.0, 0.0, -40.0]",
            )
        },
        &[
            "[[lines]] #1 (moor) end_a.point",
            "must lie on the seabed at z = -50",
        ],
    );
    check(
        "below",
        |t| {
            t.replace(
                "point = [-100.0, 0.0, -50.0]",
                "point = [-100.0, 0.0, -60.0]",
            )
        },
        &["[[lines]] #1 (moor) end_a.point", "below the seabed"],
    );
}

#[test]
fn test_line_errors_no_seabed_for_an_anchor() {
    check(
        "nodepth",
        |t| t.replace("[environment]\nwater_depth = 50.0\n", ""),
        &[
            "[[lines]] #1 (moor)",
            "water depth is infinite",
            "water_depth",
        ],
    );
}

#[test]
fn test_line_errors_unknown_type_and_key() {
    check(
        "type",
        |t| t.replace("type = \"chain\"", "type = \"wire\""),
        &["[[lines]] #1 (moor): type = \"wire\" is not a line type (known: chain)"],
    );
    check(
        "key",
        |t| t.replace("EA = 2e8", "EA = 2e8\nCd = 1.2"),
        &["unknown key `Cd` in [[line_types]] #1", "Cdn"],
    );
}

#[test]
fn test_line_errors_clump_weights() {
    let add = |entry: &'static str| {
        move |t: String| {
            t.replace(
                "n_elements = 10\n",
                &format!("n_elements = 10\nclump_weights = [{entry}]\n"),
            )
        }
    };
    check(
        "clump_out",
        add("{ at = 130.0, mass = 100.0 }"),
        &[
            "[[lines]] #1 (moor) clump_weights #1: at = 130 m",
            "strictly between 0 m",
            "120 m",
        ],
    );
    check(
        "clump_order",
        add("{ at = 60.0, mass = 100.0 }, { at = 30.0, mass = 1.0 }"),
        &[
            "[[lines]] #1 (moor) clump_weights #2: at = 30 m",
            "increasing order",
        ],
    );
    check(
        "clump_mass",
        add("{ at = 60.0, mass = -100.0 }"),
        &["[[lines]] #1 (moor) clump_weights #1 mass = -100", "≥ 0"],
    );
    check(
        "clump_volume",
        add("{ at = 60.0, volume = nan }"),
        &["[[lines]] #1 (moor) clump_weights #1 volume = NaN", "≥ 0"],
    );
    check(
        "clump_key",
        add("{ at = 60.0, weight = 100.0 }"),
        &["unknown key `weight` in [[lines]] #1", "at, mass, volume"],
    );
    let many = |t: String| {
        t.replace(
            "n_elements = 10\n",
            "n_elements = 2\nclump_weights = [{ at = 30.0, mass = 1.0 }, { at = 60.0, mass = 1.0 \
             }]\n",
        )
    };
    check(
        "clump_elements",
        many,
        &[
            "[[lines]] #1 (moor) n_elements = 2",
            "2 clump weights",
            "at least 3 elements",
        ],
    );
}
