//! Solver checkpoints (issue 17 item 4, first part): a run continued from a checkpoint computes
//! the same bits as the run that wrote it. Each test runs a case from t = 0 writing a checkpoint
//! after step K, then builds the case afresh, restores the checkpoint and runs the remaining
//! steps; every output row after K must be equal bit for bit (tolerance 0: the point of the
//! checkpoint is an exact continuation). Cases: the project's own sphere decay (convolution,
//! still water, one body) and RM3 in a JONSWAP sea (two bodies, a prismatic joint, a PTO, the
//! wave phasors), shortened; and the refusals (another case, an unsupported coupling).

use hydrofmu_host::case::{self, LoadedCase};
use hydrofmu_host::run::{build, Built};
use std::path::{Path, PathBuf};

fn resources() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../resources/cases")
}

fn out_dir(test: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("checkpoint")
        .join(test);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// `resources/cases/<name>.toml` with its `duration = …` line replaced (paths still resolve
/// against the resources folder).
fn case_with(name: &str, duration: f64, extra: &str) -> LoadedCase {
    let path = resources().join(format!("{name}.toml"));
    let text = std::fs::read_to_string(&path).unwrap();
    let text: String = text
        .lines()
        .map(|l| {
            if l.starts_with("duration =") {
                format!("duration = {duration:?}\n")
            } else {
                format!("{l}\n")
            }
        })
        .collect();
    case::parse(&format!("{text}\n{extra}"), &path).unwrap()
}

/// Steps `from..to` of `built`, the output row after each; a checkpoint after `save_after`
/// steps when given.
fn steps(
    built: &mut Built,
    from: u64,
    to: u64,
    save_after: Option<u64>,
) -> (Vec<Vec<f64>>, Vec<u8>) {
    let mut rows = Vec::new();
    let mut saved = Vec::new();
    let mut row = Vec::new();
    for k in from..to {
        if save_after == Some(k) {
            saved = built.save_checkpoint(k).expect("checkpoint");
        }
        built.system.commit_hydro(built.dt).unwrap();
        built.system.step(built.dt).unwrap();
        built.row(&mut row);
        rows.push(row.clone());
    }
    (rows, saved)
}

/// Runs `case` for `n` steps with a checkpoint after `k`, continues a fresh build from it, and
/// compares the rows after `k` bit for bit.
fn continues_exactly(test: &str, case: &LoadedCase, n: u64, k: u64) {
    let dir = out_dir(test);
    let mut first = build(case, &dir).unwrap();
    first.system.initialize(0.0).unwrap();
    let (rows, saved) = steps(&mut first, 0, n, Some(k));
    assert!(!saved.is_empty());
    let mut second = build(case, &dir).unwrap();
    assert_eq!(second.restore_checkpoint(&saved).unwrap(), k);
    let (resumed, _) = steps(&mut second, k, n, None);
    assert_eq!(resumed.len(), rows[k as usize..].len());
    for (i, (a, b)) in rows[k as usize..].iter().zip(&resumed).enumerate() {
        let same = a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits());
        assert!(
            same,
            "{test}: row {} after the checkpoint differs:\n{a:?}\n{b:?}",
            i + 1
        );
    }
    // the run moved after the checkpoint: the comparison is not of constant rows
    let moved = rows[k as usize][1..]
        .iter()
        .zip(&rows[n as usize - 1][1..])
        .any(|(x, y)| x != y);
    assert!(moved, "{test}: nothing moved after the checkpoint");
}

#[test]
fn test_checkpoint_sphere_decay_continues_bit_for_bit() {
    // 10 s at dt 0.01: the checkpoint at 3 s, in the middle of the decay
    continues_exactly("sphere", &case_with("sphere_decay", 10.0, ""), 1000, 300);
}

#[test]
fn test_checkpoint_rm3_irregular_continues_bit_for_bit() {
    // 30 s at dt 0.01 inside the ramp: two bodies, a prismatic joint, the PTO, the phasors
    continues_exactly("rm3", &case_with("rm3_irregular", 30.0, ""), 3000, 1234);
}

#[test]
fn test_checkpoint_of_another_case_refused() {
    let dir = out_dir("other");
    let mut a = build(&case_with("sphere_decay", 10.0, ""), &dir).unwrap();
    a.system.initialize(0.0).unwrap();
    let (_, saved) = steps(&mut a, 0, 20, Some(10));
    let mut b = build(&case_with("sphere_decay", 20.0, ""), &dir).unwrap();
    let e = b.restore_checkpoint(&saved).unwrap_err();
    assert!(
        e.contains("duration = 10 s") && e.contains("duration = 20 s"),
        "{e}"
    );
    let mut c = build(&case_with("rm3_decay", 10.0, ""), &dir).unwrap();
    let e = c.restore_checkpoint(&saved).unwrap_err();
    assert!(e.starts_with("checkpoint: "), "{e}");
    let e = c.restore_checkpoint(&saved[..saved.len() / 2]).unwrap_err();
    assert!(e.starts_with("checkpoint: "), "{e}");
    assert!(c.restore_checkpoint(b"not a checkpoint").is_err());
}

#[test]
fn test_checkpoint_fmu_coupling_refused() {
    let dir = out_dir("fmu");
    let path = resources().join("sphere_decay.toml");
    let text: String = std::fs::read_to_string(&path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("coupling"))
        .map(|l| format!("{l}\n"))
        .collect::<String>()
        .replace("[hydro]\n", "[hydro]\ncoupling = \"fmu\"\n");
    let loaded = case::parse(&text, &path).unwrap();
    assert_eq!(
        loaded.case.hydro.as_ref().unwrap().coupling,
        case::Coupling::Fmu
    );
    let mut built = build(&loaded, &dir).unwrap();
    built.system.initialize(0.0).unwrap();
    let e = built.save_checkpoint(0).unwrap_err();
    assert!(e.contains("coupling = \"direct\""), "{e}");
}
