//! The IEA 15 MW rotor alone (AeroDyn deck of ../shared/reference/fowt/iea15_volturnus: blade
//! file with its prebend, 50 polars, 3 blades, hub radius 3.97 m, tip radius 120.97 m, cone 4°
//! upwind, shaft tilt 6° from the ElastoDyn file) by `hydrofmu_host::aero::Rotor`, against the
//! rotor performance table `Cp_Ct_Cq.IEA15MW.txt` that ROSCO's toolbox computed with CCBlade
//! (BEM with Prandtl tip and hub losses, wake rotation, drag in the induction).
//!
//! The comparison models what that run did: uniform wind (10.74 m/s, no shear), cone, tilt and
//! prebend, no skewed-wake correction, 4 azimuths, TSR = ΩR/U on the tip radius, the
//! coefficients on CCBlade's rotorR = R cos(cone). Tolerance 3 % on C_P and C_T (issue 13) over
//! the region the turbine runs in below and near rated, TSR 6–10 and pitch 0 (ROSCO's minimum)
//! to 8° — measured: C_P within 2.8 %, C_T within 2.5 % (at TSR 9, pitch 0: +1.3 %, −0.8 %).
//! Outside it the differences grow, ours above the table's in C_P by up to 3.8 % at TSR 11
//! (a drag difference: the table's C_P there is matched with C_d × 1.3 — its polars are not
//! the reference folder's), from −14 % to +6 % in stall (TSR 3–5.5 at pitch ≤ 2°), and at the
//! high pitch of the above-rated schedule (TSR 4–5, pitch 16–20°) by C_P +1.7…+4.7 %, C_T
//! +2.4…+8 %, where the polars' interpolation (linear here, CCBlade's Akima splines) matters.

use hydrofmu_host::aero::aerodyn_files::{read_airfoil, read_blade, read_main};
use hydrofmu_host::aero::{BemOptions, BladeStation, Rotor, SteadyWind};
use hydrofmu_verification::reference_dir;
use std::path::Path;

/// The table's pitch (deg) and TSR vectors and its C_P, C_T, C_Q matrices (rows TSR, columns
/// pitch).
struct Table {
    pitch: Vec<f64>,
    tsr: Vec<f64>,
    cp: Vec<Vec<f64>>,
    ct: Vec<Vec<f64>>,
    cq: Vec<Vec<f64>>,
}

fn read_table(path: &Path) -> Table {
    let text = std::fs::read_to_string(path).unwrap();
    let mut blocks: Vec<Vec<Vec<f64>>> = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with('#') {
            blocks.push(Vec::new());
            continue;
        }
        let row: Vec<f64> = line
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect();
        if !row.is_empty() {
            blocks.last_mut().unwrap().push(row);
        }
    }
    let b: Vec<Vec<Vec<f64>>> = blocks.into_iter().filter(|b| !b.is_empty()).collect();
    Table {
        pitch: b[0][0].clone(),
        tsr: b[1][0].clone(),
        cp: b[3].clone(),
        ct: b[4].clone(),
        cq: b[5].clone(),
    }
}

fn rotor(deck: &Path) -> Rotor {
    let main =
        read_main(&deck.join("IEA-15-240-RWT-UMaineSemi/IEA-15-240-RWT-UMaineSemi_AeroDyn15.dat"))
            .unwrap();
    let polars = main
        .airfoil_files
        .iter()
        .map(|p| read_airfoil(p).unwrap())
        .collect();
    let nodes = read_blade(&main.blade_files[0]).unwrap();
    let stations = nodes
        .iter()
        .map(|n| BladeStation {
            span: n.span,
            curve: if std::env::var("NOCURVE").is_ok() {
                0.0
            } else {
                n.curve
            },
            chord: n.chord,
            twist: n.twist,
            airfoil: n.airfoil,
        })
        .collect();
    Rotor {
        blades: 3,
        r_hub: 3.97,
        r_tip: 120.97,
        cone: 4f64.to_radians(),
        tilt: 6f64.to_radians(),
        stations,
        polars,
        options: BemOptions::default(),
    }
}

#[test]
fn test_iea15_rotor_against_the_cp_ct_cq_table() {
    let Some(r) = reference_dir("test_iea15_rotor_against_the_cp_ct_cq_table") else {
        return;
    };
    let deck = r.join("fowt/iea15_volturnus/OpenFAST");
    let table = read_table(&deck.join("IEA-15-240-RWT/Cp_Ct_Cq.IEA15MW.txt"));
    let rotor = rotor(&deck);
    let (u, rho) = (10.74, 1.225);
    let wind = SteadyWind {
        speed: u,
        hub_height: 150.0,
        shear: 0.0,
    };
    // the table's normalization: CCBlade's rotorR = R_tip cos(cone) (its precurveTip left at
    // 0), the area π rotorR², C_Q on rotorR; TSR on R_tip
    let rr = rotor.r_tip * rotor.cone.cos();
    let q = 0.5 * rho * u * u * std::f64::consts::PI * rr * rr;
    let (mut worst_cp, mut worst_ct, mut at_cp, mut at_ct) =
        (0.0f64, 0.0f64, (0.0, 0.0), (0.0, 0.0));
    let mut checked = 0;
    for (i, &tsr) in table
        .tsr
        .iter()
        .enumerate()
        .filter(|(_, t)| (6.0..=10.0).contains(*t))
    {
        for (j, &pitch) in table
            .pitch
            .iter()
            .enumerate()
            .filter(|(_, p)| (0.0..=8.0).contains(*p))
        {
            let perf = rotor.performance(&wind, tsr * u / rotor.r_tip, pitch.to_radians(), rho, 4);
            let (cp, ct) = (perf.power / (q * u), perf.thrust / q);
            let (ecp, ect) = (
                (cp - table.cp[i][j]) / table.cp[i][j],
                (ct - table.ct[i][j]) / table.ct[i][j],
            );
            if pitch == 0.0 || pitch == 8.0 {
                eprintln!(
                    "TSR {tsr:4.1}, pitch {pitch:4.1}°: Cp {cp:.4} vs {:.4} ({:+.2} %), Ct {ct:.4} \
                     vs {:.4} ({:+.2} %), Cq {:.5} vs {:.5}",
                    table.cp[i][j],
                    100.0 * ecp,
                    table.ct[i][j],
                    100.0 * ect,
                    perf.torque / (q * rr),
                    table.cq[i][j]
                );
            }
            if ecp.abs() > worst_cp {
                (worst_cp, at_cp) = (ecp.abs(), (tsr, pitch));
            }
            if ect.abs() > worst_ct {
                (worst_ct, at_ct) = (ect.abs(), (tsr, pitch));
            }
            checked += 1;
        }
    }
    eprintln!(
        "IEA 15 MW rotor vs the ROSCO table, {checked} points (TSR 6–10, pitch 0–8°): largest \
         differences Cp {:.2} % (TSR {}, pitch {}°), Ct {:.2} % (TSR {}, pitch {}°)",
        100.0 * worst_cp,
        at_cp.0,
        at_cp.1,
        100.0 * worst_ct,
        at_ct.0,
        at_ct.1
    );
    assert_eq!(checked, 81);
    assert!(
        worst_cp < 0.03 && worst_ct < 0.03,
        "Cp {worst_cp}, Ct {worst_ct}"
    );
}
