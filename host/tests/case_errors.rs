//! Bad case files: every error names the file and the key or the value at fault (issue 4, "Bad
//! case files: each error names the key or the value and the file"). Each test writes a small
//! TOML file to a temporary folder, loads it with `case::load` and checks the message. There is no
//! numerical tolerance here: the checks are on the message text.

use hydrofmu_host::case;
use std::path::{Path, PathBuf};

/// A fresh folder for one test.
fn dir(test: &str) -> PathBuf {
    let d = Path::new(env!("CARGO_TARGET_TMPDIR"))
        .join("case_errors")
        .join(test);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A valid case: one free body without hydrodynamics.
const BASE: &str = r#"
[simulation]
duration = 10.0
dt = 0.01

[[bodies]]
name = "float"
mass = 1000.0
inertia = [10.0, 10.0, 10.0]
cg = [0.0, 0.0, -1.0]
"#;

/// Writes `text` as `<test>/case.toml` and loads it, expecting an error; returns its text after
/// checking that it names the file.
fn load_err(test: &str, text: &str) -> String {
    let d = dir(test);
    let path = d.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let e = case::load(&path).expect_err("the case should be rejected");
    assert_eq!(e.file, path);
    let msg = e.to_string();
    assert!(
        msg.starts_with(&format!("{}: ", path.display())),
        "the message does not name the file: {msg}"
    );
    msg
}

/// Asserts that the error for `text` contains every one of `needles`.
fn check(test: &str, text: &str, needles: &[&str]) {
    let msg = load_err(test, text);
    for n in needles {
        assert!(msg.contains(n), "missing {n:?} in: {msg}");
    }
}

fn with(extra: &str) -> String {
    format!("{BASE}\n{extra}\n")
}

#[test]
fn test_case_errors_valid_base_loads() {
    let d = dir("valid");
    let path = d.join("my_case.toml");
    std::fs::write(&path, BASE).unwrap();
    let l = case::load(&path).unwrap();
    assert_eq!(l.name, "my_case");
    assert_eq!(l.text, BASE);
    assert_eq!(l.case.bodies[0].name, "float");
    assert_eq!(l.case.simulation.rho_inf, case::default_rho_inf());
}

#[test]
fn test_case_errors_unreadable_file() {
    let path = dir("unreadable").join("missing.toml");
    let e = case::load(&path).unwrap_err();
    let msg = e.to_string();
    assert!(
        msg.starts_with(&path.display().to_string()) && msg.contains("cannot read"),
        "{msg}"
    );
}

#[test]
fn test_case_errors_toml_syntax() {
    check(
        "syntax",
        &with("x = = 2"),
        &["invalid TOML", "extra `=`", "line 12, column 5"],
    );
}

#[test]
fn test_case_errors_unknown_key_in_body() {
    let text = BASE.replace("mass = 1000.0", "masss = 1000.0");
    check(
        "unknown_body_key",
        &text,
        &[
            "unknown key `masss`",
            "[[bodies]] #1",
            "expected one of name, bem_body, mass",
            "line 8, column 1",
        ],
    );
}

#[test]
fn test_case_errors_unknown_key_in_second_body() {
    let text = with(
        "[[bodies]]\nname = \"b\"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\ncg = [0.0, 0.0, \
         0.0]\nfixd = true",
    );
    check(
        "unknown_body2_key",
        &text,
        &["unknown key `fixd`", "[[bodies]] #2"],
    );
}

#[test]
fn test_case_errors_unknown_key_in_simulation() {
    let text = BASE.replace("dt = 0.01", "dt = 0.01\nstep = 0.01");
    check(
        "unknown_sim_key",
        &text,
        &[
            "unknown key `step`",
            "[simulation]",
            "expected one of duration, dt",
        ],
    );
}

#[test]
fn test_case_errors_unknown_table() {
    check(
        "unknown_table",
        &with("[solver]\nx = 1"),
        &[
            "unknown key `solver`",
            "at the top level",
            "expected one of simulation, hydro",
        ],
    );
}

#[test]
fn test_case_errors_unknown_key_in_waves_and_ptos() {
    check(
        "unknown_wave_key",
        &with("[waves]\ntype = \"regular\"\nheight = 1.0\nperiod = 8.0\nhs = 2.0"),
        &["unknown key `hs`", "[waves]", "Hs"],
    );
    check(
        "unknown_pto_key",
        &with(
            "[[ptos]]\ntype = \"linear\"\nbody1 = \"ground\"\nbody2 = \"float\"\npoint = [0.0, \
             0.0, 0.0]\naxis = [0.0, 0.0, 1.0]\ndampng = 1.0",
        ),
        &["unknown key `dampng`", "[[ptos]] #1"],
    );
}

#[test]
fn test_case_errors_missing_key() {
    check(
        "missing_dt",
        &BASE.replace("dt = 0.01", ""),
        &["missing key `dt`", "[simulation]"],
    );
    check(
        "missing_body_name",
        &BASE.replace("name = \"float\"", ""),
        &["missing key `name`", "[[bodies]] #1"],
    );
}

#[test]
fn test_case_errors_missing_simulation() {
    let text = BASE.replace("[simulation]\nduration = 10.0\ndt = 0.01\n", "");
    check("missing_simulation", &text, &["missing table [simulation]"]);
}

#[test]
fn test_case_errors_wrong_type() {
    check(
        "wrong_type",
        &BASE.replace("mass = 1000.0", "mass = \"heavy\""),
        &["key `mass`", "[[bodies]] #1", "\"heavy\"", "line 8"],
    );
}

#[test]
fn test_case_errors_bad_inertia_shape() {
    check(
        "inertia_shape",
        &BASE.replace("[10.0, 10.0, 10.0]", "[10.0, 10.0]"),
        &["key `inertia`", "[Ixx, Iyy, Izz] or a 3×3 matrix"],
    );
}

#[test]
fn test_case_errors_unknown_enum_value() {
    let text = with(
        "[[joints]]\ntype = \"revolut\"\nbody1 = \"ground\"\nbody2 = \"float\"\naxis = [0.0, 1.0, \
         0.0]",
    );
    check(
        "unknown_joint_type",
        &text,
        &[
            "unknown value \"revolut\"",
            "key `type`",
            "[[joints]] #1",
            "fixed, revolute, prismatic",
        ],
    );
    check(
        "unknown_wave_type",
        &with("[waves]\ntype = \"stil\""),
        &["unknown value \"stil\"", "[waves]"],
    );
}

#[test]
fn test_case_errors_duration_not_positive() {
    check(
        "duration",
        &BASE.replace("duration = 10.0", "duration = -1.0"),
        &["[simulation] duration = -1", "> 0"],
    );
}

#[test]
fn test_case_errors_dt_not_positive_or_nan() {
    check(
        "dt_zero",
        &BASE.replace("dt = 0.01", "dt = 0.0"),
        &["[simulation] dt = 0", "> 0"],
    );
    check(
        "dt_nan",
        &BASE.replace("dt = 0.01", "dt = nan"),
        &["[simulation] dt = NaN"],
    );
}

#[test]
fn test_case_errors_dt_larger_than_duration() {
    check(
        "dt_duration",
        &BASE.replace("dt = 0.01", "dt = 20.0"),
        &["dt = 20", "duration = 10"],
    );
}

#[test]
fn test_case_errors_rho_inf_range() {
    check(
        "rho_inf",
        &BASE.replace("dt = 0.01", "dt = 0.01\nrho_inf = 1.5"),
        &["[simulation] rho_inf = 1.5", "[0, 1]"],
    );
}

#[test]
fn test_case_errors_tolerance_and_iterations() {
    check(
        "tolerance",
        &BASE.replace("dt = 0.01", "dt = 0.01\ntolerance = 0.0"),
        &["[simulation] tolerance = 0"],
    );
    check(
        "max_iterations",
        &BASE.replace("dt = 0.01", "dt = 0.01\nmax_iterations = 0"),
        &["[simulation] max_iterations = 0"],
    );
}

#[test]
fn test_case_errors_no_bodies() {
    let sim = "[simulation]\nduration = 10.0\ndt = 0.01\n";
    check("no_bodies_key", sim, &["missing [[bodies]]"]);
    check(
        "empty_bodies",
        &format!("bodies = []\n{sim}"),
        &["no [[bodies]]"],
    );
}

#[test]
fn test_case_errors_body_names() {
    let second =
        "[[bodies]]\nname = \"float\"\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]\ncg = [0.0, 0.0, 0.0]";
    check(
        "duplicate_name",
        &with(second),
        &[
            "[[bodies]] #2",
            "name = \"float\" is already used by [[bodies]] #1",
        ],
    );
    check(
        "ground_name",
        &BASE.replace("name = \"float\"", "name = \"ground\""),
        &["name = \"ground\"", "reserved"],
    );
    check(
        "empty_name",
        &BASE.replace("name = \"float\"", "name = \"\""),
        &["[[bodies]] #1", "name = \"\"", "empty"],
    );
    check(
        "comma_name",
        &BASE.replace("name = \"float\"", "name = \"a,b\""),
        &["name = \"a,b\"", "commas"],
    );
}

#[test]
fn test_case_errors_free_body_mass() {
    check(
        "no_mass",
        &BASE.replace("mass = 1000.0", ""),
        &["[[bodies]] #1 \"float\"", "needs `mass`"],
    );
    check(
        "negative_mass",
        &BASE.replace("mass = 1000.0", "mass = -5.0"),
        &["[[bodies]] #1 \"float\" mass = -5"],
    );
}

#[test]
fn test_case_errors_fixed_body_needs_no_mass() {
    let d = dir("fixed_ok");
    let path = d.join("c.toml");
    std::fs::write(
        &path,
        BASE.replace(
            "mass = 1000.0\ninertia = [10.0, 10.0, 10.0]",
            "fixed = true",
        ),
    )
    .unwrap();
    case::load(&path).unwrap();
}

#[test]
fn test_case_errors_inertia_values() {
    check(
        "no_inertia",
        &BASE.replace("inertia = [10.0, 10.0, 10.0]", ""),
        &["\"float\"", "needs `inertia`"],
    );
    check(
        "inertia_zero",
        &BASE.replace("[10.0, 10.0, 10.0]", "[10.0, 0.0, 10.0]"),
        &["inertia = [10, 0, 10]", "> 0"],
    );
    check(
        "inertia_asymmetric",
        &BASE.replace(
            "[10.0, 10.0, 10.0]",
            "[[10.0, 1.0, 0.0], [0.0, 10.0, 0.0], [0.0, 0.0, 10.0]]",
        ),
        &["inertia = [[10, 1, 0]", "not symmetric"],
    );
    check(
        "inertia_indefinite",
        &BASE.replace(
            "[10.0, 10.0, 10.0]",
            "[[1.0, 2.0, 0.0], [2.0, 1.0, 0.0], [0.0, 0.0, 1.0]]",
        ),
        &["inertia = [[1, 2, 0]", "not positive definite"],
    );
}

#[test]
fn test_case_errors_bem_body_index() {
    let d = dir("bem_body_zero");
    std::fs::write(d.join("x.h5"), b"").unwrap();
    let text = format!(
        "[hydro]\nbem = \"x.h5\"\n{}",
        BASE.replace("name = \"float\"", "name = \"float\"\nbem_body = 0")
    );
    let path = d.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let msg = case::load(&path).unwrap_err().to_string();
    assert!(
        msg.contains(&path.display().to_string())
            && msg.contains("bem_body = 0")
            && msg.contains("1-based"),
        "{msg}"
    );
}

#[test]
fn test_case_errors_duplicate_bem_body() {
    let d = dir("bem_body_dup");
    std::fs::write(d.join("x.h5"), b"").unwrap();
    let body2 = "[[bodies]]\nname = \"b\"\nbem_body = 1\nmass = 1.0\ninertia = [1.0, 1.0, 1.0]";
    let text = format!(
        "[hydro]\nbem = \"x.h5\"\n{}\n{body2}\n",
        BASE.replace("name = \"float\"", "name = \"float\"\nbem_body = 1")
    );
    let path = d.join("case.toml");
    std::fs::write(&path, text).unwrap();
    let msg = case::load(&path).unwrap_err().to_string();
    assert!(
        msg.contains("[[bodies]] #2 \"b\": bem_body = 1 is already used by [[bodies]] #1"),
        "{msg}"
    );
}

#[test]
fn test_case_errors_bem_body_without_hydro() {
    check(
        "no_hydro",
        &BASE.replace("name = \"float\"", "name = \"float\"\nbem_body = 1"),
        &["\"float\" has bem_body = 1", "no [hydro]"],
    );
}

#[test]
fn test_case_errors_hydro_file_missing() {
    check(
        "bem_missing",
        &format!("[hydro]\nbem = \"nope.h5\"\n{BASE}"),
        &["[hydro] bem = \"nope.h5\"", "file not found"],
    );
}

#[test]
fn test_case_errors_hydro_coupling_value() {
    check(
        "coupling",
        &format!("[hydro]\nbem = \"x.h5\"\ncoupling = \"socket\"\n{BASE}"),
        &[
            "unknown value \"socket\"",
            "key `coupling`",
            "[hydro]",
            "expected direct or fmu",
        ],
    );
}

#[test]
fn test_case_errors_cg_required_without_bem() {
    check(
        "no_cg",
        &BASE.replace("cg = [0.0, 0.0, -1.0]", ""),
        &["\"float\"", "needs `cg`"],
    );
}

#[test]
fn test_case_errors_fixed_body_velocity() {
    let text = BASE.replace(
        "mass = 1000.0",
        "fixed = true\ninitial_velocity = [0.0, 0.0, 1.0, 0.0, 0.0, 0.0]\nmass = 1000.0",
    );
    check(
        "fixed_velocity",
        &text,
        &["initial_velocity", "fixed body cannot move"],
    );
}

#[test]
fn test_case_errors_linear_damping_negative_diagonal() {
    let text = BASE.replace(
        "mass = 1000.0",
        "mass = 1000.0\nlinear_damping = [1.0, 1.0, -1.0, 0.0, 0.0, 0.0]",
    );
    check("damping_matrix", &text, &["linear_damping", "-1", "≥ 0"]);
}

#[test]
fn test_case_errors_regular_waves_need_height_and_period() {
    check(
        "regular_height",
        &with("[waves]\ntype = \"regular\"\nperiod = 8.0"),
        &["[waves] type = \"regular\" needs `height`"],
    );
    check(
        "regular_period",
        &with("[waves]\ntype = \"regular\"\nheight = 1.0\nperiod = -8.0"),
        &["[waves] period = -8", "> 0"],
    );
}

#[test]
fn test_case_errors_irregular_waves_need_hs_tp() {
    check(
        "irregular_hs",
        &with("[waves]\ntype = \"irregular\"\nTp = 12.0"),
        &["needs `Hs`"],
    );
    check(
        "irregular_tp",
        &with("[waves]\ntype = \"irregular\"\nHs = 2.0\nTp = 0.0"),
        &["[waves] Tp = 0"],
    );
}

#[test]
fn test_case_errors_wave_ramp_and_gamma() {
    check(
        "ramp",
        &with("[waves]\ntype = \"regular\"\nheight = 1.0\nperiod = 8.0\nramp = -1.0"),
        &["[waves] ramp = -1"],
    );
    check(
        "gamma",
        &with(
            "[waves]\ntype = \"irregular\"\nHs = 2.0\nTp = 12.0\nspectrum = \"JONSWAP\"\ngamma = \
             0.0",
        ),
        &["[waves] gamma = 0"],
    );
}

#[test]
fn test_case_errors_elevation_file() {
    check(
        "elevation_no_file",
        &with("[waves]\ntype = \"elevation\""),
        &["type = \"elevation\" needs `file`"],
    );
    check(
        "elevation_missing",
        &with("[waves]\ntype = \"elevation\"\nfile = \"eta.txt\""),
        &["[waves] file = \"eta.txt\"", "file not found"],
    );
}

#[test]
fn test_case_errors_elevation_file_relative_to_case() {
    // The file is looked up next to the case file, not in the working folder.
    let d = dir("elevation_relative");
    std::fs::create_dir_all(d.join("data")).unwrap();
    std::fs::write(d.join("data/eta.txt"), "0 0\n1 0.1\n").unwrap();
    let path = d.join("case.toml");
    std::fs::write(
        &path,
        with("[waves]\ntype = \"elevation\"\nfile = \"data/eta.txt\""),
    )
    .unwrap();
    let l = case::load(&path).unwrap();
    assert_eq!(
        l.resolve(l.case.waves.file.as_ref().unwrap()),
        d.join("data/eta.txt")
    );
}

const JOINT: &str =
    "[[joints]]\ntype = \"prismatic\"\nbody1 = \"ground\"\nbody2 = \"float\"\naxis = [0.0, 0.0, \
     1.0]";

#[test]
fn test_case_errors_joint_unknown_body() {
    check(
        "joint_body",
        &with(&JOINT.replace("body2 = \"float\"", "body2 = \"flaot\"")),
        &["[[joints]] #1", "body2 = \"flaot\" is not a body", "float"],
    );
}

#[test]
fn test_case_errors_joint_ground_to_ground_and_self() {
    check(
        "joint_ground",
        &with(&JOINT.replace("body2 = \"float\"", "body2 = \"ground\"")),
        &["[[joints]] #1", "both \"ground\""],
    );
    check(
        "joint_self",
        &with(&JOINT.replace("body1 = \"ground\"", "body1 = \"float\"")),
        &["[[joints]] #1", "same body \"float\""],
    );
}

#[test]
fn test_case_errors_joint_axis() {
    check(
        "joint_no_axis",
        &with(&JOINT.replace("axis = [0.0, 0.0, 1.0]", "")),
        &["[[joints]] #1", "type = \"prismatic\" needs `axis`"],
    );
    check(
        "joint_zero_axis",
        &with(&JOINT.replace("[0.0, 0.0, 1.0]", "[0.0, 0.0, 0.0]")),
        &["[[joints]] #1 axis = [0, 0, 0]", "non-zero"],
    );
}

#[test]
fn test_case_errors_joint_spherical_needs_no_axis() {
    let d = dir("spherical_ok");
    let path = d.join("c.toml");
    std::fs::write(
        &path,
        with(
            "[[joints]]\ntype = \"spherical\"\nbody1 = \"ground\"\nbody2 = \"float\"\npoint = \
             [0.0, 0.0, 0.0]",
        ),
    )
    .unwrap();
    case::load(&path).unwrap();
}

const PTO: &str = "[[ptos]]\ntype = \"linear\"\nbody1 = \"ground\"\nbody2 = \"float\"\npoint = \
                   [0.0, 0.0, -1.0]\naxis = [0.0, 0.0, 1.0]\ndamping = 1.0e5";

#[test]
fn test_case_errors_pto_unknown_body() {
    check(
        "pto_body",
        &with(&PTO.replace("body1 = \"ground\"", "body1 = \"seabed\"")),
        &["[[ptos]] #1", "body1 = \"seabed\" is not a body"],
    );
}

#[test]
fn test_case_errors_pto_geometry() {
    let no_geometry = PTO.replace("point = [0.0, 0.0, -1.0]\naxis = [0.0, 0.0, 1.0]\n", "");
    check(
        "pto_none",
        &with(&no_geometry),
        &["[[ptos]] #1", "needs point1 + point2, or point + axis"],
    );
    let only_point1 = no_geometry.replace("damping", "point1 = [0.0, 0.0, 0.0]\ndamping");
    check(
        "pto_point1",
        &with(&only_point1),
        &["[[ptos]] #1", "point2 is missing"],
    );
    let both = PTO.replace("damping", "point1 = [0.0, 0.0, 0.0]\ndamping");
    check("pto_both", &with(&both), &["[[ptos]] #1", "not both"]);
    let same = no_geometry.replace(
        "damping",
        "point1 = [0.0, 0.0, 0.0]\npoint2 = [0.0, 0.0, 0.0]\ndamping",
    );
    check(
        "pto_same_points",
        &with(&same),
        &["point1 = point2 = [0, 0, 0]"],
    );
}

#[test]
fn test_case_errors_rotational_pto_axis() {
    let text = PTO
        .replace("\"linear\"", "\"rotational\"")
        .replace("axis = [0.0, 0.0, 1.0]\n", "");
    check(
        "rot_axis",
        &with(&text),
        &["[[ptos]] #1", "type = \"rotational\" needs `axis`"],
    );
}

#[test]
fn test_case_errors_pto_damping_stiffness() {
    check(
        "pto_damping",
        &with(&PTO.replace("damping = 1.0e5", "damping = -1.0")),
        &["[[ptos]] #1 damping = -1", "≥ 0"],
    );
    check(
        "pto_stiffness",
        &with(&PTO.replace("damping = 1.0e5", "stiffness = inf")),
        &["[[ptos]] #1 stiffness = inf"],
    );
}

#[test]
fn test_case_errors_table_pto() {
    let table = PTO.replace("\"linear\"", "\"table\"");
    check(
        "table_none",
        &with(&table),
        &["[[ptos]] #1", "needs force_table and/or velocity_table"],
    );
    let bad = table.replace(
        "damping = 1.0e5",
        "force_table = [[0.0, 0.0], [1.0, 5.0], [1.0, 6.0]]",
    );
    check(
        "table_order",
        &with(&bad),
        &["[[ptos]] #1 force_table row 3", "strictly increasing"],
    );
    let ok = table.replace(
        "damping = 1.0e5",
        "velocity_table = [[-1.0, 1.0e5], [1.0, -1.0e5]]",
    );
    let d = dir("table_ok");
    std::fs::write(d.join("c.toml"), with(&ok)).unwrap();
    case::load(&d.join("c.toml")).unwrap();
    let on_linear = PTO.replace("damping = 1.0e5", "force_table = [[0.0, 0.0], [1.0, 5.0]]");
    check(
        "table_on_linear",
        &with(&on_linear),
        &["force_table", "type = \"table\""],
    );
}

#[test]
fn test_case_errors_names_unique_across_items() {
    let text = with(&format!("{JOINT}\nname = \"float\""));
    check(
        "joint_name_clash",
        &text,
        &[
            "[[joints]] #1",
            "name = \"float\" is already used by [[bodies]] #1",
        ],
    );
    let text = with(&format!("{JOINT}\nname = \"j\"\n{PTO}\nname = \"j\""));
    check(
        "pto_name_clash",
        &text,
        &[
            "[[ptos]] #1",
            "name = \"j\" is already used by [[joints]] #1",
        ],
    );
}

#[test]
fn test_case_errors_output_every() {
    check(
        "every",
        &with("[output]\nevery = 0"),
        &["[output] every = 0"],
    );
}

#[test]
fn test_case_errors_env_reference_in_path() {
    // `${NAME}` in a file key is expanded from the environment; an unset variable is named.
    check(
        "env_unset",
        &with(
            "[waves]\ntype = \"elevation\"\nfile = \"${HYDROFMU_TEST_SURELY_UNSET_VAR}/eta.txt\"",
        ),
        &[
            "[waves] file = \"${HYDROFMU_TEST_SURELY_UNSET_VAR}/eta.txt\"",
            "HYDROFMU_TEST_SURELY_UNSET_VAR",
            "not set",
        ],
    );
    let d = dir("env_set");
    std::fs::write(d.join("eta.txt"), "0 0\n").unwrap();
    std::env::set_var("HYDROFMU_TEST_CASE_DIR", &d);
    let path = d.join("c.toml");
    std::fs::write(
        &path,
        with("[waves]\ntype = \"elevation\"\nfile = \"${HYDROFMU_TEST_CASE_DIR}/eta.txt\""),
    )
    .unwrap();
    let l = case::load(&path).unwrap();
    assert_eq!(
        l.resolve_file(l.case.waves.file.as_ref().unwrap()).unwrap(),
        d.join("eta.txt")
    );
}

#[test]
fn test_case_errors_equilibrium_mass_needs_bem_body() {
    check(
        "equilibrium_mass",
        &BASE.replace("mass = 1000.0", "mass = \"equilibrium\""),
        &["[[bodies]] #1", "\"equilibrium\"", "bem_body"],
    );
}

#[test]
fn test_case_errors_initial_rotation_point_finite() {
    check(
        "rotation_point",
        &BASE.replace(
            "cg = [0.0, 0.0, -1.0]",
            "cg = [0.0, 0.0, -1.0]\ninitial_rotation_point = [0.0, nan, 0.0]",
        ),
        &["initial_rotation_point", "finite"],
    );
}
