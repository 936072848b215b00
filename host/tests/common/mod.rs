//! Case texts shared by the host's integration tests.

/// A buoy (no hydrodynamics, held by a stiff spring) and one 120 m line of 10 elements to an
/// anchor 100 m away on a 50 m deep seabed.
#[allow(dead_code)]
pub const BUOY_WITH_LINE: &str = r#"
[simulation]
duration = 1.0
dt = 0.01

[environment]
water_depth = 50.0

[[bodies]]
name = "buoy"
mass = 1e5
inertia = [1e6, 1e6, 1e6]
cg = [0.0, 0.0, 0.0]
linear_stiffness = [1e6, 1e6, 1e6, 1e8, 1e8, 1e8]

[[line_types]]
name = "chain"
diameter = 0.05
mass_per_length = 50.0
EA = 2e8

[[lines]]
name = "moor"
type = "chain"
length = 120.0
n_elements = 10
end_a = { body = "ground", point = [-100.0, 0.0, -50.0] }
end_b = { body = "buoy", point = [0.0, 0.0, -5.0] }
"#;

/// `text` written as `<name>.toml` in a folder of the test target's temporary directory and
/// loaded (paths in it resolve there).
#[allow(dead_code)]
pub fn load_case_text(folder: &str, name: &str, text: &str) -> hydrofmu_host::case::LoadedCase {
    let d = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(folder);
    std::fs::create_dir_all(&d).unwrap();
    let path = d.join(format!("{name}.toml"));
    std::fs::write(&path, text).unwrap();
    hydrofmu_host::case::load(&path).unwrap()
}
