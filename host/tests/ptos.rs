//! PTOs and springs against analytic results (no hydrodynamics): a table PTO that encodes a
//! linear law reproduces the linear PTO; a rotational spring on a revolute joint oscillates at
//! √(k/I); absorbed power of a damper is c ẋ².

use hydrofmu_host::case::parse;
use hydrofmu_host::run::{run_in_memory, Recording};

fn run(name: &str, text: &str) -> Recording {
    let dir = std::env::temp_dir().join(format!("hydrofmu-ptos-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    run_in_memory(&parse(text, &path).unwrap()).unwrap()
}

const SLIDER: &str = r#"
[simulation]
duration = 5.0
dt = 0.005
gravity = 0.0
[[bodies]]
name = "b"
mass = 2.0
inertia = [1.0, 1.0, 1.0]
cg = [0.0, 0.0, 0.0]
initial_offset = [0.0, 0.0, 0.2, 0.0, 0.0, 0.0]
[[joints]]
type = "prismatic"
body1 = "ground"
body2 = "b"
axis = [0.0, 0.0, 1.0]
"#;

/// A table PTO F = F_x(x) + F_v(ẋ) with linear tables equal to −k x and −c ẋ gives the linear
/// PTO's trajectory (the tables are exact for a linear law inside their range) to 1e-9 m.
#[test]
fn test_ptos_table_equals_linear() {
    let lin = run(
        "linear",
        &format!(
            "{SLIDER}[[ptos]]\nname = \"p\"\ntype = \"linear\"\nbody1 = \"ground\"\nbody2 = \
             \"b\"\npoint = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\nstiffness = 50.0\ndamping = \
             3.0\n"
        ),
    );
    let tab = run(
        "table",
        &format!(
            "{SLIDER}[[ptos]]\nname = \"p\"\ntype = \"table\"\nbody1 = \"ground\"\nbody2 = \
             \"b\"\npoint = [0.0, 0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\nforce_table = [[-10.0, \
             500.0], [10.0, -500.0]]\nvelocity_table = [[-100.0, 300.0], [100.0, -300.0]]\n"
        ),
    );
    let (a, b) = (lin.column("b.z").unwrap(), tab.column("b.z").unwrap());
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-9, "{worst}");
    // damped oscillator: |z| ≤ z0 e^{−c t/2m}/√(1 − ζ²) (ζ = 0.15, factor 1.011); over the last
    // 2 s (more than one period 2π/ω_d = 1.27 s) the largest |z| lies between half and all of
    // the envelope at the window's start
    let t = lin.column("time").unwrap();
    let w0 = a.len() - 400;
    let env = 0.2 * (-3.0 / 4.0 * t[w0]).exp() * 1.012;
    let tail = a[w0..].iter().fold(0.0f64, |m, z| m.max(z.abs()));
    assert!(
        tail <= env && tail > 0.5 * env,
        "decay envelope {tail} vs {env}"
    );
    // absorbed power = −F ẋ = k x ẋ + c ẋ²
    let (p, x, v) = (
        lin.column("p.power").unwrap(),
        lin.column("p.stroke").unwrap(),
        lin.column("p.rate").unwrap(),
    );
    for i in 0..p.len() {
        let want = 50.0 * x[i] * v[i] + 3.0 * v[i] * v[i];
        assert!((p[i] - want).abs() < 1e-9 * (1.0 + want.abs()));
    }
}

/// A rotational spring k about the revolute axis through the CG: θ(t) = θ0 cos(√(k/I) t), with
/// I = 4, k = 16 → ω = 2 rad/s; generalized-α at dt = 0.005 is within 1e-3 of the exact solution
/// (phase error O((ωh)²)).
#[test]
fn test_ptos_rotational_spring_frequency() {
    let text = r#"
[simulation]
duration = 6.0
dt = 0.005
[[bodies]]
name = "flap"
mass = 10.0
inertia = [1.0, 4.0, 1.0]
cg = [0.0, 0.0, -1.0]
initial_offset = [0.0, 0.0, 0.0, 0.0, 0.1, 0.0]
[[joints]]
name = "hinge"
type = "revolute"
body1 = "ground"
body2 = "flap"
point = [0.0, 0.0, -1.0]
axis = [0.0, 1.0, 0.0]
[[ptos]]
name = "spring"
type = "rotational"
body1 = "ground"
body2 = "flap"
axis = [0.0, 1.0, 0.0]
stiffness = 16.0
"#;
    let r = run("rotational", text);
    let t = r.column("time").unwrap();
    let th = r.column("flap.ry").unwrap();
    let worst = t
        .iter()
        .zip(&th)
        .map(|(t, y)| (y - 0.1 * (2.0 * t).cos()).abs())
        .fold(0.0, f64::max);
    assert!(worst < 1e-3 * 0.1 * 10.0, "max error {worst}");
    // the hinge carries the weight: its vertical reaction on the flap is +m g
    let fz = r.column("hinge.Fz").unwrap();
    assert!(
        (fz[fz.len() / 2] - 10.0 * 9.81).abs() < 1e-3 * 98.1,
        "Fz = {}",
        fz[fz.len() / 2]
    );
}
