//! The IEA 15 MW turbine on a fixed base in the host (resources/cases/iea15_fixed_*.toml, written
//! by resources/turbines/iea15.py from the turbine's public definition): flexible tower (ElastoDyn
//! tower file, 10 corotational beam elements), nacelle and rotor as rigid bodies on the low-speed
//! shaft's revolute joint, rigid blades, BEM aerodynamics on the 50 AeroDyn stations of each
//! blade, ROSCO (the rosco 2.10.6 wheel's library and DISCON.IN) in the loop.

use hydrofmu_host::run::{build, run_in_memory, Recording};
use hydrofmu_verification::{edited_case as edited, rosco_installed, set_key as set};
use std::path::Path;

fn mean(r: &Recording, col: &str, from: f64) -> f64 {
    let t = r.column("time").unwrap();
    let v = r.column(col).unwrap_or_else(|| panic!("no column {col}"));
    let sel: Vec<f64> = t
        .iter()
        .zip(&v)
        .filter(|(t, _)| **t >= from)
        .map(|(_, v)| *v)
        .collect();
    sel.iter().sum::<f64>() / sel.len() as f64
}

/// The text without the section `header` (up to the next header or the end).
fn without_section(text: String, header: &str) -> String {
    let mut out = Vec::new();
    let mut skipping = false;
    for l in text.lines() {
        if l.starts_with('[') {
            skipping = l.trim() == header;
        }
        if !skipping {
            out.push(l);
        }
    }
    out.join("\n")
}

/// The text without the `[[bodies]]` entry named `name`.
fn without_body(text: String, name: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    let mut out = Vec::new();
    let mut skipping = false;
    for (i, l) in lines.iter().enumerate() {
        if l.starts_with('[') {
            skipping = l.trim() == "[[bodies]]"
                && lines
                    .get(i + 1)
                    .is_some_and(|n| n.starts_with(&format!("name = \"{name}\"")));
        }
        if !skipping {
            out.push(*l);
        }
    }
    out.join("\n")
}

/// A number or list line of an ElastoDyn file: the values before the key `key`.
fn elastodyn_value(text: &str, key: &str) -> f64 {
    text.lines()
        .find_map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            (w.len() > 1 && w[1] == key).then(|| w[0].parse().unwrap())
        })
        .unwrap_or_else(|| panic!("no {key}"))
}

/// The Rayleigh quotient (Hz) of an ElastoDyn mode shape φ(x) = Σ c_i x^i (x the span or height
/// fraction, coefficients c_2 … c_6 under the keys `{key}(2)` … `{key}(6)`) for a cantilever of
/// length `length` with the file's distributed properties (the `n_key` rows after the
/// `section` line and its two header lines; mass in column `mass`, stiffness in `stiffness`)
/// and a point mass `m_top` at its end: ω² = ∫EI φ''² / (∫μ φ² + m_top φ(1)²), linear between rows.
#[allow(clippy::too_many_arguments)]
fn rayleigh(
    text: &str,
    n_key: &str,
    section: &str,
    key: &str,
    mass: usize,
    stiffness: usize,
    length: f64,
    m_top: f64,
) -> f64 {
    let n = elastodyn_value(text, n_key) as usize;
    let lines: Vec<&str> = text.lines().collect();
    let start = lines.iter().position(|l| l.contains(section)).unwrap() + 3;
    let rows: Vec<Vec<f64>> = lines[start..start + n]
        .iter()
        .map(|l| l.split_whitespace().map(|w| w.parse().unwrap()).collect())
        .collect();
    let c: Vec<f64> = (2..=6)
        .map(|i| elastodyn_value(text, &format!("{key}({i})")))
        .collect();
    let at = |x: f64, col: usize| {
        let k = rows
            .windows(2)
            .position(|w| x >= w[0][0] && x <= w[1][0])
            .unwrap();
        let f = (x - rows[k][0]) / (rows[k + 1][0] - rows[k][0]);
        rows[k][col] + f * (rows[k + 1][col] - rows[k][col])
    };
    let phi = |x: f64| {
        c.iter()
            .enumerate()
            .map(|(i, ci)| ci * x.powi(i as i32 + 2))
            .sum::<f64>()
    };
    let d2 = |x: f64| {
        c.iter()
            .enumerate()
            .map(|(i, ci)| ci * ((i + 2) * (i + 1)) as f64 * x.powi(i as i32))
            .sum::<f64>()
            / (length * length)
    };
    let (mut k, mut m) = (0.0, 0.0);
    let steps = 4000;
    for j in 0..steps {
        let x = (j as f64 + 0.5) / steps as f64;
        k += at(x, stiffness) * d2(x).powi(2) * length / steps as f64;
        m += at(x, mass) * phi(x).powi(2) * length / steps as f64;
    }
    (k / (m + m_top * phi(1.0).powi(2))).sqrt() / (2.0 * std::f64::consts::PI)
}

/// Structure: the tower of the case file (its stations written from the ElastoDyn tower file by
/// resources/turbines/iea15.py) against the tower file's own first fore-aft mode shape. With the
/// rotor–nacelle assembly as a point mass on the tower top (its total mass, 947 765 kg: NacMass +
/// YawBrMass + HubMass + the blades) and no gravity — the idealization the Rayleigh quotient of
/// that shape models — the first bending frequency must lie below the quotient (an upper bound)
/// and within 1.5 % of it (the shape is a fitted polynomial, not this model's exact mode).
/// Measured: 0.3835 Hz vs 0.3860 Hz (−0.66 %). The full model (the RNA's inertia and offsets,
/// gravity, rotor parked) gives the fore-aft/side-side pair at 0.352 and 0.356 Hz, which sets
/// the tower's 1 % damping (β = 2ζ/ω). The IEA 15 MW report tabulates tower frequencies for its
/// monopile, not for this tower on a fixed base, so there is no published value to hold it to.
#[test]
fn test_iea15_turbine_tower_frequencies() {
    let Some(r) = hydrofmu_verification::reference_dir("test_iea15_turbine_tower_frequencies")
    else {
        return;
    };
    let tower = std::fs::read_to_string(r.join(
        "fowt/iea15_volturnus/OpenFAST/IEA-15-240-RWT-UMaineSemi/\
         IEA-15-240-RWT-UMaineSemi_ElastoDyn_tower.dat",
    ))
    .unwrap();
    let m_top = 947_765.0;
    // the tower file's first fore-aft shape TwFAM1Sh with TMassDen (column 1), TwFAStif (2)
    let reference = rayleigh(
        &tower,
        "NTwInpSt",
        "DISTRIBUTED TOWER PROPERTIES",
        "TwFAM1Sh",
        1,
        2,
        144.386 - 15.0,
        m_top,
    );
    let c = edited("iea15_fixed_steady_12.toml", |t| {
        let t = without_section(
            without_section(without_section(t, "[controller]"), "[rotor]"),
            "[wind]",
        );
        // the nacelle body becomes the point mass; the rotor body goes
        let t = without_body(t, "rotor");
        let t = set(set(t, "gravity", "0.0"), "mass", &format!("{m_top}"));
        set(
            set(t, "cg", "[0.0, 0.0, 144.386]"),
            "inertia",
            "[1.0, 1.0, 1.0]",
        )
    });
    let mut b = build(&c, &std::env::temp_dir()).unwrap();
    let f1 = b.system.natural_frequencies().unwrap()[0] / (2.0 * std::f64::consts::PI);
    let e = (f1 - reference) / reference;
    eprintln!(
        "tower + point mass: {f1:.4} Hz, Rayleigh quotient of the ElastoDyn shape {reference:.4} \
         Hz ({:+.2} %)",
        100.0 * e
    );
    assert!(e <= 0.0 && e > -0.015, "{f1} Hz vs {reference} Hz");
    // the full model, rotor parked: the fore-aft / side-side pair
    let c = edited("iea15_fixed_steady_12.toml", |t| {
        set(without_section(t, "[controller]"), "speed", "0.0")
    });
    let mut b = build(&c, &std::env::temp_dir()).unwrap();
    let w: Vec<f64> = b
        .system
        .natural_frequencies()
        .unwrap()
        .iter()
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect();
    eprintln!(
        "fixed-base turbine, rotor parked: {:.4} Hz (the shaft's free rotation), {:.4} Hz, {:.4} \
         Hz, {:.4} Hz",
        w[0], w[1], w[2], w[3]
    );
    assert!(
        w[0] < 1e-3,
        "the rotor turns freely on its shaft: {} Hz",
        w[0]
    );
    // the RNA's rotary inertia about the tower top and the weight lower the pair below the
    // point-mass value
    assert!(w[1] < f1 && w[2] < f1 && w[1] > 0.85 * f1, "{w:?}");
}

/// The report's "Rotor Performance" sheet (Documentation/IEA-15-240-RWT_tabular.xlsx, WISDEM's
/// steady states), linearly interpolated between its rows at the wind speeds: wind (m/s),
/// rotor speed (rpm), pitch (deg), aerodynamic power (MW: Power × Aero Power Coefficient / Power
/// Coefficient) and thrust (MN).
const ROTOR_PERFORMANCE: [(f64, f64, f64, f64, f64); 7] = [
    (6.00, 5.0000, 1.6129, 2.7258, 0.7936),
    (8.00, 5.6836, 0.0000, 6.6227, 1.3904),
    (10.59, 7.4618, 0.0000, 15.3744, 2.4194),
    (12.00, 7.4992, 6.1328, 15.6648, 1.6947),
    (15.00, 7.4992, 11.5547, 15.6648, 1.2470),
    (20.00, 7.4992, 17.7932, 15.6648, 0.9295),
    (25.00, 7.4992, 22.8802, 15.6648, 0.7725),
];

/// One steady run of `test_iea15_turbine_steady_states_against_the_report`: the fixed-base
/// case at wind speed `u` (m/s), starting at the table's rotor speed `rpm` and `pitch` (°), 200 s
/// without the skewed-wake correction (PS_Mode off at 10.59 m/s). Returns `u`, the means over the
/// last 30 s of [rotor speed (rpm), pitch (°), aero power (MW), thrust (MN)] and of
/// [generator speed, generator torque, generator power] (SI units of the recording).
fn steady_state(u: f64, rpm: f64, pitch: f64) -> (f64, [f64; 4], [f64; 3]) {
    let c = edited("iea15_fixed_steady_12.toml", |t| {
        let mut t = set(
            set(set(t, "duration", "200.0"), "speed", &format!("{u}")),
            "pitch",
            &format!("{pitch}"),
        );
        // the rotor's initial speed: the second `speed =` line (the [rotor]'s)
        let k = t.match_indices("\nspeed = ").nth(1).unwrap().0;
        let end = k + 1 + t[k + 1..].find('\n').unwrap();
        t.replace_range(k + 1..end, &format!("speed = {rpm}"));
        if u == 10.59 {
            t = set(t, "overrides", "{ LoggingLevel = 0, PS_Mode = 0 }");
        }
        // WISDEM's CCBlade has no skewed-wake correction
        t.replace(
            "\nblade_elements = ",
            "\nskewed_wake = false\nblade_elements = ",
        )
    });
    let r = run_in_memory(&c).unwrap();
    let from = 170.0;
    let ours = [
        mean(&r, "rotor.rpm", from),
        mean(&r, "blade.pitch", from).to_degrees(),
        mean(&r, "rotor.power", from) / 1e6,
        mean(&r, "rotor.thrust", from) / 1e6,
    ];
    (
        u,
        ours,
        [
            mean(&r, "generator.speed", from),
            mean(&r, "generator.torque", from),
            mean(&r, "generator.power", from),
        ],
    )
}

/// VS_Rgn2K (N·m s²), the k of the k ω² generator torque below rated, read from the semi's
/// DISCON.IN of the ROSCO wheel in fmpy_tests/.venv/site.
fn vs_rgn2k() -> f64 {
    let discon = std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(
        "fmpy_tests/.venv/site/Examples/Test_Cases/IEA-15-240-RWT/IEA-15-240-RWT-UMaineSemi/\
         IEA-15-240-RWT-UMaineSemi_DISCON.IN",
    ))
    .unwrap();
    discon
        .lines()
        .find_map(|l| {
            l.split_once('!')
                .filter(|(_, k)| k.split_whitespace().next() == Some("VS_Rgn2K"))
                .map(|(v, _)| v.trim().parse().unwrap())
        })
        .unwrap()
}

/// Steady states with ROSCO closing the loop, against the report's table (issue 13: rotor speed,
/// pitch, aerodynamic power and thrust within 3 %). The comparison models what WISDEM computed:
/// steady wind with the report's shear exponent 0.12 (its environment), rigid blades, no tower
/// influence, no skewed-wake correction (CCBlade has none; the cases have AeroDyn's on); the same
/// rotor geometry (cone 4°, tilt 6°, prebend). ROSCO runs as the wheel's
/// DISCON.IN sets it, but for its thrust limit ("peak shaving", PS_Mode) at 10.59 m/s: the
/// table's thrust peaks at rated (2.45 MN) with no limit, ROSCO's caps it near 80 % there (with
/// it on: thrust −17 %, power −5.5 %); its minimum-pitch schedule at low wind is what the table
/// does too (6 m/s: 1.5° vs 1.6°). Each run starts at the table's speed and pitch, lasts 200 s;
/// the averages of the last 30 s. ROSCO holds 7.56 rpm above rated (its VS_RefSpd, the report's
/// maximum rotor speed), the table 7.499 (its 95 m/s tip speed): +0.8 %. Pitch: 3 % above
/// rated, 0.3° where the table's pitch is small. Measured: speed ≤ 0.81 %, power ≤ 1.1 %,
/// thrust ≤ 0.9 %, pitch ≤ 1.8 % (12 m/s: 6.24° vs 6.13°). The controller's own targets are
/// checked too (below).
#[test]
fn test_iea15_turbine_steady_states_against_the_report() {
    if !rosco_installed("test_iea15_turbine_steady_states_against_the_report") {
        return;
    }
    let results: Vec<(f64, [f64; 4], [f64; 3])> = std::thread::scope(|s| {
        let handles: Vec<_> = ROTOR_PERFORMANCE
            .iter()
            .map(|&(u, rpm, pitch, _, _)| s.spawn(move || steady_state(u, rpm, pitch)))
            .collect();
        handles.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let rgn2k = vs_rgn2k();
    let mut worst = [0.0f64; 4];
    for ((u, ours, gen), &(_, rpm, pitch, power, thrust)) in results.iter().zip(&ROTOR_PERFORMANCE)
    {
        // the controller: 15 MW electrical above rated (VS_RtPwr, ROSCO's constant power), and
        // below rated the k ω² torque of VS_Rgn2K (the wheel's DISCON.IN: 32 804 687 N·m s²) within
        // 5 % (ROSCO tracks the tip-speed ratio here, VS_ControlMode = 2, so the torque is the
        // rotor's own at TSR 9, which k ω² gives with the toolbox's C_P)
        if *u >= 12.0 {
            assert!(
                (gen[2] - 15e6).abs() < 0.005 * 15e6,
                "U = {u}: electrical power {} W",
                gen[2]
            );
        }
        if *u == 8.0 {
            let k_omega2 = rgn2k * gen[0] * gen[0];
            eprintln!(
                "U = 8 m/s: generator torque {:.4e} N·m vs k ω² {k_omega2:.4e} ({:+.2} %)",
                gen[1],
                100.0 * (gen[1] - k_omega2) / k_omega2
            );
            assert!((gen[1] - k_omega2).abs() < 0.05 * k_omega2);
        }
        let refs = [rpm, pitch, power, thrust];
        let e: Vec<f64> = (0..4)
            .map(|k| (ours[k] - refs[k]) / refs[k].max(1e-9))
            .collect();
        eprintln!(
            "U = {u:5.2} m/s: {:.4} rpm vs {rpm:.4} ({:+.2} %), pitch {:.3}° vs {pitch:.3}°, power \
             {:.3} MW vs {power:.3} ({:+.2} %), thrust {:.4} MN vs {thrust:.4} ({:+.2} %)",
            ours[0], 100.0 * e[0], ours[1], ours[2], 100.0 * e[2], ours[3], 100.0 * e[3]
        );
        for k in [0, 2, 3] {
            worst[k] = worst[k].max(e[k].abs());
            assert!(e[k].abs() < 0.03, "U = {u}: {:?} vs {refs:?}", ours);
        }
        if pitch > 5.0 {
            worst[1] = worst[1].max(e[1].abs());
            assert!(e[1].abs() < 0.03, "U = {u}: pitch {} vs {pitch}", ours[1]);
        } else {
            assert!(
                (ours[1] - pitch).abs() < 0.3,
                "U = {u}: pitch {} vs {pitch}",
                ours[1]
            );
        }
    }
    eprintln!(
        "largest differences: speed {:.2} %, pitch (above rated) {:.2} %, power {:.2} %, thrust \
         {:.2} %",
        100.0 * worst[0],
        100.0 * worst[1],
        100.0 * worst[2],
        100.0 * worst[3]
    );
}

/// The rotor in the host against the steady rotor it is built from: the host's BEM on the
/// moving, rigid rotor (sections placed and moved by the rotor body, loads summed on the body)
/// at a held rotor speed, averaged over 30 s (about 3 turns), equals `aero::Rotor::performance`
/// of the same blade file and geometry averaged over 36 azimuths, within 0.3 % (the tower's
/// steady lean under the thrust tilts the shaft by a few hundredths of a degree; measured
/// below 0.05 %). 8 m/s at 5.684 rpm, shear 0.12.
#[test]
fn test_iea15_turbine_rotor_in_the_host_matches_the_steady_rotor() {
    let (u, rpm) = (8.0, 5.6836);
    let c = edited("iea15_fixed_steady_8.toml", |t| {
        let t = without_section(
            set(set(t, "duration", "60.0"), "pitch", "0.0"),
            "[controller]",
        );
        let k = t.match_indices("\nspeed = ").nth(1).unwrap().0;
        let end = k + 1 + t[k + 1..].find('\n').unwrap();
        let mut t = t;
        // the steady rotor has no skewed-wake correction (CCBlade's model): off here too
        t.replace_range(
            k + 1..end,
            &format!("speed = {rpm}\nfixed_speed = true\nskewed_wake = false"),
        );
        t
    });
    let r = run_in_memory(&c).unwrap();
    let (thrust, power, speed) = (
        mean(&r, "rotor.thrust", 30.0),
        mean(&r, "rotor.power", 30.0),
        mean(&r, "rotor.rpm", 30.0),
    );
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let (stations, polars) = hydrofmu_host::aero::blade_file::read_blade(
        &root.join("resources/turbines/iea15/blade_aero.csv"),
        117.0,
    )
    .unwrap();
    let rotor = hydrofmu_host::aero::Rotor {
        blades: 3,
        r_hub: 3.97,
        r_tip: 120.97,
        cone: 4f64.to_radians(),
        tilt: 6f64.to_radians(),
        stations,
        polars,
        options: Default::default(),
    };
    let apex_z = 150.00009;
    let wind = hydrofmu_host::aero::SteadyWind {
        speed: u,
        hub_height: apex_z,
        shear: 0.12,
    };
    let perf = rotor.performance(&wind, speed * std::f64::consts::PI / 30.0, 0.0, 1.225, 12);
    let (et, ep) = (
        (thrust - perf.thrust) / perf.thrust,
        (power - perf.power) / perf.power,
    );
    eprintln!(
        "host: thrust {thrust:.1} N, power {power:.1} W at {speed:.4} rpm; steady rotor: {:.1} N \
         ({:+.3} %), {:.1} W ({:+.3} %)",
        perf.thrust,
        100.0 * et,
        perf.power,
        100.0 * ep
    );
    assert!((speed - rpm).abs() < 1e-3 * rpm, "held speed {speed} rpm");
    assert!(et.abs() < 0.003 && ep.abs() < 0.003);
}

/// The first `count` natural frequencies (Hz) of one blade of resources/turbines/iea15/
/// blade_structure.csv as a cantilever of `elements` beam elements (each element's section
/// averaged over its span, as the turbine builds them; no gravity, not turning), its structural
/// twist kept or set to zero.
fn blade_frequencies(elements: usize, twist: bool, count: usize) -> Vec<f64> {
    use hydrofmu_host::fea::{Beam, BladeStructure};
    use hydrofmu_host::mbd::{Attachment, Joint, JointType, System};
    use nalgebra::Vector3;
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut s = BladeStructure::read(
        &root.join("resources/turbines/iea15/blade_structure.csv"),
        117.0,
    )
    .unwrap();
    if !twist {
        s.stations.iter_mut().for_each(|st| st.twist = 0.0);
    }
    let half = 0.5 * 117.0 / elements as f64;
    let beam = Beam::straight(
        "blade",
        Vector3::zeros(),
        Vector3::new(117.0, 0.0, 0.0),
        Vector3::z(),
        elements,
        |f| s.element_section(f * 117.0 - half, f * 117.0 + half, 0.0, 0.0),
    );
    let weld = Joint::between(
        "root".into(),
        JointType::Fixed,
        Attachment::BeamNode { beam: 0, node: 0 },
        Attachment::Ground(Vector3::zeros()),
        Vector3::x(),
    );
    let mut sys = System::with_meshes(
        vec![],
        vec![],
        vec![beam],
        vec![weld],
        vec![],
        0.0,
        0.9,
        1e-10,
        20,
    );
    sys.natural_frequencies()
        .unwrap()
        .iter()
        .take(count)
        .map(|w| w / (2.0 * std::f64::consts::PI))
        .collect()
}

/// Structure: the blades' beams against the ElastoDyn blade file's own first flapwise and
/// edgewise mode shapes. Untwisted (the shapes' uncoupled idealization) and converged (40
/// elements), the first flapwise and edgewise frequencies must lie below the Rayleigh quotients
/// of those shapes (upper bounds) and within 3 % of them — measured 0.5377 Hz vs 0.5429 Hz
/// (−0.96 %), 0.7285 Hz vs 0.7414 Hz (−1.74 %); the cases' 10 elements within 2 % of the
/// converged values (0.5289, 0.7182 Hz). With the structural twist the modes couple: within 3 %
/// of the untwisted ones (0.5294, 0.7169 Hz at 10 elements). Printed beside them, not held: the
/// report's isolated-blade values (Gaertner et al. 2020, Table 2.1, BeamDyn's full sections with
/// their mass and elastic-centre offsets): first flapwise 0.555 Hz, first edgewise 0.642 Hz —
/// ours, from ElastoDyn's offset-free properties, −3.1 % and +13.5 % (the deck's own edgewise
/// shape gives 0.741 Hz for them too); the report's values are not in the reference folder.
#[test]
fn test_iea15_turbine_blade_frequencies() {
    let Some(r) = hydrofmu_verification::reference_dir("test_iea15_turbine_blade_frequencies")
    else {
        return;
    };
    let text = std::fs::read_to_string(
        r.join("fowt/iea15_volturnus/OpenFAST/IEA-15-240-RWT/IEA-15-240-RWT_ElastoDyn_blade.dat"),
    )
    .unwrap();
    // the blade file's BldFl1Sh with FlpStff (column 4), BldEdgSh with EdgStff (5), BMassDen (3)
    let blade = |key: &str, stiffness: usize| {
        rayleigh(
            &text,
            "NBlInpSt",
            "DISTRIBUTED BLADE PROPERTIES",
            key,
            3,
            stiffness,
            117.0,
            0.0,
        )
    };
    let (flap_ref, edge_ref) = (blade("BldFl1Sh", 4), blade("BldEdgSh", 5));
    let plain = blade_frequencies(10, false, 4);
    let converged = blade_frequencies(40, false, 4);
    let twisted = blade_frequencies(10, true, 4);
    eprintln!(
        "blade, untwisted, 10 elements: {plain:.4?} Hz; 40 elements: {converged:.4?} Hz; twisted, \
         10 elements: {twisted:.4?} Hz"
    );
    eprintln!(
        "Rayleigh quotients of the ElastoDyn shapes: flapwise {flap_ref:.4} Hz, edgewise \
         {edge_ref:.4} Hz"
    );
    let (flap, edge) = (converged[0], converged[1]);
    eprintln!(
        "the report's isolated blade (Table 2.1): flapwise 0.555 Hz ({:+.1} %), edgewise 0.642 Hz \
         ({:+.1} %)",
        100.0 * (flap - 0.555) / 0.555,
        100.0 * (edge - 0.642) / 0.642
    );
    for (ours, reference, what) in [(flap, flap_ref, "flapwise"), (edge, edge_ref, "edgewise")] {
        let e = (ours - reference) / reference;
        eprintln!(
            "{what}, 40 elements: {ours:.4} Hz vs {reference:.4} Hz ({:+.2} %)",
            100.0 * e
        );
        assert!(
            e <= 0.0 && e > -0.03,
            "{what}: {ours} Hz vs the Rayleigh bound {reference} Hz"
        );
    }
    for k in 0..2 {
        assert!(
            (twisted[k] - plain[k]).abs() < 0.03 * plain[k],
            "{twisted:?} vs {plain:?}"
        );
        // the cases' 10 elements: each element's mass uniform over 11.7 m, the root's heavy
        // sections spread outboard, lowers the frequencies by 1.6 % (flap), 1.4 % (edge)
        assert!(
            (plain[k] - converged[k]).abs() < 0.02 * converged[k],
            "10 elements {plain:?} vs 40 {converged:?}"
        );
    }
}

/// Flexible blades (resources/cases/iea15_fixed_flexible_12.toml: 10 beam elements per blade on
/// pitch bearings, structural twist, the aerodynamic stations on the moving beams) at 12 m/s with
/// ROSCO: the rotor holds 7.56 rpm and 15 MW (0.5 %, the averages of the last 30 s of 150 s), the
/// aerodynamic power and the thrust are the report's within 3 % (measured +0.1 %, −1.2 %), the
/// mean out-of-plane tip deflection is downwind, 11.0 m. The blades bend the precone and prebend
/// (upwind, 4° and 4 m) away: the rotor sweeps more area than the rigid one, so ROSCO pitches
/// more to hold 15 MW (6.86° vs the rigid rotor's 6.24° and the table's 6.13°): the pitch is
/// printed, not held to the rigid table.
#[test]
fn test_iea15_turbine_flexible_blades_at_12() {
    if !rosco_installed("test_iea15_turbine_flexible_blades_at_12") {
        return;
    }
    let c = edited("iea15_fixed_flexible_12.toml", |t| {
        set(t, "duration", "150.0")
    });
    let r = run_in_memory(&c).unwrap();
    let from = 120.0;
    let (rpm, power, thrust, pitch) = (
        mean(&r, "rotor.rpm", from),
        mean(&r, "rotor.power", from),
        mean(&r, "rotor.thrust", from),
        mean(&r, "blade.pitch", from).to_degrees(),
    );
    let (electrical, tip) = (
        mean(&r, "generator.power", from),
        (1..=3)
            .map(|b| mean(&r, &format!("blade{b}.tip_oop"), from))
            .sum::<f64>()
            / 3.0,
    );
    let (_, _, _, p_ref, t_ref) = ROTOR_PERFORMANCE[3];
    eprintln!(
        "flexible blades, 12 m/s: {rpm:.4} rpm, {:.4} MW electrical, aero power {:.3} MW \
         ({:+.2} %), thrust {:.4} MN ({:+.2} %), pitch {pitch:.3}°, tip deflection {tip:.3} m out \
         of plane",
        electrical / 1e6,
        power / 1e6,
        100.0 * (power / 1e6 - p_ref) / p_ref,
        thrust / 1e6,
        100.0 * (thrust / 1e6 - t_ref) / t_ref
    );
    assert!((rpm - 7.56).abs() < 0.005 * 7.56 && (electrical - 15e6).abs() < 0.005 * 15e6);
    assert!(
        (power / 1e6 - p_ref).abs() < 0.03 * p_ref && (thrust / 1e6 - t_ref).abs() < 0.03 * t_ref
    );
    assert!(tip > 5.0 && tip < 20.0, "tip deflection {tip} m");
    assert!(pitch > 6.0 && pitch < 8.0, "pitch {pitch}°");
}
