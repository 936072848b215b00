//! Clump weights and buoys on a line (`[[lines]] clump_weights`): a node of the mesh at each
//! one, its weight m g and its buoyancy ρ g V there. Checked on a taut vertical chain between an
//! anchor and a point fixed in the water, which stays straight, so that statics gives exact
//! sums: the tension rises from end A to end B by the submerged weight of the chain w L plus
//! the net weight (m − ρV) g of each clump (tolerance 1e-6 of the chain's weight: the static
//! tolerance 1e-10 m is a force error of EA/l · 1e-10 ≈ 1e-2 N per element here), and follows
//! the staircase of those weights along the line (1 %, see the test).

mod common;

use hydrofmu_host::mbd::StaticOptions;
use hydrofmu_host::run::build;

/// The line of the shared buoy case replaced by a taut vertical chain between an anchor and a
/// point fixed in the water, with a clump weight and a buoy on it.
fn case_text() -> String {
    let line = r#"[[lines]]
name = "riser"
type = "chain"
length = 40.0
n_elements = 10
end_a = { body = "ground", point = [0.0, 0.0, -50.0] }
end_b = { body = "ground", point = [0.0, 0.0, -9.9] }
clump_weights = [{ at = 15.0, mass = 2000.0, volume = 0.5 },
  { at = 31.0, mass = 500.0, volume = 5.0 }]
"#;
    let base = common::BUOY_WITH_LINE;
    format!("{}{line}", &base[..base.find("[[lines]]").expect("a line")])
}

#[test]
fn test_fea_clump_weights_on_a_vertical_chain() {
    let c = common::load_case_text("clump_weights", "case", &case_text());
    let d = c.path.parent().unwrap().to_path_buf();
    let mut built = build(&c, &d).unwrap();
    let n_user = built.n_user_joints();
    let sys = &mut built.system;
    sys.solve_static(&StaticOptions {
        tolerance: 1e-10,
        max_iterations: 100,
        hold_bodies: true,
    })
    .unwrap();
    // the shared case's defaults: ρ 1025 (no BEM file), g 9.81
    let (rho, g) = (1025.0, 9.81);
    let w = (50.0 - rho * std::f64::consts::PI * 0.05 * 0.05 / 4.0) * g;
    let clumps = [(15.0, 2000.0, 0.5), (31.0, 500.0, 5.0)];
    let net: Vec<f64> = clumps.iter().map(|&(_, m, v)| (m - rho * v) * g).collect();
    let cable = &sys.cables[0];
    // a node at each clump, 10 elements in all, and the line straight
    assert_eq!(cable.n_elements(), 10);
    for &(at, _, _) in &clumps {
        let node = cable
            .arcs
            .iter()
            .position(|&s| s == at)
            .unwrap_or_else(|| panic!("no node at {at} m: {:?}", cable.arcs));
        let p = cable.node_position(node);
        assert!(
            p[0].abs() < 1e-9 && p[1].abs() < 1e-9,
            "the line left the vertical: {p:?}"
        );
    }
    // the tension along the line, at each element's mid-point, against the exact staircase
    // T(s) = T_A + w s + Σ_{clumps below s} net: a gradient-deficient ANCF line shares the slope
    // r′ at a node, so its tension is continuous there and a clump's jump is spread over the
    // elements beside it (measured: 0.7 % of T next to a clump, 0.05–0.2 % one element further,
    // 0.001 % four elements off); 1 % of T, where a clump one element off would be 3 % off
    let ta = sys.joint_force_on_a(n_user)[2].abs();
    for k in 0..cable.n_elements() {
        let s_mid = (cable.arcs[k] + cable.arcs[k + 1]) / 2.0;
        let exact = ta
            + w * s_mid
            + clumps
                .iter()
                .zip(&net)
                .filter(|(c, _)| c.0 < s_mid)
                .map(|(_, n)| n)
                .sum::<f64>();
        let t = cable.tension(k, 0.5);
        eprintln!(
            "element {k} (s {s_mid:.2} m): T {t:.1} N, staircase {exact:.1} N ({:+.3} %)",
            100.0 * (t - exact) / exact
        );
        assert!(
            (t - exact).abs() < 1e-2 * exact,
            "element {k}: {t} vs {exact}"
        );
    }
    // end forces: the pins' vertical reactions (the pin at B holds the line up, at A down)
    let fa = sys.joint_force_on_a(n_user);
    let fb = sys.joint_force_on_a(n_user + 1);
    let rise = fb[2].abs() - fa[2].abs();
    let expected = w * 40.0 + net.iter().sum::<f64>();
    eprintln!(
        "end tensions A {:.2} N, B {:.2} N: rise {rise:.3} N vs w L + Σ net {expected:.3} N",
        fa[2].abs(),
        fb[2].abs()
    );
    assert!(
        (rise - expected).abs() < 1e-6 * w * 40.0,
        "rise {rise} vs {expected}"
    );
    assert!(fa[0].abs() < 1e-6 && fb[1].abs() < 1e-6);
}
